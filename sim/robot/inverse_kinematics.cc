#include "sim/robot/inverse_kinematics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "haptics/config_check.h"

namespace hapnav::sim {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Rotation vector (axis · angle, angle in [0, π]) of R, from the quaternion with w ≥ 0 so that it
// stays accurate near the identity (where AngleAxis goes through acos).
Vec3 RotationVector(const Mat3& R) {
  Eigen::Quaterniond quat(R);
  if (quat.w() < 0) quat.coeffs() = -quat.coeffs();
  const Vec3 v = quat.vec();
  const double s = v.norm();
  if (s < 1e-300) return 2.0 * v;
  const double angle = 2.0 * std::atan2(s, quat.w());
  return (angle / s) * v;
}

bool IsMovable(const RobotJoint& joint) { return joint.type != RobotJoint::kFixed; }

// One independent variable of the solve: a movable, non-mimic joint that moves the tool, with the
// bounds every iterate is clamped into (its own limits intersected with those of its mimics).
struct Variable {
  int joint = -1;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

// The state of one iterate: the tool pose, the weighted 6-vector error and its parts.
struct Evaluation {
  std::vector<Pose> X_WL;
  Pose X_WT = Pose::Identity();
  Vec6 error_weighted = Vec6::Zero();  // [w_p·(p_target − p_T); w_o·rotvec(R_target R_Tᵀ)]
  double weighted_norm = 0;
  double position_error_m = 0;
  double orientation_error_rad = 0;
};

bool IsFinitePose(const Pose& X) { return X.matrix().allFinite(); }

void CheckLinkAndFrames(const RobotModel& model, int tool_link, const Pose& X_LT, const Pose& X_WB) {
  if (tool_link < 0 || static_cast<std::size_t>(tool_link) >= model.links.size())
    throw std::invalid_argument(fmt::format("SolveIk: tool link index {} is out of range for model '{}' ({} links)",
                                            tool_link, model.name, model.links.size()));
  if (!IsFinitePose(X_LT) || !IsFinitePose(X_WB))
    throw std::invalid_argument("SolveIk: X_LT, X_WB or X_WT_target has a non-finite entry");
}

void CheckProblem(const RobotModel& model, const Pose& X_WT_target, const std::vector<double>& q_start,
                  const IkConfig& options) {
  if (q_start.size() != model.joints.size())
    throw std::invalid_argument(fmt::format("SolveIk: q_start has {} entries, model '{}' has {} joints", q_start.size(),
                                            model.name, model.joints.size()));
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const RobotJoint& joint = model.joints[j];
    if (IsMovable(joint) && !joint.has_mimic && !std::isfinite(q_start[j]))
      throw std::invalid_argument(
          fmt::format("SolveIk: q_start[{}] (joint '{}') is not finite: {}", j, joint.name, q_start[j]));
  }
  if (!IsFinitePose(X_WT_target))
    throw std::invalid_argument("SolveIk: X_LT, X_WB or X_WT_target has a non-finite entry");
  options.Validate();
}

}  // namespace

void IkConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("IkConfig");
  Require.NonNegative("damping", damping);
  Require.NonNegative("position_weight", position_weight);
  Require.NonNegative("orientation_weight", orientation_weight);
  Require(max_iterations >= 0, "max_iterations", ">= 0", max_iterations);
  Require.NonNegative("tolerance_m", tolerance_m);
  Require.Positive("max_step_rad", max_step_rad);
}

class IkSolver::Impl {
 public:
  const RobotModel& model() const { return model_; }

  Impl(const RobotModel& model, int tool_link, const Pose& X_LT, const Pose& X_WB)
      : model_(model), tool_link_(tool_link), X_LT_(X_LT), X_WB_(X_WB) {
    CollectVariables();
    const auto n = static_cast<Eigen::Index>(variables_.size());
    J_.resize(6, n);
    dq_.resize(n);
    free_.resize(variables_.size());
  }

