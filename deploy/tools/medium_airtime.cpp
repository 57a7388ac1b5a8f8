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

double FramesPerTick(int vehicles) {
  if (vehicles < 1) throw InvalidArgument("a platoon has at least one vehicle");
  // One vehicle alone sends no truth to neighbours: at least its sample's frames.
  return std::max(3.0,
                  static_cast<double>(kFramesPerVehicleTick * vehicles + kFramesPerPlatoonTick));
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
  n.frames_per_s = FramesPerTick(vehicles) * time_scale / period_s;
  n.kbit_s = n.frames_per_s * bits_per_frame / 1e3;
  n.share = n.kbit_s / medium.rate_kbit_s;
  n.fits = n.share <= 1.0;
  n.fitting_rate_hz = medium.rate_kbit_s * 1e3 / (FramesPerTick(vehicles) * bits_per_frame);
  return n;
}

std::string Describe(const Medium& medium, const AirtimeNeed& need, int vehicles, double period_s,
                     double time_scale) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer,
                "%d vehicles at %g Hz (time-scale %g) send about %.0f frames/s of %.0f bytes: "
                "%.0f kbit/s of airtime with %.0f bytes a frame; the medium%s%s carries %.0f "
                "kbit/s: %s (%.0f %%; it would fit at %.3g ticks per second of wall clock)",
                vehicles, 1.0 / period_s, time_scale, need.frames_per_s, kBytesPerFrame,
                need.kbit_s, medium.overhead_bytes, medium.name.empty() ? "" : " ",
                medium.name.c_str(), medium.rate_kbit_s, need.fits ? "fits" : "does not fit",
                100.0 * need.share, need.fitting_rate_hz);
  return buffer;
}

}  // namespace fdi::lab
