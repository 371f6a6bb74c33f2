#include "sim/robot/joint_gains.h"

namespace hapnav::sim {

using haptics::Mat3;
using haptics::Pose;
using haptics::Vec3;

void CriticallyDampedGains(const RobotModel& m, const std::vector<double>& q, double omega_rad_per_s,
                           std::vector<double>* kp, std::vector<double>* kd) {
  const std::vector<Pose> X = LinkPoses(m, q);
  kp->assign(m.joints.size(), 0.0);
  kd->assign(m.joints.size(), 0.0);
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const RobotJoint& joint = m.joints[j];
    if (joint.type == RobotJoint::kFixed) continue;
    const Pose& X_WJ = X[static_cast<std::size_t>(joint.child_link)];
    const Vec3 a = X_WJ.linear() * joint.axis_J;
    double I = 0;
    for (std::size_t k = 1; k < m.links.size(); ++k) {
      bool in_subtree = false;  // walk up from link k to the root looking for joint j
      for (int jj = m.links[k].parent_joint; jj >= 0;
           jj = m.links[static_cast<std::size_t>(m.joints[static_cast<std::size_t>(jj)].parent_link)].parent_joint) {
        if (jj == static_cast<int>(j)) in_subtree = true;
      }
      if (!in_subtree) continue;
      const RobotLink& link = m.links[k];
      const Mat3 R = X[k].linear();
      const Vec3 r = X[k] * link.com_L - X_WJ.translation();
      if (joint.type == RobotJoint::kPrismatic) {
        I += link.mass;
      } else {
        I += a.dot(R * link.inertia * R.transpose() * a) + link.mass * r.cross(a).squaredNorm();
      }
    }
    (*kp)[j] = I * omega_rad_per_s * omega_rad_per_s;
    (*kd)[j] = 2.0 * I * omega_rad_per_s;
  }
}

}  // namespace hapnav::sim
