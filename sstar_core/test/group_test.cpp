// Groups: removing a mission from a running network (Network::addGroup,
// removeGroup; docs/runtime.md, "Groups and removing a mission").
#if defined(__GLIBC__) || defined(__linux__)
#include <malloc.h>
#endif

#include <random>

#include "test_support.h"

namespace sstar_test {
namespace {

/// Reactive supporting behaviour (like Wander): armed by start(), runs on
/// every change of "Sensor"; counts its cycles and resumptions.
class Roam : public PureBehaviour {
 public:
  static std::atomic<int> cycles;
  static std::atomic<int> resumed;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Roam";
    m.inputs = {SlotSpec{"sensor", "number", "Sensor", true, ""}};
    m.termination = Termination::Continuous;
    m.reactive = true;
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    ++cycles;
    if ((ctx.wakeReasons() & kWakeResumed) != 0) ++resumed;
    return CycleResult::Continue;
  }
};
std::atomic<int> Roam::cycles{0};
std::atomic<int> Roam::resumed{0};

/// Continuous, started by a change of "Input" (an armed instance waits Active).
class Armed : public PureBehaviour {
 public:
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Armed";
    m.inputs = {SlotSpec{"input", "number", "Input", true, ""}};
    m.termination = Termination::Continuous;
    m.start_mode = StartMode::OnTrigger;
    return m;
  }
  CycleResult cycle(CycleContext&) override { return CycleResult::Continue; }
};

/// Contributes 1.5 to the fusing "Speed" in every cycle.
class Pusher : public PureBehaviour {
 public:
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Pusher";
    m.outputs = {SlotSpec{"speed", "", "Speed", false, ""}};
    m.termination = Termination::Continuous;
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    ctx.contribute<double>(0, 1.5);
    return CycleResult::Continue;
  }
};

/// Continuous, cycles at its period (InstanceConfig::period); counts cycles.
class Ticker : public PureBehaviour {
 public:
  static std::atomic<int> cycles;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Ticker";
    m.termination = Termination::Continuous;
    m.period = seconds(0.001);
    return m;
  }
  CycleResult cycle(CycleContext&) override {
    ++cycles;
    return CycleResult::Continue;
  }
};
std::atomic<int> Ticker::cycles{0};

/// Its first cycle blocks until `release`, then succeeds; records how it ended.
class Blocker : public PureBehaviour {
 public:
  static std::atomic<bool> in_cycle;
  static std::atomic<bool> release;
  static std::atomic<bool> removed;      // set by the test once removeGroup returned
  static std::atomic<bool> saw_removed;  // removed, as the cycle saw it when it returned
  static std::atomic<int> end_reason;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Blocker";
    m.termination = Termination::Terminating;
    return m;
  }
  CycleResult cycle(CycleContext&) override {
    in_cycle = true;
    while (!release) std::this_thread::yield();
    saw_removed = removed.load();
    return CycleResult::Succeeded;
  }
  void onEnd(CycleContext&, EndReason r) override { end_reason = static_cast<int>(r); }
};
std::atomic<bool> Blocker::in_cycle{false};
std::atomic<bool> Blocker::release{false};
std::atomic<bool> Blocker::removed{false};
std::atomic<bool> Blocker::saw_removed{false};
std::atomic<int> Blocker::end_reason{-1};

/// The fixture with the behaviours above and the representations they use.
struct GroupFixture : Fixture {
  explicit GroupFixture(unsigned workers = 2) : Fixture(workers) {
    registry->add<Roam>();
    registry->add<Armed>();
    registry->add<Pusher>();
    registry->add<Ticker>();
    registry->add<Blocker>();
    net->addNumber("Sensor", 0);
    net->addFusing<double>("Speed", 0.0);
  }
  BehaviourInstance& in(GroupId g, const std::string& type, const std::string& id,
                        std::vector<std::optional<double>> numbers = {}) {
    InstanceConfig cfg;
    cfg.id = id;
    cfg.numbers = std::move(numbers);
    cfg.group = g;
    return net->addInstance(type, std::move(cfg));
  }
  /// The transitions of `id` in `records`.
  static std::vector<TraceRecord> of(const std::vector<TraceRecord>& records,
                                     const std::string& id) {
    std::vector<TraceRecord> out;
    for (const auto& r : records) {
      if (r.kind == TraceEvent::Kind::Transition && r.instance == id) out.push_back(r);
    }
    return out;
  }
};

