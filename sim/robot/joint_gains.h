#pragma once
// PD gains for the slave's joint control, from the robot's own inertia.

#include <vector>

#include "sim/robot/robot_model.h"

namespace hapnav::sim {

/// Critically damped PD gains per joint at posture q: with I_j the inertia of everything beyond
/// joint j about its axis (the diagonal of the joint-space mass matrix; for a prismatic joint the
/// moving mass), kp_j = I_j ω² and kd_j = 2 I_j ω, a closed-loop time constant of 1/ω. With the
/// 1 ms step h, kd·h/I = 2ωh and kp·h²/I = (ωh)² — the BulletRobot stability rule holds for every
/// joint alike when ωh ≪ 1 (ω = 30 rad/s: 0.06 and 9e-4). Fixed joints get 0. One entry per
/// RobotModel joint.
void CriticallyDampedGains(const RobotModel& model, const std::vector<double>& q, double omega_rad_per_s,
                           std::vector<double>* kp, std::vector<double>* kd);

}  // namespace hapnav::sim
