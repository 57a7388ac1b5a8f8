#include "fdi/model/monitor_model.hpp"

#include <string>

#include "fdi/common/error.hpp"

namespace fdi::model {

MonitorModel BuildMonitorModel(const PlatoonParams& params, ModelVariant variant) {
  params.Validate();
  const int n = params.vehicles();
  MonitorModel m;
  m.variant = variant;
  m.gains = Eigen::Map<const Eigen::VectorXd>(params.gains.data(), n);

  m.C = Eigen::MatrixXd::Zero(n - 1, n);
  m.c_z.resize(n - 1);
  m.G = Eigen::MatrixXd::Zero(n, n - 1);
  for (int j = 0; j < n - 1; ++j) {
    m.C(j, j) = 1.0;
    m.C(j, j + 1) = -1.0;
    m.c_z(j) = -params.length_m[j + 1];
    // g_j = −e_j + m_j e_{j+1}: spacing j pushes vehicle j back (its rear term) and pulls
    // vehicle j+1 forward (its front term) with the gain ratio m_j = k_j / k_{j+1}.
    m.G(j, j) = -1.0;
    m.G(j + 1, j) = m.gains(j) / m.gains(j + 1);
  }
  m.A = m.G * m.C;
  if (variant == ModelVariant::kPaper) {
    // The paper prints −1 − m_{n−2} as the last diagonal entry, anchoring the last vehicle to
    // a phantom follower (DESIGN §3.2).
    m.A(n - 1, n - 1) -= 1.0;
  }
  m.B = Eigen::MatrixXd(m.gains.cwiseInverse().asDiagonal()) * -1.0;
  m.L = Eigen::MatrixXd::Identity(n, n);
  return m;
}

void MonitorModel::Exogenous(double v_ref_m_s, double desired_gap_m,
                             Eigen::Ref<Eigen::VectorXd> out) const {
  // e = −G(L_{1..n−1} + d*·1) + v_ref·1 and c_z = −L_{1..n−1}, so e = G(c_z − d*·1) + v_ref·1.
  out.setConstant(v_ref_m_s);
  for (int j = 0; j < G.cols(); ++j) {
    const double s = c_z(j) - desired_gap_m;
    out(j) += G(j, j) * s;
    out(j + 1) += G(j + 1, j) * s;
  }
}

Eigen::VectorXd MonitorModel::Exogenous(double v_ref_m_s, double desired_gap_m) const {
  Eigen::VectorXd out(vehicles());
  Exogenous(v_ref_m_s, desired_gap_m, out);
  return out;
}

SteadyState SteadyStateUnderFaults(const MonitorModel& model, const Eigen::VectorXd& f) {
  if (f.size() != model.vehicles()) {
    throw InvalidArgument("SteadyStateUnderFaults: f has " + std::to_string(f.size()) +
                          " entries, the platoon has " + std::to_string(model.vehicles()));
  }
  if (model.variant != ModelVariant::kCorrected) {
    throw InvalidArgument("SteadyStateUnderFaults needs the corrected model variant");
  }
  SteadyState s;
  s.speed_offset_m_s = model.gains.dot(f) / model.gains.sum();
  const Eigen::VectorXd rhs = Eigen::VectorXd::Constant(f.size(), s.speed_offset_m_s) - f;
  s.gap_offset_m = model.G.colPivHouseholderQr().solve(rhs);
  return s;
}

}  // namespace fdi::model
