// Target tracking (targets.h) on a manual clock: a kinematic rover whose
// mast carries a synthetic stereo camera. Each step draws the targets as
// discs where a pinhole camera would see them (with the disparity of their
// depth), so LookForTargets runs the real vision pipeline on known geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include <fstream>
#include <sstream>

#include "sstar_core/trace.h"
#include "sstar_mission/compile.h"
#include "sstar_mission/network_file.h"
#include "sstar_mission/robot.h"
#include "sstar_mission/targets.h"

namespace {

using namespace sstar;
using namespace sstar::robot;

constexpr double kDeg = M_PI / 180.0;

struct WorldTarget {
  TargetSpec spec;
  double x, y;  // its centre on the ground plane (m)
};

struct FakeField {
  static constexpr int kWidth = 320, kHeight = 240;
  static constexpr double kHfov = 60 * kDeg;
  static constexpr double kBaseline = 0.12;
  explicit FakeField(std::vector<WorldTarget> world) : world_(std::move(world)) {
    registerRobotBehaviours(registry);
    registerTargetBehaviours(registry);
    NetworkOptions o;
    o.clock = clock;
    o.registry = &registry;
    o.workers = 2;
    o.trace = &trace;
    net = std::make_unique<Network>(o);
    reps = addRobotRepresentations(*net);
    std::vector<TargetSpec> specs;
    for (const auto& t : world_) specs.push_back(t.spec);
    targets = addTargetRepresentations(*net, specs);
    MastState m;
    m.known = true;
    reps.mast_state->set(m, "world", clock->now());
    fx = (kWidth / 2.0) / std::tan(kHfov / 2);
  }

  /// The pair the mast camera sees now: sand, with each target a disc.
  void shoot() {
    const Pose2D p = reps.pose->get();
    const MastState m = reps.mast_state->get();
    const double heading = p.theta + m.yaw;
    auto left = std::make_shared<Image>(), right = std::make_shared<Image>();
    cv::Mat l(kHeight, kWidth, CV_8UC3, cv::Scalar(194, 166, 115));
    cv::Mat r = l.clone();
    const double cx = (kWidth - 1) / 2.0, cy = (kHeight - 1) / 2.0;
    for (const auto& t : world_) {
      // Camera frame: Z forward along the heading, X to the right.
      const double dx = t.x - p.x, dy = t.y - p.y;
      const double z = dx * std::cos(heading) + dy * std::sin(heading);
      const double xr = dx * std::sin(heading) - dy * std::cos(heading);
      if (z < 0.3) continue;
      const double u = fx * xr / z + cx;
      const double rad = fx * (t.spec.diameter / 2) / z;
      const double d = fx * kBaseline / z;
      const cv::Scalar c(t.spec.r * 230, t.spec.g * 230, t.spec.b * 230);
      cv::circle(l, cv::Point2d(u, cy), static_cast<int>(std::lround(rad)), c, cv::FILLED);
      cv::circle(r, cv::Point2d(u - d, cy), static_cast<int>(std::lround(rad)), c, cv::FILLED);
    }
    for (auto [im, mat] : {std::pair{left.get(), &l}, std::pair{right.get(), &r}}) {
      im->width = kWidth;
      im->height = kHeight;
      im->encoding = "rgb8";
      im->step = kWidth * 3;
      im->data.assign(mat->data, mat->data + mat->total() * 3);
    }
    StereoFrame f;
    f.frame = ++frame_;
    f.stamp = toSeconds(clock->now());
    f.width = kWidth;
    f.height = kHeight;
    f.fx = f.fy = fx;
    f.cx = cx;
    f.cy = cy;
    f.baseline = kBaseline;
    f.left = left;
    f.right = right;
    reps.stereo->set(f, "camera", clock->now());
  }

