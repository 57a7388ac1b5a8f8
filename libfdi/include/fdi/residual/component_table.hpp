#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "fdi/sim/fault.hpp"

namespace fdi::residual {

// The component level's one table (DESIGN §5): which analytical-redundancy residuals each
// vehicle has, what each compares, which sensors they watch and which residuals a fault of each
// sensor moves. Every size and name of the component level derives from here: the residual
// computations, the signature match, the pipeline's flags and ratios, FleetStatus (which
// carries the residual names to the console and its page) and the alarm ids.
//
// Adding a sensor starts in this file: a row in kMonitoredSensorTable (and, if it is new to
// the platoon, a sim::Component with its name in sim/fault.cpp and its reading in
// sim::SensorSample / sim::ScalarReading); a new residual gets an enumerator below, a row in
// kComponentResidualTable and its computation in VehicleComponentResiduals.

/// The analytical-redundancy residuals of one vehicle (DESIGN §5, Section IV-A corrected).
enum ComponentResidual : int {
  kR1IrFront = 0,  ///< d̂^F_i − z_{i−1}
  kR2WheelGyro,    ///< ω_L − ω_R + (d/r) ω_gyro (eq. 41)
  kR3RightIncrement,  ///< [v̂_R(t) − v̂_R(t−W)] − ∫_{t−W}^{t} a_acc, v̂_R = r ω_R − (d/2) ω_gyro
  kR4LeftIncrement,  ///< the same with v̂_L = r ω_L + (d/2) ω_gyro
  kR5Gps,            ///< ẋ_G cos θ̂ + ẏ_G sin θ̂ − v̂ (eq. 37–38)
  kR6IrRear,         ///< d̂^R_i − z_i
  kComponentResidualCount
};

/// A set of component residuals, bit r for R(r+1).
using ResidualMask = std::uint8_t;
inline constexpr ResidualMask Bit(int r) { return static_cast<ResidualMask>(1u << r); }
static_assert(kComponentResidualCount <= 8, "ResidualMask holds one bit per residual");

/// One row of kComponentResidualTable.
struct ComponentResidualInfo {
  ComponentResidual id;
  std::string_view name;      ///< On the wire and in alarm ids: "R1" … "R6".
  std::string_view label;     ///< For plots and tiles: "front IR", ...
  std::string_view compares;  ///< What it compares (DESIGN §5).
};

inline constexpr std::array<ComponentResidualInfo, kComponentResidualCount>
    kComponentResidualTable = {{
        {kR1IrFront, "R1", "front IR", "front IR range − roadside spacing ahead"},
        {kR2WheelGyro, "R2", "wheel/gyro", "ω_L − ω_R + (d/r)·gyro yaw rate"},
        {kR3RightIncrement, "R3", "right incr.",
         "right wheel speed change over W − ∫ accelerometer over W"},
        {kR4LeftIncrement, "R4", "left incr.",
         "left wheel speed change over W − ∫ accelerometer over W"},
        {kR5Gps, "R5", "GPS", "GPS velocity along the course − encoder speed"},
        {kR6IrRear, "R6", "rear IR", "rear IR range − roadside spacing behind"},
    }};

/// The sign of each residual's response to a sensor that reads high (+1, −1; 0: not in the
/// signature), indexed like ComponentResidual. A sensor reading low flips every sign.
using ResidualDirection = std::array<std::int8_t, kComponentResidualCount>;

/// One row of kMonitoredSensorTable: a sensor the residuals use, and its fault signature
/// (the residuals that respond to a fault of it, DESIGN §5's signature matrix). Every row
/// differs, so every single sensor fault is isolable.
///
/// `transient`: the residuals of the signature that respond for about the window W after the
/// onset only. R3/R4 compare a wheel speed's change over W with ∫a over W: a step in v̂_R or v̂_L
/// (an encoder's gain or bias, a gyro bias through ±(d/2)·ω_gyro) is inside the window for W,
/// then both sides change alike again. An accelerometer bias b grows ∫a by b·W for good: not
/// transient. `direction`: the signs (ResidualDirection) from the residuals' definitions above;
/// e.g. a right encoder reading high moves R2 = ω_L − ω_R + … down, R3 up, and R5 = GPS − v̂ down.
struct MonitoredSensorInfo {
  sim::Component component;
  ResidualMask signature;
  ResidualMask transient;
  ResidualDirection direction;  //  R1  R2  R3  R4  R5  R6
};

inline constexpr std::array<MonitoredSensorInfo, 7> kMonitoredSensorTable = {{
    {sim::Component::kIrFront, Bit(kR1IrFront), 0, {+1, 0, 0, 0, 0, 0}},
    {sim::Component::kIrRear, Bit(kR6IrRear), 0, {0, 0, 0, 0, 0, +1}},
    {sim::Component::kEncoderLeft,
     Bit(kR2WheelGyro) | Bit(kR4LeftIncrement) | Bit(kR5Gps),
     Bit(kR4LeftIncrement),
     {0, +1, 0, +1, -1, 0}},
    {sim::Component::kEncoderRight,
     Bit(kR2WheelGyro) | Bit(kR3RightIncrement) | Bit(kR5Gps),
     Bit(kR3RightIncrement),
     {0, -1, +1, 0, -1, 0}},
    {sim::Component::kGyro,
     Bit(kR2WheelGyro) | Bit(kR3RightIncrement) | Bit(kR4LeftIncrement),
     Bit(kR3RightIncrement) | Bit(kR4LeftIncrement),
     {0, +1, -1, +1, 0, 0}},
    {sim::Component::kAccelerometer,
     Bit(kR3RightIncrement) | Bit(kR4LeftIncrement),
     0,
     {0, 0, -1, -1, 0, 0}},
    {sim::Component::kGps, Bit(kR5Gps), 0, {0, 0, 0, 0, +1, 0}},
}};
inline constexpr int kMonitoredSensorCount = static_cast<int>(kMonitoredSensorTable.size());

/// "R1" … "R6" ("R?" outside the table).
constexpr std::string_view ComponentResidualName(int r) {
  return r >= 0 && r < kComponentResidualCount ? kComponentResidualTable[r].name : "R?";
}

/// The index of `c` in kMonitoredSensorTable, −1 if the residuals do not watch it (actuator).
constexpr int MonitoredSensorIndex(sim::Component c) {
  for (int i = 0; i < kMonitoredSensorCount; ++i) {
    if (kMonitoredSensorTable[i].component == c) return i;
  }
  return -1;
}

}  // namespace fdi::residual
