#include "medium_airtime.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fdi/common/error.hpp"

namespace fdi::lab {

std::vector<std::string> MediumPresetNames() { return {"802.15.4", "802.11p"}; }

Medium MediumPreset(const std::string& name) {
  if (name == "802.15.4") return {name, 250.0, 109.0};
  if (name == "802.11p") return {name, 6000.0, 100.0};
  throw InvalidArgument("no medium preset '" + name + "' (presets: 802.15.4, 802.11p)");
}

namespace {
double PerTick(int vehicles) {
  return std::max(0.0, kFramesPerVehicleTick * vehicles + kFramesPerPlatoonTick);
}
double PerSecond(int vehicles) {
  return std::max(0.0, kFramesPerVehicleSecond * vehicles + kFramesPerPlatoonSecond);
}
}  // namespace

double FramesPerSecond(int vehicles, double ticks_per_s) {
  if (vehicles < 1) throw InvalidArgument("a platoon has at least one vehicle");
  return PerTick(vehicles) * ticks_per_s + PerSecond(vehicles);
}

AirtimeNeed Need(const Medium& medium, int vehicles, double period_s, double time_scale) {
  if (!(period_s > 0.0) || !(time_scale > 0.0) || !std::isfinite(period_s) ||
      !std::isfinite(time_scale)) {
    throw InvalidArgument("the period and the time-scale must be positive numbers");
  }
  if (!(medium.rate_kbit_s > 0.0) || !(medium.overhead_bytes >= 0.0)) {
    throw InvalidArgument("a medium needs a rate > 0 and an overhead ≥ 0");
  }
  AirtimeNeed n;
  const double bits_per_frame = 8.0 * (kBytesPerFrame + medium.overhead_bytes);
  n.frames_per_s = FramesPerSecond(vehicles, time_scale / period_s);
  n.kbit_s = n.frames_per_s * bits_per_frame / 1e3;
  n.share = n.kbit_s / medium.rate_kbit_s;
  n.fits = n.share <= 1.0;
  // The frames the medium carries, less the wall clock's part, over the ticks' part.
  const double carried = medium.rate_kbit_s * 1e3 / bits_per_frame;
  n.fitting_rate_hz = std::max(0.0, (carried - PerSecond(vehicles)) / PerTick(vehicles));
  return n;
}

std::string Describe(const Medium& medium, const AirtimeNeed& need, int vehicles, double period_s,
                     double time_scale) {
  char head[400], tail[120];
  std::snprintf(head, sizeof head,
                "%d vehicles at %g Hz (time-scale %g) send about %.0f frames/s of %.0f bytes: "
                "%.0f kbit/s of airtime with %.0f bytes a frame; the medium%s%s carries %.0f "
                "kbit/s: %s (%.0f %%",
                vehicles, 1.0 / period_s, time_scale, need.frames_per_s, kBytesPerFrame,
                need.kbit_s, medium.overhead_bytes, medium.name.empty() ? "" : " ",
                medium.name.c_str(), medium.rate_kbit_s, need.fits ? "fits" : "does not fit",
                100.0 * need.share);
  if (need.fitting_rate_hz > 0.0) {
    std::snprintf(tail, sizeof tail, "; it fits up to %.3g ticks per second of wall clock)",
                  need.fitting_rate_hz);
  } else {
    std::snprintf(tail, sizeof tail,
                  "; at no tick rate: the platoon's periodic traffic alone is more)");
  }
  return std::string(head) + tail;
}

}  // namespace fdi::lab