TEST(Groups, IdsErrorsAndMembership) {
  GroupFixture f;
  GroupId g1 = f.net->addGroup();
  GroupId g2 = f.net->addGroup();
  EXPECT_EQ(g1, 1u);
  EXPECT_EQ(g2, 2u);
  auto& a = f.in(g1, "Forever", "A");
  auto& b = f.in(g2, "Forever", "B");
  auto& z = f.add("Forever", "Z");
  EXPECT_EQ(a.group(), g1);
  EXPECT_EQ(b.group(), g2);
  EXPECT_EQ(z.group(), 0u);
  EXPECT_EQ(f.net->groupSize(g1), 1u);
  EXPECT_EQ(f.net->groupSize(0), 1u);
  EXPECT_EQ(f.net->groupSize(77), 0u);
  f.net->reserve(10, 10, g1);
  EXPECT_THROW(f.net->reserve(10, 10, 77), ConfigError);
  EXPECT_THROW(f.in(77, "Forever", "X"), ConfigError);
  EXPECT_EQ(f.net->instance("X"), nullptr);

  // A rule's instances: one group, or one group and group 0.
  EXPECT_THROW(f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&b}), ConfigError);
  f.rule({&z}, RuleEvent::Ended, RuleAction::Violation, {&z});  // of group 0
  f.rule({&z}, RuleEvent::Started, RuleAction::Activate, {&a});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Stop, {&z});
  TemporalRule mixed;
  mixed.sources = {&z};
  mixed.targets = {&z};
  mixed.unless_activated = {&b};
  mixed.description = "unless in g2";
  f.net->addRule(mixed);  // belongs to g2
  mixed.targets = {&a};
  EXPECT_THROW(f.net->addRule(mixed), ConfigError);

  EXPECT_THROW(f.net->removeGroup(0), ConfigError);
  EXPECT_THROW(f.net->removeGroup(77), ConfigError);
  f.net->removeGroup(g1);
  EXPECT_THROW(f.net->removeGroup(g1), ConfigError);
  EXPECT_EQ(f.net->groupSize(g1), 0u);
  EXPECT_THROW(f.in(g1, "Forever", "A"), ConfigError);
  EXPECT_EQ(f.net->addGroup(), 3u);  // never reused
  EXPECT_EQ(f.net->instances(), (std::vector<BehaviourInstance*>{&z, &b}));
}

