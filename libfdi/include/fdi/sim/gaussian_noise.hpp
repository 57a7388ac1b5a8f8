#pragma once

#include <cstdint>
#include <random>

namespace fdi::sim {

/// A seeded stream of standard normal draws that is bit-identical on every platform:
/// std::mt19937_64 (fully specified by the standard) seeded through std::seed_seq (also
/// specified), turned into normals by the Box–Muller transform (std::normal_distribution is
/// implementation-defined, so it is not used).
///
/// Each (seed, vehicle, stream) triple gives an independent stream, so adding a vehicle or a
/// fault never shifts the draws of another sensor.
class GaussianNoise {
 public:
  GaussianNoise(std::uint64_t seed, std::uint32_t vehicle, std::uint32_t stream);

  /// One N(0, 1) draw.
  double Next();

 private:
  double Uniform01();  // in (0, 1]

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace fdi::sim
