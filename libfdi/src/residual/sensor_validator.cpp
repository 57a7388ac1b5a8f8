#include "fdi/residual/sensor_validator.hpp"

#include <cmath>

namespace fdi::residual {

std::string_view ToString(DataStatus s) {
  switch (s) {
    case DataStatus::kValid:
      return "valid";
    case DataStatus::kMissing:
      return "missing";
    case DataStatus::kNonFinite:
      return "non_finite";
    case DataStatus::kOutOfRange:
      return "out_of_range";
    case DataStatus::kStuck:
      return "stuck";
  }
  return "unknown";
}

DataStatus SensorValidator::Check(double x) {
  if (std::isnan(x)) {
    status_ = DataStatus::kMissing;
  } else if (!std::isfinite(x)) {
    status_ = DataStatus::kNonFinite;
  } else if (x < min_ || x > max_) {
    status_ = DataStatus::kOutOfRange;
  } else {
    repeats_ = (have_last_ && x == last_) ? repeats_ + 1 : 0;
    last_ = x;
    have_last_ = true;
    status_ = (stuck_samples_ > 0 && repeats_ + 1 >= stuck_samples_) ? DataStatus::kStuck
                                                                     : DataStatus::kValid;
  }
  return status_;
}

}  // namespace fdi::residual
