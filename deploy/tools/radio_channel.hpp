#pragma once
// The distance-driven radio channel of the lab (docs/NETWORK.md, "Distance-driven loss"): the
// packet loss and delay of a vehicle's link to the roadside unit from the distance d between
// them, along a straight road.
//
//   received power  P_rx(d) = P_tx − PL(d) − S(x)                                   [dBm]
//   path loss       PL(d), per preset (below)
//   shadowing       S(x) log-normal with σ dB, correlated along the road with the decorrelation
//                   distance d_c (Gudmundson 1991, "Correlation model for shadow fading in mobile
//                   radio systems"): S(x + Δ) = ρ·S(x) + √(1 − ρ²)·σ·N(0, 1), ρ = e^{−|Δ|/d_c}
//   noise           N = −174 dBm/Hz + 10·log10(B) + NF;  SNR = P_rx − N                [dB]
//   frame error     PER(SNR, L bytes), per preset
//   retries         a frame is sent up to 1 + R times: loss = PER^{1+R}, and each failed
//                   attempt adds its airtime and a backoff to the delay.
//   fragments       a datagram of L bytes travels in F = ⌈L / payload⌉ frames, each of which
//                   must arrive: its loss is 1 − (1 − PER^{1+R})^F, its delay F times a frame's.
//   range           a preset's transmit power may be moved so that a frame is lost with
//                   probability ½ (or another) at a given distance without shadowing
//                   (SetRange).
//
// Presets:
//  - "802.11p-highway": 5.9 GHz, P_tx 23 dBm, B 10 MHz, NF 9 dB; PL = 32.4 + 20·log10(d) +
//    20·log10(f/GHz) (3GPP TR 37.885, Table 6.2.1-1, highway, line of sight), σ = 3 dB, d_c =
//    25 m (the same report's highway shadowing); PER of 6 Mbit/s (QPSK ½) as a logistic in SNR,
//    50 % at 5 dB, 10 % → 90 % over ±1.76 dB (an approximation of the AWGN curve, not a
//    standard's); broadcast: R = 0.
//  - "802.15.4": 2.4 GHz O-QPSK DSSS, 250 kbit/s, P_tx 0 dBm, B 2 MHz, NF 10 dB; log-distance
//    PL = 40.2 + 10·n·log10(d/1 m), n = 2.5 (40.2 dB: free space at 1 m and 2.44 GHz), σ = 4 dB,
//    d_c = 10 m; BER of IEEE 802.15.4-2006 Annex E.4.1.8,
//      BER = (8/15)·(1/16)·Σ_{k=2}^{16} (−1)^k·C(16,k)·e^{20·SINR·(1/k − 1)}   (SINR linear),
//    PER = 1 − (1 − BER)^{8·(L + 6)} (6 bytes of PHY header); unicast with acknowledgements:
//    R = 3 (macMaxFrameRetries), each retry costs the frame's airtime at 250 kbit/s and the
//    mean of the first backoff, 3.5 × 320 µs; a frame carries 102 bytes of the datagram (127 less
//    the MAC header and FCS, 25 bytes; 6LoWPAN's own fragment headers are neglected).
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace fdi::lab {

/// A radio preset (RadioPreset() for the named ones).
struct RadioParams {
  std::string name;
  double tx_power_dbm = 0;
  double noise_dbm = 0;  ///< −174 + 10·log10(B) + NF
  /// Path loss: "tr37885-highway" (f_ghz) or "log-distance" (pl_1m_db, exponent).
  std::string path_loss;
  double f_ghz = 0, pl_1m_db = 0, exponent = 2;
  double min_distance_m = 1;  ///< Below it the distance is taken as this (near field).
  double shadowing_db = 0, decorrelation_m = 1;
  /// PER: "logistic" (snr50_db, snr_scale_db) or "oqpsk-dsss".
  std::string per;
  double snr50_db = 0, snr_scale_db = 1;
  int retries = 0;
  double bit_rate_bps = 0;     ///< For the airtime of a retry.
  double retry_backoff_s = 0;  ///< Mean backoff before a retry.
  int frame_bytes = 200;       ///< L of the PER [bytes].
  int payload_bytes = 2304;    ///< Of a datagram per frame [bytes].
};

/// "802.11p-highway" or "802.15.4"; anything else throws fdi::InvalidArgument listing them.
RadioParams RadioPreset(const std::string& name);
/// The names RadioPreset knows, for --help.
std::vector<std::string> RadioPresetNames();

/// PL(d) of `p` [dB].
double PathLossDb(const RadioParams& p, double distance_m);
/// The frame error rate of one attempt at `snr_db` for a frame of `p.frame_bytes`.
double FrameErrorRate(const RadioParams& p, double snr_db);
/// IEEE 802.15.4-2006 E.4.1.8's BER of O-QPSK DSSS at `sinr_db`.
double OqpskDsssBitErrorRate(double sinr_db);

/// What a link gets at one distance and shadowing.
struct LinkQuality {
  double snr_db = 0;
  double loss = 0;     ///< After the retries, in [0, 1].
  double delay_s = 0;  ///< Mean added delay of the retries.
};
LinkQuality Link(const RadioParams& p, double distance_m, double shadowing_db);

/// What a datagram of `bytes` gets on a link of frame quality `frame`: its F frames must all
/// arrive (loss), each costs its retries (delay).
LinkQuality Datagram(const RadioParams& p, const LinkQuality& frame, int bytes);

/// Moves p.tx_power_dbm so that Link(p, range_m, 0).loss is `loss` (½ by default).
/// @throws fdi::InvalidArgument unless p.min_distance_m < range_m ≤ 1e5 and 0 < loss < 1.
void SetRange(RadioParams* p, double range_m, double loss = 0.5);
/// The distance at which Link(p, d, 0).loss is `loss` [m] (within 1 mm up to 1e5 m; 1e5 beyond).
double RangeOf(const RadioParams& p, double loss = 0.5);

/// The shadowing along the road of one link: a Gauss–Markov process in the position
/// (Gudmundson), seeded, so that a vehicle passing the same place twice sees it again only
/// within d_c. The first call draws from N(0, σ²).
class Shadowing {
 public:
  Shadowing(double sigma_db, double decorrelation_m, std::uint64_t seed);
  /// S at position x [m] (any order of positions; each step correlates with the last one).
  double At(double x_m);

 private:
  double sigma_db_, decorrelation_m_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  bool started_ = false;
  double last_x_ = 0, last_s_ = 0;
};

/// The shadowing of a road as a function of the arc length s along it: Gudmundson's process on
/// a grid of step d_c/8 from s = −10 km, drawn from the seed as far as it is asked for and
/// interpolated linearly, so that it is the same at the same place whoever asks and in which
/// order (both directions of a link, every vehicle passing there). Below −10 km it is the
/// value at −10 km.
class ShadowMap {
 public:
  ShadowMap(double sigma_db, double decorrelation_m, std::uint64_t seed);
  double At(double s_m);

 private:
  static constexpr double kStartM = -10e3;
  static constexpr double kMaxM = 1e6;  ///< Beyond it: the value at it.
  Shadowing process_;
  double step_m_;
  std::vector<double> grid_;
};

}  // namespace fdi::lab
