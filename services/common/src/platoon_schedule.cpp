#include "fdi/services/platoon_schedule.hpp"

#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <limits>

#include "fdi/common/error.hpp"

namespace fdi::services {

namespace {
// `ticks` (any double) as an int64, saturated at the type's ends.
std::int64_t SaturatedTicks(double ticks) {
  constexpr double kMax = 9.0e18;  // below 2^63, exactly representable
  if (!(ticks < kMax))
    return ticks > 0 || std::isnan(ticks) ? std::numeric_limits<std::int64_t>::max()
                                          : std::numeric_limits<std::int64_t>::min();
  if (ticks <= -kMax) return std::numeric_limits<std::int64_t>::min();
  return static_cast<std::int64_t>(std::floor(ticks));
}
}  // namespace

bool IsPlausibleEpoch(std::int64_t unix_ms) {
  return unix_ms >= kMinEpochUnixMs && unix_ms <= kMaxEpochUnixMs;
}

PlatoonSchedule::PlatoonSchedule(double period_s) : period_s_(period_s) {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) {
    throw InvalidArgument(fmt::format("a tick period must be finite and > 0 (got {})", period_s));
  }
}

std::optional<std::string> PlatoonSchedule::WhyNotFollowable(std::int64_t epoch_unix_ms,
                                                             double time_scale) {
  if (!IsPlausibleEpoch(epoch_unix_ms)) {
    return fmt::format("tick 0 at {} Unix ms is not a time between 2000 and 3000", epoch_unix_ms);
  }
  if (!(time_scale > 0.0) || !std::isfinite(time_scale)) {
    return fmt::format("time scale {} is not finite and > 0", time_scale);
  }
  return std::nullopt;
}

void PlatoonSchedule::Follow(std::int64_t epoch_unix_ms, double time_scale) {
  if (const auto why = WhyNotFollowable(epoch_unix_ms, time_scale)) throw InvalidArgument(*why);
  epoch_unix_ms_ = epoch_unix_ms;
  time_scale_ = time_scale;
  known_ = true;
}

std::int64_t PlatoonSchedule::DueTick(std::int64_t now_unix_ms) const {
  // Both times lie within the plausible span (now is this host's clock): no overflow.
  const double wall_s = 1e-3 * static_cast<double>(now_unix_ms - epoch_unix_ms_);
  return SaturatedTicks(wall_s * time_scale_ / period_s_);
}

double PlatoonSchedule::WrittenLateS(std::int64_t tick, std::int64_t written_unix_ns) const {
  const double since_epoch_s =
      1e-9 * static_cast<double>(written_unix_ns - epoch_unix_ms_ * 1000000);
  return since_epoch_s - static_cast<double>(tick) * period_s_ / time_scale_;
}

std::int64_t PlatoonSchedule::LatestPossibleTick(std::int64_t now_unix_ms) const {
  return DueTick(now_unix_ms + static_cast<std::int64_t>(kScheduleSkewS * 1000.0));
}

std::string PlatoonSchedule::AheadMessage(int vehicle, const std::string& stream, std::int64_t tick,
                                          std::int64_t now_unix_ms) const {
  return fmt::format(
      "a writer of {} {} wrote tick {} while the platoon's schedule is at tick {}: it does not "
      "follow the platoon's tick 0 (a rogue publisher, or a host clock more than {} s ahead); it "
      "may not speak for {}",
      vehicle >= 0 ? fmt::format("vehicle {}'s", vehicle) : std::string("the roadside's"), stream,
      tick, DueTick(now_unix_ms), kScheduleSkewS, vehicle >= 0 ? "the vehicle" : "the roadside");
}

}  // namespace fdi::services
