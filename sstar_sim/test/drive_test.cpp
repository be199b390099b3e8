// The locomotion model: kinematics, the one-axis profile, the differential
// and Ackermann drives at every command level, limits at every step,
// blocking and non-blocking commands, estimates, the brake timeout, stalls,
// command validation and odometry noise. ROS-free and stepped, never timed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "sstar_sim/drive.h"

namespace sstar::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.01;  // the simulator's 100 Hz step
constexpr double kDeg = kPi / 180;

// The S* rovers' values from src/urdf/README.md, as the node reads them from
// the URDF.
DriveParams differential() {
  DriveParams p;
  p.type = DriveType::kDifferential;
  p.wheel_radius = 0.08;
  p.wheel_separation = 0.36;
  p.max_wheel_speed = 6.25;
  p.max_wheel_accel = 10;
  return p;
}

DriveParams ackermann() {
  DriveParams p = differential();
  p.type = DriveType::kAckermann;
  p.wheelbase = 0.24;
  p.steer_track = 0.36;
  p.max_steer = 0.5236;
  p.max_steer_rate = 1.0;
  p.max_steer_accel = 4;
  return p;
}

DriveCommand move(double distance, bool blocking = false, uint32_t id = 1, double speed = 0) {
  DriveCommand c;
  c.mode = DriveMode::kMoveDistance;
  c.distance = distance;
  c.linear = speed;
  c.blocking = blocking;
  c.id = id;
  return c;
}

DriveCommand turn(double angle, bool blocking = false, uint32_t id = 1, double rate = 0) {
  DriveCommand c;
  c.mode = DriveMode::kTurnAngle;
  c.angle = angle;
  c.angular = rate;
  c.blocking = blocking;
  c.id = id;
  return c;
}

DriveCommand velocity(double linear, double angular, uint32_t id = 1) {
  DriveCommand c;
  c.mode = DriveMode::kVelocity;
  c.linear = linear;
  c.angular = angular;
  c.id = id;
  return c;
}

DriveCommand wheels(double left, double right, uint32_t id = 1) {
  DriveCommand c;
  c.mode = DriveMode::kWheelSpeeds;
  c.left_wheel = left;
  c.right_wheel = right;
  c.id = id;
  return c;
}

DriveCommand stop(uint32_t id = 99) {
  DriveCommand c;
  c.mode = DriveMode::kStop;
  c.id = id;
  return c;
}

/// Steps a drive and checks the driven wheels' speed and acceleration limits
/// at every step, on what was proposed and on what happened.
class Stepper {
 public:
  explicit Stepper(Drive& d) : d_(d) {}

  void step(double fraction = 1.0) {
    const DriveMotion& m = d_.propose(kDt);
    const DriveParams& p = d_.params();
    const double speed = p.max_wheel_speed * (1 + 1e-9);
    const double acc = p.max_wheel_accel * kDt * (1 + 1e-9) + 1e-12;
    EXPECT_LE(std::fabs(m.left_wheel), speed) << "at t = " << t_;
    EXPECT_LE(std::fabs(m.right_wheel), speed) << "at t = " << t_;
    EXPECT_LE(std::fabs(m.left_wheel - left_), acc) << "at t = " << t_;
    EXPECT_LE(std::fabs(m.right_wheel - right_), acc) << "at t = " << t_;
    peak_linear_ = std::max(peak_linear_, std::fabs(m.linear));
    peak_angular_ = std::max(peak_angular_, std::fabs(m.angular));
    d_.commit(fraction);
    const DriveStatus s = d_.status();
    left_ = s.left_wheel;
    right_ = s.right_wheel;
    if (p.type == DriveType::kAckermann) {
      const DriveJoints j = d_.joints();
      const double lim = p.max_steer * (1 + 1e-9);
      EXPECT_LE(std::fabs(j.front_left_steer), lim) << "at t = " << t_;
      EXPECT_LE(std::fabs(j.front_right_steer), lim) << "at t = " << t_;
      const double rate = p.max_steer_rate * (1 + 1e-6);
      EXPECT_LE(std::fabs(j.front_left_steer_velocity), rate) << "at t = " << t_;
      EXPECT_LE(std::fabs(j.front_right_steer_velocity), rate) << "at t = " << t_;
    }
    t_ += kDt;
  }