  /// One step: the network runs, the rover and mast move, and every 0.1 s a
  /// stereo pair is taken.
  void step(double dt = 0.02) {
    net->runFor(seconds(dt));
    const Velocity v = reps.locomotor->get();
    Pose2D p = reps.pose->get();
    p.theta = std::remainder(p.theta + v.turn_rate * dt, 2 * M_PI);
    p.x += v.speed * std::cos(p.theta) * dt;
    p.y += v.speed * std::sin(p.theta) * dt;
    reps.pose->set(p, "world", clock->now());
    const MastTarget t = reps.mast->get();
    MastState s = reps.mast_state->get();
    const double d = t.yaw - s.yaw;
    s.yaw = std::abs(d) <= 1.5 * dt ? t.yaw : s.yaw + std::copysign(1.5 * dt, d);
    s.busy = s.yaw != t.yaw;
    reps.mast_state->set(s, "world", clock->now());
    since_shot_ += dt;
    if (since_shot_ >= 0.1 - 1e-9) {
      since_shot_ = 0;
      shoot();
    }
  }
  bool runUntilEnded(BehaviourInstance& inst, double limit) {
    for (double t = 0; t < limit; t += 0.02) {
      if (inst.status().ended()) return true;
      step();
    }
    return inst.status().ended();
  }
  BehaviourInstance& add(const std::string& type, InstanceConfig c = {}) {
    if (c.id.empty()) c.id = type;
    return net->addInstance(type, std::move(c));
  }
  /// A config whose `target` argument is the list's field `name` (what the
  /// symbol NAME_TARGET binds).
  static InstanceConfig naming(const std::shared_ptr<TargetListRepresentation>& list,
                               const std::string& name) {
    InstanceConfig c;
    c.arguments = {Binding{list, name}};
    return c;
  }

  BehaviourRegistry registry;
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  TraceBuffer trace;  // before the network, which records into it
  std::unique_ptr<Network> net;
  RobotRepresentations reps;
  TargetRepresentations targets;
  double fx = 0;

