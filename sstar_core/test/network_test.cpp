#include "test_support.h"

namespace sstar_test {
namespace {

class NetworkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Counter::shared.cycles = 0;
    Counter::shared.activated = 0;
    Counter::shared.resumed = 0;
    Counter::shared.triggered = 0;
    Counter::shared.overlaps = 0;
    Counter::shared.slow = false;
    Forever::ends = 0;
    Forever::stopped_ends = 0;
  }
  void write(double v) { f.net->representationAs<double>("Input")->set(v, "test", f.clock->now()); }
  Fixture f;
};

TEST_F(NetworkTest, ImmediateStartRunsOneFirstCycle) {
  auto& c = f.add("Counter", "C");
  EXPECT_EQ(c.state(), BehaviourState::Dormant);
  f.net->activate(c);
  f.net->waitIdle();
  EXPECT_EQ(c.state(), BehaviourState::Running);
  EXPECT_EQ(Counter::shared.cycles, 1);
  EXPECT_EQ(Counter::shared.activated, 1);
  EXPECT_EQ(c.status().activations, 1u);
}

// expectInstance is a hint: before a table exists, for ids that come, that
// exist or never come, from another thread while instances are added, it
// changes nothing (TSan runs this too).
TEST_F(NetworkTest, ExpectingAnInstanceChangesNothing) {
  Fixture empty;
  empty.net->expectInstance("nobody");
  f.net->expectInstance("C0");
  std::atomic<bool> done{false};
  std::thread hinter([&] {
    for (int k = 0; !done.load(); k = (k + 1) % 400) f.net->expectInstance("C" + std::to_string(k));
  });
  for (int k = 0; k < 300; ++k) {
    f.net->expectInstance("C" + std::to_string(k + 1));
    f.add("Counter", "C" + std::to_string(k));
  }
  done = true;
  hinter.join();
  f.net->expectInstance("C0");
  EXPECT_EQ(f.net->instances().size(), 300u);
  EXPECT_NE(f.net->instance("C299"), nullptr);
  EXPECT_EQ(f.net->instance("C300"), nullptr);
  EXPECT_THROW(f.add("Counter", "C7"), ConfigError);
}

// expectRule is a hint too: for instances with and without rules, null
// ones, from another thread while rules are added, it changes nothing: the
// rules added work as they would without it (TSan runs this too).
TEST_F(NetworkTest, ExpectingARuleChangesNothing) {
  auto& a = f.add("Counter", "A");
  auto& b = f.add("Counter", "B");
  BehaviourInstance* const sources[] = {&a, nullptr};
  BehaviourInstance* const others[] = {&b, nullptr, &a};
  f.net->expectRule(sources, 2, others, 3);
  f.net->expectRule(nullptr, 0, nullptr, 0);
  EXPECT_EQ(a.statusRepresentation().watcherCount(), 0u);
  std::atomic<bool> done{false};
  std::thread hinter([&] {
    while (!done.load()) f.net->expectRule(sources, 2, others, 3);
  });
  TemporalRule r;
  r.sources = {&a};
  r.event = RuleEvent::Started;
  r.action = RuleAction::Activate;
  r.targets = {&b};
  r.description = "A starts B";
  for (int k = 0; k < 50; ++k) f.net->addRule(r);
  done = true;
  hinter.join();
  EXPECT_EQ(a.statusRepresentation().watcherCount(), 50u);
  EXPECT_EQ(b.statusRepresentation().watcherCount(), 0u);
  f.net->activate(a);
  f.net->waitIdle();
  EXPECT_EQ(b.state(), BehaviourState::Running);
}

// A change wakes exactly the daemons watching it, and only live ones.
TEST_F(NetworkTest, TriggersWakeOnlyLiveDaemons) {
  auto& c = f.add("Counter", "C");
  write(1);  // dormant: nothing runs
  f.net->waitIdle();
  EXPECT_EQ(Counter::shared.cycles, 0);
  f.net->activate(c);
  f.net->waitIdle();
  write(2);
  f.net->waitIdle();
  EXPECT_EQ(Counter::shared.cycles, 2);
  EXPECT_EQ(Counter::shared.triggered, 1);
  f.net->stop(c);
  f.net->waitIdle();
  write(3);
  f.net->waitIdle();
  EXPECT_EQ(Counter::shared.cycles, 2);
  EXPECT_EQ(c.status().cycles, 2u);
}