  /// Steps until the command is no longer busy (at most `max_time`);
  /// returns how long it took.
  double untilDone(double max_time = 60) {
    const double start = t_;
    while (d_.status().busy && t_ - start < max_time) step();
    EXPECT_FALSE(d_.status().busy) << "still busy after " << max_time << " s";
    return t_ - start;
  }

  /// As untilDone(), re-sending the set-point command `cmd` at 10 Hz, as a
  /// cmd_vel publisher does (a single one would hit the brake timeout).
  double streamUntilDone(const DriveCommand& cmd, double max_time = 5) {
    const double start = t_;
    for (int i = 0; d_.status().busy && t_ - start < max_time; ++i) {
      if (i % 10 == 0) {
        EXPECT_TRUE(d_.command(cmd).accepted());
      }
      step();
    }
    EXPECT_FALSE(d_.status().busy) << "still busy after " << max_time << " s";
    return t_ - start;
  }

  void run(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / kDt));
    for (int i = 0; i < n; ++i) step();
  }

  double peakLinear() const { return peak_linear_; }
  double peakAngular() const { return peak_angular_; }

 private:
  Drive& d_;
  double left_ = 0, right_ = 0, t_ = 0;
  double peak_linear_ = 0, peak_angular_ = 0;
};

double distanceFromOrigin(const Pose2& p) { return std::hypot(p.x, p.y); }

// ---------------------------------------------------------------------------
// Kinematics.

TEST(Kinematics, ArcDeltaMatchesFineIntegration) {
  for (double w : {0.0, 0.3, -1.7, 2.78}) {
    for (double v : {0.5, -0.2, 0.0}) {
      const double t = 0.8;
      Pose2 fine;
      const int n = 100000;
      for (int i = 0; i < n; ++i) {
        // Midpoint rule over tiny steps: converges to the true arc.
        const double h = fine.yaw + w * t / n / 2;
        fine.x += v * t / n * std::cos(h);
        fine.y += v * t / n * std::sin(h);
        fine.yaw += w * t / n;
      }
      const Pose2 exact = integrateTwist(Pose2{}, v, w, t);
      EXPECT_NEAR(exact.x, fine.x, 1e-9) << v << " " << w;
      EXPECT_NEAR(exact.y, fine.y, 1e-9) << v << " " << w;
      EXPECT_NEAR(exact.yaw, normalizeAngle(fine.yaw), 1e-9) << v << " " << w;
    }
  }
}

TEST(Kinematics, ComposeAndFullCircle) {
  // A full circle of radius 0.5 in 100 arcs comes back to the start.
  Pose2 p{1, 2, 0.3};
  const double w = 1.0, v = 0.5;
  for (int i = 0; i < 100; ++i) p = integrateTwist(p, v, w, 2 * kPi / w / 100);
  EXPECT_NEAR(p.x, 1, 1e-9);
  EXPECT_NEAR(p.y, 2, 1e-9);
  EXPECT_NEAR(p.yaw, 0.3, 1e-9);
  // A quarter circle to the left from the origin facing +x ends at (R, R).
  const Pose2 q = integrateTwist(Pose2{}, v, w, kPi / 2 / w);
  EXPECT_NEAR(q.x, 0.5, 1e-12);
  EXPECT_NEAR(q.y, 0.5, 1e-12);
  EXPECT_NEAR(q.yaw, kPi / 2, 1e-12);
  // compose with a rotated frame.
  const Pose2 c = compose(Pose2{1, 0, kPi / 2}, Pose2{1, 0, kPi});
  EXPECT_NEAR(c.x, 1, 1e-12);
  EXPECT_NEAR(c.y, 1, 1e-12);
  EXPECT_NEAR(c.yaw, -kPi / 2, 1e-12);  // 3pi/2 normalised
  EXPECT_NEAR(normalizeAngle(7 * kPi), kPi, 1e-12);
  EXPECT_NEAR(normalizeAngle(-kPi), kPi, 1e-12);
}

// ---------------------------------------------------------------------------
// The one-axis profile.

