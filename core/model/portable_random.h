#pragma once
// A small pseudo-random generator whose output is bit-identical on every
// platform and standard library. std::uniform_*_distribution and
// std::normal_distribution are implementation-defined, so anything that must
// reproduce exactly (terrain fields, sensor noise) draws from this instead.

#include <cmath>
#include <cstdint>
#include <string_view>

namespace tracer {

/// SplitMix64 (Steele, Lea & Flood 2014): 64-bit state, full period 2^64,
/// passes BigCrush; cheap to seed from any integer, including 0.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  /// The generator's output function applied to one word: a strong 64-bit
  /// mix (equal to SplitMix64(x).Next()), for hashing seeds together.
  static std::uint64_t Mix(std::uint64_t x) { return SplitMix64(x).Next(); }

  /// Next raw 64-bit value.
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  /// Uniform on [0, 1) with 53 random bits (exactly representable doubles).
  double Uniform01() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  /// Uniform integer on [0, n) for n > 0 (Lemire's multiply-shift; the bias
  /// for n << 2^64 is below 2^-40, irrelevant for shuffles of small tables).
  std::uint64_t UniformBelow(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(Next()) * n) >> 64);
  }

  /// Standard normal by the Box-Muller transform. Uses std::log, std::sqrt,
  /// std::cos: sqrt is exact under IEEE 754; log/cos from glibc are
  /// correctly rounded in practice, so results agree on every machine we run.
  double Normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = Uniform01();
    while (u1 <= 0.0) u1 = Uniform01();  // log(0) guard; probability 2^-53
    const double u2 = Uniform01();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586476925 * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Mixes several 64-bit words into one seed (e.g. experiment seed, context
/// index, stream id), so that sub-streams never share a state sequence.
inline std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  SplitMix64 g(a ^ (0x9E3779B97F4A7C15ULL * (b + 1)));
  g.Next();
  return g.Next();
}

/// How seeds are derived from names and numbers: one SplitMix64 mix of the
/// base seed, then one mix per byte of each name and one per number, so
/// every input changes every output bit. Used by the perturbation seeds and
/// the `explore` Strategy's draws.
class SeedChain {
 public:
  explicit SeedChain(std::uint64_t seed) : h_(SplitMix64::Mix(seed)) {}
  SeedChain& Add(std::string_view name) {
    for (unsigned char c : name) h_ = SplitMix64::Mix(h_ ^ c);
    return *this;
  }
  SeedChain& Add(std::uint64_t x) {
    h_ = SplitMix64::Mix(h_ ^ x);
    return *this;
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_;
};

}  // namespace tracer
