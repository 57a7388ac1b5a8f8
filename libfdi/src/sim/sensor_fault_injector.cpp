#include "fdi/sim/sensor_fault_injector.hpp"

namespace fdi::sim {
namespace {

constexpr int kComponents = static_cast<int>(Component::kActuator) + 1;
// Fault-noise streams are numbered after the sensor-noise streams so that they never overlap.
constexpr std::uint32_t kFaultStreamBase = 100;

}  // namespace

double* ScalarReading(SensorSample* s, Component c) {
  switch (c) {
    case Component::kIrFront:
      return &s->ir_front_m;
    case Component::kIrRear:
      return &s->ir_rear_m;
    case Component::kEncoderLeft:
      return &s->wheel_left_rad_s;
    case Component::kEncoderRight:
      return &s->wheel_right_rad_s;
    case Component::kGyro:
      return &s->gyro_rad_s;
    case Component::kAccelerometer:
      return &s->accel_m_s2;
    case Component::kGps:
    case Component::kActuator:
      return nullptr;
  }
  return nullptr;
}

SensorFaultInjector::SensorFaultInjector(std::uint64_t seed, int vehicle) : chains_(kComponents) {
  for (int c = 0; c <= kComponents; ++c) {  // the last: the GPS north axis
    noise_.emplace_back(seed, static_cast<std::uint32_t>(vehicle),
                        kFaultStreamBase + static_cast<std::uint32_t>(c));
  }
}

void SensorFaultInjector::Add(const FaultSpec& f) { chains_[static_cast<int>(f.component)].Add(f); }

void SensorFaultInjector::Clear(std::optional<Component> component) {
  for (int c = 0; c < kComponents; ++c) {
    if (!component || static_cast<int>(*component) == c) chains_[c].Clear();
  }
}

bool SensorFaultInjector::empty() const {
  for (const ScalarFaultChain& c : chains_) {
    if (!c.empty()) return false;
  }
  return true;
}

double SensorFaultInjector::Draw(Component c) { return noise_[static_cast<int>(c)].Next(); }

double SensorFaultInjector::DrawGpsNorth() { return noise_[kComponents].Next(); }

double SensorFaultInjector::Apply(Component c, double healthy, double t_s, double dropout_value) {
  const double draw = Draw(c);
  return chains_[static_cast<int>(c)].Apply(healthy, t_s, draw, dropout_value);
}

void SensorFaultInjector::ApplyTo(SensorSample* s, double t_s) {
  for (int c = 0; c < kComponents; ++c) {
    double* y = ScalarReading(s, static_cast<Component>(c));
    if (y != nullptr) *y = Apply(static_cast<Component>(c), *y, t_s, kNoReading);
  }
}

}  // namespace fdi::sim
