#include "sim/teleop/physiological_tremor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace hapnav::sim {
namespace {

using haptics::Vec3;

constexpr double kFs = 1000.0;   // sampled at the 1 kHz tick
constexpr int kSamples = 60000;  // 60 s: DFT bins of 1/60 Hz

// w_n = sin²(π n/N), the (periodic) Hann window.
double Hann(int n) {
  const double s = std::sin(std::numbers::pi * n / kSamples);
  return s * s;
}

// Windowed power of one axis: the total Σ (w x)² and, by Parseval (Σ|y_n|² = (1/N)·Σ_k|Y_k|²),
// the part in DFT bins k with f_k = k·fs/N in [lo, hi] (each counted twice: k and N − k).
struct BandPower {
  double total = 0.0;
  double in_band = 0.0;
};

BandPower PowerIn(const std::vector<double>& x, double lo_Hz, double hi_Hz) {
  BandPower p;
  std::vector<double> y(x.size());
  for (int n = 0; n < kSamples; ++n) {
    y[n] = Hann(n) * x[n];
    p.total += y[n] * y[n];
  }
  const int k_lo = static_cast<int>(std::ceil(lo_Hz * kSamples / kFs - 1e-9));
  const int k_hi = static_cast<int>(std::floor(hi_Hz * kSamples / kFs + 1e-9));
  for (int k = k_lo; k <= k_hi; ++k) {
    // |Y_k|² by Goertzel's recurrence (one multiply-add per sample; its rounding grows like
    // N·ε/sin(2πk/N) ≈ 1e-10 relative here, far below the bounds tested).
    const double coeff = 2.0 * std::cos(2.0 * std::numbers::pi * k / kSamples);
    double s1 = 0.0, s2 = 0.0;
    for (int n = 0; n < kSamples; ++n) {
      const double s0 = y[n] + coeff * s1 - s2;
      s2 = s1;
      s1 = s0;
    }
    p.in_band += 2.0 * (s1 * s1 + s2 * s2 - coeff * s1 * s2) / kSamples;
  }
  return p;
}

TEST(PhysiologicalTremor, SpectrumLiesInTheBand) {
  // The claim: all of the tremor's power is in 8–12 Hz. Every component lies ≥ 0.1·w = 0.1 Hz
  // inside the band (w = 4 Hz / 4 components), i.e. ≥ 6 bins of a 60 s record from either edge.
  // What a Hann-windowed sinusoid leaks beyond ν bins: its window spectrum (normalised to 1 at 0)
  // is sinc(ν)/(1 − ν²), |·|² ≤ 1/(π²ν²(ν² − 1)²) ≤ (36/35)²/(π²ν⁶) for ν ≥ 6, so the fraction of
  // its power (∫|W|² = 3/2) beyond 6 bins on both sides is ≤ 2·(36/35)²·6⁻⁵/(5π²)/1.5 ≈ 3.7e-6.
  // The four components of an axis add as amplitudes: |Σ a_i W_i|² ≤ 4·Σ a_i²|W_i|² (Cauchy–
  // Schwarz), so ≤ 1.5e-5 of the axis's power leaks out of [8, 12] Hz; and the total windowed
  // power is the sum of the components' to within their cross terms, ≤ 1.6e-5 for components ≥
  // 12 bins apart (below). A bound of 1e-3 holds with a wide margin, while one component outside
  // the band would put ~1/4 of the power there.
  TremorConfig c;
  c.rms_m = 40e-6;
  const PhysiologicalTremor tremor(c, 2024);
  std::vector<double> axis[3];
  for (auto& a : axis) a.resize(kSamples);
  for (int n = 0; n < kSamples; ++n) {
    Vec3 x, v;
    tremor.Evaluate(n / kFs, x, v);
    for (int a = 0; a < 3; ++a) axis[a][n] = x[a];
  }
  for (int a = 0; a < 3; ++a) {
    const BandPower p = PowerIn(axis[a], 8.0, 12.0);
    EXPECT_GT(p.total, 0.0);
    EXPECT_LE((p.total - p.in_band) / p.total, 1e-3) << "axis " << a;
  }
  // The measurement sees power outside the band: one more component of the same amplitude at
  // 6 Hz carries 1/5 of the power, out of band (to within the cross terms, ~1e-3 relative as in
  // RmsIsTheConfiguredOne, and the leakage above; ±0.01 is loose).
  std::vector<double> control = axis[0];
  for (int n = 0; n < kSamples; ++n)
    control[n] += tremor.amplitude_m() * std::sin(2 * std::numbers::pi * 6.0 * n / kFs);
  const BandPower q = PowerIn(control, 8.0, 12.0);
  EXPECT_NEAR((q.total - q.in_band) / q.total, 0.2, 0.01);
}

TEST(PhysiologicalTremor, RmsIsTheConfiguredOne) {
  // The Hann-weighted mean square Σ w_n x_n² / Σ w_n of x = A·Σ sin θ_i is N·A²/2 up to the terms
  // A²[cos(θ_i − θ_j) − cos(θ_i + θ_j)] of each pair and −(A²/2)·cos 2θ_i of each component. The
  // weighted mean of cos(2π f t + φ) is at most |W(ν)| = |sinc(ν)/(1 − ν²)| ≤ 1/(πν(ν² − 1)) with
  // ν = f·60 s; pairs are ≥ 0.2 Hz apart (ν ≥ 12: ≤ 1.9e-4), sums and doubles ≥ 16 Hz (negligible).
  // So the mean square is off by ≤ 2·(N(N − 1)/2)·1.9e-4·A² against N·A²/2, i.e. ≤ 2(N − 1)·1.9e-4
  // = 1.1e-3 relative for N = 4, and the RMS by half that: 5.6e-4 < 1e-3.
  TremorConfig c;
  c.rms_m = 25e-6;
  const PhysiologicalTremor tremor(c, 99);
  Vec3 sum = Vec3::Zero();
  double weights = 0.0;
  for (int n = 0; n < kSamples; ++n) {
    Vec3 x, v;
    tremor.Evaluate(n / kFs, x, v);
    sum += Hann(n) * x.cwiseAbs2();
    weights += Hann(n);
  }
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::sqrt(sum[a] / weights) / 25e-6, 1.0, 1e-3) << "axis " << a;
}

