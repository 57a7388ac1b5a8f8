#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "fdi/residual/vehicle_component_residuals.hpp"
#include "fdi/sim/fault.hpp"

namespace fdi::decision {

/// A set of component residuals, bit r for R(r+1).
using ResidualMask = std::uint8_t;

inline constexpr ResidualMask Bit(int r) { return static_cast<ResidualMask>(1u << r); }

/// The component fault signature matrix of DESIGN §5: which residuals respond to a fault of
/// each sensor. Every row differs, so every single sensor fault is isolable.
struct SignatureRow {
  sim::Component component;
  ResidualMask residuals;
};
inline constexpr std::array<SignatureRow, 7> kComponentSignatures = {{
    {sim::Component::kIrFront, Bit(residual::kR1IrFront)},
    {sim::Component::kEncoderRight,
     Bit(residual::kR2WheelGyro) | Bit(residual::kR3RightIncrement) | Bit(residual::kR5Gps)},
    {sim::Component::kEncoderLeft,
     Bit(residual::kR2WheelGyro) | Bit(residual::kR4LeftIncrement) | Bit(residual::kR5Gps)},
    {sim::Component::kGps, Bit(residual::kR5Gps)},
    {sim::Component::kAccelerometer,
     Bit(residual::kR3RightIncrement) | Bit(residual::kR4LeftIncrement)},
    {sim::Component::kGyro, Bit(residual::kR2WheelGyro) | Bit(residual::kR3RightIncrement) |
                                Bit(residual::kR4LeftIncrement)},
    {sim::Component::kIrRear, Bit(residual::kR6IrRear)},
}};

/// The component whose row equals `flags` exactly, if any.
inline std::optional<sim::Component> MatchSignature(ResidualMask flags) {
  for (const SignatureRow& row : kComponentSignatures) {
    if (row.residuals == flags) return row.component;
  }
  return std::nullopt;
}

}  // namespace fdi::decision
