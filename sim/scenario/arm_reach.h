#pragma once
// Whether the slave arm can put its tool at a target, and if not, why: the inverse kinematics
// `hapnav run` uses to place the first target (sim/scenario/scenario_world.h ArmTracker), run once per
// target, so that `hapnav check` refuses the first target `run` would refuse and warns on the
// later ones it would not follow, and both say the same.
//
// A target is a tool tip position p_W with the tool along z_W (its roll is free). It is reached
// when SolveIk (sim/robot/inverse_kinematics.h, up to kReachIkIterations) converges from one of the
// home postures q_j = c · upper_j, c = 0, 0.2, 0.4, 0.6, 0.8 (a joint without a finite upper
// limit taking c), the first that converges; or first from a given posture (the previous
// target's). When none converges, the cause is found by solving again for the position alone
// (orientation weight 0) from the same postures:
//  - the position alone converges: the tool cannot point along z_W there (orientation);
//  - it does not: the tip cannot get there (position), by how much, and which joints of the tool's
//    chain rest on a limit in the closest posture (none: the point is beyond the arm's reach).

#include <string>
#include <vector>

#include "haptics/geometry_types.h"
#include "sim/robot/inverse_kinematics.h"
#include "sim/robot/robot_model.h"

namespace hapnav::sim {

/// Iterations per starting posture (ArmTracker's first target and `check` alike).
inline constexpr int kReachIkIterations = 500;

/// The robot, its tool frame and its base: what reaching depends on.
struct ArmGeometry {
  const RobotModel* model = nullptr;
  int tool_link = -1;
  haptics::Pose X_LT = haptics::Pose::Identity();  ///< tool frame in the tool link
  haptics::Pose X_WB = haptics::Pose::Identity();  ///< robot root in the world
};

struct ReachResult {
  IkResult ik;           ///< the best solution found (converged when reached)
  bool reached = false;  ///< ik.converged
  /// Empty when reached; else one line without a full stop: "the tip comes no closer than 3.2 mm
  /// to it (joint elbow_pitch rests on its upper limit 2.4 rad): move world.robot.base or this
  /// point" or "the tip reaches it, but the tool cannot point along [0, 0, 1] there (0.61 rad off
  /// at best): change trajectory.tool_axis or world.robot.tool_frame".
  std::string cause;
  bool orientation_cause = false;  ///< not reached: the position alone is reachable
};

/// The tool target pose of a tip at p_W with the tool along z_W, its x axis that of X_hint
/// projected onto the plane ⟂ z (sim/scenario/scenario_world.h ToolTargetPose), reached or not (see the
/// file comment). `q_from`, when not null, is tried first. `axis_key` is the key the cause tells
/// the user to change for an orientation it cannot take. Throws std::invalid_argument as SolveIk
/// does (a non-finite target).
ReachResult ReachTarget(const ArmGeometry& arm, const haptics::Vec3& p_W, const haptics::Vec3& z_W,
                        const std::vector<double>* q_from = nullptr, const char* axis_key = "trajectory.tool_axis");

/// "the arm cannot reach the WHICH target (tip [x, y, z] m, tool along [a, b, c]): CAUSE", the
/// one line `run` and `check` give for a target that is not reached (WHICH: "first", "later", or
/// empty: "the target").
std::string UnreachableReason(const std::string& which, const haptics::Vec3& p_W, const haptics::Vec3& z_W,
                              const ReachResult& result);

/// The joints of the tool's chain resting on a position limit in posture q, as "joint NAME rests
/// on its upper limit 2.4 rad" joined by ", "; empty when none.
std::string JointsAtLimits(const ArmGeometry& arm, const std::vector<double>& q);

}  // namespace hapnav::sim