TEST(Profile, ReachesTargetWithinLimitsAndEstimate) {
  const double vmax = 0.5, a = 0.8;
  struct Case {
    double d, v0;
  };
  // Short (triangular), long (trapezoidal), backwards, starting in motion
  // towards and away from the target, too fast to stop in time.
  for (Case c : std::vector<Case>{
           {0.05, 0}, {0.2, 0}, {3, 0}, {-1.2, 0}, {1, 0.4}, {1, -0.4}, {0.05, 0.5}, {2, 0.5}}) {
    double x = 0, v = c.v0;
    const double estimate = profileTime(c.d, v, vmax, a, kDt);
    int steps = 0;
    for (; steps < 100000; ++steps) {
      if (std::fabs(c.d - x) <= 1e-9 && std::fabs(v) <= a * kDt) break;
      const double next = profileVelocity(c.d - x, v, vmax, a, kDt);
      ASSERT_LE(std::fabs(next - v), a * kDt * (1 + 1e-12)) << c.d << " " << c.v0;
      if (std::fabs(c.v0) <= vmax) {
        ASSERT_LE(std::fabs(next), vmax + 1e-12);
      }
      v = next;
      x += v * kDt;
    }
    EXPECT_NEAR(x, c.d, 1e-9) << c.d << " " << c.v0;
    const double actual = steps * kDt;
    EXPECT_NEAR(estimate, actual, 0.05 * actual) << c.d << " " << c.v0;
  }
  EXPECT_EQ(profileTime(0, 0, vmax, a, kDt), 0);
}

// ---------------------------------------------------------------------------
// Differential drive.

TEST(DifferentialDrive, MoveDistanceReachedWithinLimitsAndEstimate) {
  // 0.05 and 0.2 m are triangular profiles (under v^2/a = 0.3125 m), the
  // others trapezoidal.
  for (double d : {0.05, 0.2, 1.0, 3.0, -0.7}) {
    Drive drive(differential());
    Stepper s(drive);
    ASSERT_EQ(drive.command(move(d)).result, CommandResult::kAccepted);
    const double estimate = drive.status().estimate;
    EXPECT_NEAR(estimate, drive.estimate(move(d)), 1e-12);
    const double took = s.untilDone();
    EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
    EXPECT_NEAR(drive.truth().x, d, 0.01) << d;
    EXPECT_NEAR(drive.truth().y, 0, 1e-9) << d;
    EXPECT_NEAR(drive.truth().yaw, 0, 1e-9) << d;
    EXPECT_NEAR(estimate, took, 0.05 * took) << d;
    EXPECT_LE(s.peakLinear(), 0.5 + 1e-9);
    s.run(0.1);  // and it stays put
    EXPECT_NEAR(drive.truth().x, d, 0.01) << d;
    EXPECT_EQ(drive.status().left_wheel, 0);
  }
}

TEST(DifferentialDrive, TurnAngleReachedWithinLimitsAndEstimate) {
  // Triangular below w_max^2 / a = 1.74 rad (100 deg), trapezoidal above.
  for (double deg : {10.0, 30.0, 90.0, 180.0, -270.0}) {
    Drive drive(differential(), Pose2{1, -2, 0.5});
    Stepper s(drive);
    ASSERT_TRUE(drive.command(turn(deg * kDeg)).accepted());
    const double estimate = drive.status().estimate;
    const double took = s.untilDone();
    EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
    EXPECT_NEAR(normalizeAngle(drive.truth().yaw - 0.5 - deg * kDeg), 0, 0.5 * kDeg) << deg;
    EXPECT_NEAR(drive.truth().x, 1, 1e-9) << "turns in place";
    EXPECT_NEAR(drive.truth().y, -2, 1e-9);
    EXPECT_NEAR(estimate, took, 0.05 * took) << deg;
    EXPECT_LE(s.peakAngular(), 2 * 0.5 / 0.36 + 1e-9);
  }
}

TEST(DifferentialDrive, CommandedSpeedLimitsApply) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_EQ(drive.command(move(1.0, false, 1, 0.2)).result, CommandResult::kAccepted);
  s.untilDone();
  EXPECT_NEAR(s.peakLinear(), 0.2, 1e-9);
  EXPECT_NEAR(drive.truth().x, 1.0, 0.01);

  Drive d2(differential());
  Stepper s2(d2);
  ASSERT_EQ(d2.command(turn(kPi, false, 1, 1.0)).result, CommandResult::kAccepted);
  s2.untilDone();
  EXPECT_NEAR(s2.peakAngular(), 1.0, 1e-9);

  // Above the wheel limit: clamped, with a reason.
  Drive d3(differential());
  const Acceptance a = d3.command(move(1.0, false, 1, 2.0));
  EXPECT_EQ(a.result, CommandResult::kClamped);
  EXPECT_GT(std::strlen(a.reason), 0u);
}

