#pragma once
// The airtime a platoon needs on a shared radio channel, and the channels the lab's shared
// medium knows (deploy/netlab.sh medium; docs/NETWORK.md "A shared medium").
//
// What a platoon sends (measured in the lab, 2026-12-24: paper C's platoon of 2, 3 and 5
// vehicles at 100 Hz, time-scale 1, profile udp_only, counted at the shared medium):
// 9.02, 14.90 and 26.93 frames per tick, 247–252 bytes each (Ethernet, IP and UDP headers
// included). Every vehicle's sample and truth, the clock exchanges, the reliable streams'
// heartbeats and acknowledgements: F(n) = 6·n − 3 frames per tick of 250 bytes. The airtime is
//   A = F(n) · (time_scale / period_s) · (250 + overhead) · 8   [bit/s],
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

constexpr int kFramesPerVehicleTick = 6;
constexpr int kFramesPerPlatoonTick = -3;
constexpr double kBytesPerFrame = 250.0;

/// Frames per tick of a platoon of `vehicles` (≥ 1).
double FramesPerTick(int vehicles);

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