// 1 and 2: the rules are disarmed first, then what is active or running is
// stopped (traced); dormant and ended instances get no transition.
TEST(Groups, RemovalDisarmsRulesThenStops) {
  GroupFixture f;
  GroupId g = f.net->addGroup();
  auto& z = f.add("Forever", "Z");       // group 0: a rule of g must not activate it
  auto& a = f.in(g, "Forever", "A");     // running
  auto& b = f.in(g, "Timed", "B", {1});  // A's successor: must not start
  auto& act = f.in(g, "Armed", "Act");   // active, waiting for a trigger
  auto& d = f.in(g, "Forever", "D");     // dormant
  auto& e = f.in(g, "Timed", "E", {0});  // ended by itself
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&b});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&z});
  f.rule({&act}, RuleEvent::Ended, RuleAction::Activate, {&d});
  f.rule({&z}, RuleEvent::Started, RuleAction::Activate, {&b});  // of g, on a group-0 source
  f.net->activate(a);
  f.net->activate(act);
  f.net->activate(e);
  f.net->runFor(seconds(0.5));
  ASSERT_EQ(a.state(), BehaviourState::Running);
  ASSERT_EQ(act.state(), BehaviourState::Active);
  ASSERT_EQ(e.state(), BehaviourState::Succeeded);
  ASSERT_EQ(z.statusRepresentation().watcherCount(), 1u);
  const int stopped_before = Forever::stopped_ends;
  f.trace.drain();

  f.net->removeGroup(g);
  auto trace = f.trace.drain();
  auto ta = GroupFixture::of(trace, "A");
  ASSERT_EQ(ta.size(), 1u);
  EXPECT_EQ(ta[0].from, BehaviourState::Running);
  EXPECT_EQ(ta[0].to, BehaviourState::Succeeded);
  auto tact = GroupFixture::of(trace, "Act");
  ASSERT_EQ(tact.size(), 1u);
  EXPECT_EQ(tact[0].from, BehaviourState::Active);
  EXPECT_EQ(tact[0].to, BehaviourState::Succeeded);
  EXPECT_TRUE(GroupFixture::of(trace, "B").empty());
  EXPECT_TRUE(GroupFixture::of(trace, "D").empty());
  EXPECT_TRUE(GroupFixture::of(trace, "E").empty());
  EXPECT_TRUE(GroupFixture::of(trace, "Z").empty());
  EXPECT_EQ(trace.size(), 2u);
  EXPECT_EQ(Forever::stopped_ends, stopped_before + 1);  // A's onEnd(Stopped) ran
  EXPECT_EQ(z.state(), BehaviourState::Dormant);
  EXPECT_EQ(z.statusRepresentation().watcherCount(), 0u);  // g's watcher is gone
  // Group 0 goes on.
  f.net->activate(z);
  f.net->runFor(seconds(0.5));
  EXPECT_EQ(z.state(), BehaviourState::Running);
  for (const auto& x : f.exceptions()) ADD_FAILURE() << x.what;
}

// A Stop rule and a Violation rule of the group do not act on its stop either.
TEST(Groups, NoRuleOfTheGroupActsDuringRemoval) {
  GroupFixture f;
  GroupId g = f.net->addGroup();
  auto& z = f.add("Forever", "Z");
  auto& a = f.in(g, "Forever", "A");
  auto& b = f.in(g, "Forever", "B");
  f.rule({&a}, RuleEvent::Ended, RuleAction::Stop, {&z});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Violation, {&b}, 0, RuleGuard::Always, "A ends");
  f.net->activate(z);
  f.net->activate(a);
  f.net->runFor(seconds(0.1));
  f.net->removeGroup(g);
  f.net->runFor(seconds(0.1));
  EXPECT_EQ(z.state(), BehaviourState::Running);
  EXPECT_TRUE(f.exceptions().empty());
}