TEST(DifferentialDrive, VelocityCommandClampedKeepsCurvature) {
  Drive drive(differential());
  Stepper s(drive);
  // 0.5 m/s with 2 rad/s needs the right wheel at (0.5 + 0.36) / 0.08 =
  // 10.75 rad/s: both wheels are scaled by 6.25 / 10.75.
  const Acceptance a = drive.command(velocity(0.5, 2.0));
  EXPECT_EQ(a.result, CommandResult::kClamped);
  EXPECT_NE(std::strstr(a.reason, "clamped"), nullptr);
  const double estimate = drive.status().estimate;
  const double took = s.streamUntilDone(velocity(0.5, 2.0));
  EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
  EXPECT_NEAR(estimate, took, 1e-9) << "a ramp is estimated to the step";
  const DriveStatus st = drive.status();
  EXPECT_NEAR(st.right_wheel, 6.25, 1e-9);
  EXPECT_NEAR(st.left_wheel, (0.5 - 0.36) / 0.08 * 6.25 / 10.75, 1e-9);
  const Odometry& o = drive.odometry();
  EXPECT_NEAR(o.angular / o.linear, 4.0, 1e-9) << "the curvature w / v is kept";
  // The set-point is held after it is reached, while commands keep coming.
  for (int i = 0; i < 10; ++i) {
    drive.command(velocity(0.5, 2.0));
    s.run(0.1);
  }
  EXPECT_NEAR(drive.status().right_wheel, 6.25, 1e-9);
  EXPECT_FALSE(drive.status().timed_out);
}

TEST(DifferentialDrive, WheelSpeedsGiveTheKinematicTwist) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_EQ(drive.command(wheels(2.0, 4.0)).result, CommandResult::kAccepted);
  s.run(0.4);
  const Odometry& o = drive.odometry();
  EXPECT_NEAR(o.linear, 0.08 * 3.0, 1e-9);
  EXPECT_NEAR(o.angular, 0.08 * 2.0 / 0.36, 1e-9);
  // Over the limit: both scaled.
  EXPECT_EQ(drive.command(wheels(-10, 5)).result, CommandResult::kClamped);
  s.streamUntilDone(wheels(-10, 5));
  EXPECT_NEAR(drive.status().left_wheel, -6.25, 1e-9);
  EXPECT_NEAR(drive.status().right_wheel, 3.125, 1e-9);
}

TEST(DifferentialDrive, BlockingRefusesUntilDoneButNotStop) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_TRUE(drive.command(move(1.0, true, 1)).accepted());
  s.run(0.5);
  EXPECT_TRUE(drive.status().busy);
  EXPECT_TRUE(drive.status().blocking);
  for (const DriveCommand& c :
       {move(2.0, false, 2), turn(1.0, true, 3), velocity(0.1, 0, 4), wheels(1, 1, 5)}) {
    const Acceptance a = drive.command(c);
    EXPECT_EQ(a.result, CommandResult::kBusy);
    EXPECT_NE(std::strstr(a.reason, "blocking"), nullptr);
  }
  EXPECT_EQ(drive.status().command_id, 1u) << "refusals leave the command running";
  s.untilDone();
  EXPECT_NEAR(drive.truth().x, 1.0, 0.01);
  EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
  // Done: the next command is accepted.
  EXPECT_EQ(drive.command(turn(1.0, true, 6)).result, CommandResult::kAccepted);
  EXPECT_EQ(drive.status().previous_id, 1u);
  EXPECT_EQ(drive.status().previous_outcome, Outcome::kCompleted);
}

TEST(DifferentialDrive, EmergencyStopOverridesBlocking) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_TRUE(drive.command(move(3.0, true, 1)).accepted());
  s.run(2.0);  // cruising at 0.5 m/s
  ASSERT_NEAR(drive.status().left_wheel, 6.25, 1e-9);
  const double x0 = drive.truth().x;
  ASSERT_EQ(drive.command(stop(7)).result, CommandResult::kAccepted);
  EXPECT_EQ(drive.status().previous_id, 1u);
  EXPECT_EQ(drive.status().previous_outcome, Outcome::kStopped);
  // 6.25 rad/s at 10 rad/s^2: 62.5 steps, so 63.
  EXPECT_NEAR(drive.status().estimate, 0.63, 1e-9);
  const double took = s.untilDone(2);  // the limits are checked while braking
  EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
  EXPECT_NEAR(took, 0.63, 1e-9);
  EXPECT_EQ(drive.status().left_wheel, 0);
  // Braked within the acceleration limit: about v^2 / 2a = 0.156 m further.
  EXPECT_NEAR(drive.truth().x - x0, 0.5 * 0.5 / (2 * 0.8), 0.01);
  EXPECT_LT(drive.truth().x, 2.0);
}

