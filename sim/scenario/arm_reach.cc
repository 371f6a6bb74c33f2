#include "sim/scenario/arm_reach.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "sim/scenario/scenario_world.h"

namespace hapnav::sim {
namespace {

using haptics::Pose;
using haptics::Vec3;

constexpr double kHomeFractions[] = {0.0, 0.2, 0.4, 0.6, 0.8};

// A joint on its limit: the IK clamps iterates into the limits exactly; 1e-9 absorbs the mimic rule.
constexpr double kAtLimit = 1e-9;

Pose ToolPoseAt(const ArmGeometry& arm, const std::vector<double>& q) {
  return arm.X_WB * LinkPoses(*arm.model, q)[static_cast<std::size_t>(arm.tool_link)] * arm.X_LT;
}

// The starting postures in the order tried: q_from (when given), then the home postures.
std::vector<std::vector<double>> StartingPostures(const ArmGeometry& arm, const std::vector<double>* q_from) {
  std::vector<std::vector<double>> starts;
  if (q_from) starts.push_back(*q_from);
  for (double f : kHomeFractions) {
    std::vector<double> home(arm.model->joints.size(), 0.0);
    for (std::size_t j = 0; j < home.size(); ++j) {
      const RobotJoint& joint = arm.model->joints[j];
      if (joint.type == RobotJoint::kFixed) continue;
      const double upper = std::isfinite(joint.upper) ? joint.upper : 1.0;
      home[j] = std::clamp(f * upper, joint.lower, joint.upper);
    }
    starts.push_back(std::move(home));
  }
  return starts;
}

// The best of the solves from every start (the first that converges), as ArmTracker always did:
// the position error plus the orientation error weighed at 20 mm per rad.
IkResult BestSolve(const ArmGeometry& arm, const Vec3& p_W, const Vec3& z_W,
                   const std::vector<std::vector<double>>& starts, const IkConfig& options) {
  IkResult best;
  bool have = false;
  for (const std::vector<double>& q0 : starts) {
    const Pose X_start = ToolPoseAt(arm, q0);
    IkResult r = SolveIk(*arm.model, arm.tool_link, arm.X_LT, arm.X_WB,
                         ToolTargetPose(p_W, z_W, X_start.linear().col(0)), q0, options);
    const double score = r.position_error_m + options.orientation_weight * r.orientation_error_rad;
    const double best_score = best.position_error_m + options.orientation_weight * best.orientation_error_rad;
    if (!have || score < best_score) {
      best = std::move(r);
      have = true;
    }
    if (best.converged) break;
  }
  return best;
}

std::string Vector(const Vec3& v) { return fmt::format("[{:.4g}, {:.4g}, {:.4g}]", v.x(), v.y(), v.z()); }

}  // namespace

std::string JointsAtLimits(const ArmGeometry& arm, const std::vector<double>& q) {
  const RobotModel& model = *arm.model;
  std::vector<int> chain;  // the movable joints between the root and the tool link, root first
  for (int link = arm.tool_link; link >= 0 && model.links[static_cast<std::size_t>(link)].parent_joint >= 0;) {
    const int j = model.links[static_cast<std::size_t>(link)].parent_joint;
    if (model.joints[static_cast<std::size_t>(j)].type != RobotJoint::kFixed) chain.push_back(j);
    link = model.joints[static_cast<std::size_t>(j)].parent_link;
  }
  std::reverse(chain.begin(), chain.end());
  std::string out;
  for (int j : chain) {
    const RobotJoint& joint = model.joints[static_cast<std::size_t>(j)];
    const double v = q[static_cast<std::size_t>(j)];
    const char* unit = joint.type == RobotJoint::kPrismatic ? "m" : "rad";
    const char* side = nullptr;
    double limit = 0.0;
    if (std::isfinite(joint.lower) && v <= joint.lower + kAtLimit) side = "lower", limit = joint.lower;
    if (std::isfinite(joint.upper) && v >= joint.upper - kAtLimit) side = "upper", limit = joint.upper;
    if (!side) continue;
    out += fmt::format("{}joint {} rests on its {} limit {:.4g} {}", out.empty() ? "" : ", ", joint.name, side, limit,
                       unit);
  }
  return out;
}

std::string UnreachableReason(const std::string& which, const Vec3& p_W, const Vec3& z_W, const ReachResult& r) {
  return fmt::format("the arm cannot reach the {}target (tip {} m, tool along {}): {}",
                     which.empty() ? "" : which + " ", Vector(p_W), Vector(z_W.normalized()), r.cause);
}

ReachResult ReachTarget(const ArmGeometry& arm, const Vec3& p_W, const Vec3& z_W, const std::vector<double>* q_from,
                        const char* axis_key) {
  const std::vector<std::vector<double>> starts = StartingPostures(arm, q_from);
  IkConfig full;
  full.max_iterations = kReachIkIterations;
  ReachResult r;
  r.ik = BestSolve(arm, p_W, z_W, starts, full);
  r.reached = r.ik.converged;
  if (r.reached) return r;

  // Why not: the position alone, from the same postures.
  IkConfig position_only = full;
  position_only.orientation_weight = 0.0;
  const IkResult p = BestSolve(arm, p_W, z_W, starts, position_only);
  if (p.converged) {
    r.orientation_cause = true;
    const std::string limits = JointsAtLimits(arm, r.ik.q);
    r.cause = fmt::format(
        "the tip reaches it, but the tool cannot point along {} there ({:.3g} rad off at best{}): change {} or "
        "world.robot.tool_frame",
        Vector(z_W.normalized()), r.ik.orientation_error_rad, limits.empty() ? "" : "; " + limits, axis_key);
    return r;
  }
  const std::string limits = JointsAtLimits(arm, p.q);
  r.cause = fmt::format("the tip comes no closer than {:.3g} mm to it ({}): move world.robot.base or this point",
                        p.position_error_m * 1e3,
                        limits.empty() ? "no joint rests on a limit: it lies beyond the arm's reach" : limits);
  return r;
}

}  // namespace hapnav::sim
