#include "radio_channel.hpp"

#include <algorithm>
#include <cmath>

#include "fdi/common/error.hpp"
#include "fdi/scenario/radio_setting.hpp"

namespace fdi::lab {
namespace {

double NoiseDbm(double bandwidth_hz, double noise_figure_db) {
  return -174.0 + 10.0 * std::log10(bandwidth_hz) + noise_figure_db;
}

RadioParams Ieee80211pHighway() {
  RadioParams p;
  p.name = "802.11p-highway";
  p.tx_power_dbm = 23;
  p.noise_dbm = NoiseDbm(10e6, 9);
  p.path_loss = "tr37885-highway";
  p.f_ghz = 5.9;
  p.min_distance_m = 3;  // TR 37.885's highway model holds from 3 m
  p.shadowing_db = 3;
  p.decorrelation_m = 25;
  p.per = "logistic";
  p.snr50_db = 5;
  p.snr_scale_db = 0.8;
  p.retries = 0;  // broadcast
  p.bit_rate_bps = 6e6;
  p.frame_bytes = 300;
  p.payload_bytes = 2304;  // the MSDU limit
  return p;
}

RadioParams Ieee802154() {
  RadioParams p;
  p.name = "802.15.4";
  p.tx_power_dbm = 0;
  p.noise_dbm = NoiseDbm(2e6, 10);
  p.path_loss = "log-distance";
  p.pl_1m_db = 40.2;
  p.exponent = 2.5;
  p.min_distance_m = 1;
  p.shadowing_db = 4;
  p.decorrelation_m = 10;
  p.per = "oqpsk-dsss";
  p.retries = 3;  // macMaxFrameRetries
  p.bit_rate_bps = 250e3;
  p.retry_backoff_s = 3.5 * 320e-6;  // mean of (2^3 − 1)/2 unit backoffs of 320 µs
  p.frame_bytes = 127;               // aMaxPHYPacketSize
  p.payload_bytes = 127 - 25;        // less the MAC header (23) and the FCS (2)
  return p;
}

}  // namespace

std::vector<std::string> RadioPresetNames() { return scenario::RadioPresetNames(); }

RadioParams RadioPreset(const std::string& name) {
  if (name == "802.11p-highway") return Ieee80211pHighway();
  if (name == "802.15.4") return Ieee802154();
  std::string known;
  for (const std::string& n : RadioPresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidArgument("no radio preset '" + name + "' (presets: " + known + ")");
}

double PathLossDb(const RadioParams& p, double distance_m) {
  if (!std::isfinite(distance_m) || distance_m < 0) {
    throw InvalidArgument("distance must be a finite number of m ≥ 0, got " +
                          std::to_string(distance_m));
  }
  const double d = std::max(distance_m, p.min_distance_m);
  if (p.path_loss == "tr37885-highway") {
    return 32.4 + 20.0 * std::log10(d) + 20.0 * std::log10(p.f_ghz);
  }
  return p.pl_1m_db + 10.0 * p.exponent * std::log10(d);
}

double OqpskDsssBitErrorRate(double sinr_db) {
  const double sinr = std::pow(10.0, sinr_db / 10.0);
  double sum = 0.0, binomial = 1.0;  // C(16, k), built up from C(16, 1) = 16
  for (int k = 1; k <= 16; ++k) {
    binomial = binomial * (16 - k + 1) / k;
    if (k < 2) continue;
    sum += (k % 2 == 0 ? 1.0 : -1.0) * binomial * std::exp(20.0 * sinr * (1.0 / k - 1.0));
  }
  return std::clamp(8.0 / 15.0 / 16.0 * sum, 0.0, 0.5);
}

double FrameErrorRate(const RadioParams& p, double snr_db) {
  if (p.per == "oqpsk-dsss") {
    const double ber = OqpskDsssBitErrorRate(snr_db);
    return 1.0 - std::pow(1.0 - ber, 8.0 * (p.frame_bytes + 6));
  }
  return 1.0 / (1.0 + std::exp((snr_db - p.snr50_db) / p.snr_scale_db));
}

LinkQuality Link(const RadioParams& p, double distance_m, double shadowing_db) {
  LinkQuality q;
  q.snr_db = p.tx_power_dbm - PathLossDb(p, distance_m) - shadowing_db - p.noise_dbm;
  const double per = FrameErrorRate(p, q.snr_db);
  q.loss = std::pow(per, 1 + p.retries);
  // Attempt k + 1 happens when the first k failed: the mean number of retries is
  // Σ_{k=1}^{R} per^k; each costs the frame's airtime and a backoff.
  double retries = 0.0, pk = 1.0;
  for (int k = 1; k <= p.retries; ++k) retries += (pk *= per);
  const double airtime_s = p.bit_rate_bps > 0 ? 8.0 * (p.frame_bytes + 6) / p.bit_rate_bps : 0.0;
  q.delay_s = retries * (airtime_s + p.retry_backoff_s);
  return q;
}

LinkQuality Datagram(const RadioParams& p, const LinkQuality& frame, int bytes) {
  const int fragments = std::max(1, (std::max(bytes, 1) + p.payload_bytes - 1) / p.payload_bytes);
  LinkQuality q = frame;
  q.loss = 1.0 - std::pow(1.0 - frame.loss, fragments);
  q.delay_s = fragments * frame.delay_s;
  return q;
}

void SetRange(RadioParams* p, double range_m, double loss) {
  if (!(loss > 0.0 && loss < 1.0)) {
    throw InvalidArgument("the loss at a radio's range must be in (0, 1), got " +
                          std::to_string(loss));
  }
  if (!(range_m > 0.0 && range_m <= 1e5)) {
    throw InvalidArgument("a radio range must be in (0, 100000] m, got " + std::to_string(range_m));
  }
  if (range_m <= p->min_distance_m) {
    throw InvalidArgument("a range of " + std::to_string(range_m) + " m is within " + p->name +
                          "'s near field (its path loss holds beyond " +
                          std::to_string(p->min_distance_m) + " m)");
  }
  // The loss falls monotonically with the SNR: bisect for the SNR of `loss`, then put it at
  // range_m.
  RadioParams at = *p;
  double lo = -60.0, hi = 100.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    at.tx_power_dbm = mid + PathLossDb(at, range_m) + at.noise_dbm;
    (Link(at, range_m, 0.0).loss > loss ? lo : hi) = mid;
  }
  p->tx_power_dbm = 0.5 * (lo + hi) + PathLossDb(*p, range_m) + p->noise_dbm;
}

double RangeOf(const RadioParams& p, double loss) {
  double lo = 0.0, hi = 1e5;
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (Link(p, mid, 0.0).loss < loss ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Shadowing::Shadowing(double sigma_db, double decorrelation_m, std::uint64_t seed)
    : sigma_db_(sigma_db), decorrelation_m_(decorrelation_m), rng_(seed) {
  if (!(sigma_db >= 0) || !(decorrelation_m > 0) || !std::isfinite(sigma_db) ||
      !std::isfinite(decorrelation_m)) {
    throw InvalidArgument("shadowing needs σ ≥ 0 dB and a decorrelation distance > 0 m");
  }
}

double Shadowing::At(double x_m) {
  if (!started_) {
    started_ = true;
    last_s_ = sigma_db_ * normal_(rng_);
  } else {
    const double rho = std::exp(-std::abs(x_m - last_x_) / decorrelation_m_);
    last_s_ = rho * last_s_ + std::sqrt(1.0 - rho * rho) * sigma_db_ * normal_(rng_);
  }
  last_x_ = x_m;
  return last_s_;
}

ShadowMap::ShadowMap(double sigma_db, double decorrelation_m, std::uint64_t seed)
    : process_(sigma_db, decorrelation_m, seed), step_m_(decorrelation_m / 8.0) {}

double ShadowMap::At(double s_m) {
  if (!std::isfinite(s_m)) throw InvalidArgument("a position along the road must be finite");
  const double u = (std::clamp(s_m, kStartM, kMaxM) - kStartM) / step_m_;
  const auto i = static_cast<std::size_t>(u);
  while (grid_.size() < i + 2) grid_.push_back(process_.At(step_m_ * grid_.size()));
  const double f = u - static_cast<double>(i);
  return (1.0 - f) * grid_[i] + f * grid_[i + 1];
}

}  // namespace fdi::lab
