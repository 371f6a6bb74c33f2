#include "haptics/passivity_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hapnav::haptics {
namespace {

void RequireNonNegative(const char* function, const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream msg;
    msg << function << ": " << field << " must be finite and >= 0, got " << v;
    throw std::invalid_argument(msg.str());
  }
}

void RequirePeriod(const char* function, double period_s) {
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    std::ostringstream msg;
    msg << function << ": period_s must be finite and > 0, got " << period_s;
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace

double SamplingStiffnessLimit(double device_damping_N_s_per_m, double period_s, double virtual_damping_N_s_per_m) {
  RequireNonNegative("SamplingStiffnessLimit", "device damping", device_damping_N_s_per_m);
  RequirePeriod("SamplingStiffnessLimit", period_s);
  if (!std::isfinite(virtual_damping_N_s_per_m)) {
    std::ostringstream msg;
    msg << "SamplingStiffnessLimit: virtual damping must be finite, got " << virtual_damping_N_s_per_m;
    throw std::invalid_argument(msg.str());
  }
  return 2.0 * (device_damping_N_s_per_m - std::abs(virtual_damping_N_s_per_m)) / period_s;
}

double QuantisationStiffnessLimit(double coulomb_friction_N, double encoder_resolution_m) {
  RequireNonNegative("QuantisationStiffnessLimit", "Coulomb friction", coulomb_friction_N);
  RequireNonNegative("QuantisationStiffnessLimit", "encoder resolution", encoder_resolution_m);
  if (encoder_resolution_m == 0.0) return std::numeric_limits<double>::infinity();
  return 2.0 * coulomb_friction_N / encoder_resolution_m;
}

PassivityReport CheckVirtualWall(const VirtualWallCheck& c) {
  constexpr const char* kFn = "CheckVirtualWall";
  RequireNonNegative(kFn, "stiffness_N_per_m", c.stiffness_N_per_m);
  if (!std::isfinite(c.virtual_damping_N_s_per_m)) {
    std::ostringstream msg;
    msg << kFn << ": virtual_damping_N_s_per_m must be finite, got " << c.virtual_damping_N_s_per_m;
    throw std::invalid_argument(msg.str());
  }
  RequireNonNegative(kFn, "device_damping_N_s_per_m", c.device_damping_N_s_per_m);
  RequireNonNegative(kFn, "coulomb_friction_N", c.coulomb_friction_N);
  RequireNonNegative(kFn, "encoder_resolution_m", c.encoder_resolution_m);
  RequirePeriod(kFn, c.period_s);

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
