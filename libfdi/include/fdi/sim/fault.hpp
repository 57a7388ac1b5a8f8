#pragma once

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fdi::sim {

/// The components a fault can be injected on (DESIGN §2 names).
enum class Component {
  kIrFront,
  kIrRear,
  kEncoderLeft,
  kEncoderRight,
  kGps,
  kGyro,
  kAccelerometer,
  kActuator,
};

/// What a fault does to the output y of the component it names, while it is active
/// (start_s ≤ t < end_s). For the GPS, "output" is the fix's east/north position in metres
/// relative to the origin, and "along" is the vehicle's current heading.
enum class FaultKind {
  kBias,     ///< y + value. GPS: value metres along the heading.
  kGain,     ///< value · y. GPS: value · (position relative to the origin).
  kStuck,    ///< y frozen at `value` if given, else at the last healthy output.
  kDrift,    ///< y + value·(t − start_s); value per second. GPS: along the heading (m/s).
  kNoise,    ///< y + value·w, w ~ N(0, 1) from a stream of its own; value is the extra σ.
  kDropout,  ///< No reading: NaN (GPS: no fix). Actuator: no command reaches the engine, u = 0.
};

/// Whether a fault of kind `k` needs a value: every kind but kStuck (optional: the last healthy
/// output) and kDropout (none).
constexpr bool NeedsValue(FaultKind k) {
  return k != FaultKind::kStuck && k != FaultKind::kDropout;
}

inline constexpr double kForever = std::numeric_limits<double>::infinity();

/// One fault of a scenario.
struct FaultSpec {
  int vehicle = 0;
  Component component = Component::kIrFront;
  FaultKind kind = FaultKind::kBias;
  std::optional<double> value;  ///< Required except for kStuck (optional) and kDropout (unused).
  double start_s = 0.0;
  double end_s = kForever;  ///< Exclusive; kForever for a permanent fault.

  bool ActiveAt(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

std::string_view ComponentName(Component c);
std::string_view FaultKindName(FaultKind k);
/// Parse a DESIGN §2 name; std::nullopt if unknown.
std::optional<Component> ParseComponent(std::string_view name);
std::optional<FaultKind> ParseFaultKind(std::string_view name);
/// All component names, comma-separated (for error messages).
std::string ComponentNames();
std::string FaultKindNames();

/// A human-readable one-liner, e.g. "vehicle 1 ir_front bias -0.08 from 28 s".
std::string Describe(const FaultSpec& f);

/// Applies the faults of one scalar output (every component but the GPS) in the order given.
/// Keeps the state that `stuck` needs. Allocation-free per call.
class ScalarFaultChain {
 public:
  ScalarFaultChain() = default;
  explicit ScalarFaultChain(std::vector<FaultSpec> faults) : faults_(std::move(faults)) {}

  void Add(const FaultSpec& f) { faults_.push_back(f); }
  void Clear() { faults_.clear(); }
  bool empty() const { return faults_.empty(); }

  /// @param healthy the sensor's output without faults (noise included).
  /// @param noise_draw one N(0,1) draw used by a `noise` fault (drawn by the caller every
  ///        tick so that streams stay aligned).
  /// @param dropout_value what a dropout produces (NaN for sensors, 0 for the actuator).
  double Apply(double healthy, double t_s, double noise_draw, double dropout_value);

 private:
  std::vector<FaultSpec> faults_;
  double last_healthy_ = std::numeric_limits<double>::quiet_NaN();
};

/// Applies the faults of the GPS to one fix, east/north metres relative to the origin.
class PlanarFaultChain {
 public:
  PlanarFaultChain() = default;
  void Add(const FaultSpec& f) { faults_.push_back(f); }
  void Clear() { faults_.clear(); }

  /// @param heading_rad the vehicle's heading (for faults acting along it).
  /// @param noise_east, noise_north N(0,1) draws for a `noise` fault.
  /// @return false for a dropout (no fix); otherwise *east_m, *north_m hold the faulty fix.
  bool Apply(double t_s, double heading_rad, double noise_east, double noise_north, double* east_m,
             double* north_m);

 private:
  std::vector<FaultSpec> faults_;
  double last_east_ = std::numeric_limits<double>::quiet_NaN();
  double last_north_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace fdi::sim