// 3: inhibitions the mission holds are released (a supporting behaviour
// resumes); those group 0 holds on the mission are dropped from its list.
TEST(Groups, InhibitionsReleasedAndDropped) {
  GroupFixture f;
  auto& roam = f.add("Roam", "Roam");
  InstanceConfig hc;
  hc.id = "H";
  hc.incompatible_types = {"Counter"};
  auto& h = f.net->addInstance("Forever", hc);
  f.net->start();
  f.net->runFor(seconds(0.1));
  ASSERT_EQ(roam.state(), BehaviourState::Running);

  GroupId g = f.net->addGroup();
  InstanceConfig mc;
  mc.id = "M";
  mc.group = g;
  mc.incompatible_instances = {"Roam", "V2"};
  auto& m = f.net->addInstance("Forever", mc);
  auto& v = f.in(g, "Counter", "V");
  f.in(g, "Forever", "V2");  // inhibited by M, inside the group
  f.net->activate(v);
  f.net->activate(m);
  f.net->activate(h);
  f.net->runFor(seconds(0.1));
  ASSERT_EQ(roam.state(), BehaviourState::Inhibited);
  ASSERT_EQ(roam.status().inhibitions, 1u);
  ASSERT_EQ(h.holding(), (std::vector<std::string>{"V"}));
  const int resumed = Roam::resumed;
  f.trace.drain();

  f.net->removeGroup(g);
  f.net->runFor(seconds(0.1));
  EXPECT_EQ(roam.status().inhibitions, 0u);
  EXPECT_EQ(roam.state(), BehaviourState::Running);
  EXPECT_EQ(Roam::resumed, resumed + 1);
  EXPECT_TRUE(h.holding().empty());
  auto trace = f.trace.drain();
  EXPECT_TRUE(GroupFixture::of(trace, "V2").empty());  // dormant: its count just goes with it
  // H's end releases nothing that no longer exists (no underflow record).
  f.net->stop(h);
  f.net->runFor(seconds(0.1));
  EXPECT_EQ(h.state(), BehaviourState::Succeeded);
  for (const auto& x : f.exceptions()) ADD_FAILURE() << x.what;
  // Instances added later under the same type are inhibited afresh.
  f.net->activate(h);
  GroupId g2 = f.net->addGroup();
  auto& v3 = f.in(g2, "Counter", "V");
  f.net->stop(h);
  f.net->activate(h);
  f.net->runFor(seconds(0.1));
  EXPECT_EQ(v3.status().inhibitions, 1u);
  EXPECT_EQ(h.holding(), (std::vector<std::string>{"V"}));
  f.net->removeGroup(g2);
  EXPECT_TRUE(h.holding().empty());
}

// 3: the mission's fusing contributions are retracted.
TEST(Groups, FusingContributionsRetracted) {
  GroupFixture f;
  auto speed =
      std::dynamic_pointer_cast<FusingRepresentation<double>>(f.net->representation("Speed"));
  ASSERT_TRUE(speed);
  auto& p0 = f.add("Pusher", "P0");
  GroupId g = f.net->addGroup();
  auto& p1 = f.in(g, "Pusher", "P1");
  f.net->activate(p0);
  f.net->activate(p1);
  f.net->runFor(seconds(0.1));
  ASSERT_EQ(speed->contributors(), 2u);
  ASSERT_DOUBLE_EQ(speed->get(), 3.0);
  f.net->removeGroup(g);
  EXPECT_EQ(speed->contributors(), 1u);
  EXPECT_DOUBLE_EQ(speed->get(), 1.5);
}

// 4: daemons leave the representations, which outlive the group; writes
// after the removal reach nothing of it.
TEST(Groups, DaemonsAndRuleWatchersDetached) {
  GroupFixture f;
  auto input = f.net->representationAs<double>("Input");
  auto& z = f.add("Forever", "Z");
  const size_t before = input->watcherCount();
  GroupId g = f.net->addGroup();
  std::vector<BehaviourInstance*> counters;
  for (int i = 0; i < 10; ++i) counters.push_back(&f.in(g, "Counter", "C" + std::to_string(i)));
  for (auto* c : counters) {
    f.net->activate(*c);
    f.rule({&z}, RuleEvent::Ended, RuleAction::Stop, {c});
  }
  f.net->runFor(seconds(0.1));
  EXPECT_EQ(input->watcherCount(), before + 10);
  EXPECT_EQ(z.statusRepresentation().watcherCount(), 10u);
  f.net->removeGroup(g);
  EXPECT_EQ(input->watcherCount(), before);
  EXPECT_EQ(z.statusRepresentation().watcherCount(), 0u);
  const int cycles = Counter::shared.cycles;
  input->set(5, "test", f.clock->now());
  f.net->activate(z);
  f.net->stop(z);
  f.net->runFor(seconds(0.1));
  EXPECT_EQ(Counter::shared.cycles, cycles);
}

