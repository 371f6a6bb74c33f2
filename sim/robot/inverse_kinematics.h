#pragma once
// Cartesian tool targets → joint positions: damped least squares on the robot's geometric
// Jacobian (docs/design.md §2: "inverse kinematics and joint control"). Not on the 1 kHz haptic path, but
// on the slave's per-tick path: IkSolver keeps its workspace, so a solve allocates nothing once
// warmed up; SolveIk is the one-shot form (it builds a solver and allocates).

#include <memory>
#include <vector>

#include "sim/robot/robot_model.h"

namespace hapnav::sim {

/// Configuration of SolveIk. The task error is the 6-vector
///   e = [position_weight · (p_target − p_T);  orientation_weight · rotvec(R_target · R_Tᵀ)]
/// in the world frame W (position in m, rotation vector in rad), so its norm is in "weighted
/// metres"; with the defaults, 1 rad of orientation error weighs as much as 20 mm of position.
struct IkConfig {
  double damping = 1e-4;             ///< λ of (JᵀWJ + λ²I)⁻¹JᵀW (same units as the weighted task), ≥ 0
  double position_weight = 1.0;      ///< per metre of position error, ≥ 0
  double orientation_weight = 0.02;  ///< per radian of orientation error (≈ 20 mm per rad), ≥ 0
  int max_iterations = 50;           ///< accepted steps at most, ≥ 0
  /// Stop when |e| ≤ tolerance_m (weighted task error): then |p_target − p_T| ≤ tolerance_m /
  /// position_weight and the rotation angle ≤ tolerance_m / orientation_weight (1e-7 m, 5e-6 rad).
  double tolerance_m = 1e-7;
  double max_step_rad = 0.2;  ///< per-iteration joint step limit (rad or m), > 0; the whole step is scaled

  /// Throws std::invalid_argument "IkConfig: FIELD must be RULE, got VALUE" for a value outside
  /// the ranges above (every one finite). Allocation free when the config is valid.
  void Validate() const;
};

struct IkResult {
  /// One entry per RobotModel joint: the solution for the joints that move the tool; other
  /// movable joints and fixed entries as in q_start; mimic entries set to multiplier · q_master +
  /// offset.
  std::vector<double> q;
  double position_error_m = 0.0;                   ///< |p_target − p_T| at the returned q, m
  double orientation_error_rad = 0.0;              ///< angle of R_target · R_Tᵀ at the returned q, rad in [0, π]
  haptics::Pose X_WT = haptics::Pose::Identity();  ///< tool pose at the returned q (forward kinematics)
  int iterations = 0;                              ///< accepted steps
  bool converged = false;                          ///< the weighted task error is ≤ options.tolerance_m
};

/// Solves for the joint positions that put the tool frame T (fixed at X_LT in link `tool_link`)
/// at X_WT_target (world frame W), starting from q_start; the robot's root is at X_WB.
///
/// Method: damped least squares, dq = Jᵀ(JJᵀ + λ²I)⁻¹e, on the weighted geometric Jacobian J of
/// T in W built from the joint axes (revolute/continuous: [a × (p_T − p_joint); a], prismatic:
/// [a; 0]; a mimic joint adds multiplier × its column to its master's; fixed joints none). The
/// step is scaled so that no joint moves more than max_step_rad, and halved until the weighted
/// error decreases (the solve stops, not converged, when it cannot). Joint limits are respected:
/// every iterate is clamped into them (continuous joints are unbounded; a master is also bounded
/// by the limits of its mimics, through the mimic rule, unless they contradict its own), and a
/// joint resting on a limit that the step would push through is frozen for that step. Mimic
/// joints follow their masters. Deterministic: the same input gives the same bits.
///
/// Never throws for an unreachable target: it returns the best iterate (the last accepted one,
/// as the error only decreases) with converged = false. Throws std::invalid_argument (naming the
/// value) for a bad link index, a q_start of the wrong size or with a non-finite entry for a
/// movable non-mimic joint, a non-finite pose, or an option out of its range.
IkResult SolveIk(const RobotModel& model, int tool_link, const haptics::Pose& X_LT, const haptics::Pose& X_WB,
                 const haptics::Pose& X_WT_target, const std::vector<double>& q_start, const IkConfig& options = {});

/// SolveIk for one robot, tool link, X_LT and X_WB, solved again and again (one target per tick):
/// the chain, its variables and bounds are found once, and the iterates, link poses, Jacobian and
/// result live in buffers kept between calls, so Solve allocates nothing after its first call.
/// Same method and the same bits as SolveIk. `model` must outlive the solver. Not thread-safe.
class IkSolver {
 public:
  /// Throws std::invalid_argument as SolveIk does for a bad link index or a non-finite X_LT / X_WB.
  IkSolver(const RobotModel& model, int tool_link, const haptics::Pose& X_LT, const haptics::Pose& X_WB);
  ~IkSolver();
  IkSolver(const IkSolver&) = delete;
  IkSolver& operator=(const IkSolver&) = delete;

  /// Solves toward X_WT_target from q_start into *result (q_start may be result->q);
  /// returns *result. Throws std::invalid_argument as SolveIk does for q_start, the target or the
  /// options.
  const IkResult& Solve(const haptics::Pose& X_WT_target, const std::vector<double>& q_start, const IkConfig& options,
                        IkResult* result);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hapnav::sim
