// Missions compiled, planned and run on a real sstar_core network on a manual
// clock: the meaning of every connector (DESIGN 3.1) and of while-ensure
// (3.2) as the executive enforces it, exact to the dispatch instant; the
// supporting and default behaviours (5.3); and the pseudo-behaviour removal
// (5.2.2) with the same observable ordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "sstar_core/network.h"
#include "sstar_mission/compile.h"
#include "sstar_mission/netplan.h"

namespace sstar::mission {
namespace {

using sstar::BehaviourManifest;
using sstar::BehaviourState;
using sstar::CycleContext;
using sstar::CycleResult;
using sstar::PureBehaviour;

/// Terminating: ends `duration` seconds (parameter, unit s) after its start.
class Timed : public PureBehaviour {
 public:
  static BehaviourManifest make(const char* name, double default_s, bool estimate) {
    BehaviourManifest m;
    m.name = name;
    m.inputs = {sstar::SlotSpec{"duration", "number", "", false, ""}};
    m.params = {sstar::ParamSpec{"duration", "duration", sstar::kNumberArg, "s", default_s, ""}};
    m.termination = sstar::Termination::Terminating;
    m.period = sstar::seconds(0.05);
    if (estimate) m.duration_estimate = sstar::seconds(default_s);
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) start_ = ctx.now();
    return ctx.now() - start_ >= sstar::seconds(ctx.number(0)) - sstar::Duration(1000)
               ? CycleResult::Succeeded
               : CycleResult::Continue;
  }

 private:
  sstar::Time start_{0};
};

/// Continuous: runs until stopped.
class Forever : public PureBehaviour {
 public:
  static BehaviourManifest make(const char* name, bool reactive = false) {
    BehaviourManifest m;
    m.name = name;
    m.termination = sstar::Termination::Continuous;
    m.reactive = reactive;
    if (reactive) {
      m.start_mode = sstar::StartMode::OnTrigger;
      m.inputs = {sstar::SlotSpec{"bump", "number", "Bumper", true, ""}};
    }
    return m;
  }
  CycleResult cycle(CycleContext&) override { return CycleResult::Continue; }
};

struct World {
  World() {
    auto timed = [](const BehaviourManifest& m) {
      return [](const sstar::InstanceConfig&) { return std::make_unique<Timed>(); };
    };
    for (auto m : {Timed::make("T", 1.0, false), Timed::make("Short", 1.0, true),
                   Timed::make("Long", 3.0, true)}) {
      registry.add(m, timed(m));
    }
    for (auto m : {Forever::make("F"), Forever::make("G"), Forever::make("Idle"),
                   Forever::make("Guard", true)}) {
      registry.add(m, [](const sstar::InstanceConfig&) { return std::make_unique<Forever>(); });
    }
    catalog = Catalog::fromRegistry(registry);
    RepresentationInfo level;
    level.name = "Level";
    level.type = "number";
    level.fields = {FieldInfo{"value", "double", "m", ""}};
    catalog.addRepresentation(level);
    RepresentationInfo bumper;
    bumper.name = "Bumper";
    bumper.type = "number";
    bumper.role = RepresentationRole::Sensor;
    catalog.addRepresentation(bumper);
  }
  sstar::BehaviourRegistry registry;
  Catalog catalog;
};

struct Event {
  double t;
  std::string id;
  BehaviourState to;
  bool operator<(const Event& o) const {
    return std::tie(t, id, to) < std::tie(o.t, o.id, o.to);
  }
  bool operator==(const Event& o) const { return t == o.t && id == o.id && to == o.to; }
};

struct MissionRun {
  /// `consume_plan`: built by instantiate(NetworkPlan&&) from a copy of the plan.
  explicit MissionRun(const std::string& text, PlanOptions options = {}, double until = 30,
               std::string default_behaviour = "", bool consume_plan = false) {
    world.catalog.default_behaviour = std::move(default_behaviour);
    SourceFile source("t.sstar", text);
    Diagnostics diags(source);
    CompileResult r = compileMission(source, world.catalog, diags);
    if (!r.ok) {
      ADD_FAILURE() << diags.rendered();
      return;
    }
    plan = planNetwork(r.graph, world.catalog, options);
    graph = std::move(r.graph);
    sstar::NetworkOptions o;
    o.clock = clock;
    o.registry = &world.registry;
    o.trace = &trace;
    o.workers = 1;
    net = std::make_unique<sstar::Network>(o);
    level = net->add<double>("Level", 5.0);
    net->add<double>("Bumper", 0.0);
    made = consume_plan ? instantiate(NetworkPlan(plan), *net) : instantiate(plan, *net);
    net->start();
    if (auto* d = made.find("Idle")) net->activate(*d);
    net->runUntil(sstar::seconds(0.5));
    net->activate(*made.start);
    net->runUntil(sstar::seconds(0.5 + until));
    for (const auto& rec : trace.drain()) {
      if (rec.kind == sstar::TraceEvent::Kind::Exception) {
        exceptions.push_back(rec.exception);
        continue;
      }
      events.push_back({sstar::toSeconds(rec.time) - 0.5, rec.instance, rec.to});
    }
  }
  /// Time of the first transition of `id` into `state` (mission time), or -1.
  double when(const std::string& id, BehaviourState state) const {
    for (const auto& e : events) {
      if (e.id == id && e.to == state) return e.t;
    }
    return -1;
  }
  double started(const std::string& id) const { return when(id, BehaviourState::Running); }
  double ended(const std::string& id) const { return when(id, BehaviourState::Succeeded); }
  bool stopped(const std::string& id) const {
    auto* i = net->instance(id);
    return i != nullptr && i->status().stopped;
  }
  size_t violations(const std::string& source) const {
    return std::count_if(exceptions.begin(), exceptions.end(), [&](const auto& e) {
      return e.kind == sstar::ExceptionKind::TemporalViolation && e.source == source;
    });
  }
  /// What an observer sees: the transitions of the mission's own behaviours
  /// (not the Start/End pseudo-behaviours or cancel markers), by time.
  std::vector<Event> observable() const {
    std::vector<Event> out;
    for (const auto& e : events) {
      const PlanInstance* pi = plan.find(e.id);
      if (pi == nullptr || pi->role == PlanInstance::Role::Pseudo ||
          pi->role == PlanInstance::Role::Cancel)
        continue;
      out.push_back(e);
    }
    std::stable_sort(out.begin(), out.end());
    return out;
  }

