#include "sim/teleop/teleop_mapping.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "haptics/config_check.h"

namespace hapnav::sim {
namespace {

using haptics::Mat3;
using haptics::Pose;
using haptics::Vec3;

constexpr haptics::ConfigCheck Require("TeleopMappingConfig");

// The worst entry of RᵀR − I (or NaN): what the error message shows for a bad rotation.
double OrthonormalityError(const Mat3& R) noexcept {
  return (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
}

bool FinitePose(const Pose& X) noexcept { return X.matrix().allFinite(); }

}  // namespace

bool IsRotation(const Mat3& R, double tolerance) noexcept {
  return R.allFinite() && OrthonormalityError(R) <= tolerance && R.determinant() > 0.0;
}

void TeleopMappingConfig::Validate() const {
  Require(std::isfinite(motion_scale) && motion_scale > 0.0, "motion_scale", "finite and > 0", motion_scale);
  Require(IsRotation(R_WD), "R_WD", "a rotation (orthonormal to 1e-9, det +1); max |R^T R - I| or det shown",
          R_WD.allFinite() && OrthonormalityError(R_WD) <= 1e-9 ? R_WD.determinant() : OrthonormalityError(R_WD));
  Require(FinitePose(X_DH_anchor), "X_DH_anchor", "finite", X_DH_anchor.translation().norm());
  Require(IsRotation(X_DH_anchor.linear()), "X_DH_anchor.linear()", "a rotation (orthonormal to 1e-9, det +1)",
          OrthonormalityError(X_DH_anchor.linear()));
  Require(std::isfinite(force_scale) && force_scale >= 0.0, "force_scale", "finite and >= 0", force_scale);
}

TeleopMapping::TeleopMapping(const TeleopMappingConfig& config, const Pose& X_WT_initial)
    : config_(config), X_DH_a_(config.X_DH_anchor), X_WT_a_(X_WT_initial), X_WT_(X_WT_initial) {
  config_.Validate();
  if (!FinitePose(X_WT_initial) || !IsRotation(X_WT_initial.linear())) {
    std::ostringstream msg;
    msg << "TeleopMapping: X_WT_initial must be finite with a rotation as its linear part, got\n"
        << X_WT_initial.matrix();
    throw std::invalid_argument(msg.str());
  }
}

const Pose& TeleopMapping::Update(const Vec3& p_DH, const Eigen::Quaterniond& q_DH, bool clutch_engaged) noexcept {
  const double q_norm = q_DH.norm();
  if (!p_DH.allFinite() || !std::isfinite(q_norm) || q_norm < 1e-12) {
    ++bad_inputs_;
    return X_WT_;
  }
  if (!clutch_engaged) {
    engaged_ = false;
    return X_WT_;
  }
  const Mat3 R_DH = Eigen::Quaterniond(q_DH.coeffs() / q_norm).toRotationMatrix();
  if (!engaged_) {
    // Re-anchor: this handle pose now corresponds to the held target, which is returned as is.
    engaged_ = true;
    ++reanchors_;
    X_DH_a_.linear() = R_DH;
    X_DH_a_.translation() = p_DH;
    X_WT_a_ = X_WT_;
    return X_WT_;
  }
  const Mat3& R_WD = config_.R_WD;
  X_WT_.translation() = X_WT_a_.translation() + config_.motion_scale * (R_WD * (p_DH - X_DH_a_.translation()));
  if (config_.map_orientation) {
    X_WT_.linear() = R_WD * (R_DH * X_DH_a_.linear().transpose()) * R_WD.transpose() * X_WT_a_.linear();
  }
  return X_WT_;
}

void TeleopMapping::SetScales(double motion_scale, double force_scale) noexcept {
  config_.motion_scale = motion_scale;
  config_.force_scale = force_scale;
  engaged_ = false;  // re-anchor at the next engaged pose: the target continues from here
}

Vec3 TeleopMapping::ForceToMaster(const Vec3& F_W, bool clutch_engaged) const noexcept {
  if ((!clutch_engaged && !config_.force_while_clutched) || !F_W.allFinite()) return Vec3::Zero();
  return config_.force_scale * (config_.R_WD.transpose() * F_W);
}

Vec3 TeleopMapping::MasterPointFor(const Vec3& p_W) const noexcept {
  return X_DH_a_.translation() + config_.R_WD.transpose() * (p_W - X_WT_a_.translation()) / config_.motion_scale;
}

}  // namespace hapnav::sim
