#include "fdi/geometric/residual_generator.hpp"

#include <limits>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::geometric {

ResidualBank::ResidualBank(const ResidualBankDesign& design) {
  if (!design.discrete()) {
    throw InvalidArgument(
        "ResidualBank needs a discrete design (period_s > 0); a continuous design is for "
        "analysis only");
  }
  const Eigen::Index p = design.outputs(), n = design.states();
  const Eigen::Index m = design.input_matrix.cols();
  Eigen::Index total_q = 0, total_rho = 0;
  for (const ChannelDesign& ch : design.channels) {
    Block b;
    b.feasible = ch.feasible();
    if (b.feasible) {
      b.w_offset = total_q;
      b.q = ch.Q.rows();
      b.rho_offset = total_rho;
      b.rho = ch.H.rows();
      b.F = ch.F;
      b.M = ch.M;
      b.c = ch.c;
      total_q += b.q;
      total_rho += b.rho;
    }
    blocks_.push_back(std::move(b));
  }
  Kz_.resize(total_q, p);
  QGammaO_.resize(total_q, m);
  QPsi_.resize(total_q, n);
  start_.resize(total_q, p);
  H_.resize(total_rho, p);
  for (size_t j = 0; j < blocks_.size(); ++j) {
    const Block& b = blocks_[j];
    if (!b.feasible) continue;
    const ChannelDesign& ch = design.channels[j];
    Kz_.middleRows(b.w_offset, b.q) = ch.Kz;
    QGammaO_.middleRows(b.w_offset, b.q) = ch.Q_Gamma_O;
    QPsi_.middleRows(b.w_offset, b.q) = ch.Q_Psi;
    start_.middleRows(b.w_offset, b.q) = ch.start;
    H_.middleRows(b.rho_offset, b.rho) = ch.H;
  }
  c_z_ = design.c_z;
  y_.setZero(p);
  hy_.setZero(total_rho);
  rho_.setZero(total_rho);
  drive_.setZero(total_q);
  w_.setZero(total_q);
  w_next_.setZero(total_q);
}

void ResidualBank::CheckSizes(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Index o,
                              Eigen::Index e, Eigen::Index r) const {
  if (z.size() != c_z_.size() || o != QGammaO_.cols() || e != QPsi_.cols() ||
      r != static_cast<Eigen::Index>(blocks_.size())) {
    throw InvalidArgument("ResidualBank: expected z of size " + std::to_string(c_z_.size()) +
                          ", O of size " + std::to_string(QGammaO_.cols()) + ", e of size " +
                          std::to_string(QPsi_.cols()) + " and r of size " +
                          std::to_string(blocks_.size()));
  }
}

void ResidualBank::Reset(const Eigen::Ref<const Eigen::VectorXd>& z0) {
  CheckSizes(z0, QGammaO_.cols(), QPsi_.cols(), static_cast<Eigen::Index>(blocks_.size()));
  y_ = z0 - c_z_;
  w_.noalias() = start_ * y_;  // w_0 = pinv(M) H (z_0 − c_z)
  started_ = true;
}

void ResidualBank::Step(const Eigen::Ref<const Eigen::VectorXd>& z,
                        const Eigen::Ref<const Eigen::VectorXd>& O,
                        const Eigen::Ref<const Eigen::VectorXd>& e, Eigen::Ref<Eigen::VectorXd> r) {
  CheckSizes(z, O.size(), e.size(), r.size());
  if (!started_) Reset(z);
  y_ = z - c_z_;
  hy_.noalias() = H_ * y_;
  drive_.noalias() = QGammaO_ * O;
  drive_.noalias() += QPsi_ * e;
  drive_.noalias() -= Kz_ * y_;
  for (size_t j = 0; j < blocks_.size(); ++j) {
    const Block& b = blocks_[j];
    if (!b.feasible) {
      r(static_cast<Eigen::Index>(j)) = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    auto w = w_.segment(b.w_offset, b.q);
    auto rho = rho_.segment(b.rho_offset, b.rho);
    rho.noalias() = b.M * w;
    rho -= hy_.segment(b.rho_offset, b.rho);
    r(static_cast<Eigen::Index>(j)) = b.c.dot(rho);
    auto next = w_next_.segment(b.w_offset, b.q);
    next.noalias() = b.F * w;
    next += drive_.segment(b.w_offset, b.q);
  }
  w_.swap(w_next_);
}

ResidualBankDesign ResidualGenerator::OneChannel(const ResidualBankDesign& design, int channel) {
  if (channel < 0 || channel >= static_cast<int>(design.channels.size())) {
    throw InvalidArgument("ResidualGenerator: channel " + std::to_string(channel) +
                          " is out of range (the bank has " +
                          std::to_string(design.channels.size()) + ")");
  }
  const ChannelDesign& ch = design.channels[channel];
  if (!ch.feasible()) {
    throw InvalidArgument("ResidualGenerator: channel " + std::to_string(channel) +
                          " is infeasible: " + ch.reason);
  }
  ResidualBankDesign one;
  one.plant = design.plant;
  one.period_s = design.period_s;
  one.input_matrix = design.input_matrix;
  one.c_z = design.c_z;
  one.channels.push_back(ch);
  return one;
}

ResidualGenerator::ResidualGenerator(const ResidualBankDesign& design, int channel)
    : bank_(OneChannel(design, channel)), r_(1) {}

double ResidualGenerator::Step(const Eigen::Ref<const Eigen::VectorXd>& z,
                               const Eigen::Ref<const Eigen::VectorXd>& O,
                               const Eigen::Ref<const Eigen::VectorXd>& e) {
  bank_.Step(z, O, e, r_);
  return r_(0);
}

}  // namespace fdi::geometric