  // The solve; every buffer below keeps its capacity between calls.
  void Solve(const Pose& X_WT_target, const std::vector<double>& q_start, const IkConfig& options, IkResult* result) {
    target_ = X_WT_target;
    options_ = options;
    std::vector<double>& q = q_;
    q = q_start;
    for (const Variable& v : variables_) {
      double& qj = q[static_cast<std::size_t>(v.joint)];
      qj = std::clamp(qj, v.lower, v.upper);
    }
    Evaluation& current = current_;
    Evaluation& trial = trial_;
    Evaluate(q, &current);
    int iterations = 0;
    const std::size_t n = variables_.size();
    Mat6X& J = J_;
    Eigen::VectorXd& dq = dq_;
    std::vector<double>& q_trial = q_trial_;
    std::vector<char>& free = free_;

    while (current.weighted_norm > options_.tolerance_m && iterations < options_.max_iterations && n > 0) {
      Jacobian(current, J);
      // Damped least squares dq = Jᵀ(JJᵀ + λ²I)⁻¹e; a variable resting on a bound that the step
      // would push through is frozen (its column dropped) and the step solved again.
      std::fill(free.begin(), free.end(), 1);
      for (std::size_t round = 0; round <= n; ++round) {
        Mat6 A = options_.damping * options_.damping * Mat6::Identity();
        for (std::size_t k = 0; k < n; ++k)
          if (free[k])
            A.noalias() += J.col(static_cast<Eigen::Index>(k)) * J.col(static_cast<Eigen::Index>(k)).transpose();
        const Vec6 y = A.ldlt().solve(current.error_weighted);
        bool changed = false;
        for (std::size_t k = 0; k < n; ++k) {
          const auto kk = static_cast<Eigen::Index>(k);
          dq[kk] = free[k] ? J.col(kk).dot(y) : 0.0;
          const double qk = q[static_cast<std::size_t>(variables_[k].joint)];
          if (free[k] && ((qk <= variables_[k].lower && dq[kk] < 0) || (qk >= variables_[k].upper && dq[kk] > 0))) {
            free[k] = 0;
            changed = true;
          }
        }
        if (!changed) break;
      }
      const double largest = dq.cwiseAbs().maxCoeff();
      if (!(largest > 0)) break;  // every variable frozen on a bound: no descent left
      if (largest > options_.max_step_rad) dq *= options_.max_step_rad / largest;

      // Backtrack by halving until the weighted error decreases; stop when it no longer can.
      bool improved = false;
      for (int halving = 0; halving < kMaxHalvings && !improved; ++halving, dq *= 0.5) {
        q_trial = q;
        for (std::size_t k = 0; k < n; ++k) {
          const Variable& v = variables_[k];
          double& qj = q_trial[static_cast<std::size_t>(v.joint)];
          qj = std::clamp(qj + dq[static_cast<Eigen::Index>(k)], v.lower, v.upper);
        }
        Evaluate(q_trial, &trial);
        improved = trial.weighted_norm < current.weighted_norm;
      }
      if (!improved) break;
      ++iterations;
      q.swap(q_trial);
      std::swap(current, trial);
    }

    // Mimic entries carry the value the mimic rule gives them, so that q reads as the robot's state.
    for (std::size_t j = 0; j < model_.joints.size(); ++j)
      if (model_.joints[j].has_mimic) q[j] = EffectiveJointPosition(model_, q, static_cast<int>(j));
    result->q = q;
    result->position_error_m = current.position_error_m;
    result->orientation_error_rad = current.orientation_error_rad;
    result->X_WT = current.X_WT;
    result->iterations = iterations;
    result->converged = current.weighted_norm <= options_.tolerance_m;
  }

 private:
  static constexpr int kMaxHalvings = 12;  // 0.5¹² ≈ 2.4e-4 of the first step

  void CollectVariables() {
    const std::size_t joint_count = model_.joints.size();
    std::vector<bool> is_variable(joint_count, false);
    for (int link = tool_link_; model_.links[static_cast<std::size_t>(link)].parent_joint >= 0;) {
      const int j = model_.links[static_cast<std::size_t>(link)].parent_joint;
      const RobotJoint& joint = model_.joints[static_cast<std::size_t>(j)];
      if (IsMovable(joint)) {
        chain_.push_back(j);
        is_variable[static_cast<std::size_t>(joint.has_mimic ? joint.mimic_master : j)] = true;
      }
      link = joint.parent_link;
    }
    std::vector<int> variable_of_joint(joint_count, -1);
    for (std::size_t j = 0; j < joint_count; ++j) {
      if (!is_variable[j]) continue;
      variable_of_joint[j] = static_cast<int>(variables_.size());
      variables_.push_back({static_cast<int>(j), model_.joints[j].lower, model_.joints[j].upper});
    }
    // A mimic joint's limits bound its master through q = multiplier · q_master + offset.
    for (Variable& v : variables_) {
      double lower = v.lower, upper = v.upper;
      for (const RobotJoint& joint : model_.joints) {
        if (!joint.has_mimic || joint.mimic_master != v.joint || joint.multiplier == 0) continue;
        double a = (joint.lower - joint.offset) / joint.multiplier;
        double b = (joint.upper - joint.offset) / joint.multiplier;
        if (a > b) std::swap(a, b);
        if (!std::isnan(a)) lower = std::max(lower, a);
        if (!std::isnan(b)) upper = std::min(upper, b);
      }
      if (lower <= upper) v.lower = lower, v.upper = upper;  // inconsistent mimic limits: master's own
    }
    column_of_chain_joint_.resize(chain_.size());
    for (std::size_t c = 0; c < chain_.size(); ++c) {
      const RobotJoint& joint = model_.joints[static_cast<std::size_t>(chain_[c])];
      column_of_chain_joint_[c] =
          variable_of_joint[static_cast<std::size_t>(joint.has_mimic ? joint.mimic_master : chain_[c])];
    }
  }

