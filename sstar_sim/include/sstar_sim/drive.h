// The rover's locomotion model (thesis chapter 2, "locomotion package"): a
// differential drive or a car-like (Ackermann) drive with wheel speed and
// acceleration limits, commanded at every level (wheel speeds, velocity, move
// a distance, turn an angle) in blocking or non-blocking mode, with time
// estimates, seeded wheel-encoder odometry and ground truth. Plain C++17, no
// ROS: the sim node translates sstar_msgs/LocomotorCommand and cmd_vel into
// DriveCommand, and DriveStatus into sstar_msgs/LocomotorStatus.
//
// Units are SI (m, rad, s) and axes follow REP 103: x forward, y left, yaw
// counter-clockwise. Documented in docs/simulator.md, "Locomotion".
//
// Determinism: a Drive is a pure function of its parameters (seed included),
// the commands it is given and the sequence of propose/commit calls. Nothing
// reads a clock; time advances only by the `dt` passed to propose().
#ifndef SSTAR_SIM_DRIVE_H
#define SSTAR_SIM_DRIVE_H

#include <cstdint>

namespace sstar::sim {

// ---------------------------------------------------------------------------
// Planar kinematics.

/// A pose in the plane: position (m) and yaw (rad, in (-pi, pi]).
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

/// `a` wrapped into (-pi, pi].
double normalizeAngle(double a);

/// The pose `b`, given in the frame of `a`, expressed in the frame `a` is in.
Pose2 compose(const Pose2& a, const Pose2& b);

/// The body-frame displacement of a motion along a circular arc (or a
/// straight line) of signed length `ds` that turns the heading by `dyaw`.
/// Exact for any constant twist: arcDelta(v * dt, w * dt).
Pose2 arcDelta(double ds, double dyaw);

/// `p` moved for `dt` at the constant body twist (v forward, w yaw rate):
/// compose(p, arcDelta(v * dt, w * dt)).
Pose2 integrateTwist(const Pose2& p, double v, double w, double dt);

// ---------------------------------------------------------------------------
// One axis with a speed and an acceleration limit (a wheel pair's linear or
// angular motion, a steering angle, a mast joint).

/// The velocity to hold during the next step of length `dt` so as to travel
/// the signed distance `remaining` and stop there, starting from `velocity`:
/// a trapezoidal (or triangular) profile. The result never differs from
/// `velocity` by more than max_acceleration * dt, and never exceeds
/// max_velocity once within reach of it; the last step lands on the target
/// exactly, from a speed the axis can stop from within one step.
double profileVelocity(double remaining, double velocity, double max_velocity,
                       double max_acceleration, double dt);

/// The time profileVelocity() takes, stepped at `dt`, to travel `remaining`
/// from `velocity` and stop: the continuous trapezoid plus one step (the
/// step-hold latency of a fixed-step executor). 0 when nothing is left.
double profileTime(double remaining, double velocity, double max_velocity, double max_acceleration,
                   double dt);

/// Where an axis at `position` moving at `velocity` comes to rest braking at
/// `max_acceleration` in steps of `dt` (an axis slower than one step's
/// change stops at once).
double stopPoint(double position, double velocity, double max_acceleration, double dt);

// ---------------------------------------------------------------------------
// Commands and their results, shared with the mast (mast.h).

/// What became of a command given to command().
enum class CommandResult : uint8_t {
  kAccepted,  // taken as given
  kClamped,   // taken, but a value was limited or reinterpreted (see reason)
  kBusy,      // refused: a blocking command is still running
  kInvalid,   // refused: NaN/Inf, unknown mode, or not possible on this drive
};

/// The answer of command(). `reason` is a static string ("" when accepted as
/// given), so answering costs no allocation; the node logs it, throttled.
struct Acceptance {
  CommandResult result = CommandResult::kAccepted;
  const char* reason = "";
  bool accepted() const {
    return result == CommandResult::kAccepted || result == CommandResult::kClamped;
  }
};

/// How a command ended (or that it has not yet).
enum class Outcome : uint8_t {
  kNone,            // no command yet
  kRunning,         // still being executed
  kCompleted,       // reached its target (set-point commands: the set-point)
  kReplaced,        // a non-blocking command was replaced by a newer one
  kStopped,         // ended by an emergency stop
  kAbortedStalled,  // distance/turn: blocked for longer than the stall timeout
  kTimedOut,        // velocity/wheel speeds: no new command within the timeout
};

/// "none", "running", "completed", "replaced", "stopped", "aborted: stalled",
/// "timed out".
const char* outcomeName(Outcome outcome);

// ---------------------------------------------------------------------------
// The drive.

enum class DriveType : uint8_t { kDifferential, kAckermann };

/// The drive's parameters. The geometry and limits come from the rover's URDF
/// (src/urdf/README.md, "Drive types"); the node reads them, the model does
/// not know any rover. Zero geometry or limits are invalid (see validate()).
struct DriveParams {
  DriveType type = DriveType::kDifferential;
  double wheel_radius = 0;      // m
  double wheel_separation = 0;  // m, the driven wheels' track (Ackermann: rear track)
  double wheelbase = 0;         // m, Ackermann only: rear axle to steering axis
  double steer_track = 0;  // m, Ackermann only: between the steering joints (0 = wheel_separation)
  double max_wheel_speed = 0;  // rad/s, driven wheels (<limit velocity>)
  double max_wheel_accel = 0;  // rad/s^2, driven wheels (<sstar_limits acceleration>)
  double max_steer = 0;        // rad, Ackermann: steer joints' |limit|
  double max_steer_rate = 0;   // rad/s, Ackermann: steer joints' <limit velocity>
  double max_steer_accel = 0;  // rad/s^2, Ackermann: steer joints' <sstar_limits acceleration>
  double cmd_timeout = 0.5;  // s: brake when no velocity/wheel-speed command arrives for this long
  double stall_timeout = 2.0;   // s: a blocked distance/turn command aborts after this long
  double stall_fraction = 0.1;  // a step is "blocked" when less than this fraction of it happened
  double encoder_noise = 0;     // relative standard deviation of each wheel's encoder increment
  uint64_t seed = 0;            // of the encoder noise
  double step = 0.01;           // s, the core's fixed step, for estimates made before the
                                // first propose() (afterwards its dt is used)
};

/// nullptr when `p` is usable, else what is wrong (a static string).
const char* validate(const DriveParams& p);

/// The command levels of sstar_msgs/LocomotorCommand, with its numbers.
enum class DriveMode : uint8_t {
  kStop = 0,          // stop now: always accepted, even by a busy blocking drive
  kWheelSpeeds = 1,   // left_wheel / right_wheel (rad/s)
  kVelocity = 2,      // linear (m/s) / angular (rad/s): cmd_vel
  kMoveDistance = 3,  // distance (m, negative = backwards) at most at |linear| (0 = the limit)
  kTurnAngle = 4,     // angle (rad, CCW) at most at |angular| (0 = the limit)
};

/// A command, field for field as sstar_msgs/LocomotorCommand.
struct DriveCommand {
  DriveMode mode = DriveMode::kStop;
  double left_wheel = 0, right_wheel = 0;
  double linear = 0, angular = 0;
  double distance = 0, angle = 0;
  bool blocking = false;
  uint32_t id = 0;
};

/// The state of the current (or last) command, for LocomotorStatus.
struct DriveStatus {
  uint32_t command_id = 0;
  DriveMode mode = DriveMode::kStop;
  bool busy = false;      // the command is being executed
  bool blocking = false;  // ... and refuses others (emergency stops excepted)
  Outcome outcome = Outcome::kNone;
  double estimate = 0;       // s, estimated total duration, from when it was accepted
  double time_left = 0;      // s, estimated from the present state (0 when done)
  double elapsed = 0;        // s since it was accepted
  bool timed_out = false;    // braking because the velocity/wheel-speed set-point went stale
  uint32_t previous_id = 0;  // the command before it ...
  Outcome previous_outcome = Outcome::kNone;  // ... and how that one ended
  double left_wheel = 0, right_wheel = 0;     // rad/s, driven wheels, as they turned last step
};

/// What the drive would do during the next step if nothing were in the way.
/// The twist is constant over the step, so `delta` = arcDelta(linear * dt,
/// angular * dt) exactly; a fraction f of the step is the same arc cut at f.
struct DriveMotion {
  double dt = 0;
  double linear = 0, angular = 0;          // body twist (m/s, rad/s) of base_link
  Pose2 delta;                             // body-frame displacement over the step
  double left_wheel = 0, right_wheel = 0;  // rad/s, driven wheels
};

/// Odometry from the wheel encoders (and, Ackermann, the steering angle),
/// integrated in the odom frame, which starts at the rover's start pose
/// (REP 105: odom = the start, so the pose starts at 0).
struct Odometry {
  Pose2 pose;
  double linear = 0, angular = 0;  // body twist measured over the last step
};

/// The drive's joints for joint_states: positions (rad, continuous joints
/// unwrapped) and velocities (rad/s). The driven wheels are left/right
/// (rear_left/rear_right on the Ackermann rover); the front_* joints only
/// move on the Ackermann rover (the steer angles follow the Ackermann
/// geometry, the front wheels roll freely along their own paths).
struct DriveJoints {
  double left_wheel = 0, right_wheel = 0;
  double left_wheel_velocity = 0, right_wheel_velocity = 0;
  double front_left_steer = 0, front_right_steer = 0;
  double front_left_steer_velocity = 0, front_right_steer_velocity = 0;
  double front_left_wheel = 0, front_right_wheel = 0;
  double front_left_wheel_velocity = 0, front_right_wheel_velocity = 0;
};

/// One rover's drive. Per simulation step the core calls propose(dt), checks
/// the proposed motion for collisions, and reports with commit(fraction) how
/// much of it happened (1 = all, 0 = blocked); the wheel speeds, the
/// command's progress, the odometry and the ground truth follow what really
/// happened. step(dt) is both with nothing in the way. Neither allocates.
class Drive {
 public:
  /// `start` is the ground-truth start pose in the world. Invalid parameters
  /// (validate() != nullptr) make a drive that refuses every command with
  /// that reason and never moves.
  explicit Drive(const DriveParams& params, const Pose2& start = {});