// One instance's cycles never overlap, however fast its triggers change;
// changes during a cycle coalesce into one more cycle.
TEST_F(NetworkTest, CyclesNeverOverlapAndTriggersCoalesce) {
  auto& c = f.add("Counter", "C");
  f.net->activate(c);
  f.net->waitIdle();
  Counter::shared.slow = true;
  std::vector<std::thread> writers;
  for (int w = 0; w < 3; ++w) {
    writers.emplace_back([&] {
      auto rep = f.net->representationAs<double>("Input");
      for (int i = 0; i < 300; ++i) rep->set(i, "writer", f.clock->now());
    });
  }
  for (auto& t : writers) t.join();
  f.net->waitIdle();
  EXPECT_EQ(Counter::shared.overlaps, 0);
  EXPECT_GE(Counter::shared.cycles, 2);
  EXPECT_LT(Counter::shared.cycles, 1 + 900);  // coalesced
}

TEST_F(NetworkTest, OnTriggerStartNeedsARelevantTrigger) {
  // Collide-like: armed (active), starts at the first trigger.
  InstanceConfig cfg;
  cfg.id = "C";
  cfg.start_mode = StartMode::OnTrigger;
  auto& c = f.net->addInstance("Counter", cfg);
  f.net->activate(c);
  f.net->waitIdle();
  EXPECT_EQ(c.state(), BehaviourState::Active);
  EXPECT_EQ(Counter::shared.cycles, 0);
  f.clock->set(seconds(4));
  write(1);
  f.net->waitIdle();
  EXPECT_EQ(c.state(), BehaviourState::Running);
  EXPECT_DOUBLE_EQ(startOf(c), 4.0);
  EXPECT_EQ(Counter::shared.activated, 1);
}

TEST_F(NetworkTest, StopEndsContinuousAndRunsOnEnd) {
  auto& a = f.add("Forever", "A");
  f.net->activate(a);
  f.net->waitIdle();
  f.clock->set(seconds(2));
  f.net->stop(a);
  f.net->waitIdle();
  auto s = a.status();
  EXPECT_EQ(s.lifecycle, BehaviourState::Succeeded);
  EXPECT_TRUE(s.stopped);
  EXPECT_EQ(s.end_time, seconds(2));
  EXPECT_EQ(Forever::ends, 1);
  EXPECT_EQ(Forever::stopped_ends, 1);
  f.net->stop(a);  // stopping an ended instance does nothing
  f.net->waitIdle();
  EXPECT_EQ(Forever::ends, 1);
}

TEST_F(NetworkTest, ThrowingBehaviourFailsWithRuntimeError) {
  auto& a = f.add("Failing", "A", {1.0});
  f.net->activate(a);
  f.net->waitIdle();
  EXPECT_EQ(a.state(), BehaviourState::Failed);
  auto ex = f.exceptions();
  ASSERT_EQ(ex.size(), 2u);
  EXPECT_EQ(ex[0].kind, ExceptionKind::RuntimeError);
  EXPECT_NE(ex[0].what.find("boom"), std::string::npos);
  EXPECT_EQ(ex[1].kind, ExceptionKind::BehaviourFailed);
  EXPECT_EQ(ex[0].seq + 1, ex[1].seq);
}

// Every transition and exception reaches the trace, in order, with a
// contiguous sequence number.
TEST_F(NetworkTest, TraceIsContiguousAndComplete) {
  auto& a = f.timed("A", 0.2);
  auto& b = f.add("Failing", "B");
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&b});
  f.net->activate(a);
  f.net->runUntil(seconds(1));
  auto records = f.trace.drain();
  ASSERT_FALSE(records.empty());
  for (size_t i = 0; i < records.size(); ++i) EXPECT_EQ(records[i].seq, i + 1);
  std::vector<std::string> lines;
  for (const auto& r : records) {
    if (r.kind == TraceEvent::Kind::Transition) {
      lines.push_back(r.instance + ":" + stateName(r.from) + "->" + stateName(r.to));
    } else {
      lines.push_back(std::string("exception:") + exceptionKindName(r.exception.kind));
    }
  }
  EXPECT_EQ(lines, (std::vector<std::string>{"A:dormant->active", "A:active->running",
                                             "A:running->succeeded", "B:dormant->active",
                                             "B:active->running", "B:running->failed",
                                             "exception:behaviour-failed"}));
  EXPECT_EQ(f.net->stats().trace_seq, records.size());
  EXPECT_EQ(f.net->stats().transitions, 6u);
}