// 5: periodic wakes and delayed activations of the group are harmless
// afterwards (under ASan: no use after free), and do nothing.
TEST(Groups, TimersOfTheGroupAreHarmless) {
  GroupFixture f;
  auto& z = f.add("Forever", "Z");
  GroupId g = f.net->addGroup();
  auto& a = f.in(g, "Timed", "A", {0});
  auto& b = f.in(g, "Timed", "B", {1});
  auto& t = f.in(g, "Timed", "T", {100});  // periodic (0.1 s), long
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&b}, 5.0);
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&z}, 5.0);
  f.net->activate(a);
  f.net->activate(t);
  f.net->runFor(seconds(1));
  ASSERT_EQ(a.state(), BehaviourState::Succeeded);
  ASSERT_EQ(b.state(), BehaviourState::Dormant);  // its activation is due at 5 s
  f.net->removeGroup(g);
  f.trace.drain();
  f.net->runFor(seconds(10));
  EXPECT_EQ(f.trace.size(), 0u);  // no periodic cycle, no delayed activation
  EXPECT_EQ(z.state(), BehaviourState::Dormant);
}

// A delayed activation due in the same instant as the removal, and a
// periodic timer due then, race with it on the timer thread.
TEST(Groups, RemovalRacingDueTimers) {
  GroupFixture f;
  auto& z = f.add("Forever", "Z");
  for (int round = 0; round < 50; ++round) {
    GroupId g = f.net->addGroup();
    auto& a = f.in(g, "Timed", "A", {0});
    auto& t = f.in(g, "Timed", "T", {100});
    f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&z}, 0.1);
    f.net->activate(a);
    f.net->activate(t);
    f.net->waitIdle();
    std::thread clock([&] { f.clock->advance(seconds(0.1)); });
    f.net->removeGroup(g);
    clock.join();
    f.net->waitIdle();
    if (z.state() == BehaviourState::Running) f.net->stop(z);  // the activation came first
  }
  f.net->runFor(seconds(1));
  EXPECT_EQ(f.net->instances().size(), 1u);
}

// 5: a cycle in progress finishes first; its result (an end) is ignored.
TEST(Groups, RemovalWaitsForACycleInProgress) {
  GroupFixture f;
  Blocker::in_cycle = false;
  Blocker::release = false;
  Blocker::removed = false;
  Blocker::saw_removed = true;
  Blocker::end_reason = -1;
  GroupId g = f.net->addGroup();
  auto& b = f.in(g, "Blocker", "B");
  f.net->activate(b);
  while (!Blocker::in_cycle) std::this_thread::yield();
  f.trace.drain();
  std::thread remover([&] {
    f.net->removeGroup(g);
    Blocker::removed = true;
  });
  // removeGroup has stopped B (traced) while its cycle is still blocked.
  std::vector<TraceRecord> seen;
  while (GroupFixture::of(seen, "B").empty()) {
    f.trace.waitForRecords(std::chrono::milliseconds(50));
    for (auto& r : f.trace.drain()) seen.push_back(std::move(r));
  }
  Blocker::release = true;
  remover.join();
  EXPECT_FALSE(Blocker::saw_removed);  // removeGroup returned only after the cycle
  EXPECT_EQ(Blocker::end_reason, static_cast<int>(EndReason::Stopped));
  for (auto& r : f.trace.drain()) seen.push_back(std::move(r));
  auto tb = GroupFixture::of(seen, "B");
  ASSERT_EQ(tb.size(), 1u);  // the cycle's Succeeded came after the stop: ignored
  EXPECT_EQ(tb[0].to, BehaviourState::Succeeded);
  EXPECT_TRUE(f.exceptions().empty());
}

