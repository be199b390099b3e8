// The standard robot behaviours (robot.h) on a manual clock, with a
// kinematic rover that the test steps: the locomotor's sum moves the pose,
// the mast follows its target at a fixed speed.
#include <gtest/gtest.h>

#include <cmath>

#include "sstar_mission/compile.h"
#include "sstar_mission/netplan.h"
#include "sstar_mission/robot.h"

namespace {

using namespace sstar;
using namespace sstar::robot;

struct FakeRover {
  explicit FakeRover(unsigned workers = 2) {
    registerRobotBehaviours(registry);
    NetworkOptions o;
    o.clock = clock;
    o.registry = &registry;
    o.workers = workers;
    net = std::make_unique<Network>(o);
    reps = addRobotRepresentations(*net);
  }
  /// Steps the world by dt after letting the network settle.
  void step(double dt = 0.01) {
    net->runFor(seconds(dt));
    const Velocity v = reps.locomotor->get();
    Pose2D p = reps.pose->get();
    p.theta = std::remainder(p.theta + v.turn_rate * dt, 2 * M_PI);
    p.x += v.speed * std::cos(p.theta) * dt;
    p.y += v.speed * std::sin(p.theta) * dt;
    p.speed = v.speed;
    p.turn_rate = v.turn_rate;
    distance += std::abs(v.speed) * dt;
    reps.pose->set(p, "world", clock->now());
    // The mast moves at 0.5 m/s and 1 rad/s towards its target.
    const MastTarget t = reps.mast->get();
    MastState s = reps.mast_state->get();
    auto follow = [&](double& x, double goal, double rate) {
      const double d = goal - x;
      x = std::abs(d) <= rate * dt ? goal : x + std::copysign(rate * dt, d);
    };
    follow(s.height, t.height, 0.5);
    follow(s.yaw, t.yaw, 1.0);
    follow(s.pitch, t.pitch, 1.0);
    follow(s.roll, t.roll, 1.0);
    s.busy = s.height != t.height || s.yaw != t.yaw || s.pitch != t.pitch || s.roll != t.roll;
    s.known = true;
    reps.mast_state->set(s, "world", clock->now());
  }
  /// Steps until `inst` has ended or `limit` seconds have passed.
  bool runUntilEnded(BehaviourInstance& inst, double limit) {
    for (double t = 0; t < limit; t += 0.01) {
      if (inst.status().ended()) return true;
      step();
    }
    return inst.status().ended();
  }
  BehaviourInstance& add(const std::string& type, std::vector<std::optional<double>> numbers = {},
                         const std::string& id = "") {
    InstanceConfig c;
    c.id = id.empty() ? type : id;
    c.numbers = std::move(numbers);
    return net->addInstance(type, std::move(c));
  }

