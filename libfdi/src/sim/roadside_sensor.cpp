#include "fdi/sim/roadside_sensor.hpp"

namespace fdi::sim {

RoadsideSensor::RoadsideSensor(std::uint64_t seed, int spacings, double sigma_m)
    : sigma_m_(sigma_m) {
  // The roadside unit's streams use vehicle ids above any platoon's.
  for (int j = 0; j < spacings; ++j) {
    streams_.emplace_back(seed, 0x80000000u + static_cast<std::uint32_t>(j), 0);
  }
}

void RoadsideSensor::Measure(const std::vector<double>& true_gaps, std::vector<double>* out) {
  for (size_t j = 0; j < true_gaps.size(); ++j) {
    (*out)[j] = true_gaps[j] + sigma_m_ * streams_[j].Next();
  }
}

}  // namespace fdi::sim
