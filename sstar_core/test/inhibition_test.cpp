// Mutual inhibition (4.1.4, 5.4): counters that pair up.
#include "test_support.h"

namespace sstar_test {
namespace {

InstanceConfig inhibitor(const std::string& id, std::vector<std::string> types) {
  InstanceConfig cfg;
  cfg.id = id;
  cfg.incompatible_types = std::move(types);
  return cfg;
}

TEST(Inhibition, StartInhibitsEndReleases) {
  Fixture f;
  auto& victim = f.add("Forever", "V");
  auto& inh = f.net->addInstance("Forever", inhibitor("I", {"Counter"}));
  auto& c1 = f.add("Counter", "C1");
  auto& c2 = f.add("Counter", "C2");
  f.net->activate(victim);
  f.net->activate(c1);
  f.net->waitIdle();
  f.net->activate(inh);
  f.net->waitIdle();
  // Every instance of the incompatible type, running or not, is inhibited.
  EXPECT_EQ(c1.state(), BehaviourState::Inhibited);
  EXPECT_EQ(c1.status().inhibitions, 1u);
  EXPECT_EQ(c2.status().inhibitions, 1u);
  EXPECT_EQ(c2.state(), BehaviourState::Dormant);  // a dormant one just carries the count
  EXPECT_EQ(victim.status().inhibitions, 0u);
  EXPECT_EQ(inh.holding(), (std::vector<std::string>{"C1", "C2"}));
  f.net->stop(inh);
  f.net->waitIdle();
  EXPECT_EQ(c1.state(), BehaviourState::Running);
  EXPECT_EQ(c1.status().inhibitions, 0u);
  EXPECT_EQ(c2.status().inhibitions, 0u);
  EXPECT_TRUE(inh.holding().empty());
}

// An instance added while an inhibitor holds its inhibitions is inhibited
// too, from the moment it is added (a mission that arrives while Collide
// backs off), and released with the rest; one added after the release is
// free. By type and by id, once each.
TEST(Inhibition, InstancesAddedWhileInhibitionsAreHeldStartInhibited) {
  Fixture f;
  InstanceConfig ic = inhibitor("I", {"Counter"});
  ic.incompatible_instances = {"Named"};
  auto& inh = f.net->addInstance("Forever", std::move(ic));
  f.net->activate(inh);
  f.net->waitIdle();
  ASSERT_EQ(inh.state(), BehaviourState::Running);
  EXPECT_TRUE(inh.holding().empty());  // nothing to inhibit yet
  auto& late = f.add("Counter", "Late");
  auto& named = f.add("Forever", "Named");
  auto& other = f.add("Forever", "Other");
  EXPECT_EQ(late.status().inhibitions, 1u);
  EXPECT_EQ(named.status().inhibitions, 1u);
  EXPECT_EQ(other.status().inhibitions, 0u);
  EXPECT_EQ(inh.holding(), (std::vector<std::string>{"Late", "Named"}));
  f.net->activate(late);
  f.net->waitIdle();
  EXPECT_EQ(late.state(), BehaviourState::Inhibited);  // started, waits for the release
  f.net->stop(inh);
  f.net->waitIdle();
  EXPECT_EQ(late.status().inhibitions, 0u);
  EXPECT_EQ(named.status().inhibitions, 0u);
  EXPECT_NE(late.state(), BehaviourState::Inhibited);
  EXPECT_TRUE(inh.holding().empty());
  auto& after = f.add("Counter", "After");
  EXPECT_EQ(after.status().inhibitions, 0u);
  // Re-activated, it inhibits what is there again (and only once each).
  f.net->activate(inh);
  f.net->waitIdle();
  EXPECT_EQ(after.status().inhibitions, 1u);
  auto& again = f.add("Counter", "Again");
  EXPECT_EQ(again.status().inhibitions, 1u);
  EXPECT_EQ(after.status().inhibitions, 1u);
  for (const auto& x : f.exceptions()) ADD_FAILURE() << x.what;
}

TEST(Inhibition, CountersPairAcrossOverlappingInhibitors) {
  Fixture f;
  auto& c = f.add("Counter", "C");
  auto& i1 = f.net->addInstance("Forever", inhibitor("I1", {"Counter"}));
  auto& i2 = f.net->addInstance("Forever", inhibitor("I2", {"Counter"}));
  f.net->activate(c);
  f.net->activate(i1);
  f.net->activate(i2);
  f.net->inhibit(c);  // an external request too
  f.net->waitIdle();
  EXPECT_EQ(c.status().inhibitions, 3u);
  f.net->stop(i1);
  f.net->waitIdle();
  EXPECT_EQ(c.state(), BehaviourState::Inhibited);
  f.net->release(c);
  f.net->stop(i2);
  f.net->waitIdle();
  EXPECT_EQ(c.status().inhibitions, 0u);
  EXPECT_EQ(c.state(), BehaviourState::Running);
}

TEST(Inhibition, InhibitedIgnoresTriggersAndResumesWithACycle) {
  Counter::shared.cycles = 0;
  Counter::shared.resumed = 0;
  Fixture f;
  auto& c = f.add("Counter", "C");
  f.net->activate(c);
  f.net->waitIdle();
  f.net->inhibit(c);
  auto input = f.net->representationAs<double>("Input");
  input->set(1, "t", f.clock->now());
  input->set(2, "t", f.clock->now());
  f.net->waitIdle();
  EXPECT_EQ(Counter::shared.cycles, 1);
  f.net->release(c);
  f.net->waitIdle();
  EXPECT_EQ(Counter::shared.cycles, 2);
  EXPECT_EQ(Counter::shared.resumed, 1);
}

TEST(Inhibition, ReleaseWithoutInhibitIsRecordedNotUnderflowed) {
  Fixture f;
  auto& c = f.add("Counter", "C");
  f.net->release(c);
  EXPECT_EQ(c.status().inhibitions, 0u);
  auto ex = f.exceptions();
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0].kind, ExceptionKind::RuntimeError);
}