 private:
  std::vector<WorldTarget> world_;
  int64_t frame_ = 0;
  double since_shot_ = 1;
};

WorldTarget red(double x, double y) { return {{"red", 0.9, 0.1, 0.1, 0.5}, x, y}; }
WorldTarget blue(double x, double y) { return {{"blue", 0.1, 0.2, 0.9, 0.5}, x, y}; }

TEST(Targets, SelectTakesTheHeadAndUpdateTicksOffOrRequeues) {
  FakeField f({red(5, 0), blue(5, 2)});
  auto& select = f.add("SelectCurrentTarget");
  f.net->activate(select);
  ASSERT_TRUE(f.runUntilEnded(select, 1));
  EXPECT_EQ(select.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_EQ(f.targets.current->get().name, "red");
  // Not analysed: to the end of the list; blue is the head now.
  InstanceConfig c;
  c.id = "update1";
  auto& update = f.add("UpdateTargetList", c);
  f.net->activate(update);
  ASSERT_TRUE(f.runUntilEnded(update, 1));
  EXPECT_EQ(f.targets.list->get().targets.front().spec.name, "blue");
  EXPECT_EQ(*f.targets.list->field("head")->asString(), "blue");
  // Analysed: ticked off.
  f.targets.current->set(CurrentTarget{"blue", true, true}, "test", f.clock->now());
  c.id = "update2";
  auto& update2 = f.add("UpdateTargetList", c);
  f.net->activate(update2);
  ASSERT_TRUE(f.runUntilEnded(update2, 1));
  EXPECT_EQ(f.targets.list->get().analysed(), 1u);
  EXPECT_EQ(f.targets.list->get().head()->spec.name, "red");
  // The list's fields name its targets (what RED_TARGET binds).
  EXPECT_EQ(*f.targets.list->field("red")->asString(), "red");
  EXPECT_FALSE(f.targets.list->field("green").has_value());
}

TEST(Targets, SelectFailsWhenEveryTargetIsAnalysed) {
  FakeField f({});
  auto& select = f.add("SelectCurrentTarget");
  f.net->activate(select);
  ASSERT_TRUE(f.runUntilEnded(select, 1));
  EXPECT_EQ(select.status().lifecycle, BehaviourState::Failed);
}

// LookForTargets (added as a supporting behaviour in a mission) on the
// synthetic camera: the bearing and the stereo range of known geometry.
TEST(Targets, LookForTargetsMeasuresBearingAndStereoRange) {
  FakeField f({red(4.0, 1.0), blue(6.0, -8.0)});  // blue is out of view
  auto& look = f.add("LookForTargets");
  f.net->activate(look);
  // No target worked on: no vision at all.
  for (int k = 0; k < 30; ++k) f.step();
  EXPECT_EQ(f.targets.sightings->get().frame, 0);
  EXPECT_EQ(f.targets.sightings->version(), 0u);
  f.targets.current->set(CurrentTarget{"red", false, false}, "test", f.clock->now());
  for (int k = 0; k < 30; ++k) f.step();
  const TargetSightings s = f.targets.sightings->get();
  ASSERT_GT(s.frame, 0);
  const Sighting* r = s.find("red");
  ASSERT_NE(r, nullptr);
  ASSERT_TRUE(r->seen);
  EXPECT_NEAR(r->bearing, std::atan2(1.0, 4.0), 1.0 * kDeg);
  ASSERT_TRUE(r->ranged);
  // The disc is drawn at the centre's depth: the range is that depth (to
  // within the disparity's quantisation) plus the radius the sphere model adds.
  EXPECT_NEAR(r->range, 4.0 + 0.25, 0.25);
  EXPECT_NEAR(r->x, 4.0, 0.4);
  EXPECT_NEAR(r->y, 1.0, 0.2);
  ASSERT_NE(s.find("blue"), nullptr);
  EXPECT_FALSE(s.find("blue")->seen);
  // Analysed: it stops looking.
  f.targets.current->set(CurrentTarget{"red", true, true}, "test", f.clock->now());
  f.step();
  const uint64_t v = f.targets.sightings->version();
  for (int k = 0; k < 30; ++k) f.step();
  EXPECT_EQ(f.targets.sightings->version(), v);
}

TEST(Targets, ScanTurnsTheMastUntilTheTargetIsCentred) {
  FakeField f({red(3.0, 3.0)});  // 45 degrees to the left, out of the 60-degree view
  f.add("LookForTargets");
  f.net->activate(*f.net->instance("LookForTargets"));
  auto& scan = f.add("ScanForTarget", FakeField::naming(f.targets.list, "red"));
  f.net->activate(scan);
  ASSERT_TRUE(f.runUntilEnded(scan, 20));
  EXPECT_EQ(scan.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_NEAR(f.reps.mast_state->get().yaw, 45 * kDeg, 3 * kDeg);
  const CurrentTarget c = f.targets.current->get();
  EXPECT_EQ(c.name, "red");
  EXPECT_TRUE(c.acquired);
}

TEST(Targets, ScanFailsWhenTheTargetIsBehind) {
  FakeField f({red(-4.0, 0.2)});
  f.add("LookForTargets");
  f.net->activate(*f.net->instance("LookForTargets"));
  auto& scan = f.add("ScanForTarget", FakeField::naming(f.targets.list, "red"));
  f.net->activate(scan);
  ASSERT_TRUE(f.runUntilEnded(scan, 30));
  EXPECT_EQ(scan.status().lifecycle, BehaviourState::Failed);
  bool said = false;
  for (const auto& e : f.net->exceptions().since(0))
    said = said || e.what.find("not found") != std::string::npos;
  EXPECT_TRUE(said);
}

// GoToTarget and TrackTarget together (5.5.3's [GoTo, Track) list): the
// rover drives to the target, the mast keeps it in view, both end once it
// is analysed, with its position in the list.
TEST(Targets, GoToAndTrackReachTheTargetAndTickItOff) {
  FakeField f({red(5.0, 1.5)});
  f.add("LookForTargets");
  f.net->activate(*f.net->instance("LookForTargets"));
  f.targets.current->set(CurrentTarget{"red", true, false}, "test", f.clock->now());
  auto& go = f.add("GoToTarget");
  auto& track = f.add("TrackTarget");
  f.net->activate(go);
  f.net->activate(track);
  ASSERT_TRUE(f.runUntilEnded(go, 60));
  EXPECT_EQ(go.status().lifecycle, BehaviourState::Succeeded);
  ASSERT_TRUE(f.runUntilEnded(track, 2));
  EXPECT_EQ(track.status().lifecycle, BehaviourState::Succeeded);
  const Pose2D p = f.reps.pose->get();
  const double left = std::hypot(5.0 - p.x, 1.5 - p.y);
  EXPECT_LT(left, 1.0 + 0.5);  // the default distance, from the camera to the centre
  EXPECT_GT(left, 0.6);
  const TargetList list = f.targets.list->get();
  ASSERT_EQ(list.analysed(), 1u);
  EXPECT_NEAR(list.targets[0].x, 5.0, 0.4);
  EXPECT_NEAR(list.targets[0].y, 1.5, 0.4);
  EXPECT_TRUE(f.targets.current->get().analysed);
  // Nothing drives once it is there.
  f.step();
  EXPECT_EQ(f.reps.locomotor->get().speed, 0.0);
}

// 5.5.5's summation: MaintainSafeDistance adds its offsets to what drives;
// an obstacle on the left turns the rover right and slows it.
TEST(Targets, MaintainSafeDistanceSumsWithTheDrive) {
  FakeField f({});
  InstanceConfig c;
  c.numbers = {0.3};  // m: a config's numbers are SI (the planner converts a mission's 30cm)
  auto& keep = f.add("MaintainSafeDistance", c);
  f.net->activate(keep);
  Proximity p;
  p.readings = {RangeReading{"front_left", 30 * kDeg, 0.4}};
  p.min_range = 0.4;
  p.min_bearing = 30 * kDeg;
  f.reps.locomotor->contribute("driver", Velocity{0.3, 0.0}, f.clock->now());
  f.reps.proximity->set(p, "sonar", f.clock->now());
  f.net->runFor(seconds(0.2));
  const Velocity v = f.reps.locomotor->get();
  EXPECT_LT(v.speed, 0.3);
  EXPECT_LT(v.turn_rate, 0.0);
  // Out of range: nothing added.
  p.readings = {RangeReading{"front_left", 30 * kDeg, 3.0}};
  p.min_range = 3.0;
  f.reps.proximity->set(p, "sonar", f.clock->now());
  f.net->runFor(seconds(0.2));
  EXPECT_DOUBLE_EQ(f.reps.locomotor->get().speed, 0.3);
  EXPECT_DOUBLE_EQ(f.reps.locomotor->get().turn_rate, 0.0);
}

// Summed with a goal straight ahead, pure repulsion stands still in front
// of an obstacle dead ahead (the readings either side of it cancel): the
// field turns to one side and keeps to it, brakes at the distance, and
// slides forward along what is beside the rover.
TEST(Targets, MaintainSafeDistanceGoesRoundWhatIsAhead) {
  FakeField f({});
  InstanceConfig c;
  c.numbers = {0.1};  // m
  auto& keep = f.add("MaintainSafeDistance", c);
  f.net->activate(keep);
  f.reps.locomotor->contribute("driver", Velocity{0.3, 0.0}, f.clock->now());
  // The simulated rover's sonars (sstar_rover.urdf): bearing and position.
  auto sonar = [](const char* name, double range) {
    struct Mount {
      const char* name;
      double bearing, x, y;
    };
    static const Mount kMounts[] = {{"front", 0, 0.15, 0},           {"front_left", 45, 0.1, 0.15},
                                    {"front_right", -45, 0.1, -0.15}, {"left", 90, -0.05, 0.15},
                                    {"right", -90, -0.05, -0.15},     {"rear_left", 135, -0.2, 0.15}};
    for (const Mount& m : kMounts) {
      if (std::string(m.name) == name) return RangeReading{name, m.bearing * kDeg, range, 0.1, 4.0, m.x, m.y};
    }
    throw std::logic_error(name);
  };
  auto see = [&](std::vector<RangeReading> readings) {
    Proximity p;
    p.readings = std::move(readings);
    for (const auto& r : p.readings) p.min_range = std::min(p.min_range, r.range);
    f.reps.proximity->set(p, "sonar", f.clock->now());
    f.net->runFor(seconds(0.2));
    return f.reps.locomotor->get();
  };
  // Dead ahead, symmetric, at the distance: it stops going forward and turns.
  Velocity v = see({sonar("front", 0.1), sonar("front_left", 0.15), sonar("front_right", 0.15)});
  EXPECT_LE(v.speed, 0.0);
  EXPECT_GT(std::abs(v.turn_rate), 0.5);
  const double side = v.turn_rate > 0 ? 1 : -1;
  // Further off but still ahead: the same side (no swinging in front of it),
  // slower.
  v = see({sonar("front", 0.3), sonar("front_left", 0.35), sonar("front_right", 0.35)});
  EXPECT_GT(v.turn_rate * side, 0.0);
  EXPECT_LT(v.speed, 0.3);
  // Once turned, it is beside the rover: forward along it, turning away.
  v = see({sonar(side > 0 ? "right" : "left", 0.2)});
  EXPECT_GT(v.speed, 0.3);
  EXPECT_GT(v.turn_rate * side, 0.0);
  // Behind and to the left: turning left swings the tail away from it.
  v = see({sonar("rear_left", 0.15)});
  EXPECT_GT(v.turn_rate, 0.0);
  // Clear for longer than a second: the side is forgotten. An obstacle ahead
  // nearer on the left is passed on the right, one nearer on the right on the left.
  see({});
  f.net->runFor(seconds(1.5));
  v = see({sonar("front", 0.3), sonar("front_left", 0.25), sonar("front_right", 0.5)});
  EXPECT_LT(v.turn_rate, 0.0);
  see({});
  f.net->runFor(seconds(1.5));
  v = see({sonar("front", 0.3), sonar("front_left", 0.5), sonar("front_right", 0.25)});
  EXPECT_GT(v.turn_rate, 0.0);
}

// 5.5.5's inhibition scheme: AvoidObstacles takes over when an obstacle is
// nearer than its distance, inhibiting GoToTarget until it is clear.
TEST(Targets, AvoidObstaclesInhibitsGoToTarget) {
  FakeField f({red(8.0, 0.0)});
  f.targets.current->set(CurrentTarget{"red", true, false}, "test", f.clock->now());
  auto& go = f.add("GoToTarget");
  InstanceConfig c;
  c.numbers = {0.5};  // m
  auto& avoid = f.add("AvoidObstacles", c);
  f.net->activate(avoid);
  f.net->activate(go);
  f.net->runFor(seconds(0.2));
  EXPECT_EQ(avoid.state(), BehaviourState::Active);
  EXPECT_EQ(go.status().inhibitions, 0u);
  Proximity p;
  p.readings = {RangeReading{"front", 0.0, 0.3}};
  p.min_range = 0.3;
  f.reps.proximity->set(p, "sonar", f.clock->now());
  f.net->runFor(seconds(0.3));
  EXPECT_EQ(avoid.state(), BehaviourState::Running);
  EXPECT_GT(go.status().inhibitions, 0u);
  p.readings = {RangeReading{"front", 0.0, 2.0}};
  p.min_range = 2.0;
  f.reps.proximity->set(p, "sonar", f.clock->now());
  f.net->runFor(seconds(0.5));
  EXPECT_EQ(go.status().inhibitions, 0u);
}

// The symbols: RED_TARGET is the list's field "red", and the compiler
// checks missions that name targets against them.
// Thesis figure 10 from its network file (networks/), no mission: the
// instances chain through the representations they write, for every target
// of the list, each in the figure's order.
TEST(Targets, TheFigure10NetworkAnalysesEveryTargetInTurn) {
  FakeField f({red(5.0, 1.5), blue(4.0, -2.0)});
  mission::Catalog catalog = mission::Catalog::fromRegistry(f.registry);
  addRobotToCatalog(catalog);
  addTargetsToCatalog(catalog, {red(0, 0).spec, blue(0, 0).spec});
  std::ifstream in(SSTAR_MISSION_DIR "/networks/target_tracking_fig10.network.yaml");
  std::stringstream text;
  text << in.rdbuf();
  mission::SourceFile src("fig10", text.str());
  mission::Diagnostics diags(src);
  mission::NetworkFile nf;
  ASSERT_TRUE(mission::loadNetworkFile(src, catalog, nf, diags)) << diags.rendered();
  f.add("LookForTargets");  // the executive's supporting behaviour
  f.net->activate(*f.net->instance("LookForTargets"));
  const mission::Instantiated made = mission::instantiate(nf.plan, *f.net, f.net->addGroup());
  ASSERT_EQ(made.instances.size(), 5u);
  f.net->start();  // arms them
  for (auto* i : made.instances) EXPECT_EQ(i->state(), BehaviourState::Active) << i->id();
  // Nothing starts before the list changes.
  for (int k = 0; k < 20; ++k) f.step();
  for (auto* i : made.instances) EXPECT_EQ(i->state(), BehaviourState::Active) << i->id();
  f.trace.drain();
  f.targets.current->set(CurrentTarget{}, "test", f.clock->now());
  TargetList fresh = f.targets.list->get();
  f.targets.list->set(fresh, "test", f.clock->now());
  auto until = mission::toPredicate(*nf.until, *f.net, "until");
  double t = 0;
  for (; t < 150 && !until->evaluate().holds; t += 0.02) f.step();
  ASSERT_TRUE(until->evaluate().holds) << "not every target was analysed in 150 s";
  EXPECT_EQ(f.targets.list->get().analysed(), 2u);
  f.step();
  EXPECT_EQ(f.targets.current->get().name, "");  // UpdateTargetList was done with the last

  // The starts, in the order they happened.
  std::vector<std::string> starts;
  for (const TraceRecord& r : f.trace.drain()) {
    if (r.kind == TraceEvent::Kind::Transition && r.to == BehaviourState::Running &&
        r.from == BehaviourState::Active && r.instance != "LookForTargets")
      starts.push_back(r.instance);
  }
  // Per target: Select, Scan, then Track and GoTo (in either order: Track
  // starts on the change of the current target, GoTo on the next frame),
  // then Update.
  ASSERT_EQ(starts.size(), 10u) << ::testing::PrintToString(starts);
  for (size_t k = 0; k < 2; ++k) {
    const auto* at = &starts[5 * k];
    EXPECT_EQ(at[0], "SelectCurrentTarget");
    EXPECT_EQ(at[1], "ScanForTarget");
    EXPECT_EQ(std::set<std::string>({at[2], at[3]}),
              std::set<std::string>({"TrackTarget", "GoToTarget"}));
    EXPECT_EQ(at[4], "UpdateTargetList");
  }
  // Each where the world puts it.
  const TargetList list = f.targets.list->get();
  EXPECT_NEAR(list.find("red")->x, 5.0, 0.4);
  EXPECT_NEAR(list.find("red")->y, 1.5, 0.4);
  EXPECT_NEAR(list.find("blue")->x, 4.0, 0.4);
  EXPECT_NEAR(list.find("blue")->y, -2.0, 0.4);
  // Armed again, and nothing drives.
  for (auto* i : made.instances) EXPECT_EQ(i->state(), BehaviourState::Active) << i->id();
  EXPECT_EQ(f.reps.locomotor->get().speed, 0.0);
}

TEST(Targets, TheCatalogHasATargetSymbolPerTarget) {
  BehaviourRegistry registry;
  registerRobotBehaviours(registry);
  registerTargetBehaviours(registry);
  mission::Catalog catalog = mission::Catalog::fromRegistry(registry);
  addRobotToCatalog(catalog);
  addTargetsToCatalog(catalog, targetFieldTargets());
  const mission::SymbolInfo* s = catalog.findSymbol("RED_TARGET");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->representation, kTargetList);
  EXPECT_EQ(s->field, "red");
  mission::SourceFile src("t.sstar",
                          "start while W1 { B_ScanForTargetBehaviour(BLUE_TARGET); "
                          "[ B_GoToTargetBehaviour(BLUE_TARGET), B_TrackTargetBehaviour(BLUE_TARGET) ); "
                          "} ensure ( B_ MaintainSafeDistance(10.0) ) end");
  mission::Diagnostics diags(src);
  mission::CompileResult r = mission::compileMission(src, catalog, diags);
  EXPECT_TRUE(r.ok) << diags.rendered();
  EXPECT_THROW(validateTargets({{"red", 0.9, 0.1, 0.1, 0.5}, {"red", 0, 0, 1, 0.5}}),
               std::invalid_argument);
  EXPECT_THROW(validateTargets({{"9lives", 1, 0, 0, 0.5}}), std::invalid_argument);
  EXPECT_THROW(validateTargets({{"x", 2, 0, 0, 0.5}}), std::invalid_argument);
}

}  // namespace