  BehaviourRegistry registry;
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  std::unique_ptr<Network> net;
  RobotRepresentations reps;
  double distance = 0;
};

TEST(Robot, MoveForwardDrivesTheDistanceOnOdometryAndStops) {
  FakeRover r;
  auto& move = r.add("MoveForward", {1.5});
  r.net->activate(move);
  ASSERT_TRUE(r.runUntilEnded(move, 20));
  EXPECT_EQ(move.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_NEAR(r.reps.pose->get().x, 1.5, 0.02);
  EXPECT_NEAR(r.reps.pose->get().y, 0.0, 1e-9);
  // Its contribution is taken back: nothing drives the rover any more.
  EXPECT_EQ(r.reps.locomotor->get().speed, 0.0);
  EXPECT_EQ(r.reps.locomotor->contributors(), 0u);
}

TEST(Robot, MoveForwardBackwardsAndAtItsOwnSpeed) {
  FakeRover r;
  auto& move = r.add("MoveForward", {-0.5, 0.1});
  r.net->activate(move);
  r.step();
  r.step();
  EXPECT_NEAR(r.reps.locomotor->get().speed, -0.1, 1e-12);
  ASSERT_TRUE(r.runUntilEnded(move, 20));
  EXPECT_NEAR(r.reps.pose->get().x, -0.5, 0.01);
}

TEST(Robot, TurnTurnsByTheAngleAcrossPi) {
  FakeRover r;
  Pose2D start;
  start.theta = 3.0;  // the turn crosses +pi
  r.reps.pose->set(start, "world", r.clock->now());
  auto& turn = r.add("Turn", {M_PI / 2});
  r.net->activate(turn);
  ASSERT_TRUE(r.runUntilEnded(turn, 20));
  EXPECT_NEAR(std::remainder(r.reps.pose->get().theta - (3.0 + M_PI / 2), 2 * M_PI), 0.0, 0.02);
  EXPECT_EQ(r.reps.locomotor->get().turn_rate, 0.0);

  auto& back = r.add("Turn", {-M_PI}, "back");
  r.net->activate(back);
  ASSERT_TRUE(r.runUntilEnded(back, 20));
  EXPECT_NEAR(std::remainder(r.reps.pose->get().theta - (3.0 - M_PI / 2), 2 * M_PI), 0.0, 0.02);
}

TEST(Robot, CollideTakesOverFromMoveForwardWhichResumesAndFinishes) {
  FakeRover r;
  auto& collide = r.add("Collide");
  auto& move = r.add("MoveForward", {2.0});
  r.net->start();  // arms Collide
  r.net->activate(move);
  for (int i = 0; i < 100; ++i) r.step();  // 1 s: driving forward
  EXPECT_GT(r.reps.locomotor->get().speed, 0.0);
  EXPECT_EQ(collide.state(), BehaviourState::Active);

  Contact c;
  c.contact = true;
  c.bumps = 1;
  r.reps.collision->set(c, "world", r.clock->now());
  r.step();
  EXPECT_EQ(collide.state(), BehaviourState::Running);
  EXPECT_EQ(move.state(), BehaviourState::Inhibited);
  // Only Collide drives now: backwards.
  EXPECT_LT(r.reps.locomotor->get().speed, 0.0);
  r.reps.collision->set(Contact{false, 1, {}}, "world", r.clock->now());
  // A reactive instance is re-armed the moment it ends: its activation count tells.
  const uint32_t activations = collide.status().activations;
  for (int i = 0; i < 500 && collide.status().activations == activations; ++i) r.step();
  ASSERT_EQ(collide.status().activations, activations + 1);
  r.step();
  // Re-armed, and the inhibition it held is gone.
  EXPECT_EQ(collide.state(), BehaviourState::Active);
  EXPECT_EQ(move.status().inhibitions, 0u);
  EXPECT_EQ(move.state(), BehaviourState::Running);
  ASSERT_TRUE(r.runUntilEnded(move, 30));
  const Pose2D p = r.reps.pose->get();
  // Two metres from where it started (MoveForward measures from its start).
  EXPECT_GT(std::hypot(p.x, p.y), 1.95);
}

// Collide clears the obstacle by what the bumpers say: a rear press drives it
// forward, a left press turns it right; still pressed at the end of a round
// (a bumper that stays pressed makes no new trigger), it goes round again
// until nothing is pressed.
TEST(Robot, CollideEvadesByThePressedBumpersUntilClear) {
  FakeRover r;
  auto& collide = r.add("Collide");
  r.net->start();
  r.reps.collision->set(Contact{true, 1, {"bumper_rear"}}, "world", r.clock->now());
  r.step();
  ASSERT_EQ(collide.state(), BehaviourState::Running);
  EXPECT_GT(r.reps.locomotor->get().speed, 0.0);  // away from what is behind
  r.reps.collision->set(Contact{true, 1, {"bumper_left"}}, "world", r.clock->now());
  // Still pressed after the first round (0.8 s back, at most 2 s turning):
  // the second round backs away from the left bumper's obstacle and turns right.
  bool backed = false, turned_right = false, turned_left = false;
  for (int i = 0; i < 3000 && collide.status().lifecycle == BehaviourState::Running; ++i) {
    r.step();
    const auto v = r.reps.locomotor->get();
    if (r.clock->now() > seconds(3.0)) {
      backed = backed || v.speed < 0;
      turned_right = turned_right || v.turn_rate < 0;
      turned_left = turned_left || v.turn_rate > 0;
    }
  }
  EXPECT_TRUE(backed);
  EXPECT_TRUE(turned_right);
  EXPECT_FALSE(turned_left);
  // Still pressed after ten rounds' time: it is still at it.
  EXPECT_EQ(collide.state(), BehaviourState::Running);
  EXPECT_GE(toSeconds(r.clock->now()), 10 * (0.8 + 2.0));
  // Let go: the round in progress is finished, then it ends (and is armed
  // again).
  r.reps.collision->set(Contact{false, 1, {}}, "world", r.clock->now());
  const double released = toSeconds(r.clock->now());
  for (int i = 0; i < 1000 && collide.status().lifecycle == BehaviourState::Running; ++i) r.step();
  EXPECT_EQ(collide.state(), BehaviourState::Active);
  EXPECT_LE(toSeconds(r.clock->now()) - released, 0.8 + 2.0 + 0.2);
}

TEST(Robot, ReleasingTheBumperDoesNotStartCollide) {
  FakeRover r;
  auto& collide = r.add("Collide");
  r.net->start();
  r.reps.collision->set(Contact{false, 0, {}}, "world", r.clock->now());
  r.step();
  EXPECT_EQ(collide.state(), BehaviourState::Active);
}

TEST(Robot, MastBehavioursReachTheirTargetsAndTurnsAddUp) {
  FakeRover r;
  auto& raise = r.add("RaiseMast");
  r.net->activate(raise);
  ASSERT_TRUE(r.runUntilEnded(raise, 10));
  EXPECT_NEAR(r.reps.mast_state->get().height, 0.35, 1e-9);
  for (int k = 0; k < 2; ++k) {
    auto& turn = r.add("TurnCamera", {M_PI / 4}, "turn" + std::to_string(k));
    r.net->activate(turn);
    ASSERT_TRUE(r.runUntilEnded(turn, 10));
  }
  EXPECT_NEAR(r.reps.mast->get().yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(r.reps.mast_state->get().yaw, M_PI / 2, 1e-9);
  EXPECT_NEAR(r.reps.mast->get().height, 0.35, 1e-12);  // a turn keeps the height
  auto& lower = r.add("LowerMast");
  r.net->activate(lower);
  ASSERT_TRUE(r.runUntilEnded(lower, 10));
  EXPECT_EQ(r.reps.mast_state->get().height, 0.0);
}

TEST(Robot, AMastCommandStoppedShortByALimitStillEnds) {
  FakeRover r;
  auto& raise = r.add("RaiseMast", {0.35});
  r.net->activate(raise);
  // A mast that stops at 0.2 m (a joint limit): the behaviour ends once the
  // mast is idle, half a second after the command.
  for (int i = 0; i < 300 && !raise.status().ended(); ++i) {
    r.net->runFor(seconds(0.01));
    MastState s = r.reps.mast_state->get();
    s.height = std::min(0.2, s.height + 0.005);
    s.busy = s.height < 0.2;
    s.known = true;
    r.reps.mast_state->set(s, "world", r.clock->now());
  }
  EXPECT_TRUE(raise.status().ended());
}

// A mast that reports its state but ignores the first `ignored` commands
// (lost before the robot listened); then it jumps to the target. `v0` is the
// mast command's version before `b` was activated (read after, it might
// already count the first command, which a worker sends as soon as `b` is
// activated).
int mastCommandsUntilEnd(FakeRover& r, BehaviourInstance& b, int ignored, uint64_t v0) {
  for (int i = 0; i < 1000 && !b.status().ended(); ++i) {
    r.net->runFor(seconds(0.01));
    MastState s = r.reps.mast_state->get();
    if (static_cast<int>(r.reps.mast->version() - v0) > ignored) s.height = r.reps.mast->get().height;
    s.known = true;
    r.reps.mast_state->set(s, "world", r.clock->now());
  }
  return static_cast<int>(r.reps.mast->version() - v0);
}

TEST(Robot, AMastCommandThatIsLostIsSentAgain) {
  FakeRover r;
  auto& raise = r.add("RaiseMast", {0.35});
  const uint64_t v0 = r.reps.mast->version();
  r.net->activate(raise);
  EXPECT_EQ(mastCommandsUntilEnd(r, raise, 1, v0), 2);
  EXPECT_EQ(raise.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_EQ(r.reps.mast_state->get().height, 0.35);
}

TEST(Robot, AMastThatNeverMovesFailsTheBehaviour) {
  FakeRover r;
  auto& raise = r.add("RaiseMast", {0.35});
  const uint64_t v0 = r.reps.mast->version();
  r.net->activate(raise);
  EXPECT_EQ(mastCommandsUntilEnd(r, raise, 1000, v0), 4);  // the first and three more
  EXPECT_EQ(raise.status().lifecycle, BehaviourState::Failed);
  bool said_why = false;
  for (const auto& e : r.net->exceptions().since(0))
    said_why = said_why || e.what.find("did not move after 4 commands") != std::string::npos;
  EXPECT_TRUE(said_why);
}

// A locomotor controller that takes `steps` steps for a task, ignores the
// first `lost` tasks it is sent, and refuses everything when `refuse`.
struct FakeController {
  int steps = 20, lost = 0;
  bool refuse = false;
  uint64_t seen_version = 0;
  int left = -1, received = 0;
  void step(FakeRover& r) {
    const uint64_t v = r.reps.task->version();
    LocomotorState s = r.reps.task_state->get();
    if (v != seen_version) {
      seen_version = v;
      const LocomotorTask t = r.reps.task->get();
      if (++received > lost) {
        s.command_id = t.id;
        s.known = true;
        if (refuse) {
          s.state = LocomotorState::kRefused;
        } else if (t.mode == LocomotorTask::kStop) {
          s.state = LocomotorState::kIdle;
          s.busy = false;
          left = -1;
        } else {
          s.state = LocomotorState::kRunning;
          s.busy = true;
          left = steps;
        }
      }
    } else if (left > 0 && --left == 0) {
      s.state = LocomotorState::kSucceeded;
      s.busy = false;
    }
    r.reps.task_state->set(s, "controller", r.clock->now());
  }
  void run(FakeRover& r, BehaviourInstance& b, int max_steps = 1000) {
    for (int i = 0; i < max_steps && !b.status().ended(); ++i) {
      r.net->runFor(seconds(0.01));
      step(r);
    }
  }
};

TEST(Robot, DriveDistanceAndTurnAngleHandTheMoveToTheController) {
  FakeRover r;
  FakeController c;
  auto& drive = r.add("DriveDistance", {0.5});
  r.net->activate(drive);
  c.run(r, drive);
  EXPECT_EQ(drive.status().lifecycle, BehaviourState::Succeeded);
  const LocomotorTask t = r.reps.task->get();
  EXPECT_EQ(t.mode, LocomotorTask::kDistance);
  EXPECT_EQ(t.distance, 0.5);
  EXPECT_EQ(t.speed, 0.0);  // the robot's default
  EXPECT_EQ(c.received, 1);
  auto& turn = r.add("TurnAngle", {-M_PI / 2, 0.5});
  r.net->activate(turn);
  c.run(r, turn);
  EXPECT_EQ(turn.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_EQ(r.reps.task->get().mode, LocomotorTask::kAngle);
  EXPECT_EQ(r.reps.task->get().angle, -M_PI / 2);
  EXPECT_EQ(r.reps.task->get().speed, 0.5);
  EXPECT_NE(r.reps.task->get().id, t.id);
}

TEST(Robot, ALostLocomotorTaskIsSentAgainAndARefusedOneFails) {
  FakeRover r;
  FakeController lossy;
  lossy.lost = 1;
  auto& drive = r.add("DriveDistance", {0.5});
  r.net->activate(drive);
  lossy.run(r, drive);
  EXPECT_EQ(drive.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_EQ(lossy.received, 2);

  FakeController refusing;
  refusing.refuse = true;
  refusing.seen_version = r.reps.task->version();
  auto& again = r.add("DriveDistance", {0.5}, "again");
  r.net->activate(again);
  refusing.run(r, again);
  EXPECT_EQ(again.status().lifecycle, BehaviourState::Failed);
  bool said_why = false;
  for (const auto& e : r.net->exceptions().since(0))
    said_why = said_why || e.what == "again: the locomotor refused it";
  EXPECT_TRUE(said_why);
}

TEST(Robot, AStoppedLocomotorTaskCommandsAStop) {
  FakeRover r;
  FakeController c;
  c.steps = 100000;
  auto& drive = r.add("DriveDistance", {5.0});
  r.net->activate(drive);
  for (int i = 0; i < 20; ++i) {
    r.net->runFor(seconds(0.01));
    c.step(r);
  }
  EXPECT_EQ(drive.state(), BehaviourState::Running);
  const uint32_t id = r.reps.task->get().id;
  r.net->stop(drive);
  r.net->waitIdle();
  EXPECT_EQ(r.reps.task->get().mode, LocomotorTask::kStop);
  EXPECT_EQ(r.reps.task->get().id, id);
}

TEST(Robot, WanderDrivesAndTurnsAwayFromObstaclesAhead) {
  FakeRover r;
  auto& wander = r.add("Wander");
  r.net->start();
  Proximity open;
  open.readings = {{"front", 0, 3.0, 0.05, 3}, {"left", M_PI / 2, 3.0, 0.05, 3},
                   {"right", -M_PI / 2, 3.0, 0.05, 3}};
  open.min_range = 3.0;
  r.reps.proximity->set(open, "world", r.clock->now());
  r.step();
  EXPECT_EQ(wander.state(), BehaviourState::Running);
  EXPECT_NEAR(r.reps.locomotor->get().speed, 0.3, 1e-12);
  EXPECT_EQ(r.reps.locomotor->get().turn_rate, 0.0);
  Proximity blocked = open;
  blocked.readings[0].range = 0.4;  // ahead
  blocked.readings[2].range = 1.0;  // the right is nearer than the left
  r.reps.proximity->set(blocked, "world", r.clock->now());
  r.step();
  EXPECT_LT(r.reps.locomotor->get().speed, 0.3);
  EXPECT_GT(r.reps.locomotor->get().turn_rate, 0.0);  // turns left
  // The side readings flicker while it is blocked: it keeps turning left
  // (swapping every cycle, it would stand in front of the obstacle for good).
  blocked.readings[0].range = 0.25;  // too near to drive on
  blocked.readings[1].bearing = M_PI / 3;  // where Wander looks for the open side
  blocked.readings[2].bearing = -M_PI / 3;
  blocked.readings[1].range = 0.6;  // now the left is nearer
  r.reps.proximity->set(blocked, "world", r.clock->now());
  r.step(0.2);
  EXPECT_EQ(r.reps.locomotor->get().speed, 0.0);
  EXPECT_GT(r.reps.locomotor->get().turn_rate, 0.0);
  // Clear ahead, the choice is forgotten: blocked again with the left
  // nearer, it turns right.
  r.reps.proximity->set(open, "world", r.clock->now());
  r.step(0.2);  // a cycle (every 0.1 s at most)
  EXPECT_EQ(r.reps.locomotor->get().turn_rate, 0.0);
  r.reps.proximity->set(blocked, "world", r.clock->now());
  r.step(0.2);
  EXPECT_LT(r.reps.locomotor->get().turn_rate, 0.0);
  // Nearer than 0.2 m ahead it backs off, straight, and then turns the way
  // it chose (right), the left reading now the farther one.
  blocked.readings[0].range = 0.1;
  blocked.readings[1].range = 3.0;
  r.reps.proximity->set(blocked, "world", r.clock->now());
  r.step(0.2);
  EXPECT_LT(r.reps.locomotor->get().speed, 0.0);
  EXPECT_EQ(r.reps.locomotor->get().turn_rate, 0.0);
  blocked.readings[0].range = 0.25;
  r.reps.proximity->set(blocked, "world", r.clock->now());
  r.step(0.2);
  EXPECT_EQ(r.reps.locomotor->get().speed, 0.0);
  EXPECT_LT(r.reps.locomotor->get().turn_rate, 0.0);
}

TEST(Robot, WaitEndsAfterItsTime) {
  FakeRover r;
  auto& wait = r.add("Wait", {2.0});
  r.net->activate(wait);
  r.net->runFor(seconds(1.9));
  EXPECT_FALSE(wait.status().ended());
  r.net->runFor(seconds(0.2));
  EXPECT_TRUE(wait.status().ended());
}

TEST(Robot, ProximityNearestWithinAnArc) {
  Proximity p;
  p.readings = {{"a", 0, 1.0, 0, 3}, {"b", M_PI, 0.5, 0, 3}, {"c", -3.0, 0.7, 0, 3}};
  EXPECT_EQ(p.nearestWithin(0, 0.1), 1.0);
  EXPECT_EQ(p.nearestWithin(M_PI, 0.2), 0.5);  // b, and c is 0.14 rad from -pi
  EXPECT_EQ(p.nearestWithin(-M_PI + 0.3, 0.2), 0.7);
  EXPECT_TRUE(std::isinf(p.nearestWithin(M_PI / 2, 0.1)));
}

TEST(Robot, CatalogHasTheRobotAndAMissionCompilesWithUnitsAgainstIt) {
  FakeRover r;
  mission::Catalog catalog = mission::Catalog::fromRegistry(r.registry);
  addRobotToCatalog(catalog);
  ASSERT_NE(catalog.findRepresentation("Locomotor"), nullptr);
  EXPECT_EQ(catalog.findRepresentation("Locomotor")->role, mission::RepresentationRole::Actuator);
  EXPECT_EQ(catalog.findRepresentation("CollisionSensor")->role, mission::RepresentationRole::Sensor);
  ASSERT_NE(catalog.findSymbol("MIN_PROXIMITY"), nullptr);
  // `turn (90)` is 90 degrees; `move forward (50cm)` is half a metre;
  // `turn ()` takes the manifest's default of 90 degrees.
  mission::SourceFile src("m.sstar", "start move forward (50cm); turn (90); turn () end");
  mission::Diagnostics diags(src);
  auto compiled = mission::compileMission(src, catalog, diags);
  ASSERT_TRUE(compiled.ok) << diags.rendered();
  mission::PlanOptions po;
  po.supporting = false;
  po.default_behaviour = "-";
  auto plan = mission::planNetwork(compiled.graph, catalog, po);
  auto made = mission::instantiate(std::move(plan), *r.net);
  ASSERT_NE(made.start, nullptr);
  r.net->activate(*made.start);
  ASSERT_TRUE(r.runUntilEnded(*made.end, 60));
  const Pose2D p = r.reps.pose->get();
  EXPECT_NEAR(p.x, 0.5, 0.02);
  EXPECT_NEAR(std::remainder(p.theta - M_PI, 2 * M_PI), 0.0, 0.04);
}

}  // namespace