TEST(DifferentialDrive, NonBlockingCommandIsReplaced) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_TRUE(drive.command(move(2.0, false, 1)).accepted());
  s.run(1.0);
  const double x0 = drive.truth().x;
  // A new command replaces it at once, even a blocking one.
  ASSERT_EQ(drive.command(move(-0.5, true, 2)).result, CommandResult::kAccepted);
  EXPECT_EQ(drive.status().previous_outcome, Outcome::kReplaced);
  EXPECT_EQ(drive.status().command_id, 2u);
  const double estimate = drive.status().estimate;
  const double took = s.untilDone();  // brakes, then backs up
  EXPECT_NEAR(drive.truth().x, x0 - 0.5, 0.01);
  EXPECT_NEAR(estimate, took, 0.05 * took);
}

TEST(DifferentialDrive, TimeLeftCountsDown) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_TRUE(drive.command(move(2.0)).accepted());
  const double estimate = drive.status().estimate;
  for (int i = 0; i < 300; ++i) {
    s.step();
    const DriveStatus st = drive.status();
    EXPECT_NEAR(st.time_left, estimate - st.elapsed, 0.05 * estimate) << st.elapsed;
  }
  s.untilDone();
  EXPECT_EQ(drive.status().time_left, 0);
}

TEST(DifferentialDrive, BrakesWhenVelocityCommandsStop) {
  DriveParams p = differential();
  p.cmd_timeout = 0.5;
  Drive drive(p);
  Stepper s(drive);
  // Commands at 10 Hz keep it going.
  for (int i = 0; i < 30; ++i) {
    ASSERT_TRUE(drive.command(velocity(0.4, 0)).accepted());
    s.run(0.1);
  }
  EXPECT_NEAR(drive.odometry().linear, 0.4, 1e-9);
  EXPECT_FALSE(drive.status().timed_out);
  // Then silence (the last command was 0.1 s ago): it keeps its speed until
  // the timeout, then brakes within the acceleration limit (the Stepper
  // checks every step).
  s.run(0.38);
  EXPECT_NEAR(drive.odometry().linear, 0.4, 1e-9);
  EXPECT_FALSE(drive.status().timed_out);
  s.run(0.04);
  EXPECT_TRUE(drive.status().timed_out);
  EXPECT_LT(drive.odometry().linear, 0.4);
  s.run(0.5);
  EXPECT_EQ(drive.status().left_wheel, 0);
  EXPECT_EQ(drive.status().outcome, Outcome::kCompleted) << "the set-point had been reached";

  // A set-point still ramping when the timeout hits ends as "timed out".
  Drive d2(p);
  Stepper s2(d2);
  ASSERT_TRUE(d2.command(velocity(0.5, 0)).accepted());  // 0.625 s ramp
  s2.run(0.55);
  EXPECT_EQ(d2.status().outcome, Outcome::kTimedOut);
  EXPECT_FALSE(d2.status().busy);

  // Distance and turn commands are not subject to the timeout.
  Drive d3(p);
  Stepper s3(d3);
  ASSERT_TRUE(d3.command(move(2.0)).accepted());
  s3.untilDone();
  EXPECT_EQ(d3.status().outcome, Outcome::kCompleted);
  EXPECT_NEAR(d3.truth().x, 2.0, 0.01);
  EXPECT_FALSE(d3.status().timed_out);
}