// 6: ids, per-type lists and the numbers made for the instances are freed;
// representations the user added are not.
TEST(Groups, NamesFreed) {
  GroupFixture f;
  auto keep = f.net->addNumber("Keep", 2.0);
  auto users = f.net->addNumber("U.duration", 4.0);  // the user's, named like a made one
  GroupId g = f.net->addGroup();
  f.in(g, "Timed", "T", {3});
  InstanceConfig kc;
  kc.id = "K";
  kc.group = g;
  kc.arguments = {Binding{keep, ""}};
  f.net->addInstance("Timed", kc);
  InstanceConfig uc;
  uc.id = "U";
  uc.group = g;
  uc.arguments = {Binding{users, ""}};
  f.net->addInstance("Timed", uc);
  f.in(g, "Timed", "D");  // the default number: "D.duration"
  ASSERT_NE(f.net->representation("T.duration"), nullptr);
  ASSERT_NE(f.net->representation("D.duration"), nullptr);
  ASSERT_EQ(f.net->instancesOf("Timed").size(), 4u);
  auto& z = f.add("Timed", "Z", {1});
  f.net->removeGroup(g);
  EXPECT_EQ(f.net->representation("T.duration"), nullptr);
  EXPECT_EQ(f.net->representation("D.duration"), nullptr);
  EXPECT_EQ(f.net->representation("Keep"), keep);
  EXPECT_EQ(f.net->representation("U.duration"), users);
  EXPECT_NE(f.net->representation("Z.duration"), nullptr);
  EXPECT_EQ(f.net->instance("T"), nullptr);
  EXPECT_EQ(f.net->instancesOf("Timed"), (std::vector<BehaviourInstance*>{&z}));
  // The next mission reuses the ids.
  GroupId g2 = f.net->addGroup();
  EXPECT_GT(g2, g);
  auto& t2 = f.in(g2, "Timed", "T", {0.5});
  EXPECT_EQ(f.net->instance("T"), &t2);
  EXPECT_NE(f.net->representation("T.duration"), nullptr);
  f.net->activate(t2);
  f.net->runFor(seconds(1));
  EXPECT_EQ(t2.state(), BehaviourState::Succeeded);
}

// 7: adding and removing a 1000-instance mission over and over leaves the
// network as it was (and, under ASan, leaks nothing).
TEST(Groups, RepeatedMissionsDoNotGrow) {
#ifdef SSTAR_UNDER_TSAN
  const int kRounds = 20;
#else
  const int kRounds = 200;
#endif
  const int kInstances = 1000;
  GroupFixture f;
  auto& roam = f.add("Roam", "Roam");
  auto& h = f.add("Forever", "H");
  f.net->start();
  f.net->runFor(seconds(0.1));
  auto sensor = f.net->representation("Sensor");
  auto input = f.net->representation("Input");
  const size_t instances = f.net->instances().size();
  const size_t reps = f.net->representations().size();
  const size_t sensor_watchers = sensor->watcherCount();
  const size_t input_watchers = input->watcherCount();
  size_t heap_after_warmup = 0;
  for (int round = 0; round < kRounds; ++round) {
    GroupId g = f.net->addGroup();
    f.net->reserve(kInstances, kInstances, g);
    std::vector<BehaviourInstance*> chain;
    for (int i = 0; i < kInstances; ++i) {
      InstanceConfig cfg;
      cfg.id = "W1/P" + std::to_string(i);
      cfg.group = g;
      if (i % 10 == 0) {
        cfg.incompatible_instances = {"Roam"};
        chain.push_back(&f.net->addInstance("Counter", std::move(cfg)));
      } else {
        cfg.numbers = {0.05 * (i % 3)};
        chain.push_back(&f.net->addInstance("Timed", std::move(cfg)));
      }
      if (i > 0) {
        TemporalRule r;
        r.sources = {chain[i - 1]};
        r.event = RuleEvent::Started;
        r.targets = {chain[i]};
        r.delay = seconds(i % 7 == 0 ? 0.01 : 0);
        r.description = "P ; Q";
        f.net->addRule(std::move(r));
      }
    }
    TemporalRule s;
    s.sources = {&roam};
    s.event = RuleEvent::Ended;
    s.action = RuleAction::Stop;
    s.targets = {chain[0]};
    f.net->addRule(std::move(s));
    f.rule({&h}, RuleEvent::Started, RuleAction::Activate, {chain[1]});
    f.net->activate(*chain[0]);
    f.net->runFor(seconds(0.05));
    f.net->removeGroup(g);
    f.trace.drain();
    ASSERT_EQ(f.net->instances().size(), instances) << "round " << round;
    ASSERT_EQ(f.net->representations().size(), reps) << "round " << round;
    ASSERT_EQ(sensor->watcherCount(), sensor_watchers);
    ASSERT_EQ(input->watcherCount(), input_watchers);
    ASSERT_EQ(roam.statusRepresentation().watcherCount(), 0u);
    ASSERT_EQ(h.statusRepresentation().watcherCount(), 0u);
    ASSERT_EQ(roam.status().inhibitions, 0u);
#if defined(__GLIBC__) && !defined(SSTAR_UNDER_TSAN) && !defined(__SANITIZE_ADDRESS__)
    if (round == 20) heap_after_warmup = mallinfo2().uordblks;
#endif
  }
#if defined(__GLIBC__) && !defined(SSTAR_UNDER_TSAN) && !defined(__SANITIZE_ADDRESS__)
  // Heap in use after 180 more missions: within a quarter of what one
  // mission takes (~1 MB), not 180 of them.
  const size_t heap_now = mallinfo2().uordblks;
  EXPECT_LT(heap_now, heap_after_warmup + 256 * 1024)
      << "heap grew from " << heap_after_warmup << " to " << heap_now;
#else
  (void)heap_after_warmup;
#endif
  for (const auto& x : f.exceptions()) ADD_FAILURE() << x.what;
  EXPECT_EQ(f.net->stats().internal_errors, 0u);
}

