#pragma once
// The sweep's random numbers: splitmix64 and its own uniform, normal and integer draws, so that
// a sweep file and seed give the same cases on every platform and standard library (the
// standard's distributions are implementation-defined).
#include <cmath>
#include <cstdint>
#include <string_view>

namespace slung::sweep {

/// splitmix64's finaliser: a 64-bit mix with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() { return mix64(state_ += 0x9E3779B97F4A7C15ULL); }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box–Muller, one of the pair).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// Uniform integer in [lo, hi].
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {
    const double span = static_cast<double>(hi - lo) + 1.0;
    const auto k = static_cast<std::int64_t>(std::floor(uniform() * span));
    return lo + (k > hi - lo ? hi - lo : k);
  }

 private:
  std::uint64_t state_;
};

/// FNV-1a of a string (group names into seeds).
constexpr std::uint64_t fnv1a(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ULL;
  return h;
}

/// The seed of one case's draws: the sweep's seed, its group's name, its grid point and its
/// sample. Adding a group or a sample leaves the other cases' draws as they were.
constexpr std::uint64_t caseSeed(std::uint64_t sweep_seed, std::string_view group, std::uint64_t point,
                                 std::uint64_t sample) {
  return mix64(mix64(mix64(sweep_seed ^ fnv1a(group)) ^ point) ^ (sample * 0x9E3779B97F4A7C15ULL));
}

}  // namespace slung::sweep
