#include "fdi/geometric/bank_analysis.hpp"

#include <limits>
#include <sstream>

#include "fdi/common/error.hpp"
#include "internal.hpp"

namespace fdi::geometric {

const char* ToString(FaultIsolability isolability) {
  switch (isolability) {
    case FaultIsolability::kIsolable:
      return "isolable";
    case FaultIsolability::kDetectableOnly:
      return "detectable_only";
    case FaultIsolability::kInvisible:
      return "invisible";
  }
  return "unknown";
}

std::string BankAnalysis::Summary() const {
  std::ostringstream os;
  for (size_t i = 0; i < omega.size(); ++i) {
    os << "fault " << i << ": " << ToString(isolability[i]) << " (Omega = {";
    for (size_t k = 0; k < omega[i].size(); ++k) os << (k ? ", " : "") << omega[i][k];
    os << "})\n";
  }
  return os.str();
}

BankAnalysis AnalyzeBank(const ResidualBankDesign& design, const Eigen::MatrixXd& directions,
                         const BankAnalysisOptions& options) {
  internal::RequireRows(directions, design.states(), "AnalyzeBank");
  internal::RequireFinite(directions, "AnalyzeBank");
  if (!(options.structural_tolerance > 0.0 && options.structural_tolerance < 1.0)) {
    throw InvalidArgument("BankAnalysisOptions.structural_tolerance must be in (0, 1)");
  }
  const Eigen::Index nc = static_cast<Eigen::Index>(design.channels.size());
  const Eigen::Index k = directions.cols();
  // How the directions enter the design system: Ψ d (discrete) or d (continuous).
  const Eigen::MatrixXd entering = design.exogenous_matrix * directions;
  BankAnalysis a;
  a.dc_gain.setConstant(nc, k, std::numeric_limits<double>::quiet_NaN());
  a.signature.setConstant(nc, k, -1);
  a.markov.resize(nc);
  for (Eigen::Index j = 0; j < nc; ++j) {
    const ChannelDesign& ch = design.channels[j];
    if (!ch.feasible()) continue;
    const Eigen::Index q = ch.Q.rows();
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(q, q);
    const Eigen::MatrixXd qd = ch.Q * entering;  // q×k
    const Eigen::RowVectorXd cm = ch.c * ch.M;   // 1×q
    // DC gains (see ChannelDesign): the error ε obeys ε⁺ = Fε − Q Γ d, r = c M ε.
    if (design.discrete()) {
      a.dc_gain.row(j) = -cm * (I - ch.F).partialPivLu().solve(qd);
    } else {
      a.dc_gain.row(j) = cm * ch.F.partialPivLu().solve(qd);
    }
    Eigen::MatrixXd markov(q, k);
    Eigen::RowVectorXd cmf = cm;
    for (Eigen::Index l = 0; l < q; ++l) {
      markov.row(l) = -cmf * qd;
      cmf = cmf * ch.F;
    }
    // Reference: the channel's own Markov parameters.
    Eigen::RowVectorXd cmf_own = cm;
    double own = 0.0;
    for (Eigen::Index l = 0; l < q; ++l) {
      own = std::max(own, std::abs(cmf_own.dot(ch.Q_Gamma_f.col(0))));
      cmf_own = cmf_own * ch.F;
    }
    for (Eigen::Index i = 0; i < k; ++i) {
      // Relative to the own channel, for a direction of the same length as L_j.
      const double scale =
          own * entering.col(i).norm() / design.fault_matrix.col(ch.channel).norm();
      a.signature(j, i) =
          markov.col(i).cwiseAbs().maxCoeff() > options.structural_tolerance * scale ? 1 : 0;
    }
    a.markov[j] = std::move(markov);
  }
  a.omega.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j < nc; ++j) {
      if (a.signature(j, i) == 1) a.omega[i].push_back(static_cast<int>(j));
    }
  }
  a.isolability.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    if (a.omega[i].empty()) {
      a.isolability[i] = FaultIsolability::kInvisible;
      continue;
    }
    bool shared = false;
    for (Eigen::Index o = 0; o < k && !shared; ++o) shared = o != i && a.omega[o] == a.omega[i];
    a.isolability[i] = shared ? FaultIsolability::kDetectableOnly : FaultIsolability::kIsolable;
  }
  return a;
}

BankAnalysis AnalyzeBank(const ResidualBankDesign& design, const BankAnalysisOptions& options) {
  return AnalyzeBank(design, Eigen::MatrixXd::Identity(design.states(), design.states()), options);
}

}  // namespace fdi::geometric