TEST(DifferentialDrive, RejectsNaNAndInf) {
  const double nan = std::nan(""), inf = HUGE_VAL;
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_TRUE(drive.command(velocity(0.3, 0, 1)).accepted());
  s.run(0.2);
  for (const DriveCommand& c : {velocity(nan, 0, 2), velocity(0, -inf, 2), wheels(inf, 0, 2),
                                wheels(0, nan, 2), move(nan, false, 2), move(1, false, 2, inf),
                                turn(-inf, false, 2), turn(1, false, 2, nan)}) {
    const Acceptance a = drive.command(c);
    EXPECT_EQ(a.result, CommandResult::kInvalid);
    EXPECT_NE(std::strstr(a.reason, "NaN or Inf"), nullptr) << a.reason;
    EXPECT_LT(drive.estimate(c), 0);
  }
  EXPECT_EQ(drive.status().command_id, 1u);
  // Invalid commands do not count as a live sender: the timeout still brakes.
  for (int i = 0; i < 10; ++i) {
    drive.command(velocity(nan, 0, 3));
    s.run(0.1);
  }
  EXPECT_TRUE(drive.status().timed_out);
  EXPECT_EQ(drive.status().left_wheel, 0);
  // An unknown mode (the node casts the message's uint8).
  DriveCommand bad = stop();
  bad.mode = static_cast<DriveMode>(9);
  EXPECT_EQ(drive.command(bad).result, CommandResult::kInvalid);
}

TEST(DifferentialDrive, StalledCommandAborts) {
  DriveParams p = differential();
  p.stall_timeout = 2.0;
  Drive drive(p);
  Stepper s(drive);
  ASSERT_TRUE(drive.command(move(1.0, true)).accepted());
  s.run(0.3);
  const double x0 = drive.truth().x;
  // Against a wall: nothing of any step happens.
  for (int i = 0; i < 199; ++i) s.step(0.0);
  EXPECT_TRUE(drive.status().busy) << "not before the stall timeout";
  EXPECT_EQ(drive.truth().x, x0);
  EXPECT_EQ(drive.odometry().pose.x, x0) << "stalled wheels do not count";
  s.step(0.0);
  EXPECT_FALSE(drive.status().busy);
  EXPECT_EQ(drive.status().outcome, Outcome::kAbortedStalled);
  EXPECT_STREQ(outcomeName(Outcome::kAbortedStalled), "aborted: stalled");
  EXPECT_TRUE(drive.command(turn(1.0)).accepted()) << "no longer blocking";
}

TEST(DifferentialDrive, ProgressFollowsWhatHappened) {
  Drive drive(differential());
  Stepper s(drive);
  ASSERT_TRUE(drive.command(move(1.0)).accepted());
  // Half of every step for a while (sliding along something), then free.
  for (int i = 0; i < 150; ++i) s.step(0.5);
  EXPECT_TRUE(drive.status().busy);
  s.untilDone();
  EXPECT_NEAR(drive.truth().x, 1.0, 0.01);
  EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
  // A brief block resets the stall clock when motion resumes.
  ASSERT_TRUE(drive.command(move(1.0)).accepted());
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 150; ++i) s.step(0.0);
    s.run(0.2);
  }
  EXPECT_TRUE(drive.status().busy);
  s.untilDone();
  EXPECT_NEAR(drive.truth().x, 2.0, 0.01);
}

TEST(DifferentialDrive, InvalidParametersRefuseEverything) {
  DriveParams p = differential();
  p.wheel_radius = 0;
  EXPECT_NE(validate(p), nullptr);
  Drive drive(p);
  EXPECT_EQ(drive.command(move(1)).result, CommandResult::kInvalid);
  EXPECT_EQ(drive.command(stop()).result, CommandResult::kInvalid);
  drive.step(kDt);
  EXPECT_EQ(drive.truth().x, 0);
  EXPECT_EQ(validate(differential()), nullptr);
  EXPECT_EQ(validate(ackermann()), nullptr);
  DriveParams q = ackermann();
  q.max_steer = 2.0;
  EXPECT_NE(validate(q), nullptr);
}

// ---------------------------------------------------------------------------
// Odometry.

/// A fixed drive pattern; returns the final odometry pose.
Pose2 drivePattern(Drive& drive) {
  drive.command(move(1.0));
  while (drive.status().busy) drive.step(kDt);
  drive.command(turn(kPi / 2));
  while (drive.status().busy) drive.step(kDt);
  for (int i = 0; i < 100; ++i) {
    if (i % 10 == 0) drive.command(velocity(0.3, 0.5));
    drive.step(kDt);
  }
  return drive.odometry().pose;
}