  void Evaluate(const std::vector<double>& q, Evaluation* out) const {
    Evaluation& e = *out;
    LinkPoses(model_, q, &e.X_WL);
    e.X_WT = X_WB_ * e.X_WL[static_cast<std::size_t>(tool_link_)] * X_LT_;
    const Vec3 dp = target_.translation() - e.X_WT.translation();
    const Vec3 dtheta = RotationVector(target_.linear() * e.X_WT.linear().transpose());
    e.error_weighted.head<3>() = options_.position_weight * dp;
    e.error_weighted.tail<3>() = options_.orientation_weight * dtheta;
    e.weighted_norm = e.error_weighted.norm();
    e.position_error_m = dp.norm();
    e.orientation_error_rad = dtheta.norm();
  }

  // Weighted geometric Jacobian of the tool frame in the world, one column per variable.
  void Jacobian(const Evaluation& e, Mat6X& J) const {
    J.setZero();
    const Vec3 p_WT = e.X_WT.translation();
    for (std::size_t c = 0; c < chain_.size(); ++c) {
      const RobotJoint& joint = model_.joints[static_cast<std::size_t>(chain_[c])];
      // The child frame is the joint frame displaced along/about the axis: same axis, same origin
      // for revolute joints.
      const Pose X_WC = X_WB_ * e.X_WL[static_cast<std::size_t>(joint.child_link)];
      const Vec3 a_W = X_WC.linear() * joint.axis_J;
      Vec6 column;
      if (joint.type == RobotJoint::kPrismatic) {
        column << options_.position_weight * a_W, Vec3::Zero();
      } else {
        column << options_.position_weight * a_W.cross(p_WT - X_WC.translation()), options_.orientation_weight * a_W;
      }
      const double scale = joint.has_mimic ? joint.multiplier : 1.0;
      J.col(column_of_chain_joint_[c]) += scale * column;
    }
  }

  const RobotModel& model_;
  const int tool_link_;
  const Pose X_LT_, X_WB_;
  Pose target_ = Pose::Identity();
  IkConfig options_;
  std::vector<int> chain_;                  // movable joints between the root and the tool link
  std::vector<int> column_of_chain_joint_;  // their variable (the master for a mimic)
  std::vector<Variable> variables_;         // in joint order
  // Workspace, kept between solves.
  std::vector<double> q_, q_trial_;
  Evaluation current_, trial_;
  Mat6X J_;
  Eigen::VectorXd dq_;
  std::vector<char> free_;
};

IkSolver::IkSolver(const RobotModel& model, int tool_link, const Pose& X_LT, const Pose& X_WB) {
  CheckLinkAndFrames(model, tool_link, X_LT, X_WB);
  impl_ = std::make_unique<Impl>(model, tool_link, X_LT, X_WB);
}

IkSolver::~IkSolver() = default;

const IkResult& IkSolver::Solve(const Pose& X_WT_target, const std::vector<double>& q_start, const IkConfig& options,
                                IkResult* result) {
  CheckProblem(impl_->model(), X_WT_target, q_start, options);
  impl_->Solve(X_WT_target, q_start, options, result);
  return *result;
}

IkResult SolveIk(const RobotModel& model, int tool_link, const haptics::Pose& X_LT, const haptics::Pose& X_WB,
                 const haptics::Pose& X_WT_target, const std::vector<double>& q_start, const IkConfig& options) {
  CheckLinkAndFrames(model, tool_link, X_LT, X_WB);
  CheckProblem(model, X_WT_target, q_start, options);
  IkSolver solver(model, tool_link, X_LT, X_WB);
  IkResult result;
  solver.Solve(X_WT_target, q_start, options, &result);
  return result;
}

}  // namespace hapnav::sim