TEST_F(NetworkTest, StatusIsAWatchableRepresentation) {
  auto& a = f.add("Forever", "A");
  EXPECT_EQ(a.statusRepresentation().name(), "A/status");
  EXPECT_EQ(a.statusRepresentation().type(), "sstar/BehaviourStatus");
  f.clock->set(seconds(1.5));
  f.net->activate(a);
  f.net->waitIdle();
  EXPECT_EQ(a.statusRepresentation().field("state")->text(), "running");
  EXPECT_DOUBLE_EQ(a.statusRepresentation().field("start_time")->number(), 1.5);
  EXPECT_DOUBLE_EQ(a.statusRepresentation().field("end_time")->number(), -1.0);
  EXPECT_EQ(a.statusRepresentation().meta().writer, "A");
}

// A reactive instance that started on activation and terminated by itself
// would restart at once, forever: rejected when it is built.
TEST_F(NetworkTest, ReactiveImmediateTerminatingIsRejected) {
  InstanceConfig cfg;
  cfg.id = "R";
  cfg.reactive = true;
  EXPECT_THROW(f.net->addInstance("Timed", cfg), ConfigError);
}

TEST_F(NetworkTest, ReactiveInstancesAreArmedAtStartAndRearmed) {
  InstanceConfig cfg;
  cfg.id = "R";
  cfg.reactive = true;
  cfg.start_mode = StartMode::OnTrigger;
  cfg.numbers = {0.0};
  auto& r = f.net->addInstance("Timed", cfg);
  f.net->start();
  f.net->waitIdle();
  EXPECT_EQ(r.state(), BehaviourState::Active);
  EXPECT_EQ(r.status().activations, 1u);
  InstanceConfig c2;
  c2.id = "T";
  c2.reactive = true;
  c2.start_mode = StartMode::OnTrigger;
  c2.slots = {{"duration", Binding{f.net->representation("Input"), ""}}};
  auto& t = f.net->addInstance("Timed", c2);  // triggered by nothing: armed, never starts
  f.net->start();
  f.net->waitIdle();
  EXPECT_EQ(t.state(), BehaviourState::Active);
}

/// Ends in its first cycle, slowly.
class SlowOnce : public PureBehaviour {
 public:
  static std::atomic<bool> entered;
  static std::atomic<bool> go;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "SlowOnce";
    m.inputs = {SlotSpec{"input", "number", "Input", true, ""}};
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    return m;
  }
  CycleResult cycle(CycleContext&) override {
    entered = true;
    while (!go) std::this_thread::yield();
    return CycleResult::Succeeded;
  }
};
std::atomic<bool> SlowOnce::entered{false};
std::atomic<bool> SlowOnce::go{false};

// A cycle's result belongs to its activation: stopped (and re-armed) while
// the cycle runs, the instance does not take the stale result as a new end.
TEST_F(NetworkTest, StaleCycleResultIsIgnored) {
  SlowOnce::entered = false;
  SlowOnce::go = false;
  f.registry->add<SlowOnce>();
  auto& r = f.add("SlowOnce", "R");
  f.net->start();
  f.net->waitIdle();
  write(1);
  while (!SlowOnce::entered) std::this_thread::yield();
  f.net->stop(r);  // ends it, and re-arms it (reactive)
  EXPECT_EQ(r.state(), BehaviourState::Active);
  SlowOnce::go = true;
  f.net->waitIdle();
  EXPECT_EQ(r.state(), BehaviourState::Active);
  EXPECT_EQ(r.status().activations, 2u);
}