TEST(Odometry, ZeroNoiseEqualsGroundTruth) {
  for (const DriveParams& base : {differential(), ackermann()}) {
    Drive drive(base);
    const Pose2 o = drivePattern(drive);
    EXPECT_EQ(o.x, drive.truth().x);
    EXPECT_EQ(o.y, drive.truth().y);
    EXPECT_EQ(o.yaw, drive.truth().yaw);
  }
  // From a start pose other than the origin, odom is the motion since it.
  const Pose2 start{3, -1, 2.0};
  Drive drive(differential(), start);
  const Pose2 o = drivePattern(drive);
  const Pose2 t = compose(start, o);
  EXPECT_NEAR(t.x, drive.truth().x, 1e-12);
  EXPECT_NEAR(t.y, drive.truth().y, 1e-12);
  EXPECT_NEAR(normalizeAngle(t.yaw - drive.truth().yaw), 0, 1e-12);
}

TEST(Odometry, NoiseIsSeeded) {
  DriveParams p = differential();
  p.encoder_noise = 0.05;
  p.seed = 42;
  Drive a(p), b(p);
  const Pose2 oa = drivePattern(a), ob = drivePattern(b);
  EXPECT_EQ(oa.x, ob.x);
  EXPECT_EQ(oa.y, ob.y);
  EXPECT_EQ(oa.yaw, ob.yaw);
  p.seed = 43;
  Drive c(p);
  const Pose2 oc = drivePattern(c);
  EXPECT_NE(oa.x, oc.x);
  EXPECT_NE(oa.yaw, oc.yaw);
  // Noise moves odometry off the truth, but only a little; the truth itself
  // does not depend on the noise.
  EXPECT_NE(oa.x, a.truth().x);
  EXPECT_EQ(a.truth().x, c.truth().x);
  EXPECT_LT(distanceFromOrigin(Pose2{oa.x - a.truth().x, oa.y - a.truth().y, 0}), 0.1);
}

// ---------------------------------------------------------------------------
// Ackermann drive.

TEST(AckermannDrive, SteeringLimitAndMinimumTurningRadius) {
  Drive drive(ackermann());
  Stepper s(drive);
  // The inner wheel at 0.5236 rad: R_min = 0.24 / tan(0.5236) + 0.18 = 0.60 m.
  EXPECT_NEAR(drive.minTurnRadius(), 0.24 / std::tan(0.5236) + 0.18, 1e-12);
  EXPECT_NEAR(drive.minTurnRadius(), 0.6, 0.005);          // README: 0.60
  const Acceptance a = drive.command(velocity(0.3, 3.0));  // R = 0.1 m asked
  EXPECT_EQ(a.result, CommandResult::kClamped);
  EXPECT_NE(std::strstr(a.reason, "radius"), nullptr);
  s.streamUntilDone(velocity(0.3, 3.0));
  s.run(1.0);
  for (int i = 0; i < 200; ++i) {
    if (i % 10 == 0) drive.command(velocity(0.3, 3.0));
    s.step();
    const Odometry& o = drive.odometry();
    ASSERT_GT(o.angular, 0);
    EXPECT_GE(o.linear / o.angular, drive.minTurnRadius() - 1e-9);
  }
  EXPECT_NEAR(drive.odometry().linear / drive.odometry().angular, drive.minTurnRadius(), 1e-9);
  const DriveJoints j = drive.joints();
  EXPECT_NEAR(j.front_left_steer, 0.5236, 1e-9) << "the inner wheel at its limit";
  EXPECT_LT(j.front_right_steer, j.front_left_steer);
  EXPECT_GT(j.front_right_steer, 0);
}

TEST(AckermannDrive, VelocitySteersForTheCurvature) {
  Drive drive(ackermann());
  Stepper s(drive);
  ASSERT_EQ(drive.command(velocity(0.3, 0.2)).result, CommandResult::kAccepted);
  s.streamUntilDone(velocity(0.3, 0.2));
  EXPECT_NEAR(drive.steering(), std::atan(0.2 * 0.24 / 0.3), 1e-9);
  EXPECT_NEAR(drive.odometry().linear, 0.3, 1e-9);
  EXPECT_NEAR(drive.odometry().angular, 0.2, 1e-9);
  // Reversing with a counter-clockwise yaw rate steers right.
  drive.command(velocity(-0.3, 0.2));
  s.streamUntilDone(velocity(-0.3, 0.2));
  EXPECT_LT(drive.steering(), 0);
  EXPECT_NEAR(drive.odometry().angular, 0.2, 1e-9);
  // No speed: it cannot turn in place; the steering is held.
  const double held = drive.steering();
  const Acceptance a = drive.command(velocity(0, 1.0));
  EXPECT_EQ(a.result, CommandResult::kClamped);
  EXPECT_NE(std::strstr(a.reason, "in place"), nullptr);
  s.streamUntilDone(velocity(0, 1.0));
  s.run(0.5);
  EXPECT_EQ(drive.status().left_wheel, 0);
  EXPECT_NEAR(drive.steering(), held, 1e-9);
}