  const DriveParams& params() const { return p_; }

  /// Validates and, unless refused, starts `cmd`. Refusals leave the current
  /// command running. STOP is always accepted.
  Acceptance command(const DriveCommand& cmd);

  /// How long `cmd` would take if it were given now (the drive's present
  /// speeds included), whether or not a blocking command would refuse it.
  /// Set-point commands (velocity, wheel speeds, stop) take the time to reach
  /// their set-point. Negative when the command would be invalid.
  double estimate(const DriveCommand& cmd) const;

  /// The motion of the next step of length `dt` > 0. Call commit() after.
  const DriveMotion& propose(double dt);
  /// How much of the proposed motion happened, in [0, 1] (NaN counts as 0).
  void commit(double fraction);
  /// propose(dt) then commit(1).
  void step(double dt) {
    propose(dt);
    commit(1.0);
  }

  DriveStatus status() const;
  const Pose2& truth() const { return truth_; }
  /// Moves the rover (the core's own integration, or a reset); odometry
  /// does not see it.
  void setTruth(const Pose2& pose) { truth_ = pose; }
  const Odometry& odometry() const { return odom_; }
  DriveJoints joints() const;

  /// The virtual (bicycle) steering angle at the rear axle's midpoint; 0 on
  /// a differential drive.
  double steering() const { return steer_; }
  /// The smallest turning radius of base_link: 0 for a differential drive.
  double minTurnRadius() const;
  /// The largest |curvature| (1/m) the Ackermann drive can steer.
  double maxCurvature() const { return kappa_max_; }

