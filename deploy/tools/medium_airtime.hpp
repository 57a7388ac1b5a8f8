#pragma once
// The airtime a platoon needs on a shared radio channel, and the channels the lab's shared
// medium knows (deploy/netlab.sh medium; docs/NETWORK.md "A shared medium").
//
// What a platoon sends (measured in the lab, 2026-12-24: paper C's platoon of 2, 3 and 5
// vehicles at 100 Hz, profile udp_only, counted at the shared medium, at time-scales 1 and 3):
//
// | vehicles | frames/s at time-scale 1 | at time-scale 3 | bytes/frame |
// |---|---|---|---|
// | 2 | 902 | 2111 | 252, 263 |
// | 3 | 1490 | 3506 | 249, 261 |
// | 5 | 2693 | 6317 | 247, 259 |
//
// Part of it follows the ticks (each vehicle's sample and truth, their acknowledgements), part
// the wall clock (the reliable streams' heartbeats, the clock exchanges): with T ticks per
// second of wall clock (1/period_s × time_scale),
//   F(n, T) = (4.06·n − 2.08)·T + (191·n − 84)   frames/s, of 255 bytes on average
// (Ethernet, IP and UDP headers included). The airtime is
//   A = F(n, T) · (255 + overhead) · 8   [bit/s],
// the overhead being what the channel spends on a frame beside its bytes (headers, backoff,
// acknowledgement, inter-frame space).
#include <optional>
#include <string>
#include <vector>

namespace fdi::lab {

/// A shared channel: its rate and its cost per frame.
struct Medium {
  std::string name;  ///< A preset's name, or empty.
  double rate_kbit_s = 0.0;
  double overhead_bytes = 0.0;
};

/// "802.15.4": 250 kbit/s, 109 bytes a frame (PHY header 6, MAC header and FCS 25, the mean
/// first backoff 3.5 × 320 µs = 35 bytes of airtime, the ACK 11 + 6 and its turnaround 6, the
/// LIFS 20; a datagram over 102 bytes is several frames whose overheads are not counted, so
/// the medium is an optimistic one). "802.11p": 6000 kbit/s (QPSK ½), 100 bytes a frame
/// (preamble and PLCP header 40 µs, MAC header and FCS 28 bytes, AIFS and the mean backoff
/// ≈ 58 + 7.5 × 13 µs). Anything else throws fdi::InvalidArgument naming them.
Medium MediumPreset(const std::string& name);
std::vector<std::string> MediumPresetNames();

constexpr double kFramesPerVehicleTick = 4.06, kFramesPerPlatoonTick = -2.08;
constexpr double kFramesPerVehicleSecond = 191.0, kFramesPerPlatoonSecond = -84.0;
constexpr double kBytesPerFrame = 255.0;

/// F(n, T): frames per second of wall clock of a platoon of `vehicles` (≥ 1) at
/// `ticks_per_s` ticks per second of wall clock.
double FramesPerSecond(int vehicles, double ticks_per_s);

/// What a platoon needs of a medium.
struct AirtimeNeed {
  double frames_per_s = 0.0;
  double kbit_s = 0.0;  ///< Airtime, with the medium's overhead.
  double share = 0.0;   ///< kbit_s / the medium's rate.
  bool fits = false;    ///< share ≤ 1.
  /// The most ticks per second of wall clock (1/period_s × time_scale) that would fit.
  double fitting_rate_hz = 0.0;
};

/// @throws fdi::InvalidArgument for vehicles < 1, a period or time-scale ≤ 0, a rate ≤ 0.
AirtimeNeed Need(const Medium& medium, int vehicles, double period_s, double time_scale);

/// One line for a person: the platoon, its airtime, the medium, and whether it fits.
std::string Describe(const Medium& medium, const AirtimeNeed& need, int vehicles, double period_s,
                     double time_scale);

}  // namespace fdi::lab
