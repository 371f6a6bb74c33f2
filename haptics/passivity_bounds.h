#pragma once
// Passivity bounds of a sampled virtual wall (docs/design.md §6): can a device of physical damping b,
// Coulomb friction f_c and encoder resolution Δ, servoed at period T, render a wall of
// stiffness K (and virtual damping B) passively?
//
//  Colgate & Schenkel (1997), "Passivity of a class of sampled-data systems: application to haptic
//  interfaces": the wall F = −K·x − B·v, sampled and held, is passive iff
//      b > K·T/2 + |B|            ⇔  K < 2(b − |B|)/T                              (sampling)
//  Abbott & Okamura (2005), "Effects of position quantization and sampling rate on virtual-wall
//  passivity", IEEE T-RO 21(5): with the position read through an encoder of resolution Δ and
//  Coulomb friction f_c in the device, the spring wall is passive iff
//      K < min(2b/T, 2f_c/Δ)                                                       (quantisation)
//  hapnav applies K < min(2(b − |B|)/T, 2f_c/Δ): the sampling bound with Colgate's virtual
//  damping term (Abbott & Okamura treat B = 0), and the quantisation bound as published.
//
// Why these forms (the discrete energy argument, docs/device.md): over one servo period the held
// force F_k = −K·x̂_k does work −F_k·Δx_k on the wall, the damper absorbs at least b·Δx_k²/T and
// friction at least f_c·|Δx_k|. With x̂_k = x_k + e_k, |e_k| ≤ Δ/2, and U(x) = ½K·x²,
//     Σ_k [K x̂_k Δx_k + b Δx_k²/T + f_c|Δx_k|]
//       ≥ U(x_n) − U(x_0) + Σ_k [(b/T − K/2)·Δx_k² + (f_c − K·Δ/2)·|Δx_k|],
// which never goes below −U(x_0) when both brackets are ≥ 0 — the two bounds above. For a wall
// whose normal n is not an encoder axis, Δ along the normal is at most ‖n‖₁·Δ ≤ √3·Δ; pass that
// effective resolution for such a wall.

#include <string>

namespace hapnav::haptics {

/// What is checked: a wall and the device that renders it. SI units.
struct VirtualWallCheck {
  double stiffness_N_per_m = 0.0;          ///< K ≥ 0
  double virtual_damping_N_s_per_m = 0.0;  ///< B, the wall's own damping (sign ignored)
  double device_damping_N_s_per_m = 0.0;   ///< b ≥ 0, physical damping in parallel with the wall
  double coulomb_friction_N = 0.0;         ///< f_c ≥ 0
  double encoder_resolution_m = 0.0;       ///< Δ ≥ 0; 0 is an ideal (unquantised) encoder
  double period_s = 1e-3;                  ///< T > 0, the servo period
};

/// Which bound decides.
enum class PassivityBound {
  kSampling,      ///< Colgate–Schenkel: K < 2(b − |B|)/T
  kQuantisation,  ///< Abbott–Okamura: K < 2 f_c/Δ
};

struct PassivityReport {
  bool passive = false;
  PassivityBound limiting = PassivityBound::kSampling;  ///< the smaller of the two stiffness limits
  double sampling_limit_N_per_m = 0.0;                  ///< 2(b − |B|)/T, may be ≤ 0 (then no K > 0 is passive)
  double quantisation_limit_N_per_m = 0.0;              ///< 2f_c/Δ; +∞ for Δ = 0
  double limit_N_per_m = 0.0;                           ///< min of the two
  double required_damping_N_s_per_m = 0.0;              ///< K·T/2 + |B|: the b the sampling bound asks for
  std::string message;  ///< names stiffness, damping, friction, resolution and period, and the verdict
};

/// 2(b − |B|)/T. Throws std::invalid_argument for negative or non-finite b, non-finite B, or T not
/// finite and > 0.
double SamplingStiffnessLimit(double device_damping_N_s_per_m, double period_s, double virtual_damping_N_s_per_m = 0.0);

/// 2 f_c/Δ, or +∞ when Δ = 0. Throws std::invalid_argument for negative or non-finite inputs.
double QuantisationStiffnessLimit(double coulomb_friction_N, double encoder_resolution_m);

/// Checks K against both bounds (strict inequalities: a wall exactly at a bound is reported as
/// not passive, the marginal case). Throws std::invalid_argument naming the field for a negative
/// or non-finite input or a period that is not > 0.
PassivityReport CheckVirtualWall(const VirtualWallCheck& check);

}  // namespace hapnav::haptics