  World world;
  std::shared_ptr<sstar::ManualClock> clock = std::make_shared<sstar::ManualClock>();
  sstar::TraceBuffer trace;
  std::unique_ptr<sstar::Network> net;
  std::shared_ptr<sstar::TypedRepresentation<double>> level;
  ir::Graph graph;
  NetworkPlan plan;
  Instantiated made;
  std::vector<Event> events;
  std::vector<sstar::ExceptionRecord> exceptions;
};

constexpr double kTol = 1e-6;

// A ; B   e(A) <= s(B): B starts the instant A ends; the mission ends with B.
TEST(NetPlan, SequenceStartsEachStepWhenThePreviousEnds) {
  MissionRun r("start T(1); T(2s); T(500ms) end");
  EXPECT_NEAR(r.started("T_1"), 0, kTol);
  EXPECT_NEAR(r.ended("T_1"), 1, kTol);
  EXPECT_NEAR(r.started("T_2"), 1, kTol);
  EXPECT_NEAR(r.ended("T_2"), 3, kTol);
  EXPECT_NEAR(r.started("T_3"), 3, kTol);
  EXPECT_NEAR(r.ended("end"), 3.5, kTol);
}

// A starts with B   s(A) = s(B); the next step waits for both (a join).
TEST(NetPlan, StartsWithSharesTheInstantAndTheNextStepJoins) {
  MissionRun r("start T(1) starts with T(2); T(0.5) end");
  EXPECT_NEAR(r.started("T_1"), 0, kTol);
  EXPECT_NEAR(r.started("T_2"), 0, kTol);
  EXPECT_NEAR(r.started("T_3"), 2, kTol);
}

// A within B: A starts once B runs; B (continuous) is stopped when A ends.
TEST(NetPlan, WithinStopsTheContinuousReference) {
  MissionRun r("start T(1) within F(); T(0.5) end");
  EXPECT_NEAR(r.started("F"), 0, kTol);
  EXPECT_NEAR(r.started("T_1"), 0, kTol);
  EXPECT_NEAR(r.ended("F"), 1, kTol);
  EXPECT_TRUE(r.stopped("F"));
  EXPECT_NEAR(r.started("T_2"), 1, kTol);
  EXPECT_EQ(r.violations("T_1"), 0u);
}

// A within B where B ends first: a temporal violation, never silent.
TEST(NetPlan, WithinViolationWhenTheReferenceEndsFirst) {
  MissionRun r("start T(2) within T(1) end");
  EXPECT_NEAR(r.ended("T_2"), 1, kTol);
  EXPECT_NEAR(r.ended("T_1"), 2, kTol);
  EXPECT_EQ(r.violations("T_1"), 1u);
}

// A during B: s(B) <= s(A) <= e(B); A may outlive B.
TEST(NetPlan, DuringMayOutliveTheReference) {
  MissionRun r("start T(3) during T(1); T(0.1) end");
  EXPECT_NEAR(r.started("T_1"), 0, kTol);
  EXPECT_NEAR(r.ended("T_2"), 1, kTol);
  EXPECT_NEAR(r.ended("T_1"), 3, kTol);
  EXPECT_NEAR(r.started("T_3"), 3, kTol);
  EXPECT_TRUE(r.exceptions.empty());
}

// A starts after t B: s(A) = e(B) + t exactly; default t = 0.
TEST(NetPlan, StartsAfterWaitsTheDelay) {
  MissionRun r("start T(1) starts after 2s T(0.5); T(1) starts after T(1) end");
  EXPECT_NEAR(r.ended("T_2"), 0.5, kTol);
  EXPECT_NEAR(r.started("T_1"), 2.5, kTol);
  EXPECT_NEAR(r.ended("T_1"), 3.5, kTol);
  EXPECT_NEAR(r.started("T_4"), 3.5, kTol);
  EXPECT_NEAR(r.started("T_3"), 4.5, kTol);
}

// A ends with B: A is stopped when B ends; A ending first is a violation.
TEST(NetPlan, EndsWithStopsAAndFlagsAnEarlyEnd) {
  MissionRun r("start F() ends with T(2); T(1) ends with T(3) end");
  EXPECT_NEAR(r.started("F"), 0, kTol);
  EXPECT_NEAR(r.ended("F"), 2, kTol);
  EXPECT_TRUE(r.stopped("F"));
  EXPECT_EQ(r.violations("T_1"), 0u);
  EXPECT_NEAR(r.started("T_2"), 2, kTol);
  EXPECT_NEAR(r.ended("T_2"), 3, kTol);
  EXPECT_EQ(r.violations("T_3"), 1u);  // T(1) ended before its reference T(3)
}

// A ends during B: started together; A stopped if B ends first.
TEST(NetPlan, EndsDuringStopsAWhenBEnds) {
  MissionRun r("start F() ends during T(2) end");
  EXPECT_NEAR(r.started("F"), 0, kTol);
  EXPECT_NEAR(r.ended("F"), 2, kTol);
  EXPECT_TRUE(r.stopped("F"));
  EXPECT_TRUE(r.exceptions.empty());
}

// [b1, ..., bn): all start together; the list ends with its last member.
TEST(NetPlan, StartAlignedList) {
  MissionRun r("start [T(1), T(2), T(0.5)); T(0.1) end");
  for (const char* id : {"T_1", "T_2", "T_3"}) EXPECT_NEAR(r.started(id), 0, kTol) << id;
  EXPECT_NEAR(r.started("T_4"), 2, kTol);
}

// (b1, ..., bn]: continuous members stopped when the terminating ones end;
// with duration estimates, starts are staggered to finish together.
TEST(NetPlan, EndAlignedListStopsContinuousMembersAndStaggers) {
  MissionRun r("start (F(), T(1)]; (Long(), Short()] end");
  EXPECT_NEAR(r.ended("F"), 1, kTol);
  EXPECT_TRUE(r.stopped("F"));
  EXPECT_NEAR(r.started("Long"), 1, kTol);
  EXPECT_NEAR(r.started("Short"), 3, kTol);  // 1 + (3 - 1)
  EXPECT_NEAR(r.ended("Long"), 4, kTol);
  EXPECT_NEAR(r.ended("Short"), 4, kTol);
}

// Phases are inlined: two uses are two instances with their own ids.
TEST(NetPlan, PhaseUsesAreDistinctInstances) {
  MissionRun r("phase P { T(1); T(0.5) } start P; P end");
  EXPECT_NEAR(r.started("P_1/T_1"), 0, kTol);
  EXPECT_NEAR(r.started("P_1/T_2"), 1, kTol);
  EXPECT_NEAR(r.started("P_2/T_1"), 1.5, kTol);
  EXPECT_NEAR(r.ended("P_2/T_2"), 3, kTol);
  EXPECT_NEAR(r.ended("end"), 3, kTol);
}

// Stopping a group: `T(2) within P` stops continuous P when T(2) ends: the
// member running is stopped, the members after it never start, P ends then.
TEST(NetPlan, StoppingAGroupCancelsItsRemainingSteps) {
  MissionRun r("phase P { T(3); T(1); F() } start T(2) within P; T(0.5) end");
  EXPECT_NEAR(r.started("P/T_1"), 0, kTol);
  EXPECT_NEAR(r.ended("P/T_1"), 2, kTol);
  EXPECT_TRUE(r.stopped("P/T_1"));
  EXPECT_LT(r.started("P/T_2"), 0);
  EXPECT_LT(r.started("P/F"), 0);
  EXPECT_NEAR(r.ended("P/end"), 2, kTol);
  EXPECT_NEAR(r.started("T_2"), 2, kTol);
  EXPECT_TRUE(r.exceptions.empty());
}

// While-ensure: ensure behaviours run for the block, prohibited ones are
// inhibited, the while-ensure behaviour runs alongside and ends with it.
TEST(NetPlan, WhileEnsureBehavioursAndProhibitions) {
  MissionRun r("start while W { T(1); T(1) } ensure (F() && !G()); G() end");
  EXPECT_NEAR(r.started("W"), 0, kTol);
  EXPECT_NEAR(r.started("W/F"), 0, kTol);
  EXPECT_NEAR(r.ended("W/F"), 2, kTol);
  EXPECT_TRUE(r.stopped("W/F"));
  EXPECT_NEAR(r.ended("W"), 2, kTol);
  EXPECT_NEAR(r.started("G"), 2, kTol);
  auto holding = r.net->instance("W")->holding();
  EXPECT_TRUE(holding.empty());  // released when the block ended
  EXPECT_EQ(r.net->instance("G")->status().inhibitions, 0u);
}

TEST(NetPlan, ProhibitedBehaviourIsInhibitedWhileTheBlockRuns) {
  MissionRun r("start G() starts with while W { T(2) } ensure (!G()) end", {}, 1);
  EXPECT_EQ(r.net->instance("G")->status().inhibitions, 1u);
  EXPECT_EQ(r.net->instance("G")->state(), BehaviourState::Inhibited);
}

// The predicate is evaluated every period; each failure is an exception
// record with the block, the predicate and the values.
TEST(NetPlan, PredicateFailuresAreExceptionRecords) {
  MissionRun r("start while W { T(2) } ensure (0.5s Level >= 10) end");
  size_t failures = 0;
  for (const auto& e : r.exceptions) {
    if (e.kind != sstar::ExceptionKind::PredicateFailed) continue;
    ++failures;
    EXPECT_EQ(e.source, "W");
    EXPECT_NE(e.what.find("Level"), std::string::npos) << e.what;
    ASSERT_FALSE(e.values.empty());
  }
  EXPECT_GE(failures, 4u);
  EXPECT_LE(failures, 5u);
  MissionRun ok("start while W { T(2) } ensure (0.5 Level < 10m) end");
  EXPECT_TRUE(ok.exceptions.empty());
}

// Nested blocks: the inner block's while-ensure behaviour inhibits the
// outer one while it runs (its predicate takes precedence).
TEST(NetPlan, InnerPredicateTakesPrecedence) {
  MissionRun r("start while OUT { T(1); while IN { T(1) } ensure (0.1 Level >= 10) ; T(1) } "
        "ensure (0.1 Level >= 100) end");
  size_t outer_during_inner = 0, inner = 0;
  for (const auto& e : r.exceptions) {
    if (e.kind != sstar::ExceptionKind::PredicateFailed) continue;
    double t = sstar::toSeconds(e.stamp) - 0.5;
    if (e.source == "OUT" && t > 1.05 && t < 1.95) ++outer_during_inner;
    if (e.source == "OUT/IN") ++inner;
  }
  EXPECT_EQ(outer_during_inner, 0u);
  EXPECT_GE(inner, 9u);
}

// 5.3: supporting reactive behaviours are added by closure from the sensors;
// the default behaviour stops while the mission runs and resumes after it.
TEST(NetPlan, SupportingAndDefaultBehaviours) {
  MissionRun r("start T(1) end", {}, 3, "Idle");
  ASSERT_NE(r.plan.find("Guard"), nullptr);
  EXPECT_EQ(r.plan.find("Guard")->role, PlanInstance::Role::Supporting);
  EXPECT_NEAR(r.when("Idle", BehaviourState::Succeeded), 0, kTol);  // stopped at the start
  // ... and running again after the mission.
  EXPECT_EQ(r.net->instance("Idle")->state(), BehaviourState::Running);
  EXPECT_NEAR(r.net->instance("Idle")->status().start_time.count() / 1e9 - 0.5, 1, kTol);
}

// What a rule may wait is bounded (sstar::kMaxDelaySeconds, 1e6 s): a
// mission's delays are at most a day, an end-aligned list whose estimates
// differ by more is an error, and where removing a pseudo-behaviour would
// add delays past the bound, it stays; every plan builds.
TEST(NetPlan, DelaysStayWithinWhatARuleMayWait) {
  sstar::BehaviourRegistry registry;
  for (auto m : {Timed::make("Tiny", 1.0, true), Timed::make("Big", 950000.0, true),
                 Timed::make("Huge", 2e6, true), Timed::make("T", 1.0, false)}) {
    registry.add(m, [](const sstar::InstanceConfig&) { return std::make_unique<Timed>(); });
  }
  const Catalog catalog = Catalog::fromRegistry(registry);
  auto compile = [&](const std::string& text, std::string* errors = nullptr) {
    SourceFile source("t.sstar", text);
    Diagnostics diags(source);
    CompileResult r = compileMission(source, catalog, diags);
    if (errors != nullptr) *errors = diags.rendered();
    return r;
  };
  std::string errors;
  EXPECT_FALSE(compile("start Tiny() starts after 86401 T() end", &errors).ok);
  EXPECT_NE(errors.find("the delay of 'starts after' must be at most a day"), std::string::npos)
      << errors;
  EXPECT_TRUE(compile("start Tiny() starts after 1440min T() end").ok);
  // Reported once, though the phase is inlined twice.
  CompileResult huge = compile("phase P { (Tiny(), Huge()] } start P; P end", &errors);
  EXPECT_FALSE(huge.ok);
  const std::string list_error = "their duration estimates differ by more than 1000000 s";
  const size_t first = errors.find(list_error);
  ASSERT_NE(first, std::string::npos) << errors;
  EXPECT_EQ(errors.find(list_error, first + 1), std::string::npos) << errors;

  // P's Start relays a day's delay to Tiny, which the list starts 949999 s
  // later: together more than 1e6 s, so the optimiser keeps the relay.
  CompileResult r = compile("phase P { (Tiny(), Big()] } start P starts after 86400 T() end");
  ASSERT_TRUE(r.ok);
  for (bool optimise : {false, true}) {
    PlanOptions o;
    o.optimise = optimise;
    const NetworkPlan plan = planNetwork(r.graph, catalog, o);
    EXPECT_NE(plan.find("P/start"), nullptr) << optimise;
    for (const auto& rule : plan.rules) EXPECT_LE(rule.delay, sstar::kMaxDelaySeconds);
    sstar::NetworkOptions no;
    no.clock = std::make_shared<sstar::ManualClock>();
    no.registry = &registry;
    no.workers = 1;
    sstar::Network net(no);
    EXPECT_NO_THROW(instantiate(plan, net)) << optimise;
  }
  // With delays that fit, the relay goes (the bound is what keeps it above).
  CompileResult fits = compile("phase P { (Tiny(), Big()] } start P starts after 1min T() end");
  ASSERT_TRUE(fits.ok);
  PlanOptions o;
  o.optimise = true;
  EXPECT_EQ(planNetwork(fits.graph, catalog, o).find("P/start"), nullptr);
}

// 5.2.2: removing the Start/End pseudo-behaviours keeps what an observer sees.
TEST(NetPlan, OptimiseKeepsTheObservableOrdering) {
  const char* missions[] = {
      "start T(1); T(2s); T(500ms) end",
      "start T(1) starts with T(2); T(0.5) end",
      "start T(1) within F(); T(0.5) end",
      "start T(2) within T(1) end",
      "start T(1) starts after 2s T(0.5); T(1) starts after T(1) end",
      "start F() ends with T(2); T(1) ends with T(3) end",
      "start T(1) during T(3); T(0.5) during F(); T(1) end",
      "start F() ends during T(2); T(1) ends during T(3); T(0.5) end",
      "phase P { T(1) during T(2) } start P ends during T(3); T(1) during P end",
      "start (F(), T(1)]; (Long(), Short()] end",
      "phase P { T(1); T(0.5) } phase Q { P; [P, T(0.2)) } start P; Q; P end",
      "phase P { T(3); T(1); F() } start T(2) within P; T(0.5) end",
      "start while W { T(1); T(1) } ensure (F() && !G()); G() end",
      "start while OUT { T(1); while IN { T(1) } ensure (0.1 Level >= 10) ; T(1) } "
      "ensure (0.1 Level >= 100) end",
  };
  for (const char* m : missions) {
    MissionRun plain(m);
    PlanOptions o;
    o.optimise = true;
    MissionRun fast(m, o);
    EXPECT_EQ(plain.observable(), fast.observable()) << m;
    EXPECT_EQ(plain.exceptions.size(), fast.exceptions.size()) << m;
    // Only the mission's own Start and End are kept on purpose.
    size_t relays = std::count_if(plain.plan.instances.begin(), plain.plan.instances.end(),
                                  [&](const PlanInstance& i) {
                                    return i.role == PlanInstance::Role::Pseudo &&
                                           i.id != "start" && i.id != "end";
                                  });
    if (relays > 0) {
      EXPECT_GT(fast.plan.removed_pseudo, 0u) << m;
      EXPECT_EQ(fast.plan.instances.size() + fast.plan.removed_pseudo,
                plain.plan.instances.size())
          << m;
    }
  }
}

TEST(NetPlan, ConsumingThePlanBuildsTheSameNetwork) {
  const char* missions[] = {
      "start T(1); T(2s) starts with T(0.5) end",
      "start F() ends with T(2); (F(), T(1)] end",
      "phase P { T(1); T(0.5) } phase Q { P; [P, T(0.2)) } start P; Q; P end",
      "start while W { T(1); T(1) } ensure (F() && !G()); G() end",
      "start while OUT { T(1); while IN { T(1) } ensure (0.1 Level >= 10) ; T(1) } "
      "ensure (0.1 Level >= 100) end",
  };
  for (const char* m : missions) {
    MissionRun copied(m);
    MissionRun consumed(m, {}, 30, "", true);
    EXPECT_EQ(copied.events, consumed.events) << m;
    ASSERT_EQ(copied.made.instances.size(), consumed.made.instances.size()) << m;
    for (size_t k = 0; k < copied.made.instances.size(); ++k) {
      EXPECT_EQ(copied.made.instances[k]->id(), consumed.made.instances[k]->id()) << m;
      EXPECT_EQ(copied.made.instances[k]->label(), consumed.made.instances[k]->label()) << m;
    }
    ASSERT_NE(consumed.made.start, nullptr) << m;
    ASSERT_NE(consumed.made.end, nullptr) << m;
    EXPECT_EQ(consumed.made.start->id(), "start") << m;
    EXPECT_EQ(consumed.made.end->id(), "end") << m;
    ASSERT_EQ(copied.exceptions.size(), consumed.exceptions.size()) << m;
    for (size_t k = 0; k < copied.exceptions.size(); ++k) {
      EXPECT_EQ(copied.exceptions[k].source, consumed.exceptions[k].source) << m;
      EXPECT_EQ(copied.exceptions[k].what, consumed.exceptions[k].what) << m;
    }
  }
}

TEST(NetPlan, InstantiateNamesWhatIsMissing) {
  World w;
  SourceFile source("t.sstar", "start while W { T(1) } ensure (Level > 1) end");
  Diagnostics diags(source);
  CompileResult r = compileMission(source, w.catalog, diags);
  ASSERT_TRUE(r.ok) << diags.rendered();
  NetworkPlan plan = planNetwork(r.graph, w.catalog);
  sstar::NetworkOptions o;
  o.registry = &w.registry;
  o.clock = std::make_shared<sstar::ManualClock>();
  sstar::Network net(o);
  try {
    instantiate(plan, net);
    FAIL() << "expected a ConfigError";
  } catch (const sstar::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("Level"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sstar::mission

// A rule's index list behaves as the std::vector it replaced, in place and
// past its four in-place elements.
TEST(IndexList, BehavesAsAVectorInPlaceAndOnTheHeap) {
  sstar::mission::IndexList a = {3, 1, 2};
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a.front(), 3u);
  EXPECT_EQ(a.back(), 2u);
  std::vector<uint32_t> want = {3, 1, 2};
  for (uint32_t k = 0; k < 20; ++k) {
    a.push_back(10 + k);
    want.push_back(10 + k);
    ASSERT_EQ(std::vector<uint32_t>(a.begin(), a.end()), want) << "after " << k + 4;
  }
  // Copies and moves, from the heap and from in place.
  sstar::mission::IndexList copy = a;
  EXPECT_EQ(copy, a);
  sstar::mission::IndexList moved = std::move(copy);
  EXPECT_EQ(moved, a);
  EXPECT_TRUE(copy.empty());  // NOLINT(bugprone-use-after-move): a moved list is empty
  sstar::mission::IndexList small = {7};
  sstar::mission::IndexList small_moved = std::move(small);
  EXPECT_EQ(small_moved, (sstar::mission::IndexList{7}));
  moved = small_moved;
  EXPECT_EQ(moved, (sstar::mission::IndexList{7}));
  moved = std::move(a);
  EXPECT_EQ(std::vector<uint32_t>(moved.begin(), moved.end()), want);
  // Sorting, finding, erasing and inserting, as the planner does.
  std::sort(moved.begin(), moved.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(std::vector<uint32_t>(moved.begin(), moved.end()), want);
  moved.erase(std::remove(moved.begin(), moved.end(), 12u), moved.end());
  want.erase(std::remove(want.begin(), want.end(), 12u), want.end());
  EXPECT_EQ(std::vector<uint32_t>(moved.begin(), moved.end()), want);
  const std::vector<uint32_t> more = {100, 101};
  moved.insert(moved.begin() + 1, more.begin(), more.end());
  want.insert(want.begin() + 1, more.begin(), more.end());
  EXPECT_EQ(std::vector<uint32_t>(moved.begin(), moved.end()), want);
  EXPECT_NE(moved, small_moved);
  moved.clear();
  EXPECT_TRUE(moved.empty());
  EXPECT_EQ(moved, sstar::mission::IndexList{});
}
