#include "fdi/model/platoon_params.hpp"

#include <cmath>
#include <sstream>

#include "fdi/common/error.hpp"

namespace fdi::model {
namespace {

[[noreturn]] void Fail(const std::string& field, const std::string& rule, double value) {
  std::ostringstream os;
  os << "must be " << rule << " (got " << value << ")";
  throw FieldError("platoon." + field, os.str());
}

void RequirePositive(const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) Fail(field, "positive and finite", value);
}

void RequireNonNegative(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) Fail(field, "non-negative and finite", value);
}

void RequirePerVehicle(const std::string& field, const std::vector<double>& values, size_t n) {
  if (values.size() != n) {
    std::ostringstream os;
    os << "must have one entry per vehicle (" << n << "), got " << values.size();
    throw FieldError("platoon." + field, os.str());
  }
  for (size_t i = 0; i < n; ++i) RequirePositive(field + "[" + std::to_string(i) + "]", values[i]);
}

}  // namespace

PlatoonParams PlatoonParams::Uniform(int n) {
  if (n < 2) {
    throw InvalidArgument("platoon.vehicles must be at least 2 (got " + std::to_string(n) + ")");
  }
  PlatoonParams p;
  p.length_m.assign(n, 0.25);
  p.gains.assign(n, 1.0);
  p.engine_tau_s.assign(n, 0.2);
  return p;
}

void PlatoonParams::Validate() const {
  const size_t n = gains.size();
  if (n < 2) Fail("vehicles", "at least 2", static_cast<double>(n));
  RequirePerVehicle("gains", gains, n);
  RequirePerVehicle("length_m", length_m, n);
  RequirePerVehicle("engine_tau_s", engine_tau_s, n);
  RequireNonNegative("headway_s", headway_s);
  RequirePositive("min_gap_m", min_gap_m);
  RequireNonNegative("cruise_speed_m_s", cruise_speed_m_s);
  RequirePositive("wheel_radius_m", wheel_radius_m);
  RequirePositive("wheelbase_m", wheelbase_m);
  if (!std::isfinite(origin.lat_deg) || std::abs(origin.lat_deg) > 89.0) {
    Fail("origin.lat_deg", "in [-89, 89]", origin.lat_deg);
  }
  if (!std::isfinite(origin.lon_deg) || std::abs(origin.lon_deg) > 180.0) {
    Fail("origin.lon_deg", "in [-180, 180]", origin.lon_deg);
  }
  if (!std::isfinite(origin.heading_deg)) Fail("origin.heading_deg", "finite", origin.heading_deg);
}

namespace {

// splitmix64 (Steele, Lea, Flood 2014): a fixed, portable mix of one 64-bit word.
std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

void SpreadGains(double spread, std::uint64_t seed, PlatoonParams* platoon) {
  if (!(spread >= 0.0 && spread < 1.0)) {
    throw InvalidArgument("a gain spread must be within [0, 1) (got " + std::to_string(spread) +
                          ")");
  }
  for (std::size_t i = 0; i < platoon->gains.size(); ++i) {
    const std::uint64_t bits = SplitMix64(SplitMix64(seed) ^ (i + 1));
    const double u = 2.0 * static_cast<double>(bits >> 11) * 0x1.0p-53 - 1.0;  // [−1, 1)
    platoon->gains[i] *= 1.0 + spread * u;
  }
}

}  // namespace fdi::model