// 9: a network with groups (running instances, pending timers, inhibitions
// across groups) is destroyed without removing them.
TEST(Groups, DestructorWithGroups) {
  auto input = std::make_shared<SimpleRepresentation>("Input", 0.0);
  {
    GroupFixture f;
    f.net.reset();
    NetworkOptions o;
    o.clock = f.clock;
    o.registry = f.registry.get();
    o.trace = &f.trace;
    f.net = std::make_unique<Network>(o);
    f.net->addRepresentation(input);
    f.net->addNumber("Sensor", 0);
    auto& roam = f.add("Roam", "Roam");
    f.net->start();
    for (int k = 0; k < 3; ++k) {
      GroupId g = f.net->addGroup();
      InstanceConfig mc;
      mc.id = "M" + std::to_string(k);
      mc.group = g;
      mc.incompatible_instances = {"Roam"};
      auto& m = f.net->addInstance("Forever", mc);
      auto& c = f.in(g, "Counter", "C" + std::to_string(k));
      auto& t = f.in(g, "Timed", "T" + std::to_string(k), {0});
      f.rule({&t}, RuleEvent::Ended, RuleAction::Activate, {&m}, 3.0);
      f.rule({&roam}, RuleEvent::Ended, RuleAction::Stop, {&c});
      f.net->activate(c);
      f.net->activate(t);
    }
    f.net->runFor(seconds(1));
    f.net.reset();
  }
  EXPECT_EQ(input->watcherCount(), 0u);
  input->set(1, "after", seconds(0));
}

