// The camera mast (thesis chapter 2): four joints, height (prismatic) then
// the head's yaw, pitch and roll, each with position, speed and acceleration
// limits, commanded like sstar_msgs/MastCommand (absolute or relative, a
// joint bitmask, blocking or not) with time estimates. Plain C++17, no ROS;
// the node fills MastParams from the URDF and publishes the joints in
// joint_states. Documented in docs/simulator.md, "Mast".
#ifndef SSTAR_SIM_MAST_H
#define SSTAR_SIM_MAST_H

#include <array>
#include <cstdint>

#include "sstar_sim/drive.h"  // Acceptance, Outcome, the one-axis profile

namespace sstar::sim {

/// The joints, numbered so that (1 << joint) is its MastCommand bit.
enum class MastJoint : uint8_t { kHeight = 0, kRoll = 1, kPitch = 2, kYaw = 3 };
constexpr int kMastJoints = 4;

/// MastCommand's joint bits.
constexpr uint8_t kMastHeight = 1, kMastRoll = 2, kMastPitch = 4, kMastYaw = 8, kMastAll = 15;

/// The URDF joint of a mast joint: "mast_lift_joint", "mast_roll_joint",
/// "mast_pitch_joint", "mast_yaw_joint".
const char* mastJointName(MastJoint joint);

/// One joint's limits, from its URDF <limit lower upper velocity> and
/// <sstar_limits acceleration> (m, m/s, m/s^2 for the height; rad, rad/s,
/// rad/s^2 for the others).
struct JointLimits {
  double lower = 0, upper = 0;
  double max_velocity = 0, max_acceleration = 0;
};

/// Indexed by MastJoint.
struct MastParams {
  std::array<JointLimits, kMastJoints> joints{};
  double step = 0.01;  // s, the core's fixed step, for estimates made before the first step()
};

/// nullptr when usable, else what is wrong (a static string).
const char* validate(const MastParams& p);

enum class MastMode : uint8_t { kAbsolute = 0, kRelative = 1 };

/// Field for field as sstar_msgs/MastCommand.
struct MastCommand {
  MastMode mode = MastMode::kAbsolute;
  uint8_t joints = 0;  // bitmask of kMast* bits
  double height = 0, roll = 0, pitch = 0, yaw = 0;
  bool blocking = false;
  uint32_t id = 0;

  /// The value for `joint` (height, roll, pitch or yaw).
  double value(MastJoint joint) const;
};

struct MastStatus {
  uint32_t command_id = 0;
  bool busy = false;
  bool blocking = false;  // busy with a blocking command
  Outcome outcome = Outcome::kNone;
  double estimate = 0;   // s, from when the command was accepted
  double time_left = 0;  // s, from the present state
  double elapsed = 0;    // s since it was accepted
  uint8_t clamped = 0;   // joint bits whose target was clamped into the limits
  uint32_t previous_id = 0;
  Outcome previous_outcome = Outcome::kNone;
};

/// The mast. Every joint follows a trapezoidal profile to its target;
/// joints the current command leaves out brake to rest. step() allocates
/// nothing.
class Mast {
 public:
  /// `initial` positions (indexed by MastJoint) are clamped into the limits.
  /// Invalid parameters make a mast that refuses every command and never
  /// moves.
  explicit Mast(const MastParams& params, const std::array<double, kMastJoints>& initial = {});

  const MastParams& params() const { return p_; }

  /// Validates and, unless refused, starts `cmd`. A target outside a joint's
  /// limits is clamped to the limit (result kClamped, status().clamped).
  Acceptance command(const MastCommand& cmd);
  /// How long `cmd` would take if given now; negative when it is invalid.
  double estimate(const MastCommand& cmd) const;
  /// Always accepted, even while a blocking command runs: every joint brakes
  /// to rest within its acceleration limit, and the current command ends as
  /// kStopped.
  void emergencyStop();

  /// Advances by `dt` > 0.
  void step(double dt);

  MastStatus status() const;
  double position(MastJoint j) const { return pos_[static_cast<int>(j)]; }
  double velocity(MastJoint j) const { return vel_[static_cast<int>(j)]; }
  double target(MastJoint j) const { return target_[static_cast<int>(j)]; }

 private:
  Acceptance prepare(const MastCommand& cmd, std::array<double, kMastJoints>& targets,
                     uint8_t& clamped) const;
  double timeTo(const std::array<double, kMastJoints>& targets) const;
  double stopAt(int j) const;
  void end(Outcome outcome);

  MastParams p_;
  const char* param_error_ = nullptr;
  std::array<double, kMastJoints> pos_{}, vel_{}, target_{};
  MastCommand cmd_;
  bool busy_ = false;
  Outcome outcome_ = Outcome::kNone;
  uint32_t previous_id_ = 0;
  Outcome previous_outcome_ = Outcome::kNone;
  uint8_t clamped_ = 0;
  double estimate_ = 0, elapsed_ = 0;
  double dt_ = 0;  // the last step's length, for the estimates' one-step latency
};

}  // namespace sstar::sim

#endif  // SSTAR_SIM_MAST_H