 private:
  enum class Phase : uint8_t { kIdle, kSetPoint, kDistance, kTurn };

  /// A validated command, in the terms the step works with.
  struct Plan {
    Phase phase = Phase::kIdle;
    double sp_left = 0, sp_right = 0;  // differential set-point (rad/s)
    double sp_v = 0, sp_steer = 0;     // Ackermann set-point (m/s, virtual rad)
    double target = 0;                 // distance (m) or angle (rad)
    double limit = 0;                  // profile speed limit (m/s; rad/s for a differential turn)
  };

  Acceptance prepare(const DriveCommand& cmd, Plan& plan) const;
  /// The time `plan` needs from the present state with `remaining` left.
  double timeFor(const Plan& plan, double remaining) const;
  double steerHold() const;
  void brake();
  void end(Outcome outcome);
  void proposeDifferential(double dt);
  void proposeAckermann(double dt);
  /// The body-frame motion (ds, dyaw) of wheel increments (rad) el, er.
  void bodyIncrement(double el, double er, double& ds, double& dyaw) const;
  double normal();

  DriveParams p_;
  const char* param_error_ = nullptr;

  // Derived limits (see the constructor).
  double v_max_ = 0;  // m/s, straight at the wheel speed limit
  double a_lin_ = 0;  // m/s^2, straight at the wheel acceleration limit
  double w_max_ = 0;  // rad/s, differential: turning in place
  double a_ang_ = 0;  // rad/s^2, differential: turning in place
  double half_track_ = 0;
  double kappa_max_ = 0;       // 1/m, Ackermann
  double steer_max_ = 0;       // rad, Ackermann, virtual (bicycle) angle
  double steer_rate_max_ = 0;  // rad/s, virtual
  double steer_acc_max_ = 0;   // rad/s^2, virtual

  // The current command.
  DriveCommand cmd_;
  bool busy_ = false;
  Outcome outcome_ = Outcome::kNone;
  uint32_t previous_id_ = 0;
  Outcome previous_outcome_ = Outcome::kNone;
  double estimate_ = 0, elapsed_ = 0;
  Plan plan_;
  double progress_ = 0;  // distance (m) or angle (rad) travelled, signed
  double cmd_age_ = 0;   // s since the last velocity/wheel-speed command
  bool timed_out_ = false;
  double stall_time_ = 0;

  // Actuators, as they moved during the last committed step.
  double wl_ = 0, wr_ = 0;             // driven wheels (rad/s)
  double steer_ = 0, steer_rate_ = 0;  // Ackermann, virtual

  // The step between propose() and commit().
  DriveMotion motion_;
  double prop_steer_ = 0, prop_steer_rate_ = 0;
  bool proposed_ = false;

  Pose2 truth_;
  Odometry odom_;
  DriveJoints joints_;
  double dt_ = 0;  // the last step's length, for the estimates' one-step latency
  uint64_t rng_ = 0;
  double spare_normal_ = 0;
  bool has_spare_ = false;
};

}  // namespace sstar::sim

#endif  // SSTAR_SIM_DRIVE_H
