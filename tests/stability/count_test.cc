// Paper §3-3, Fig. 4(b): with the max-normal magnitude, the force "is not related to the number of
// sample points"; the point-shell sum grows with it.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "haptics/analytic_fields.h"
#include "tests/stability/stability_fixtures.h"

namespace hapnav::haptics::stability {
namespace {

// Largest distance from any aura point to its nearest satellite (the covering radius), on a
// dense sample of the aura.
double CoveringRadius(const ToolShape& tool, const SatelliteSet& set, double aura) {
  LayoutConfig dense;
  dense.kind = LayoutKind::kFibonacci;
  dense.aura_m = aura;
  dense.count = 20000;
  double worst = 0.0;
  for (const Satellite& q : MakeLayout(tool, dense).points) {
    double best = 1e9;
    for (const Satellite& s : set.points) best = std::min(best, (q.p_T - s.p_T).norm());
    worst = std::max(worst, best);
  }
  return worst;
}

TEST(CountStability, MaxNormalIsBoundedAcrossSatelliteCountsWhileSumGrows) {
  // A compact cylinder tool (r = 1 mm, 2 mm long, aura 2 mm), so that even 26 satellites cover
  // its aura closely enough for a non-trivial bound.
  HapticsConfig config = PaperConfig();
  config.tool.length_m = 2 * mm;
  const double aura = config.layout.aura_m;
  const double depth = 1.5 * mm;  // X*: how deep the aura's deepest point is in the plane
  const std::vector<int> counts = {26, 98, 386};

  // Deficit bound: every aura point has an inner touching ball of radius δ (the aura is the tool
  // grown by δ), so within chord distance ρ of the deepest point the aura is at most
  // δ − √(δ² − ρ²) shallower. The satellite nearest the deepest point is within the covering
  // radius ρ_N of it, so max-normal |F| ∈ [k(X* − D_N), k·X*] with D_N = δ − √(δ² − ρ_N²).
  std::vector<double> deficit;
  for (int n : counts) {
    HapticsConfig c = config;
    c.layout.kind = LayoutKind::kFibonacci;
    c.layout.count = n;
    const double rho = CoveringRadius(c.tool, MakeLayout(c.tool, c.layout), aura);
    ASSERT_LT(rho, aura) << "bound needs ρ < δ for N = " << n;
    deficit.push_back(aura - std::sqrt(aura * aura - rho * rho));
  }
  const RevolutionProfile profile = AuraProfile(config.tool, aura);

  std::mt19937 rng(20261214);
  std::normal_distribution<double> gauss;
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 n = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
    // The plane n·p = c with the aura's support point in −n at depth X*.
    const Vec3 deepest = profile.SupportPoint(-n);
    const PlaneField plane(deepest + depth * n, n);
    std::vector<double> max_normal, sum;
    for (int n_sat : counts) {
      HapticsConfig c = config;
      c.layout.kind = LayoutKind::kFibonacci;
      c.layout.count = n_sat;
      ForceModel mn = MakeForceModel(ForceModelKind::kMaxNormal, c);
      ForceModel s = MakeForceModel(ForceModelKind::kSum, c);
      max_normal.push_back(mn.Evaluate(Pose::Identity(), plane).force_W.norm());
      sum.push_back(s.Evaluate(Pose::Identity(), plane).force_W.norm());
    }
    for (std::size_t i = 0; i < counts.size(); ++i) {
      EXPECT_LE(max_normal[i], kStiffness * depth * (1 + 1e-12)) << "N = " << counts[i];
      EXPECT_GE(max_normal[i], kStiffness * (depth - deficit[i]) * (1 - 1e-12)) << "N = " << counts[i];
    }
    // The sum is a Riemann sum of k·x over the contact patch with one satellite per A/N of aura:
    // sum_N ≈ (N/A)·k∫x dA, so sum_386/sum_26 ≈ 386/26 ≈ 15. The sparse layout puts only a few
    // points (patch area / (A/26) ≈ 3–6) in the patch, each standing for a cell whose depth varies
    // by up to its size: its quadrature error can approach the sum itself, hence a factor of 2
    // either way — still far from the N-independence of max_normal (a ratio of 1).
    const double growth = sum.back() / sum.front();
    EXPECT_GT(growth, 0.5 * counts.back() / counts.front()) << "trial " << trial;
    EXPECT_LT(growth, 2.0 * counts.back() / counts.front()) << "trial " << trial;
  }
}

}  // namespace
}  // namespace hapnav::haptics::stability
