// The executive without ROS (executive.h): missions in, replaced, rejected
// and cancelled, on a manual clock with a kinematic rover the test steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sstar_mission/executive.h"

namespace {

using namespace sstar;
using namespace sstar::mission;
using sstar::robot::Pose2D;
using sstar::robot::Velocity;

struct Rig {
  explicit Rig(std::string default_behaviour = "") {
    robot::registerRobotBehaviours(registry);
    ExecutiveOptions o;
    o.clock = clock;
    o.workers = 2;
    o.registry = &registry;
    o.default_behaviour = std::move(default_behaviour);
    o.trace = &trace;
    o.on_mission = [this](const MissionReport& r) { announced.push_back(r); };
    exec = std::make_unique<Executive>(std::move(o));
  }
  void step(double dt = 0.01) {
    exec->network().runFor(seconds(dt));
    const auto& reps = exec->robot();
    const Velocity v = reps.locomotor->get();
    Pose2D p = reps.pose->get();
    p.theta = std::remainder(p.theta + v.turn_rate * dt, 2 * M_PI);
    p.x += v.speed * std::cos(p.theta) * dt;
    p.y += v.speed * std::sin(p.theta) * dt;
    reps.pose->set(p, "world", clock->now());
    exec->poll();
  }
  void run(double seconds_) {
    for (double t = 0; t < seconds_; t += 0.01) step();
  }
  bool runUntil(MissionState s, double limit) {
    for (double t = 0; t < limit; t += 0.01) {
      if (exec->report().state == s) return true;
      step();
    }
    return exec->report().state == s;
  }
  std::vector<std::string> traceLines() const {
    std::vector<std::string> out;
    std::istringstream in(trace.str());
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
  size_t count(const std::string& needle) const {
    size_t n = 0;
    for (const auto& l : traceLines()) n += l.find(needle) != std::string::npos;
    return n;
  }

  BehaviourRegistry registry;
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  std::ostringstream trace;
  std::vector<MissionReport> announced;
  std::unique_ptr<Executive> exec;
};

TEST(Executive, SupportingAndDefaultBehavioursRunWithoutAMission) {
  Rig rig;
  ASSERT_NE(rig.exec->defaultBehaviour(), nullptr);
  EXPECT_EQ(rig.exec->defaultBehaviour()->behaviour(), "Wander");
  auto* collide = rig.exec->network().instance("executive/Collide");
  ASSERT_NE(collide, nullptr);
  EXPECT_EQ(collide->state(), BehaviourState::Active);  // armed
  EXPECT_EQ(rig.exec->report().state, MissionState::Idle);
}

TEST(Executive, AMissionRunsToCompletionAndIsTraced) {
  Rig rig;
  MissionReport r = rig.exec->submit("square", "start move forward (1); turn (90) end");
  ASSERT_EQ(r.state, MissionState::Running) << r.diagnostics_text;
  EXPECT_EQ(r.mission_id, 1u);
  EXPECT_EQ(r.instances_total, 2u);
  // The default behaviour stops while the mission runs.
  rig.step();
  EXPECT_TRUE(rig.exec->defaultBehaviour()->status().ended());
  rig.run(0.5);
  r = rig.exec->report();
  ASSERT_EQ(r.running.size(), 1u);
  EXPECT_EQ(r.running[0], "MoveForward");
  ASSERT_TRUE(rig.runUntil(MissionState::Succeeded, 30));
  r = rig.exec->report();
  EXPECT_EQ(r.instances_ended, 2u);
  EXPECT_DOUBLE_EQ(r.progress(), 1.0);
  EXPECT_NEAR(rig.exec->robot().pose->get().x, 1.0, 0.02);
  // Wander resumes once the mission is over.
  rig.step();
  EXPECT_FALSE(rig.exec->defaultBehaviour()->status().ended());

  EXPECT_EQ(rig.count("\"event\":\"mission\",\"mission_id\":1,\"name\":\"square\",\"state\":\"running\""), 1u);
  EXPECT_EQ(rig.count("\"state\":\"succeeded\""), 1u);
  EXPECT_GE(rig.count("\"mission_id\":1,\"instance\":\"MoveForward\""), 2u);
  // Sequence numbers are contiguous.
  const auto lines = rig.traceLines();
  for (size_t k = 0; k < lines.size(); ++k)
    ASSERT_EQ(lines[k].rfind("{\"seq\":" + std::to_string(k + 1) + ",", 0), 0u) << lines[k];
  ASSERT_GE(rig.announced.size(), 2u);
  EXPECT_EQ(rig.announced.front().state, MissionState::Running);
  EXPECT_EQ(rig.announced.back().state, MissionState::Succeeded);
}

TEST(Executive, AMalformedMissionIsRejectedAndTheRunningOneGoesOn) {
  Rig rig;
  ASSERT_EQ(rig.exec->submit("long", "start move forward (5) end").state, MissionState::Running);
  rig.run(1.0);
  const size_t before = rig.traceLines().size();
  MissionReport bad = rig.exec->submit("bad", "start move forwrd (1) end", "bad.sstar");
  EXPECT_EQ(bad.state, MissionState::Rejected);
  EXPECT_EQ(bad.mission_id, 2u);
  ASSERT_FALSE(bad.diagnostics.empty());
  EXPECT_EQ(bad.diagnostics[0].file, "bad.sstar");
  EXPECT_EQ(bad.diagnostics[0].line, 1u);
  EXPECT_EQ(bad.diagnostics[0].column, 7u);
  EXPECT_EQ(bad.diagnostics[0].source_line, "start move forwrd (1) end");
  EXPECT_NE(bad.diagnostics_text.find("bad.sstar:1:7: error:"), std::string::npos)
      << bad.diagnostics_text;
  EXPECT_NE(bad.diagnostics_text.find("did you mean"), std::string::npos) << bad.diagnostics_text;
  // The running mission is untouched and keeps being traced.
  MissionReport r = rig.exec->report();
  EXPECT_EQ(r.mission_id, 1u);
  EXPECT_EQ(r.state, MissionState::Running);
  ASSERT_TRUE(rig.runUntil(MissionState::Succeeded, 60));
  EXPECT_EQ(rig.exec->report().mission_id, 1u);
  EXPECT_NEAR(rig.exec->robot().pose->get().x, 5.0, 0.03);
  // Its trace went on after the rejection (the line at `before`).
  const auto lines = rig.traceLines();
  ASSERT_GT(lines.size(), before + 1);
  EXPECT_NE(lines[before].find("\"state\":\"rejected\""), std::string::npos) << lines[before];
  bool ended = false;
  for (size_t k = before + 1; k < lines.size(); ++k)
    ended = ended || lines[k].find("\"mission_id\":1,\"instance\":\"MoveForward\",\"behaviour\":\"MoveForward\",\"from\":\"running\",\"to\":\"succeeded\"") != std::string::npos;
  EXPECT_TRUE(ended);
}

TEST(Executive, AReplacedMissionLeavesNoInhibitionHeldAndTheReflexesKeepRunning) {
  Rig rig;
  // W prohibits Collide while it runs: Collide's counter is 1.
  ASSERT_EQ(rig.exec->submit("hold", "while W { move forward (10); } ensure (!Collide()) start W end")
                .state,
            MissionState::Running)
      << rig.exec->report().diagnostics_text;
  rig.run(0.5);
  auto* collide = rig.exec->network().instance("executive/Collide");
  ASSERT_NE(collide, nullptr);
  EXPECT_EQ(collide->status().inhibitions, 1u);
  EXPECT_EQ(collide->state(), BehaviourState::Inhibited);
  const size_t instances_before = rig.exec->network().instances().size();

  // The next mission inhibits nothing: every counter must be back at zero.
  MissionReport next = rig.exec->submit("next", "start wait (2) end");
  ASSERT_EQ(next.state, MissionState::Running);
  EXPECT_EQ(next.mission_id, 2u);
  // The first mission ended preempted and its instances went.
  bool preempted = false;
  for (const auto& a : rig.announced)
    preempted = preempted || (a.mission_id == 1 && a.state == MissionState::Preempted);
  EXPECT_TRUE(preempted);
  EXPECT_EQ(rig.exec->network().instance("W/MoveForward"), nullptr);
  EXPECT_LT(rig.exec->network().instances().size(), instances_before);
  // Collide is free again and still armed: a bump starts it.
  EXPECT_EQ(collide->status().inhibitions, 0u);
  EXPECT_EQ(collide->state(), BehaviourState::Active);
  for (auto* inst : rig.exec->network().instances()) EXPECT_EQ(inst->status().inhibitions, 0u) << inst->id();
  robot::Contact c;
  c.contact = true;
  rig.exec->robot().collision->set(c, "world", rig.clock->now());
  rig.step();
  EXPECT_EQ(collide->state(), BehaviourState::Running);
  // The trace says the old instances stopped, as the old mission's.
  EXPECT_GE(rig.count("\"mission_id\":1,\"instance\":\"W/MoveForward\",\"behaviour\":\"MoveForward\",\"from\":\"running\",\"to\":\"succeeded\""), 1u);
  ASSERT_TRUE(rig.runUntil(MissionState::Succeeded, 30));
}

TEST(Executive, ManyReplacementsDoNotGrowTheNetwork) {
  Rig rig;
  size_t instances = 0, reps = 0;
  for (int k = 0; k < 30; ++k) {
    ASSERT_EQ(rig.exec->submit("m", "start move forward (1); turn (45); wait (2) end").state,
              MissionState::Running);
    rig.run(0.05);
    if (k == 1) {
      instances = rig.exec->network().instances().size();
      reps = rig.exec->network().representations().size();
    }
  }
  EXPECT_EQ(rig.exec->network().instances().size(), instances);
  EXPECT_EQ(rig.exec->network().representations().size(), reps);
}

TEST(Executive, CancelPreemptsAndTheDefaultBehaviourResumes) {
  Rig rig;
  ASSERT_EQ(rig.exec->submit("m", "start move forward (10) end").state, MissionState::Running);
  rig.run(1.0);
  rig.exec->cancel(MissionState::Preempted, "cancelled");
  MissionReport r = rig.exec->report();
  EXPECT_EQ(r.state, MissionState::Preempted);
  EXPECT_EQ(r.message, "cancelled");
  EXPECT_TRUE(r.running.empty());
  rig.step();
  const auto s = rig.exec->defaultBehaviour()->status().lifecycle;
  EXPECT_TRUE(s == BehaviourState::Active || s == BehaviourState::Running);
  EXPECT_EQ(rig.exec->robot().locomotor->contributors() <= 1u, true);  // Wander at most
  EXPECT_EQ(rig.count("\"state\":\"preempted\""), 1u);
}

TEST(Executive, PhasesAndWhilesAroundWhatRuns) {
  Rig rig("-");
  ASSERT_EQ(rig.exec->submit("p",
                             "phase GO { move forward (3); }\n"
                             "while W { GO } ensure ()\n"
                             "start W end")
                .state,
            MissionState::Running)
      << rig.exec->report().diagnostics_text;
  rig.run(0.5);
  MissionReport r = rig.exec->report();
  ASSERT_EQ(r.running.size(), 1u);
  ASSERT_EQ(r.whiles.size(), 1u);
  EXPECT_EQ(r.whiles[0], "W");
  ASSERT_EQ(r.phases.size(), 1u);
  EXPECT_EQ(r.phases[0], "W/GO");
}

TEST(Executive, ExecutiveExceptionsBelongToTheRunningMission) {
  Rig rig;
  ASSERT_EQ(rig.exec->submit("m", "start move forward (10) end").state, MissionState::Running);
  rig.step();
  rig.exec->raise(ExceptionKind::RuntimeError, "executive/Pose", "sensor 'Pose' is stale",
                  {{"silent", 1.5}});
  rig.step();
  ASSERT_EQ(rig.exec->missionExceptions().size(), 1u);
  EXPECT_EQ(rig.exec->missionExceptions()[0].source, "executive/Pose");
  EXPECT_EQ(rig.exec->report().exceptions, 1u);
  EXPECT_EQ(rig.count("\"event\":\"exception\",\"mission_id\":1"), 1u);
}

TEST(Executive, AMissionNeedingARepresentationTheRobotLacksIsRejected) {
  Rig rig;
  // A representation the robot does not have.
  MissionReport r = rig.exec->submit("m", "start move forward (A) end");
  EXPECT_EQ(r.state, MissionState::Rejected);
  EXPECT_EQ(rig.exec->report().state, MissionState::Rejected);
}

// The executive's own instances have ids of their own, so a mission may
// name the default and the supporting behaviours (figure 8 as a mission).
TEST(Executive, AMissionMayNameTheExecutivesOwnBehaviours) {
  Rig rig;
  EXPECT_EQ(rig.exec->defaultBehaviour()->id(), "executive/Wander");
  MissionReport r = rig.exec->submit("fig8", "start Wander() ends with Wait(2s) end");
  ASSERT_EQ(r.state, MissionState::Running) << r.diagnostics_text;
  ASSERT_NE(rig.exec->network().instance("Wander"), nullptr);
  ASSERT_TRUE(rig.runUntil(MissionState::Succeeded, 10));
  rig.step();
  EXPECT_FALSE(rig.exec->defaultBehaviour()->status().ended());  // activated again

  // Only a top-level phase called `executive` can make one of those ids:
  // the mission is rejected before the running one is touched.
  ASSERT_EQ(rig.exec->submit("long", "start wait (30) end").state, MissionState::Running);
  r = rig.exec->submit("clash", "phase executive { Collide() } start executive end");
  EXPECT_EQ(r.state, MissionState::Rejected);
  EXPECT_NE(r.diagnostics_text.find("instance id 'executive/Collide' is taken by one of the "
                                    "executive's own behaviours"),
            std::string::npos)
      << r.diagnostics_text;
  rig.step();
  EXPECT_EQ(rig.exec->report().name, "long");
  EXPECT_EQ(rig.exec->report().state, MissionState::Running);
}

// A network file (network_file.h) in a mission's place: the default
// behaviour stops while it runs, `until` ends it, and it is reported and
// traced as a mission.
TEST(Executive, ANetworkFileRunsUntilItsConditionHolds) {
  Rig rig;
  const std::string text =
      "version: 1\nname: ahead\ninstances:\n"
      "  - {behaviour: MoveForward, arguments: {distance: 2}, reactive: false, start: immediate}\n"
      "until: Pose.x >= 0.5\n";
  MissionReport r = rig.exec->submitNetwork("", text, "ahead.network.yaml");
  ASSERT_EQ(r.state, MissionState::Running) << r.diagnostics_text;
  EXPECT_EQ(r.name, "ahead");
  EXPECT_EQ(r.instances_total, 1u);
  rig.step();
  EXPECT_TRUE(rig.exec->defaultBehaviour()->status().ended());
  rig.run(0.5);
  r = rig.exec->report();
  ASSERT_EQ(r.running, std::vector<std::string>{"MoveForward"});
  ASSERT_TRUE(rig.runUntil(MissionState::Succeeded, 20));
  r = rig.exec->report();
  EXPECT_EQ(r.message, "until Pose.x >= 0.5");
  // Ended there: MoveForward stopped with the network, well short of 2 m.
  const double x = rig.exec->robot().pose->get().x;
  EXPECT_GE(x, 0.5);
  EXPECT_LT(x, 0.6);
  EXPECT_EQ(rig.exec->network().instance("MoveForward"), nullptr);
  rig.step();
  EXPECT_FALSE(rig.exec->defaultBehaviour()->status().ended());  // Wander resumes
  EXPECT_EQ(rig.count("\"mission_id\":1,\"name\":\"ahead\",\"state\":\"succeeded\""), 1u);
  EXPECT_GE(rig.count("\"mission_id\":1,\"instance\":\"MoveForward\""), 2u);
}

TEST(Executive, ANetworkFileThatDoesNotLoadIsRejectedAndTheRunningOneGoesOn) {
  Rig rig;
  ASSERT_EQ(rig.exec->submit("long", "start wait (30) end").state, MissionState::Running);
  MissionReport r = rig.exec->submitNetwork("bad", "version: 1\ninstances:\n  - {behaviour: Wiat}\n",
                                            "bad.network.yaml");
  EXPECT_EQ(r.state, MissionState::Rejected);
  ASSERT_FALSE(r.diagnostics.empty());
  EXPECT_EQ(r.diagnostics[0].line, 3u);
  EXPECT_EQ(r.diagnostics[0].column, 17u);
  EXPECT_NE(r.diagnostics_text.find("bad.network.yaml:3:17: error: unknown behaviour 'Wiat'"),
            std::string::npos)
      << r.diagnostics_text;
  // Loads, but the executive cannot initialise that.
  r = rig.exec->submitNetwork("init", "version: 1\ninstances: [{behaviour: Wait}]\ninitialise: [Pose]\n");
  EXPECT_EQ(r.state, MissionState::Rejected);
  EXPECT_NE(r.diagnostics_text.find("cannot initialise 'Pose'"), std::string::npos) << r.diagnostics_text;
  // Takes an id of the executive's own.
  r = rig.exec->submitNetwork("id", "version: 1\ninstances: [{behaviour: Wait, id: executive/Wander}]\n");
  EXPECT_EQ(r.state, MissionState::Rejected);
  rig.step();
  EXPECT_EQ(rig.exec->report().name, "long");
  EXPECT_EQ(rig.exec->report().state, MissionState::Running);
  // A mission replaces a network as it would a mission.
  r = rig.exec->submitNetwork("net", "version: 1\ninstances: [{behaviour: Wait, reactive: false, "
                                     "start: immediate, arguments: {duration: 30}}]\n");
  ASSERT_EQ(r.state, MissionState::Running) << r.diagnostics_text;
  rig.run(0.1);
  ASSERT_EQ(rig.exec->submit("after", "start wait (1) end").state, MissionState::Running);
  bool preempted = false;
  for (const auto& a : rig.announced)
    preempted = preempted || (a.name == "net" && a.state == MissionState::Preempted);
  EXPECT_TRUE(preempted);
}

// Figure 11 names Collide, which the executive runs already (5.3): its own
// instance serves, and a warning says so.
TEST(Executive, ANetworkNamingASupportingBehaviourSharesTheExecutivesInstance) {
  Rig rig;
  const size_t before = rig.exec->network().instances().size();
  MissionReport r = rig.exec->submitNetwork(
      "", "version: 1\nname: n\ninstances: [{behaviour: Collide}, {behaviour: Wait, id: w}]\n");
  ASSERT_EQ(r.state, MissionState::Running) << r.diagnostics_text;
  EXPECT_EQ(r.instances_total, 1u);
  EXPECT_EQ(rig.exec->network().instances().size(), before + 1);
  EXPECT_EQ(rig.exec->network().instancesOf("Collide").size(), 1u);
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].severity, Severity::Warning);
  EXPECT_NE(r.diagnostics[0].message.find("'executive/Collide'"), std::string::npos)
      << r.diagnostics[0].message;
  // Without `until` it runs until replaced or cancelled.
  rig.run(2.0);
  EXPECT_EQ(rig.exec->report().state, MissionState::Running);
  rig.exec->cancel(MissionState::Preempted, "enough");
  EXPECT_EQ(rig.exec->report().state, MissionState::Preempted);
}

}  // namespace

