#include "fdi/sim/fault.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <utility>

namespace fdi::sim {
namespace {

constexpr std::array<std::pair<Component, std::string_view>, 8> kComponents{{
    {Component::kIrFront, "ir_front"},
    {Component::kIrRear, "ir_rear"},
    {Component::kEncoderLeft, "encoder_left"},
    {Component::kEncoderRight, "encoder_right"},
    {Component::kGps, "gps"},
    {Component::kGyro, "gyro"},
    {Component::kAccelerometer, "accelerometer"},
    {Component::kActuator, "actuator"},
}};

constexpr std::array<std::pair<FaultKind, std::string_view>, 6> kKinds{{
    {FaultKind::kBias, "bias"},
    {FaultKind::kGain, "gain"},
    {FaultKind::kStuck, "stuck"},
    {FaultKind::kDrift, "drift"},
    {FaultKind::kNoise, "noise"},
    {FaultKind::kDropout, "dropout"},
}};

template <typename Table>
std::string JoinNames(const Table& table) {
  std::string out;
  for (const auto& [value, name] : table) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

}  // namespace

std::string_view ComponentName(Component c) {
  for (const auto& [value, name] : kComponents) {
    if (value == c) return name;
  }
  return "unknown";
}

std::string_view FaultKindName(FaultKind k) {
  for (const auto& [value, name] : kKinds) {
    if (value == k) return name;
  }
  return "unknown";
}

std::optional<Component> ParseComponent(std::string_view name) {
  for (const auto& [value, n] : kComponents) {
    if (n == name) return value;
  }
  return std::nullopt;
}

std::optional<FaultKind> ParseFaultKind(std::string_view name) {
  for (const auto& [value, n] : kKinds) {
    if (n == name) return value;
  }
  return std::nullopt;
}

std::string ComponentNames() { return JoinNames(kComponents); }
std::string FaultKindNames() { return JoinNames(kKinds); }

std::string Describe(const FaultSpec& f) {
  std::ostringstream os;
  os << "vehicle " << f.vehicle << " " << ComponentName(f.component) << " "
     << FaultKindName(f.kind);
  if (f.value) os << " " << *f.value;
  os << " from " << f.start_s << " s";
  if (std::isfinite(f.end_s)) os << " to " << f.end_s << " s";
  return os.str();
}

double ScalarFaultChain::Apply(double healthy, double t_s, double noise_draw,
                               double dropout_value) {
  double y = healthy;
  bool any_active = false;
  for (const FaultSpec& f : faults_) {
    if (!f.ActiveAt(t_s)) continue;
    any_active = true;
    switch (f.kind) {
      case FaultKind::kBias:
        y += *f.value;
        break;
      case FaultKind::kGain:
        y *= *f.value;
        break;
      case FaultKind::kStuck:
        // A fault active from the first sample freezes that sample.
        if (std::isnan(last_healthy_)) last_healthy_ = healthy;
        y = f.value ? *f.value : last_healthy_;
        break;
      case FaultKind::kDrift:
        y += *f.value * (t_s - f.start_s);
        break;
      case FaultKind::kNoise:
        y += *f.value * noise_draw;
        break;
      case FaultKind::kDropout:
        y = dropout_value;
        break;
    }
  }
  if (!any_active) last_healthy_ = healthy;
  return y;
}

bool PlanarFaultChain::Apply(double t_s, double heading_rad, double noise_east, double noise_north,
                             double* east_m, double* north_m) {
  const double healthy_east = *east_m, healthy_north = *north_m;
  const double along_east = std::cos(heading_rad), along_north = std::sin(heading_rad);
  bool any_active = false;
  for (const FaultSpec& f : faults_) {
    if (!f.ActiveAt(t_s)) continue;
    any_active = true;
    switch (f.kind) {
      case FaultKind::kBias:
        *east_m += *f.value * along_east;
        *north_m += *f.value * along_north;
        break;
      case FaultKind::kGain:
        *east_m *= *f.value;
        *north_m *= *f.value;
        break;
      case FaultKind::kStuck:
        if (std::isnan(last_east_)) {
          last_east_ = healthy_east;
          last_north_ = healthy_north;
        }
        *east_m = last_east_;
        *north_m = last_north_;
        break;
      case FaultKind::kDrift:
        *east_m += *f.value * (t_s - f.start_s) * along_east;
        *north_m += *f.value * (t_s - f.start_s) * along_north;
        break;
      case FaultKind::kNoise:
        *east_m += *f.value * noise_east;
        *north_m += *f.value * noise_north;
        break;
      case FaultKind::kDropout:
        return false;
    }
  }
  if (!any_active) {
    last_east_ = healthy_east;
    last_north_ = healthy_north;
  }
  return true;
}

}  // namespace fdi::sim
