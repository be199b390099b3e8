// The camera mast: limits at every step, absolute and relative commands
// with the joint bitmask, clamping, blocking and non-blocking commands, the
// emergency stop, estimates and validation. ROS-free and stepped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sstar_sim/mast.h"

namespace sstar::sim {
namespace {

constexpr double kDt = 0.01;

// The S* mast's URDF values (src/urdf/README.md, "Joints"), as the node
// reads them.
MastParams sstarMast() {
  MastParams p;
  p.joints[static_cast<int>(MastJoint::kHeight)] = {0.0, 0.40, 0.10, 0.2};
  p.joints[static_cast<int>(MastJoint::kRoll)] = {-0.5236, 0.5236, 0.5, 1};
  p.joints[static_cast<int>(MastJoint::kPitch)] = {-0.7854, 1.0472, 1.0, 2};
  p.joints[static_cast<int>(MastJoint::kYaw)] = {-2.9671, 2.9671, 1.0, 2};
  return p;
}

MastCommand absolute(uint8_t joints, double height, double roll, double pitch, double yaw,
                     bool blocking = false, uint32_t id = 1) {
  MastCommand c;
  c.mode = MastMode::kAbsolute;
  c.joints = joints;
  c.height = height;
  c.roll = roll;
  c.pitch = pitch;
  c.yaw = yaw;
  c.blocking = blocking;
  c.id = id;
  return c;
}

/// Steps the mast checking every joint's position, speed and acceleration
/// limits at every step.
class MastStepper {
 public:
  explicit MastStepper(Mast& m) : m_(m) {}

  void step() {
    m_.step(kDt);
    for (int j = 0; j < kMastJoints; ++j) {
      const JointLimits& l = m_.params().joints[j];
      const MastJoint J = static_cast<MastJoint>(j);
      const double p = m_.position(J), v = m_.velocity(J);
      EXPECT_GE(p, l.lower) << mastJointName(J);
      EXPECT_LE(p, l.upper) << mastJointName(J);
      EXPECT_LE(std::fabs(v), l.max_velocity * (1 + 1e-9)) << mastJointName(J);
      EXPECT_LE(std::fabs(v - last_[j]), l.max_acceleration * kDt * (1 + 1e-9)) << mastJointName(J);
      last_[j] = v;
    }
  }

  double untilDone(double max_time = 30) {
    double t = 0;
    while (m_.status().busy && t < max_time) {
      step();
      t += kDt;
    }
    EXPECT_FALSE(m_.status().busy);
    return t;
  }

  void run(double seconds) {
    for (int i = 0, n = static_cast<int>(std::lround(seconds / kDt)); i < n; ++i) step();
  }