TEST(AckermannDrive, MoveDistanceReachedStraight) {
  for (double d : {0.1, 1.5, -0.6}) {
    Drive drive(ackermann());
    Stepper s(drive);
    ASSERT_TRUE(drive.command(move(d)).accepted());
    const double estimate = drive.status().estimate;
    const double took = s.untilDone();
    EXPECT_NEAR(drive.truth().x, d, 0.01);
    EXPECT_NEAR(drive.truth().y, 0, 1e-9);
    EXPECT_NEAR(estimate, took, 0.05 * took) << d;
  }
  // Steered when the command comes: the wheels are centred first, standing,
  // so the path is straight along the heading.
  Drive drive(ackermann());
  Stepper s(drive);
  drive.command(velocity(0.2, 0.3));
  s.streamUntilDone(velocity(0.2, 0.3));
  drive.command(stop());
  s.untilDone(5);
  const Pose2 at = drive.truth();
  ASSERT_GT(std::fabs(drive.steering()), 0.1);
  ASSERT_TRUE(drive.command(move(1.0)).accepted());
  const double estimate = drive.status().estimate;
  const double took = s.untilDone();
  EXPECT_NEAR(drive.steering(), 0, 1e-9);
  EXPECT_NEAR(drive.truth().x - at.x, std::cos(at.yaw), 0.01);
  EXPECT_NEAR(drive.truth().y - at.y, std::sin(at.yaw), 0.01);
  EXPECT_NEAR(drive.truth().yaw, at.yaw, 1e-9);
  EXPECT_NEAR(estimate, took, 0.05 * took);
}

TEST(AckermannDrive, TurnAngleIsAnArcAtTheMinimumRadius) {
  for (double deg : {20.0, 90.0, -180.0}) {
    Drive drive(ackermann());
    Stepper s(drive);
    ASSERT_TRUE(drive.command(turn(deg * kDeg)).accepted());
    const double estimate = drive.status().estimate;
    const double took = s.untilDone();
    EXPECT_EQ(drive.status().outcome, Outcome::kCompleted);
    const double th = deg * kDeg;
    EXPECT_NEAR(normalizeAngle(drive.truth().yaw - th), 0, 0.5 * kDeg) << deg;
    // Forward along a circle of radius R_min about (0, +-R).
    const double R = drive.minTurnRadius() * (th > 0 ? 1 : -1);
    EXPECT_NEAR(drive.truth().x, std::fabs(R) * std::sin(std::fabs(th)), 0.01) << deg;
    EXPECT_NEAR(drive.truth().y, R * (1 - std::cos(th)), 0.01) << deg;
    EXPECT_NEAR(estimate, took, 0.05 * took) << deg;
  }
}

TEST(AckermannDrive, WheelSpeedsSetTheAxleSpeedWithSteeringHeld) {
  Drive drive(ackermann());
  Stepper s(drive);
  const Acceptance a = drive.command(wheels(2.0, 4.0));
  EXPECT_EQ(a.result, CommandResult::kClamped);
  EXPECT_NE(std::strstr(a.reason, "mean"), nullptr);
  s.streamUntilDone(wheels(2.0, 4.0));
  EXPECT_NEAR(drive.odometry().linear, 0.08 * 3.0, 1e-9);
  EXPECT_NEAR(drive.odometry().angular, 0, 1e-12) << "the steering was straight";
  EXPECT_EQ(drive.command(wheels(3.0, 3.0)).result, CommandResult::kAccepted);
  // Stalls and estimates work as for the differential drive.
  ASSERT_TRUE(drive.command(move(1.0)).accepted());
  for (int i = 0; i < 250; ++i) s.step(0.0);
  EXPECT_EQ(drive.status().outcome, Outcome::kAbortedStalled);
}

}  // namespace
}  // namespace sstar::sim
