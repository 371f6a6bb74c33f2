#include "haptics/passivity_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "haptics/config_check.h"

namespace hapnav::haptics {
double SamplingStiffnessLimit(double device_damping_N_s_per_m, double period_s, double virtual_damping_N_s_per_m) {
  constexpr ConfigCheck Require("SamplingStiffnessLimit");
  Require.NonNegative("device damping", device_damping_N_s_per_m);
  Require.Positive("period_s", period_s);
  Require.Finite("virtual damping", virtual_damping_N_s_per_m);
  return 2.0 * (device_damping_N_s_per_m - std::abs(virtual_damping_N_s_per_m)) / period_s;
}

double QuantisationStiffnessLimit(double coulomb_friction_N, double encoder_resolution_m) {
  constexpr ConfigCheck Require("QuantisationStiffnessLimit");
  Require.NonNegative("Coulomb friction", coulomb_friction_N);
  Require.NonNegative("encoder resolution", encoder_resolution_m);
  if (encoder_resolution_m == 0.0) return std::numeric_limits<double>::infinity();
  return 2.0 * coulomb_friction_N / encoder_resolution_m;
}

PassivityReport CheckVirtualWall(const VirtualWallCheck& c) {
  constexpr ConfigCheck Require("CheckVirtualWall");
  Require.NonNegative("stiffness_N_per_m", c.stiffness_N_per_m);
  Require.Finite("virtual_damping_N_s_per_m", c.virtual_damping_N_s_per_m);
  Require.NonNegative("device_damping_N_s_per_m", c.device_damping_N_s_per_m);
  Require.NonNegative("coulomb_friction_N", c.coulomb_friction_N);
  Require.NonNegative("encoder_resolution_m", c.encoder_resolution_m);
  Require.Positive("period_s", c.period_s);

  PassivityReport r;
  r.sampling_limit_N_per_m =
      SamplingStiffnessLimit(c.device_damping_N_s_per_m, c.period_s, c.virtual_damping_N_s_per_m);
  r.quantisation_limit_N_per_m = QuantisationStiffnessLimit(c.coulomb_friction_N, c.encoder_resolution_m);
  r.limiting = r.quantisation_limit_N_per_m < r.sampling_limit_N_per_m ? PassivityBound::kQuantisation
                                                                       : PassivityBound::kSampling;
  r.limit_N_per_m = std::min(r.sampling_limit_N_per_m, r.quantisation_limit_N_per_m);
  r.required_damping_N_s_per_m = c.stiffness_N_per_m * c.period_s / 2.0 + std::abs(c.virtual_damping_N_s_per_m);
  const bool sampling_ok = c.stiffness_N_per_m < r.sampling_limit_N_per_m;
  const bool quantisation_ok = c.stiffness_N_per_m < r.quantisation_limit_N_per_m;
  r.passive = sampling_ok && quantisation_ok;

  std::ostringstream msg;
  msg << "virtual wall of stiffness " << c.stiffness_N_per_m << " N/m";
  if (c.virtual_damping_N_s_per_m != 0.0) msg << " and virtual damping " << c.virtual_damping_N_s_per_m << " N*s/m";
  msg << " on a device of damping " << c.device_damping_N_s_per_m << " N*s/m, Coulomb friction " << c.coulomb_friction_N
      << " N, encoder resolution " << c.encoder_resolution_m << " m, at period " << c.period_s << " s: ";
  if (r.passive) {
    msg << "passive (limit " << r.limit_N_per_m << " N/m, set by the "
        << (r.limiting == PassivityBound::kSampling ? "Colgate-Schenkel sampling bound 2(b-|B|)/T"
                                                    : "Abbott-Okamura quantisation bound 2*fc/delta")
        << ")";
  } else {
    msg << "NOT passive:";
    if (!sampling_ok) {
      msg << " Colgate-Schenkel needs K < 2(b-|B|)/T = " << r.sampling_limit_N_per_m
          << " N/m, i.e. device damping b > K*T/2 + |B| = " << r.required_damping_N_s_per_m << " N*s/m;";
    }
    if (!quantisation_ok) {
      msg << " Abbott-Okamura needs K < 2*fc/delta = " << r.quantisation_limit_N_per_m
          << " N/m, i.e. fc > K*delta/2 = " << c.stiffness_N_per_m * c.encoder_resolution_m / 2.0 << " N;";
    }
  }
  r.message = msg.str();
  return r;
}

}  // namespace hapnav::haptics