 private:
  Mast& m_;
  double last_[kMastJoints] = {};
};

TEST(Mast, ReachesAbsoluteTargetsWithinLimitsAndEstimates) {
  struct Case {
    double height, roll, pitch, yaw;
  };
  // Short moves are triangular profiles, long ones trapezoidal (height:
  // v^2/a = 0.05 m; yaw: 0.5 rad).
  for (Case c :
       {Case{0.02, 0.05, 0.1, 0.2}, Case{0.4, 0.5, -0.7, 2.5}, Case{0.3, -0.3, 1.0, -2.9}}) {
    Mast mast(sstarMast());
    MastStepper s(mast);
    const MastCommand cmd = absolute(kMastAll, c.height, c.roll, c.pitch, c.yaw);
    ASSERT_EQ(mast.command(cmd).result, CommandResult::kAccepted);
    const double estimate = mast.status().estimate;
    EXPECT_NEAR(mast.estimate(cmd), estimate, 1e-12);
    const double took = s.untilDone();
    EXPECT_EQ(mast.status().outcome, Outcome::kCompleted);
    EXPECT_NEAR(mast.position(MastJoint::kHeight), c.height, 1e-6);
    EXPECT_NEAR(mast.position(MastJoint::kRoll), c.roll, 1e-6);
    EXPECT_NEAR(mast.position(MastJoint::kPitch), c.pitch, 1e-6);
    EXPECT_NEAR(mast.position(MastJoint::kYaw), c.yaw, 1e-6);
    EXPECT_NEAR(estimate, took, 0.05 * took);
    s.run(0.1);
    EXPECT_EQ(mast.velocity(MastJoint::kYaw), 0.0) << "at rest after the command";
  }
}

TEST(Mast, EachJointAloneEstimatedWithin5Percent) {
  // Per joint, a short and a long move; its speed reaches the limit on long ones.
  const double moves[kMastJoints][2] = {{0.03, 0.38}, {0.1, 1.0}, {0.2, 1.8}, {0.3, 5.9}};
  for (int j = 0; j < kMastJoints; ++j) {
    for (double d : moves[j]) {
      Mast mast(sstarMast());
      MastStepper s(mast);
      const JointLimits& l = mast.params().joints[j];
      const MastJoint J = static_cast<MastJoint>(j);
      // From the lower limit (yaw from -2.95) up by d.
      MastCommand start = absolute(static_cast<uint8_t>(1u << j), 0, 0, 0, 0);
      start.mode = MastMode::kAbsolute;
      const double from = l.lower + 0.01;
      start.height = start.roll = start.pitch = start.yaw = from;
      mast.command(start);
      s.untilDone();
      MastCommand c;
      c.mode = MastMode::kRelative;
      c.joints = static_cast<uint8_t>(1u << j);
      c.height = c.roll = c.pitch = c.yaw = d;
      ASSERT_TRUE(mast.command(c).accepted());
      const double estimate = mast.status().estimate;
      double peak = 0;
      double t = 0;
      while (mast.status().busy && t < 30) {
        s.step();
        t += kDt;
        peak = std::max(peak, std::fabs(mast.velocity(J)));
      }
      EXPECT_NEAR(mast.position(J), from + d, 1e-6) << mastJointName(J);
      EXPECT_NEAR(estimate, t, 0.05 * t) << mastJointName(J) << " " << d;
      if (d >= l.max_velocity * l.max_velocity / l.max_acceleration)
        EXPECT_NEAR(peak, l.max_velocity, 1e-9) << mastJointName(J);
      else
        EXPECT_LT(peak, l.max_velocity) << mastJointName(J);
    }
  }
}

TEST(Mast, RelativeMovesFromTheCurrentPositionAndOnlySelectedJoints) {
  Mast mast(sstarMast(), {0.1, 0, 0.2, -1.0});
  MastStepper s(mast);
  MastCommand c;
  c.mode = MastMode::kRelative;
  c.joints = kMastYaw | kMastHeight;
  c.height = 0.05;
  c.yaw = 0.5;
  c.pitch = 0.9;  // not selected: ignored
  ASSERT_EQ(mast.command(c).result, CommandResult::kAccepted);
  s.untilDone();
  EXPECT_NEAR(mast.position(MastJoint::kHeight), 0.15, 1e-9);
  EXPECT_NEAR(mast.position(MastJoint::kYaw), -0.5, 1e-9);
  EXPECT_EQ(mast.position(MastJoint::kPitch), 0.2);
  EXPECT_EQ(mast.position(MastJoint::kRoll), 0.0);
}

TEST(Mast, ClampsTargetsOutsideTheLimits) {
  Mast mast(sstarMast());
  MastStepper s(mast);
  const Acceptance a = mast.command(absolute(kMastHeight | kMastPitch, 0.9, 0, -1.5, 0));
  EXPECT_EQ(a.result, CommandResult::kClamped);
  EXPECT_NE(std::strstr(a.reason, "clamped"), nullptr);
  EXPECT_EQ(mast.status().clamped, kMastHeight | kMastPitch);
  s.untilDone();
  EXPECT_NEAR(mast.position(MastJoint::kHeight), 0.40, 1e-9);
  EXPECT_NEAR(mast.position(MastJoint::kPitch), -0.7854, 1e-9);
  // Relative past a limit too.
  MastCommand r;
  r.mode = MastMode::kRelative;
  r.joints = kMastRoll;
  r.roll = -2;
  EXPECT_EQ(mast.command(r).result, CommandResult::kClamped);
  EXPECT_EQ(mast.status().clamped, kMastRoll);
  s.untilDone();
  EXPECT_NEAR(mast.position(MastJoint::kRoll), -0.5236, 1e-9);
}

TEST(Mast, BlockingRefusesNonBlockingIsReplacedStopAlwaysWorks) {
  Mast mast(sstarMast());
  MastStepper s(mast);
  ASSERT_TRUE(mast.command(absolute(kMastYaw, 0, 0, 0, 2.0, true, 1)).accepted());
  s.run(0.5);
  const Acceptance a = mast.command(absolute(kMastYaw, 0, 0, 0, -1.0, false, 2));
  EXPECT_EQ(a.result, CommandResult::kBusy);
  EXPECT_EQ(mast.status().command_id, 1u);
  s.untilDone();
  EXPECT_NEAR(mast.position(MastJoint::kYaw), 2.0, 1e-9);

  // Non-blocking: replaced mid-way; the joints the new command leaves out
  // brake to rest.
  ASSERT_TRUE(mast.command(absolute(kMastYaw | kMastHeight, 0.4, 0, 0, -2.0, false, 3)).accepted());
  s.run(1.0);
  ASSERT_GT(std::fabs(mast.velocity(MastJoint::kYaw)), 0.5);
  ASSERT_TRUE(mast.command(absolute(kMastPitch, 0, 0, 0.5, 0, false, 4)).accepted());
  EXPECT_EQ(mast.status().previous_id, 3u);
  EXPECT_EQ(mast.status().previous_outcome, Outcome::kReplaced);
  const double estimate = mast.status().estimate;
  const double took = s.untilDone();
  EXPECT_NEAR(estimate, took, 0.05 * took);
  EXPECT_NEAR(mast.position(MastJoint::kPitch), 0.5, 1e-9);
  EXPECT_GT(mast.position(MastJoint::kYaw), -2.0 + 0.1) << "abandoned short of its old target";
  EXPECT_LT(mast.position(MastJoint::kHeight), 0.4 - 0.01);
  EXPECT_EQ(mast.velocity(MastJoint::kYaw), 0.0);

  // Emergency stop during a blocking command: accepted, brakes within limits.
  ASSERT_TRUE(mast.command(absolute(kMastAll, 0.4, 0.5, -0.7, 2.5, true, 5)).accepted());
  s.run(0.8);
  mast.emergencyStop();
  EXPECT_FALSE(mast.status().busy);
  EXPECT_EQ(mast.status().outcome, Outcome::kStopped);
  s.run(1.0);  // the stepper checks the deceleration
  for (int j = 0; j < kMastJoints; ++j) EXPECT_EQ(mast.velocity(static_cast<MastJoint>(j)), 0);
  EXPECT_LT(mast.position(MastJoint::kYaw), 2.5 - 0.5);
  EXPECT_TRUE(mast.command(absolute(kMastYaw, 0, 0, 0, 0, true, 6)).accepted());
}

TEST(Mast, TimeLeftCountsDown) {
  Mast mast(sstarMast());
  MastStepper s(mast);
  ASSERT_TRUE(mast.command(absolute(kMastAll, 0.3, 0.2, 0.4, -1.5)).accepted());
  const double estimate = mast.status().estimate;
  while (mast.status().busy) {
    s.step();
    const MastStatus st = mast.status();
    if (st.busy) {
      EXPECT_NEAR(st.time_left, estimate - st.elapsed, 0.05 * estimate);
    }
  }
  EXPECT_EQ(mast.status().time_left, 0);
}

TEST(Mast, RejectsInvalidCommands) {
  Mast mast(sstarMast());
  const double nan = std::nan("");
  const MastCommand bad[] = {absolute(kMastYaw, 0, 0, 0, nan),
                             absolute(kMastHeight, HUGE_VAL, 0, 0, 0), absolute(16, 0, 0, 0, 0),
                             absolute(0, 0, 0, 0, 0)};
  for (const MastCommand& c : bad) {
    const Acceptance a = mast.command(c);
    EXPECT_EQ(a.result, CommandResult::kInvalid);
    EXPECT_GT(std::strlen(a.reason), 0u);
    EXPECT_LT(mast.estimate(c), 0);
  }
  // NaN in a joint that is not selected does not matter.
  EXPECT_TRUE(mast.command(absolute(kMastYaw, nan, nan, nan, 0.3)).accepted());
  MastCommand m = absolute(kMastYaw, 0, 0, 0, 0);
  m.mode = static_cast<MastMode>(5);
  EXPECT_EQ(mast.command(m).result, CommandResult::kInvalid);

  MastParams p = sstarMast();
  p.joints[0].max_velocity = 0;
  EXPECT_NE(validate(p), nullptr);
  EXPECT_EQ(validate(sstarMast()), nullptr);
  Mast broken(p);
  EXPECT_EQ(broken.command(absolute(kMastYaw, 0, 0, 0, 1)).result, CommandResult::kInvalid);
}

TEST(Mast, InitialPositionsAreClampedAndNamesAreTheUrdfJoints) {
  Mast mast(sstarMast(), {1.0, 0, -3.0, 0});
  EXPECT_EQ(mast.position(MastJoint::kHeight), 0.40);
  EXPECT_EQ(mast.position(MastJoint::kPitch), -0.7854);
  EXPECT_STREQ(mastJointName(MastJoint::kHeight), "mast_lift_joint");
  EXPECT_STREQ(mastJointName(MastJoint::kRoll), "mast_roll_joint");
  EXPECT_STREQ(mastJointName(MastJoint::kPitch), "mast_pitch_joint");
  EXPECT_STREQ(mastJointName(MastJoint::kYaw), "mast_yaw_joint");
  EXPECT_EQ(1 << static_cast<int>(MastJoint::kYaw), kMastYaw);
  EXPECT_EQ(1 << static_cast<int>(MastJoint::kPitch), kMastPitch);
}

}  // namespace
}  // namespace sstar::sim