// 5 and 8 with real threads: supporting behaviours triggered by a sensor
// written in a loop, readers of the tables, and two builders adding and
// removing missions (periodic instances, delayed rules, inhibitions of the
// supporting behaviours) concurrently.
TEST(Groups, StressAddRemoveWhileRunning) {
#ifdef SSTAR_UNDER_TSAN
  const int kRounds = 15;
#else
  const int kRounds = 60;
#endif
  auto registry = makeRegistry();
  registry->add<Roam>();
  registry->add<Ticker>();
  NetworkOptions o;  // a SteadyClock
  o.registry = registry.get();
  o.workers = 2;
  Network net(o);
  auto sensor = net.addNumber("Sensor", 0);
  net.addNumber("Input", 0);
  std::vector<BehaviourInstance*> roams;
  for (int i = 0; i < 3; ++i) {
    InstanceConfig cfg;
    cfg.id = "Roam" + std::to_string(i);
    roams.push_back(&net.addInstance("Roam", std::move(cfg)));
  }
  net.start();
  const size_t instances = net.instances().size();
  const size_t reps = net.representations().size();
  const size_t sensor_watchers = sensor->watcherCount();
  const uint64_t watcher_errors = net.stats().watcher_errors;

  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (int64_t i = 1; !stop; ++i) sensor->set(static_cast<double>(i), "world", net.clock().now());
  });
  std::thread reader([&] {
    while (!stop) {
      auto all = net.instances();
      auto rs = net.representations();
      (void)net.instance("A/P0");
      (void)net.instancesOf("Ticker");
      (void)net.representation("A/P1.duration");
      if (all.size() < instances || rs.size() < reps) ADD_FAILURE() << "tables shrank";
    }
  });
  auto builder = [&](const std::string& prefix, unsigned seed) {
    std::mt19937 rng(seed);
    for (int round = 0; round < kRounds; ++round) {
      GroupId g = net.addGroup();
      std::vector<BehaviourInstance*> mission;
      for (int i = 0; i < 40; ++i) {
        InstanceConfig cfg;
        cfg.id = prefix + "/P" + std::to_string(i);
        cfg.group = g;
        if (i % 4 == 0) {
          cfg.period = seconds(0.0005);
          cfg.incompatible_instances = {roams[static_cast<size_t>(i / 4) % roams.size()]->id()};
          mission.push_back(&net.addInstance("Ticker", std::move(cfg)));
        } else {
          cfg.numbers = {0.0002 * static_cast<double>(rng() % 5)};
          mission.push_back(&net.addInstance("Timed", std::move(cfg)));
        }
      }
      for (int i = 1; i < 40; ++i) {
        TemporalRule r;
        r.sources = {mission[static_cast<size_t>(i - 1)]};
        r.event = i % 2 == 0 ? RuleEvent::Started : RuleEvent::Ended;
        r.targets = {mission[static_cast<size_t>(i)]};
        r.delay = seconds(i % 3 == 0 ? 0.0003 : 0);
        net.addRule(r);
      }
      TemporalRule from_support;
      from_support.sources = {roams[0]};
      from_support.event = RuleEvent::Ended;
      from_support.action = RuleAction::Activate;
      from_support.targets = {mission[5]};
      net.addRule(from_support);
      net.activate(*mission[0]);
      net.activate(*mission[20]);
      // Lets the mission run a little (not a synchronisation: any time will do).
      std::this_thread::sleep_for(std::chrono::microseconds(rng() % 3000));
      net.removeGroup(g);
    }
  };
  std::thread b1(builder, "A", 1u);
  std::thread b2(builder, "B", 2u);
  b1.join();
  b2.join();
  stop = true;
  writer.join();
  reader.join();
  net.waitIdle();
  EXPECT_EQ(net.instances().size(), instances);
  EXPECT_EQ(net.representations().size(), reps);
  EXPECT_EQ(sensor->watcherCount(), sensor_watchers);
  for (auto* r : roams) {
    EXPECT_EQ(r->status().inhibitions, 0u) << r->id();
    EXPECT_EQ(r->state(), BehaviourState::Running) << r->id();
    EXPECT_EQ(r->statusRepresentation().watcherCount(), 0u);
  }
  EXPECT_EQ(net.stats().internal_errors, 0u);
  EXPECT_EQ(net.stats().watcher_errors, watcher_errors);
  for (const auto& x : net.exceptions().since(0)) ADD_FAILURE() << x.source << ": " << x.what;
}

}  // namespace
}  // namespace sstar_test
