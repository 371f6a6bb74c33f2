#pragma once
// Physiological tremor of the virtual operator's hand (sim/teleop/virtual_operator.h): an involuntary
// oscillation in the 8–12 Hz band (the "8–12 Hz component" of physiological tremor; e.g. Elble &
// Koller, "Tremor", 1990; Riviere et al., microsurgical tremor, 1997–2003), added to the intended
// handle position.
//
// Model: per axis a of the device frame D, a sum of N sinusoids of equal amplitude,
//     x_a(t) = A · Σ_{i<N} sin(2π f_{a,i} t + φ_{a,i}),   A = rms · √(2/N),
// so that each axis has the configured RMS (the mean of x_a² over a long time is N·A²/2). The
// band [f_lo, f_hi] is cut into N strata of width w = (f_hi − f_lo)/N and f_{a,i} is drawn
// uniformly in the middle 80 % of stratum i, [f_lo + (i + 0.1)·w, f_lo + (i + 0.9)·w]; the phases
// uniformly in [0, 2π). Hence every component lies at least 0.1·w inside the band and two
// components of an axis are at least 0.2·w apart (a long record resolves them and its RMS
// converges to the configured one). Drawn once, from the seed (SplitMix64), axis by axis; the
// signal is then an exact function of time — its spectrum is N lines per axis, all in the band.

#include <array>
#include <cstdint>

#include "haptics/geometry_types.h"

namespace hapnav::sim {

struct TremorConfig {
  static constexpr int kMaxComponents = 8;
  double rms_m = 30e-6;   ///< RMS displacement per axis (m), finite and ≥ 0; 0 is no tremor
  double low_Hz = 8.0;    ///< band f_lo (Hz), finite and > 0
  double high_Hz = 12.0;  ///< band f_hi (Hz), finite and > f_lo
  int components = 4;     ///< N, sinusoids per axis, in [1, kMaxComponents]

  /// Throws std::invalid_argument naming "TremorConfig", the field and the value.
  void Validate() const;
};

class PhysiologicalTremor {
 public:
  /// Validates the config (throws std::invalid_argument) and draws frequencies and phases.
  PhysiologicalTremor(const TremorConfig& config, std::uint64_t seed);

  /// Tremor displacement x(t) (m, in D) and its exact time derivative (m/s) at t (s). noexcept,
  /// no allocation.
  void Evaluate(double t_s, haptics::Vec3& displacement_m, haptics::Vec3& velocity_m_per_s) const noexcept;

  double amplitude_m() const noexcept { return amplitude_m_; }  ///< A, per component
  /// f_{axis,i} (Hz), axis in [0, 3), i in [0, components).
  double frequency_Hz(int axis, int i) const noexcept { return frequency_Hz_[Index(axis, i)]; }
  double phase_rad(int axis, int i) const noexcept { return phase_rad_[Index(axis, i)]; }
  const TremorConfig& config() const noexcept { return config_; }

 private:
  static constexpr std::size_t Index(int axis, int i) noexcept {
    return static_cast<std::size_t>(axis * TremorConfig::kMaxComponents + i);
  }

  TremorConfig config_;
  double amplitude_m_ = 0.0;
  std::array<double, 3 * TremorConfig::kMaxComponents> frequency_Hz_{};
  std::array<double, 3 * TremorConfig::kMaxComponents> phase_rad_{};
};

}  // namespace hapnav::sim
