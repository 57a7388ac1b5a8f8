#include "fdi/sim/gaussian_noise.hpp"

#include <cmath>

namespace fdi::sim {
namespace {

std::mt19937_64 MakeEngine(std::uint64_t seed, std::uint32_t vehicle, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    vehicle, stream};
  return std::mt19937_64(seq);
}

}  // namespace

GaussianNoise::GaussianNoise(std::uint64_t seed, std::uint32_t vehicle, std::uint32_t stream)
    : engine_(MakeEngine(seed, vehicle, stream)) {}

double GaussianNoise::Uniform01() {
  // 53 random bits → a double in (0, 1]; never 0, so the logarithm below is finite.
  return (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
}

double GaussianNoise::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box–Muller: two uniforms give two independent standard normals.
  const double radius = std::sqrt(-2.0 * std::log(Uniform01()));
  const double angle = 2.0 * M_PI * Uniform01();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

}  // namespace fdi::sim
