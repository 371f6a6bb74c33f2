#pragma once
// Small, self-contained, seeded random numbers for the closed loop (teleoperation channel,
// virtual operator, operator population). Header-only, noexcept, no allocation; the same seed
// gives the same sequence on every platform that has IEEE doubles (unlike std::*_distribution,
// whose algorithms the standard leaves to the library). Never std::random_device: runs are
// reproducible by design (docs/design.md §2).

#include <cmath>
#include <cstdint>

namespace hapnav::sim {

/// The SplitMix64 finaliser (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): a bijection of 64-bit words with good avalanche.
constexpr std::uint64_t Mix64(std::uint64_t z) noexcept {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A seed for sub-stream `stream` of `seed` (e.g. operator i of a population seed): distinct
/// streams of one seed get unrelated seeds, and (seed, stream) → the same value everywhere.
constexpr std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) noexcept {
  return Mix64(Mix64(seed) + (stream + 1) * 0x9E3779B97F4A7C15ull);
}

/// SplitMix64 (same reference): state += golden gamma, output Mix64(state). Period 2⁶⁴; passes
/// BigCrush; 8 bytes of state, so copies are cheap.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed = 0) noexcept : state_(seed) {}

  constexpr std::uint64_t Next() noexcept {
    state_ += 0x9E3779B97F4A7C15ull;
    return Mix64(state_);
  }

  /// Uniform in [0, 1): the top 53 bits of Next() times 2⁻⁵³ (every double of that grid equally
  /// likely).
  constexpr double Uniform01() noexcept { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  /// Uniform in [lo, hi) (lo when lo = hi).
  constexpr double Uniform(double lo, double hi) noexcept { return lo + (hi - lo) * Uniform01(); }

  /// Uniform integer in [0, n], by Lemire's multiply-shift of one 64-bit draw: the bias is at most
  /// (n + 1)/2⁶⁴ per value (below 1e-13 for any n < 2²⁰), no rejection loop.
  constexpr std::uint64_t UniformInt(std::uint64_t n) noexcept {
    if (n == ~0ull) return Next();
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>(Next()) * (n + 1)) >> 64);
  }

  /// Standard normal by Box–Muller (one of the pair, none cached, so the state alone determines
  /// the sequence): √(−2 ln u₁)·cos(2π u₂) with u₁ in (0, 1].
  double Normal() noexcept {
    const double u1 = 1.0 - Uniform01();  // (0, 1]: the log is finite
    const double u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  std::uint64_t state() const noexcept { return state_; }

 private:
  std::uint64_t state_;
};

}  // namespace hapnav::sim
