#include "sim/teleop/teleop_link.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "haptics/config_check.h"

namespace hapnav::sim {
namespace {

using haptics::Vec3;

// period_s as the messages print a double (std::ostream, 6 significant digits).
std::string FormatPeriod(double period_s) {
  std::ostringstream out;
  out << period_s;
  return out.str();
}

PoseMessage InitialPose(const TeleopMappingConfig& mapping) {
  PoseMessage m;
  m.p_DH = mapping.X_DH_anchor.translation();
  m.q_DH = Eigen::Quaterniond(mapping.X_DH_anchor.linear());
  m.clutch_engaged = true;
  return m;
}

}  // namespace

void TeleopLinkConfig::Validate() const {
  constexpr haptics::ConfigCheck Require("TeleopLinkConfig");
  Require.Positive("period_s", period_s);
  master_to_slave.Validate();
  slave_to_master.Validate();
  mapping.Validate();
  passivity.Validate();
  const std::string same = "equal to period_s = " + FormatPeriod(period_s);
  Require(master_to_slave.period_s == period_s, "master_to_slave.period_s", same, master_to_slave.period_s);
  Require(slave_to_master.period_s == period_s, "slave_to_master.period_s", same, slave_to_master.period_s);
  Require(passivity.period_s == period_s, "passivity.period_s", same, passivity.period_s);
}

MasterSample MasterSample::FromDevice(const haptics::HapticDevice& device, bool clutch_engaged) noexcept {
  MasterSample s;
  s.p_DH = device.position();
  s.q_DH = device.orientation();
  s.velocity_D = device.velocity();
  s.applied_force_D = device.applied_force();
  s.clutch_engaged = clutch_engaged;
  return s;
}

TeleopLink::TeleopLink(const TeleopLinkConfig& config, const haptics::Pose& X_WT_initial)
    : config_((config.Validate(), config)),
      pose_channel_(config_.master_to_slave, InitialPose(config_.mapping)),
      force_channel_(config_.slave_to_master),
      mapping_(config_.mapping, X_WT_initial),
      observer_(config_.passivity) {
  output_.X_WT_target = mapping_.target();
}

const TeleopLinkOutput& TeleopLink::Step(const MasterSample& master, const SlaveSample& slave) noexcept {
  const std::int64_t n = tick_;
  const double T = config_.period_s;

  // 1–2. The ports over the period that just ended.
  observer_.Observe(master.applied_force_D, master.velocity_D);
  const double dE_s = -T * previous_slave_force_W_.dot(slave.tool_velocity_W);
  const bool force_ok = slave.force_W.allFinite();
  if (std::isfinite(dE_s)) slave_energy_J_ += dE_s;
  if (!std::isfinite(dE_s) || !force_ok) ++bad_slave_samples_;
  const Vec3 force_W = force_ok ? slave.force_W : Vec3::Zero();
  previous_slave_force_W_ = force_W;

  // 3. Both sides send.
  pose_channel_.Send(n, PoseMessage{master.p_DH, master.q_DH, master.clutch_engaged});
  force_channel_.Send(n, ForceMessage{force_W});

  // 4. Slave side: the newest pose → target (only a new pose can change it).
  const PoseMessage& pose = pose_channel_.Receive(n);
  if (pose_channel_.fresh()) output_.X_WT_target = mapping_.Update(pose.p_DH, pose.q_DH, pose.clutch_engaged);
  output_.pose_age_ticks = n - pose_channel_.held_sent_tick();

  // 5. Master side: the newest force → D → passivity controller.
  const ForceMessage& force = force_channel_.Receive(n);
  output_.force_D = mapping_.ForceToMaster(force.force_W, master.clutch_engaged);
  output_.force_command_D = observer_.Control(output_.force_D, master.velocity_D);
  output_.force_age_ticks = n - force_channel_.held_sent_tick();

  ++tick_;
  return output_;
}

}  // namespace hapnav::sim
