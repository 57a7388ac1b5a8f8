#pragma once

#include <cstdint>
#include <vector>

#include "fdi/sim/gaussian_noise.hpp"

namespace fdi::sim {

/// The RSU's roadside spacing sensor (DESIGN §1): z_j = d_j + noise, one stream per spacing.
class RoadsideSensor {
 public:
  RoadsideSensor(std::uint64_t seed, int spacings, double sigma_m);
  /// Writes the measured spacings of `true_gaps` (size n−1) into `out` (same size).
  void Measure(const std::vector<double>& true_gaps, std::vector<double>* out);

 private:
  double sigma_m_;
  std::vector<GaussianNoise> streams_;
};

}  // namespace fdi::sim