TEST(PhysiologicalTremor, ComponentsAreSpreadThroughTheBandAndSeparated) {
  TremorConfig c;
  c.components = 5;
  c.low_Hz = 8.0;
  c.high_Hz = 12.0;
  const PhysiologicalTremor tremor(c, 5);
  const double w = 4.0 / 5;
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < 5; ++i) {
      EXPECT_GE(tremor.frequency_Hz(a, i), 8.0 + (i + 0.1) * w);
      EXPECT_LE(tremor.frequency_Hz(a, i), 8.0 + (i + 0.9) * w);
      if (i > 0) {
        EXPECT_GE(tremor.frequency_Hz(a, i) - tremor.frequency_Hz(a, i - 1), 0.2 * w * (1 - 1e-12));
      }
    }
  }
  EXPECT_NEAR(tremor.amplitude_m(), 30e-6 * std::sqrt(2.0 / 5), 1e-20);
}

TEST(PhysiologicalTremor, VelocityIsTheDerivative) {
  // Central difference of step h: error ≤ h²/6·max|x'''| ≤ h²/6·A·Σω³ (≤ 4·(2π·12)³·A) plus
  // rounding ε·|x|/h.
  const PhysiologicalTremor tremor(TremorConfig{}, 11);
  const double h = 1e-5, A = tremor.amplitude_m(), w = 2 * std::numbers::pi * 12.0;
  for (int i = 0; i < 200; ++i) {
    const double t = 0.0137 * i;
    Vec3 x0, v0, xm, vm, xp, vp;
    tremor.Evaluate(t, x0, v0);
    tremor.Evaluate(t - h, xm, vm);
    tremor.Evaluate(t + h, xp, vp);
    const double tol = h * h / 6 * 4 * A * w * w * w + 10 * std::numeric_limits<double>::epsilon() * 4 * A / h;
    EXPECT_LE(((xp - xm) / (2 * h) - v0).cwiseAbs().maxCoeff(), tol) << t;
  }
}

TEST(PhysiologicalTremor, SeededAndSwitchable) {
  Vec3 a, b, va, vb;
  PhysiologicalTremor(TremorConfig{}, 1).Evaluate(0.123, a, va);
  PhysiologicalTremor(TremorConfig{}, 1).Evaluate(0.123, b, vb);
  EXPECT_EQ(a, b);
  PhysiologicalTremor(TremorConfig{}, 2).Evaluate(0.123, b, vb);
  EXPECT_NE(a, b);
  TremorConfig off;
  off.rms_m = 0.0;
  PhysiologicalTremor(off, 1).Evaluate(0.123, a, va);
  EXPECT_EQ(a, Vec3::Zero());
  EXPECT_EQ(va, Vec3::Zero());
}

TEST(PhysiologicalTremor, ValidateNamesTheBadField) {
  auto expect_field = [](const TremorConfig& c, const std::string& field) {
    try {
      PhysiologicalTremor t(c, 0);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  TremorConfig c;
  c.rms_m = -1e-6;
  expect_field(c, "rms_m");
  c = {};
  c.low_Hz = 0.0;
  expect_field(c, "low_Hz");
  c = {};
  c.high_Hz = 7.0;
  expect_field(c, "high_Hz");
  c = {};
  c.components = 0;
  expect_field(c, "components");
  c.components = 9;
  expect_field(c, "components");
}

}  // namespace
}  // namespace hapnav::sim