/// Writes 1 to "Input" in its first cycle, then waits for the test before it
/// succeeds (the test moves the clock meanwhile).
class GatedWriter : public PureBehaviour {
 public:
  static std::atomic<bool> entered;
  static std::atomic<bool> go;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "GatedWriter";
    m.outputs = {SlotSpec{"out", "number", "Input", false, ""}};
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    ctx.set<double>(0, 1.0);
    entered = true;
    while (!go) std::this_thread::yield();
    return CycleResult::Succeeded;
  }
};
std::atomic<bool> GatedWriter::entered{false};
std::atomic<bool> GatedWriter::go{false};

/// Started by a change of "Input"; succeeds in its first cycle.
class Follower : public PureBehaviour {
 public:
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Follower";
    m.inputs = {SlotSpec{"input", "number", "Input", true, ""}};
    m.start_mode = StartMode::OnTrigger;
    return m;
  }
  CycleResult cycle(CycleContext&) override { return CycleResult::Succeeded; }
};

// A cycle that ends its instance ends it at the cycle's time, the stamp of
// what it wrote, not at the clock's time once the worker got to the end
// (under /clock the clock moves on by itself): a behaviour started and ended
// by those writes never ends before the one that made them.
TEST_F(NetworkTest, EndAfterACycleIsAtTheCyclesTime) {
  GatedWriter::entered = false;
  GatedWriter::go = false;
  f.registry->add<GatedWriter>();
  f.registry->add<Follower>();
  f.clock->set(seconds(1));
  auto& follower = f.add("Follower", "Follower");
  f.net->activate(follower);  // armed
  auto& writer = f.add("GatedWriter", "Writer");
  f.net->activate(writer);
  while (!GatedWriter::entered) std::this_thread::yield();
  while (!follower.status().ended()) std::this_thread::yield();
  f.clock->set(seconds(1.5));
  GatedWriter::go = true;
  f.net->waitIdle();
  ASSERT_EQ(writer.state(), BehaviourState::Succeeded);
  EXPECT_DOUBLE_EQ(endOf(writer), 1.0);
  EXPECT_DOUBLE_EQ(toSeconds(f.net->representation("Input")->meta().stamp), 1.0);
  EXPECT_DOUBLE_EQ(endOf(follower), 1.0);
  EXPECT_GE(endOf(follower), endOf(writer));
}

// ... unless its status changed later while the cycle ran: then it ends at
// that change's time, so each instance's trace stays in time order.
TEST_F(NetworkTest, EndAfterACycleIsNotBeforeTheLastChange) {
  GatedWriter::entered = false;
  GatedWriter::go = false;
  f.registry->add<GatedWriter>();
  f.clock->set(seconds(1));
  auto& writer = f.add("GatedWriter", "Writer");
  f.net->activate(writer);
  while (!GatedWriter::entered) std::this_thread::yield();
  f.clock->set(seconds(1.5));
  f.net->inhibit(writer);
  GatedWriter::go = true;
  f.net->waitIdle();
  ASSERT_EQ(writer.status().lifecycle, BehaviourState::Succeeded);
  EXPECT_DOUBLE_EQ(endOf(writer), 1.5);
  double last = 0;
  int events = 0;
  for (const TraceRecord& r : f.trace.drain()) {
    if (r.instance != "Writer") continue;
    EXPECT_GE(toSeconds(r.time), last) << r.toString();
    last = toSeconds(r.time);
    ++events;
  }
  EXPECT_EQ(events, 4);  // armed, running, inhibited, succeeded
}

TEST_F(NetworkTest, RunUntilNeedsAManualClock) {
  auto registry = makeRegistry();
  NetworkOptions o;
  o.registry = registry.get();
  Network steady(o);
  EXPECT_THROW(steady.runUntil(seconds(1)), std::logic_error);
}

TEST_F(NetworkTest, IdleNetworkHasNoTimersOrWork) {
  for (int i = 0; i < 100; ++i) f.add("Forever", "F" + std::to_string(i));
  f.net->waitIdle();
  auto before = f.net->stats();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  auto after = f.net->stats();
  EXPECT_EQ(before.cycles, after.cycles);
  EXPECT_EQ(before.transitions, after.transitions);
}

}  // namespace
}  // namespace sstar_test
