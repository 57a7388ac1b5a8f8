#pragma once

#include <cstdint>
#include <string_view>

#include "fdi/common/state_archive.hpp"

namespace fdi::residual {

/// Why a reading was refused. kValid readings feed the residual filters; any other status
/// makes the residuals that use the reading hold their state for that sample.
enum class DataStatus : std::uint8_t {
  kValid,
  kMissing,     ///< NaN: a dropout or an absent reading.
  kNonFinite,   ///< ±Inf.
  kOutOfRange,  ///< Outside the sensor's physical range.
  kStuck,       ///< Bit-identical to the previous readings for too long (no noise any more).
};

/// "valid", "missing", "non_finite", "out_of_range", "stuck".
std::string_view ToString(DataStatus s);

/// Checks one scalar sensor's readings: finite, inside [min, max], and not stuck (the same
/// value `stuck_samples` times in a row; 0 disables the check, as for a noise-free sensor).
class SensorValidator {
 public:
  SensorValidator() = default;
  SensorValidator(double min, double max, int stuck_samples)
      : min_(min), max_(max), stuck_samples_(stuck_samples) {}

  DataStatus Check(double reading);
  DataStatus status() const { return status_; }

  /// The mutable state for pipeline::SavePipelineState (the range and the stuck count come
  /// from the constructor).
  template <class Archive>
  void SerializeState(Archive& ar) {
    ar(last_, state::Count(repeats_, "validator repeats"), have_last_, status_);
  }

 private:
  double min_ = -1e300, max_ = 1e300;
  int stuck_samples_ = 0;
  double last_ = 0.0;
  int repeats_ = 0;
  bool have_last_ = false;
  DataStatus status_ = DataStatus::kValid;
};

}  // namespace fdi::residual
