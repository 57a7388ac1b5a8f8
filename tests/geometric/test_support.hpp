#pragma once

// Shared helpers of the geometric tests: seeded random systems and platoon models.
#include <Eigen/Dense>
#include <random>
#include <vector>

#include "fdi/model/monitor_model.hpp"
#include "fdi/model/platoon_params.hpp"

namespace fdi::geometric::testing {

inline Eigen::MatrixXd RandomMatrix(Eigen::Index rows, Eigen::Index cols, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&]() { return normal(rng); });
}

inline Eigen::MatrixXd RandomOrthogonal(Eigen::Index n, std::mt19937& rng) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(RandomMatrix(n, n, rng));
  return qr.householderQ();
}

/// Monitor model with k_i = 1 (equal) or seeded random gains in [0.3, 3] (unequal).
inline model::MonitorModel Platoon(int n, bool unequal, unsigned seed = 7,
                                   model::ModelVariant variant = model::ModelVariant::kCorrected) {
  model::PlatoonParams p = model::PlatoonParams::Uniform(n);
  if (unequal) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> gain(0.3, 3.0);
    for (double& k : p.gains) k = gain(rng);
  }
  return model::BuildMonitorModel(p, variant);
}

}  // namespace fdi::geometric::testing
