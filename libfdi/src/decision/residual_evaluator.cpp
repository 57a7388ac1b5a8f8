#include "fdi/decision/residual_evaluator.hpp"

#include <cmath>
#include <string>

#include "fdi/common/error.hpp"

namespace fdi::decision {

std::string_view ToString(DetectorKind k) {
  switch (k) {
    case DetectorKind::kAdaptive:
      return "adaptive";
    case DetectorKind::kFixed:
      return "fixed";
    case DetectorKind::kCusum:
      return "cusum";
    case DetectorKind::kGlr:
      return "glr";
    case DetectorKind::kLagCompensated:
      return "lag_compensated";
  }
  return "unknown";
}

std::optional<DetectorKind> ParseDetectorKind(std::string_view name) {
  for (DetectorKind k : kDetectorKinds) {
    if (ToString(k) == name) return k;
  }
  return std::nullopt;
}

std::vector<std::string> DetectorNames() {
  std::vector<std::string> names;
  for (DetectorKind k : kDetectorKinds) names.emplace_back(ToString(k));
  return names;
}

std::string DetectorNameList() {
  const std::vector<std::string> names = DetectorNames();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

SystemResidualEvaluator::SystemResidualEvaluator(const geometric::ChannelDesign& ch,
                                                 const DetectorOptions& o)
    : o_(o),
      filter_(o.filter_s, o.period_s),
      persistence_(
          o.kind == DetectorKind::kCusum || o.kind == DetectorKind::kGlr ? 1 : o.confirm_samples,
          o.confirm_samples),
      F_(ch.F),
      cM_(ch.c * ch.M),
      window_max_(std::max(1, static_cast<int>(std::lround(o.window_s / o.period_s)))),
      lag_window_max_(std::max(1, static_cast<int>(std::lround(o.window_s / o.period_s)))),
      compensated_filter_(o.filter_s, o.period_s),
      glr_ring_(std::max(1, static_cast<int>(std::lround(o.glr_window_s / o.period_s)))) {
  // DESIGN §6: I_j = {i : |c_j M_j (I − F_j)⁻¹ Q Γ_O e_i| > 10⁻⁸}, the inputs whose model
  // error reaches r_j at DC.
  const Eigen::Index q = F_.rows();
  const Eigen::MatrixXd dc = cM_ * (Eigen::MatrixXd::Identity(q, q) - F_).inverse() * ch.Q_Gamma_O;
  for (Eigen::Index i = 0; i < dc.cols(); ++i) {
    if (std::abs(dc(0, i)) > o.input_gain_floor) inputs_.push_back(static_cast<int>(i));
  }
  b_.resize(q, static_cast<Eigen::Index>(inputs_.size()));
  for (size_t k = 0; k < inputs_.size(); ++k) b_.col(k) = ch.Q_Gamma_O.col(inputs_[k]);
  xi_ = Eigen::MatrixXd::Zero(q, b_.cols());
  xi_next_ = xi_;
  y_filters_.assign(inputs_.size(), residual::LowPassFilter(o.filter_s, o.period_s));
  response_ = Eigen::VectorXd::Zero(b_.cols());
  response_before_ = response_;
  lag_tau_ = Eigen::VectorXd::Zero(b_.cols());
  lag_filters_ = y_filters_;
  if (o.kind != DetectorKind::kLagCompensated) return;
  for (size_t k = 0; k < inputs_.size(); ++k) {
    const int i = inputs_[k];
    if (i >= static_cast<int>(o.engine_tau_s.size()) || !std::isfinite(o.engine_tau_s[i]) ||
        o.engine_tau_s[i] <= 0.0) {
      throw InvalidArgument("the lag_compensated detector needs the engine lag of input " +
                            std::to_string(i) + " (a finite τ > 0; " +
                            std::to_string(o.engine_tau_s.size()) + " given)");
    }
    lag_tau_(static_cast<Eigen::Index>(k)) = o.engine_tau_s[i];
  }
}

double SystemResidualEvaluator::AdaptiveThreshold(const Eigen::VectorXd& O) {
  // ξ_i ← F ξ_i + QΓ_O e_i O_i: the observer's response to each uncertain input alone;
  // y_i = LPF(c M ξ_i) is what that input's model error can do to r̄.
  double sum = 0.0;
  response_before_.swap(response_);
  for (Eigen::Index k = 0; k < b_.cols(); ++k) {
    xi_next_.col(k).noalias() = F_ * xi_.col(k);
    xi_next_.col(k) += b_.col(k) * O(inputs_[k]);
    response_(k) = cM_.dot(xi_.col(k));
    sum += std::abs(y_filters_[k].Update(response_(k)));
  }
  xi_.swap(xi_next_);
  return o_.theta + o_.epsilon * window_max_.Push(sum);
}

double SystemResidualEvaluator::LagTerm() {
  // DESIGN §3.2: the engine lag turns vehicle i's command into u_i = a_i + τ_i ȧ_i, so the
  // observer, fed O_i = a_i, misses an input τ_i ȧ_i along QΓ_O e_i. Its effect on r is
  // −τ_i d/dt of c M ξ_i (ξ_i: the response to O_i alone), here a difference over one period.
  double term = 0.0, spread = 0.0;
  for (Eigen::Index k = 0; k < b_.cols(); ++k) {
    const double lag = lag_tau_(k) * (response_(k) - response_before_(k)) / o_.period_s;
    term += lag;
    spread += std::abs(lag_filters_[k].Update(lag));
  }
  lag_bound_ = o_.lag_uncertainty * lag_window_max_.Push(spread);
  return term;
}

double SystemResidualEvaluator::Glr(double r) {
  const int size = static_cast<int>(glr_ring_.size());
  glr_head_ = (glr_head_ + 1) % size;
  glr_ring_[glr_head_] = r;
  glr_filled_ = std::min(glr_filled_ + 1, size);
  const double sigma2 =
      o_.glr_sigma > 0.0
          ? o_.glr_sigma * o_.glr_sigma
          : (noise_count_ > 1 ? noise_sum2_ / static_cast<double>(noise_count_) : 0.0);
  if (sigma2 <= 0.0) return 0.0;
  // max over change ages m of (Σ of the last m samples)² / (2σ²m): the log-likelihood ratio of
  // a mean change of unknown size m samples ago against no change.
  double sum = 0.0, best = 0.0;
  for (int m = 1; m <= glr_filled_; ++m) {
    sum += glr_ring_[(glr_head_ - m + 1 + size) % size];
    best = std::max(best, sum * sum / (2.0 * sigma2 * m));
  }
  return best;
}

const SystemResidualEvaluator::Output& SystemResidualEvaluator::Step(double r,
                                                                     const Eigen::VectorXd& O,
                                                                     bool decide,
                                                                     bool estimate_noise) {
  out_.filtered = filter_.Update(r);
  const double adaptive = AdaptiveThreshold(O);  // kept running for every detector (plots)
  if (estimate_noise) {
    noise_sum2_ += r * r;
    ++noise_count_;
  }
  switch (o_.kind) {
    case DetectorKind::kAdaptive:
      out_.statistic = std::abs(out_.filtered);
      out_.threshold = adaptive;
      break;
    case DetectorKind::kFixed:
      out_.statistic = std::abs(out_.filtered);
      out_.threshold = o_.theta;
      break;
    case DetectorKind::kCusum:
      g_plus_ = std::max(0.0, g_plus_ + r - o_.cusum_drift);
      g_minus_ = std::max(0.0, g_minus_ - r - o_.cusum_drift);
      if (!decide && !persistence_.active()) g_plus_ = g_minus_ = 0.0;  // no build-up before
      out_.statistic = std::max(g_plus_, g_minus_);
      out_.threshold = o_.cusum_threshold;
      break;
    case DetectorKind::kGlr:
      out_.statistic = Glr(r);
      out_.threshold = o_.glr_threshold;
      break;
    case DetectorKind::kLagCompensated:
      // r̄ᶜ = LPF(r_k + Σ_i τ_i Δ(c M ξ_i)/T); TC covers a relative error ε_τ of every τ_i.
      out_.filtered = compensated_filter_.Update(r + LagTerm());
      out_.statistic = std::abs(out_.filtered);
      out_.threshold = o_.theta + lag_bound_;
      break;
  }
  out_.transition = PersistenceCheck::Transition::kNone;
  if (decide) {
    out_.transition = persistence_.Update(out_.statistic > out_.threshold,
                                          out_.statistic < o_.clear_fraction * out_.threshold);
  } else {
    persistence_.Hold();
  }
  out_.alarm = persistence_.active();
  return out_;
}

}  // namespace fdi::decision
