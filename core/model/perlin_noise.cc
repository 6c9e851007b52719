#include "core/model/perlin_noise.h"

#include <cmath>

#include "core/model/portable_random.h"

namespace tracer {

namespace {

// Eight unit gradients at multiples of 45 degrees. A fixed set (rather than
// random angles) keeps cos/sin out of the generator, so it is exact.
constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kGradX[8] = {1.0, -1.0, 0.0, 0.0, kInvSqrt2, -kInvSqrt2, kInvSqrt2, -kInvSqrt2};
constexpr double kGradY[8] = {0.0, 0.0, 1.0, -1.0, kInvSqrt2, kInvSqrt2, -kInvSqrt2, -kInvSqrt2};

inline double Fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
inline double Lerp(double a, double b, double t) { return a + t * (b - a); }

}  // namespace

PerlinNoise2D::PerlinNoise2D(std::uint64_t seed) {
  SplitMix64 rng(seed);
  std::array<std::uint8_t, 256> p{};
  for (int i = 0; i < 256; ++i) p[i] = static_cast<std::uint8_t>(i);
  // Fisher-Yates with our own uniform integer draw (std::shuffle's use of the
  // engine is implementation-defined).
  for (int i = 255; i > 0; --i) {
    const int j = static_cast<int>(rng.UniformBelow(static_cast<std::uint64_t>(i + 1)));
    std::swap(p[i], p[j]);
  }
  for (int i = 0; i < 512; ++i) perm_[i] = p[i & 255];
}

double PerlinNoise2D::operator()(double x, double y) const {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  // Wrap the lattice to the 256-periodic table; the cast of a floor()ed double
  // is exact for |x| < 2^31, far beyond any terrain size in lattice units.
  const int xi = static_cast<int>(static_cast<long long>(fx) & 255);
  const int yi = static_cast<int>(static_cast<long long>(fy) & 255);
  const double xf = x - fx;
  const double yf = y - fy;
  auto grad = [&](int ix, int iy, double dx, double dy) {
    const int h = perm_[perm_[ix] + iy] & 7;
    return kGradX[h] * dx + kGradY[h] * dy;
  };
  const double n00 = grad(xi, yi, xf, yf);
  const double n10 = grad(xi + 1, yi, xf - 1.0, yf);
  const double n01 = grad(xi, yi + 1, xf, yf - 1.0);
  const double n11 = grad(xi + 1, yi + 1, xf - 1.0, yf - 1.0);
  const double u = Fade(xf);
  const double v = Fade(yf);
  return 1.41421356237309504880 * Lerp(Lerp(n00, n10, u), Lerp(n01, n11, u), v);
}

}  // namespace tracer
