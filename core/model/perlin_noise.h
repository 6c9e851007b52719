#pragma once
// Seeded 2-D gradient (Perlin) noise, written so that the same seed gives the
// same field bit for bit on every platform: the permutation table is shuffled
// with SplitMix64 (no std:: distributions), and evaluation uses only +, *,
// and floor, which IEEE 754 defines exactly.

#include <array>
#include <cstdint>

namespace tracer {

class PerlinNoise2D {
 public:
  /// Different seeds give different permutation tables, hence different fields.
  explicit PerlinNoise2D(std::uint64_t seed);

  /// Noise at (x, y) in lattice units (one lattice cell = one unit). C2-smooth
  /// (quintic fade), zero at lattice points, values within [-1, 1] (the
  /// classic ±sqrt(1/2) range of unit-gradient noise rescaled by sqrt(2)).
  double operator()(double x, double y) const;

 private:
  std::array<std::uint8_t, 512> perm_{};  // 256-entry permutation, repeated
};

}  // namespace tracer