// An instance started while inhibited sends its own inhibitions only once it
// executes; two mutually incompatible behaviours cannot lock each other.
TEST(Inhibition, MutuallyIncompatibleDoNotDeadlock) {
  Fixture f;
  auto& a = f.net->addInstance("Forever", inhibitor("A", {"Counter"}));
  InstanceConfig bc;
  bc.id = "B";
  bc.incompatible_instances = {"A"};
  auto& b = f.net->addInstance("Counter", bc);
  f.net->activate(a);
  f.net->activate(b);  // starts inhibited by A; must not inhibit A
  f.net->waitIdle();
  EXPECT_EQ(b.state(), BehaviourState::Inhibited);
  EXPECT_EQ(a.state(), BehaviourState::Running);
  EXPECT_TRUE(b.holding().empty());
  f.net->stop(a);
  f.net->waitIdle();
  EXPECT_EQ(b.state(), BehaviourState::Running);
  EXPECT_EQ(b.holding(),
            (std::vector<std::string>{"A"}));  // now it executes: A (ended) carries its count
  EXPECT_EQ(a.status().inhibitions, 1u);
  f.net->stop(b);
  f.net->waitIdle();
  EXPECT_EQ(a.status().inhibitions, 0u);
}

struct Drive {
  double v = 0;
};
Drive operator+(const Drive& a, const Drive& b) { return {a.v + b.v}; }

}  // namespace
}  // namespace sstar_test

namespace sstar {
template <>
struct RepresentationTraits<sstar_test::Drive> {
  static const char* typeName() { return "Drive"; }
  static FieldTable<sstar_test::Drive> fields() {
    return FieldTable<sstar_test::Drive>().add("v", &sstar_test::Drive::v);
  }
};
}  // namespace sstar

namespace sstar_test {
namespace {

/// Contributes +amount to the fusing "Drive" representation every cycle.
class Pusher : public PureBehaviour {
 public:
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Pusher";
    m.inputs = {SlotSpec{"amount", "number", "", false, ""}};
    m.outputs = {SlotSpec{"drive", "Drive", "Drive", false, ""}};
    m.params = {ParamSpec{"amount", "amount", kNumberArg, "", 1.0, ""}};
    m.termination = Termination::Continuous;
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    ctx.contribute(0, Drive{ctx.number(0)});
    return CycleResult::Continue;
  }
};

// Cooperation (5.5.5): contributions sum; an inhibited or ended writer's
// contribution is withdrawn, and restored when it resumes.
TEST(Fusion, ContributionsSumAndFollowTheWriters) {
  Fixture f;
  f.registry->add<Pusher>();
  auto drive = f.net->addFusing<Drive>("Drive");
  auto& go = f.add("Pusher", "GoTo", {0.5});
  auto& safe = f.add("Pusher", "Safe", {-0.2});
  f.net->activate(go);
  f.net->activate(safe);
  f.net->waitIdle();
  EXPECT_DOUBLE_EQ(drive->get().v, 0.3);
  f.net->inhibit(go);
  f.net->waitIdle();
  EXPECT_DOUBLE_EQ(drive->get().v, -0.2);
  f.net->release(go);
  f.net->waitIdle();
  EXPECT_DOUBLE_EQ(drive->get().v, 0.3);
  f.net->stop(safe);
  f.net->waitIdle();
  EXPECT_DOUBLE_EQ(drive->get().v, 0.5);
  EXPECT_EQ(drive->contributors(), 1u);
}

}  // namespace
}  // namespace sstar_test