#include "sstar_mission/watchdog.h"

namespace {

TEST(SensorWatchdog, ASensorGoesStaleWhenSilentAndFreshWithItsNextMessage) {
  using sstar::mission::SensorWatchdog;
  SensorWatchdog w;
  w.watch("Pose", seconds(1.0), seconds(10));
  w.watch("Camera", Duration(0), seconds(10));  // not watched
  EXPECT_TRUE(w.check(seconds(10.9)).empty());
  w.fed("Pose", seconds(10.5));
  EXPECT_TRUE(w.check(seconds(11.4)).empty());
  auto c = w.check(seconds(11.6));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "Pose");
  EXPECT_TRUE(c[0].stale);
  EXPECT_EQ(c[0].silent, seconds(1.1));
  EXPECT_TRUE(w.anyStale());
  EXPECT_TRUE(w.check(seconds(20)).empty());  // reported once
  w.fed("Pose", seconds(20.1));
  EXPECT_FALSE(w.anyStale());
  c = w.check(seconds(20.2));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].stale);
  EXPECT_EQ(w.staleSensors(), std::vector<std::string>{});
  w.fed("Unknown", seconds(21));  // ignored
}

TEST(SensorWatchdog, WithoutAStartTimeTheFirstMessageIsDueFromStartOrTheFirstMessage) {
  using sstar::mission::SensorWatchdog;
  SensorWatchdog w;
  w.watch("CollisionSensor", seconds(1.0), std::nullopt);
  w.watch("Pose", seconds(1.0), std::nullopt);
  w.watch("MastState", seconds(1.0), seconds(10));  // due from 10 s
  EXPECT_TRUE(w.waiting("CollisionSensor"));
  EXPECT_FALSE(w.waiting("MastState"));
  EXPECT_FALSE(w.waiting("Unknown"));
  // A clock that has run for a while: nothing is due yet but MastState.
  auto c = w.check(seconds(100));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "MastState");
  EXPECT_EQ(w.staleSensors(), std::vector<std::string>{"MastState"});
  // CollisionSensor's publisher connects at 100 s; Pose's first message comes at 100.2 s.
  w.start("CollisionSensor", seconds(100));
  w.fed("Pose", seconds(100.2));
  EXPECT_FALSE(w.waiting("CollisionSensor"));
  EXPECT_FALSE(w.waiting("Pose"));
  EXPECT_TRUE(w.check(seconds(101)).empty());
  c = w.check(seconds(101.1));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "CollisionSensor");
  EXPECT_EQ(c[0].silent, seconds(1.1));
  c = w.check(seconds(101.3));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].name, "Pose");
  EXPECT_EQ(c[0].silent, seconds(1.1));
  EXPECT_EQ(w.staleSensors(), (std::vector<std::string>{"CollisionSensor", "Pose", "MastState"}));
  // A start after the count has begun changes nothing.
  SensorWatchdog v;
  v.watch("Pose", seconds(1.0), seconds(10));
  v.start("Pose", seconds(10.8));
  EXPECT_EQ(v.check(seconds(11.1)).size(), 1u);
  v.watch("Odometry", seconds(1.0), std::nullopt);
  v.fed("Odometry", seconds(20));
  v.start("Odometry", seconds(20.8));
  EXPECT_EQ(v.check(seconds(21.1)).size(), 1u);
}

}  // namespace
