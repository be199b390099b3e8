// The camera mast (mast.h, docs/simulator.md "Mast"): four independent
// axes, each run by the same trapezoidal profile as the drive's distances
// and turns (profileVelocity), so limits and estimates behave alike.
#include "sstar_sim/mast.h"

#include <algorithm>
#include <cmath>

namespace sstar::sim {

namespace {

constexpr double kReached = 1e-9;  // m or rad: rounding only, as in drive.cpp

}  // namespace

const char* mastJointName(MastJoint joint) {
  switch (joint) {
    case MastJoint::kHeight:
      return "mast_lift_joint";
    case MastJoint::kRoll:
      return "mast_roll_joint";
    case MastJoint::kPitch:
      return "mast_pitch_joint";
    case MastJoint::kYaw:
      return "mast_yaw_joint";
  }
  return "";
}

double MastCommand::value(MastJoint joint) const {
  switch (joint) {
    case MastJoint::kHeight:
      return height;
    case MastJoint::kRoll:
      return roll;
    case MastJoint::kPitch:
      return pitch;
    case MastJoint::kYaw:
      return yaw;
  }
  return 0;
}

const char* validate(const MastParams& p) {
  if (!std::isfinite(p.step) || !(p.step > 0)) return "step must be > 0";
  for (const JointLimits& j : p.joints) {
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || j.lower > j.upper)
      return "a mast joint's limits must be finite with lower <= upper";
    if (!std::isfinite(j.max_velocity) || !(j.max_velocity > 0))
      return "a mast joint's velocity limit must be > 0";
    if (!std::isfinite(j.max_acceleration) || !(j.max_acceleration > 0))
      return "a mast joint's acceleration limit must be > 0";
  }
  return nullptr;
}

Mast::Mast(const MastParams& params, const std::array<double, kMastJoints>& initial)
    : p_(params), param_error_(validate(params)), dt_(params.step) {
  for (int j = 0; j < kMastJoints; ++j) {
    const JointLimits& l = p_.joints[j];
    pos_[j] = param_error_ ? 0.0 : std::clamp(initial[j], l.lower, l.upper);
    target_[j] = pos_[j];
  }
}

double Mast::stopAt(int j) const {
  // Where joint j comes to rest braking at its limit from now.
  const JointLimits& l = p_.joints[j];
  return std::clamp(stopPoint(pos_[j], vel_[j], l.max_acceleration, dt_), l.lower, l.upper);
}

Acceptance Mast::prepare(const MastCommand& cmd, std::array<double, kMastJoints>& targets,
                         uint8_t& clamped) const {
  if (param_error_) return {CommandResult::kInvalid, param_error_};
  if (cmd.mode != MastMode::kAbsolute && cmd.mode != MastMode::kRelative)
    return {CommandResult::kInvalid, "rejected: unknown mode"};
  if (cmd.joints & ~kMastAll) return {CommandResult::kInvalid, "rejected: unknown joint bits"};
  if (cmd.joints == 0) return {CommandResult::kInvalid, "rejected: no joint selected"};
  clamped = 0;
  for (int j = 0; j < kMastJoints; ++j) {
    if (!(cmd.joints & (1u << j))) {
      // Not commanded: the joint is let go of, so it brakes to rest.
      targets[j] = stopAt(j);
      continue;
    }
    const double v = cmd.value(static_cast<MastJoint>(j));
    if (!std::isfinite(v)) return {CommandResult::kInvalid, "rejected: NaN or Inf in a target"};
    // Relative: from where the joint is now, not from its previous target.
    const double t = cmd.mode == MastMode::kRelative ? pos_[j] + v : v;
    const JointLimits& l = p_.joints[j];
    targets[j] = std::clamp(t, l.lower, l.upper);
    if (targets[j] != t) clamped |= static_cast<uint8_t>(1u << j);
  }
  if (clamped) return {CommandResult::kClamped, "clamped: target outside the joint limits"};
  return {};
}

double Mast::timeTo(const std::array<double, kMastJoints>& targets) const {
  // The joints move at once; the slowest sets the time.
  double t = 0;
  for (int j = 0; j < kMastJoints; ++j) {
    const JointLimits& l = p_.joints[j];
    t = std::max(
        t, profileTime(targets[j] - pos_[j], vel_[j], l.max_velocity, l.max_acceleration, dt_));
  }
  return t;
}

double Mast::estimate(const MastCommand& cmd) const {
  std::array<double, kMastJoints> targets{};
  uint8_t clamped = 0;
  if (!prepare(cmd, targets, clamped).accepted()) return -1;
  return timeTo(targets);
}

Acceptance Mast::command(const MastCommand& cmd) {
  std::array<double, kMastJoints> targets{};
  uint8_t clamped = 0;
  const Acceptance acc = prepare(cmd, targets, clamped);
  if (!acc.accepted()) return acc;
  if (busy_ && cmd_.blocking)
    return {CommandResult::kBusy, "rejected: busy with a blocking command"};
  previous_id_ = cmd_.id;
  previous_outcome_ = busy_ ? Outcome::kReplaced : outcome_;
  cmd_ = cmd;
  target_ = targets;
  clamped_ = clamped;
  busy_ = true;
  outcome_ = Outcome::kRunning;
  elapsed_ = 0;
  estimate_ = timeTo(target_);
  return acc;
}

void Mast::emergencyStop() {
  for (int j = 0; j < kMastJoints; ++j) target_[j] = stopAt(j);
  if (busy_) end(Outcome::kStopped);
}

void Mast::end(Outcome outcome) {
  busy_ = false;
  outcome_ = outcome;
}

void Mast::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt) || param_error_) return;
  dt_ = dt;
  bool reached = true;
  for (int j = 0; j < kMastJoints; ++j) {
    const JointLimits& l = p_.joints[j];
    const double v =
        profileVelocity(target_[j] - pos_[j], vel_[j], l.max_velocity, l.max_acceleration, dt);
    double p = pos_[j] + v * dt;
    // The end stops: targets lie within the limits and the profile stops in
    // time, so this only catches rounding.
    const bool stopped = p < l.lower || p > l.upper;
    if (stopped) p = std::clamp(p, l.lower, l.upper);
    vel_[j] = stopped ? (p - pos_[j]) / dt : v;
    pos_[j] = p;
    reached = reached && std::fabs(target_[j] - p) <= kReached &&
              std::fabs(v) <= l.max_acceleration * dt * (1 + 1e-9);
  }
  if (!busy_) return;
  elapsed_ += dt;
  if (reached) end(Outcome::kCompleted);
}

MastStatus Mast::status() const {
  MastStatus s;
  s.command_id = cmd_.id;
  s.busy = busy_;
  s.blocking = busy_ && cmd_.blocking;
  s.outcome = outcome_;
  s.estimate = estimate_;
  s.time_left = busy_ ? timeTo(target_) : 0.0;
  s.elapsed = elapsed_;
  s.clamped = clamped_;
  s.previous_id = previous_id_;
  s.previous_outcome = previous_outcome_;
  return s;
}

}  // namespace sstar::sim
