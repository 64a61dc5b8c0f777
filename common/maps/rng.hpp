#pragma once
// A tiny, fully specified PRNG for map generation. std::uniform_int_distribution and friends are
// implementation-defined, so the same seed would give different maps with another standard library; this
// one is splitmix64 (Steele, Lea & Flood 2014) with our own range reduction, so a (kind, seed, index)
// names the same map everywhere.
#include <cmath>
#include <cstdint>

namespace surveyor::maps {

// One splitmix64 step: a bijective mixer, also used to derive independent per-map streams from a seed.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  // Uniform integer in [lo, hi] (inclusive; hi >= lo). Rejection removes the modulo bias.
  int uniform(int lo, int hi) {
    const auto range = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
    const std::uint64_t threshold = (0 - range) % range;  // 2^64 mod range
    std::uint64_t x = next();
    while (x < threshold) x = next();
    return static_cast<int>(static_cast<std::int64_t>(lo) + static_cast<std::int64_t>(x % range));
  }

  // Uniform double in [0, 1) from the top 53 bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  bool chance(double p) { return uniform01() < p; }

  // Standard normal by Marsaglia's polar method (only sqrt and log: no trigonometry whose last bit
  // differs between math libraries).
  double normal() {
    for (;;) {
      const double u = 2.0 * uniform01() - 1.0;
      const double v = 2.0 * uniform01() - 1.0;
      const double s = u * u + v * v;
      if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
    }
  }

 private:
  std::uint64_t state_;
};

}  // namespace surveyor::maps
