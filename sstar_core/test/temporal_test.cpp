// The meaning of every temporal connector (DESIGN 3.1), as the runtime rules
// the compiler will emit, on a manual clock: exact and deterministic.
#include "test_support.h"

namespace sstar_test {
namespace {

bool hasViolation(const Fixture& f, const std::string& target) {
  for (const auto& e : f.exceptions()) {
    if (e.kind == ExceptionKind::TemporalViolation && e.source == target) return true;
  }
  return false;
}

// A ; B   e(A) <= s(B): B activated when A has ended, at that instant.
TEST(Temporal, SequenceStartsBWhenAEnds) {
  Fixture f;
  auto& a = f.timed("A", 1.0);
  auto& b = f.timed("B", 0.5);
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&b});
  f.net->activate(a);
  f.net->runUntil(seconds(0.9));
  EXPECT_EQ(b.state(), BehaviourState::Dormant);
  f.net->runUntil(seconds(5));
  EXPECT_EQ(a.state(), BehaviourState::Succeeded);
  EXPECT_EQ(b.state(), BehaviourState::Succeeded);
  EXPECT_DOUBLE_EQ(endOf(a), 1.0);
  EXPECT_DOUBLE_EQ(startOf(b), 1.0);
  EXPECT_DOUBLE_EQ(endOf(b), 1.5);
}

// A ; B where A is a composite: B waits for the last member (a join).
TEST(Temporal, SequenceAfterCompositeWaitsForAllMembers) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& a1 = f.timed("A1", 0.3);
  auto& a2 = f.timed("A2", 0.7);
  auto& b = f.timed("B", 0.1);
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&a1, &a2});
  f.rule({&a1, &a2}, RuleEvent::Ended, RuleAction::Activate, {&b});
  f.net->activate(s);
  f.net->runUntil(seconds(2));
  EXPECT_DOUBLE_EQ(startOf(b), 0.7);
  EXPECT_EQ(b.state(), BehaviourState::Succeeded);
}

// A starts with B   s(A) = s(B): both activated at the same dispatch instant,
// and the trace shows both starts with one timestamp.
TEST(Temporal, StartsWithSharesOneInstant) {
  Fixture f;
  f.clock->set(seconds(3));
  auto& s = f.add(kStartBehaviour, "S");
  auto& a = f.timed("A", 0.2);
  auto& b = f.timed("B", 0.4);
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&a, &b});
  f.net->activate(s);
  f.net->runUntil(seconds(4));
  EXPECT_DOUBLE_EQ(startOf(a), 3.0);
  EXPECT_DOUBLE_EQ(startOf(b), 3.0);
  std::vector<Time> starts;
  for (const auto& r : f.trace.drain()) {
    if (r.to == BehaviourState::Running && (r.instance == "A" || r.instance == "B"))
      starts.push_back(r.time);
  }
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_EQ(starts[0], starts[1]);
}

// A within B   s(B) <= s(A), e(A) <= e(B): A activated once B runs; B
// (continuous) stopped when A ends.
TEST(Temporal, WithinStopsContinuousBWhenAEnds) {
  Fixture f;
  auto& b = f.add("Forever", "B");
  auto& a = f.timed("A", 2.0);
  f.rule({&b}, RuleEvent::Started, RuleAction::Activate, {&a});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Stop, {&b});
  f.rule({&b}, RuleEvent::Ended, RuleAction::Violation, {&a}, 0, RuleGuard::NotEnded, "A within B");
  f.clock->set(seconds(1));
  f.net->activate(b);
  f.net->runUntil(seconds(10));
  EXPECT_DOUBLE_EQ(startOf(b), 1.0);
  EXPECT_DOUBLE_EQ(startOf(a), 1.0);
  EXPECT_DOUBLE_EQ(endOf(a), 3.0);
  EXPECT_DOUBLE_EQ(endOf(b), 3.0);
  EXPECT_TRUE(b.status().stopped);
  EXPECT_FALSE(a.status().stopped);
  EXPECT_FALSE(hasViolation(f, "A"));
}

// ... and B ending first is a temporal violation, recorded, never silent.
TEST(Temporal, WithinViolationWhenBEndsFirst) {
  Fixture f;
  auto& b = f.timed("B", 1.0);  // a terminating B that finishes too early
  auto& a = f.timed("A", 2.0);
  f.rule({&b}, RuleEvent::Started, RuleAction::Activate, {&a});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Stop, {&b});
  f.rule({&b}, RuleEvent::Ended, RuleAction::Violation, {&a}, 0, RuleGuard::NotEnded, "A within B");
  f.net->activate(b);
  f.net->runUntil(seconds(5));
  ASSERT_TRUE(hasViolation(f, "A"));
  auto ex = f.exceptions();
  EXPECT_EQ(ex[0].what, "A within B");
  EXPECT_EQ(toSeconds(ex[0].stamp), 1.0);
  EXPECT_DOUBLE_EQ(endOf(a), 2.0);  // A itself carries on
}

// A during B   s(B) <= s(A) <= e(B): A activated once B runs; A may outlive B.
TEST(Temporal, DuringMayOutliveB) {
  Fixture f;
  auto& b = f.timed("B", 1.0);
  auto& a = f.timed("A", 3.0);
  f.rule({&b}, RuleEvent::Started, RuleAction::Activate, {&a});
  f.net->activate(b);
  f.net->runUntil(seconds(5));
  EXPECT_DOUBLE_EQ(startOf(a), 0.0);
  EXPECT_DOUBLE_EQ(endOf(b), 1.0);
  EXPECT_DOUBLE_EQ(endOf(a), 3.0);
  EXPECT_TRUE(f.exceptions().empty());
}

// A starts after t B   s(A) >= e(B) + t: exactly e(B) + t on the manual clock.
TEST(Temporal, StartsAfterDelay) {
  Fixture f;
  auto& b = f.timed("B", 1.0);
  auto& a = f.timed("A", 0.5);
  f.rule({&b}, RuleEvent::Ended, RuleAction::Activate, {&a}, 2.5);
  f.net->activate(b);
  f.net->runUntil(seconds(3.4));
  EXPECT_EQ(a.state(), BehaviourState::Dormant);
  f.net->runUntil(seconds(10));
  EXPECT_DOUBLE_EQ(startOf(a), 3.5);
  EXPECT_DOUBLE_EQ(endOf(a), 4.0);
}

// starts after with the default t = 0 behaves like ';'.
TEST(Temporal, StartsAfterZeroDelay) {
  Fixture f;
  auto& b = f.timed("B", 1.0);
  auto& a = f.timed("A", 0.5);
  f.rule({&b}, RuleEvent::Ended, RuleAction::Activate, {&a}, 0.0);
  f.net->activate(b);
  f.net->runUntil(seconds(3));
  EXPECT_DOUBLE_EQ(startOf(a), 1.0);
}

// A ends with B   e(A) = e(B): B is the reference; A stopped when B ends.
TEST(Temporal, EndsWithStopsAWhenBEnds) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& a = f.add("Forever", "A");
  auto& b = f.timed("B", 1.5);
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&a, &b});
  f.rule({&b}, RuleEvent::Ended, RuleAction::Stop, {&a});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Violation, {&b}, 0, RuleGuard::NotEnded,
         "A ends with B");
  f.net->activate(s);
  f.net->runUntil(seconds(5));
  EXPECT_DOUBLE_EQ(endOf(a), 1.5);
  EXPECT_DOUBLE_EQ(endOf(b), 1.5);
  EXPECT_TRUE(a.status().stopped);
  EXPECT_TRUE(f.exceptions().empty());
}

// ... A ending first is a violation.
TEST(Temporal, EndsWithViolationWhenAEndsFirst) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& a = f.timed("A", 0.5);
  auto& b = f.timed("B", 1.5);
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&a, &b});
  f.rule({&b}, RuleEvent::Ended, RuleAction::Stop, {&a});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Violation, {&b}, 0, RuleGuard::NotEnded,
         "A ends with B");
  f.net->activate(s);
  f.net->runUntil(seconds(5));
  EXPECT_TRUE(hasViolation(f, "B"));
}

// A ends during B   s(B) <= e(A) <= e(B): started together, A stopped if B
// ends first.
TEST(Temporal, EndsDuringStopsAIfBEndsFirst) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& a = f.add("Forever", "A");
  auto& b = f.timed("B", 1.0);
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&a, &b});
  f.rule({&b}, RuleEvent::Ended, RuleAction::Stop, {&a});
  f.rule({&a}, RuleEvent::Ended, RuleAction::Violation, {&b}, 0, RuleGuard::NotStarted,
         "A ends during B");
  f.net->activate(s);
  f.net->runUntil(seconds(3));
  EXPECT_DOUBLE_EQ(startOf(a), startOf(b));
  EXPECT_DOUBLE_EQ(endOf(a), 1.0);
  EXPECT_TRUE(f.exceptions().empty());
}

// ... A ending before B has started is a violation (B delayed here).
TEST(Temporal, EndsDuringViolationWhenAEndsBeforeBStarts) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& a = f.timed("A", 0.2);
  auto& b = f.timed("B", 1.0);
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&a});
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&b}, 0.5);
  f.rule({&a}, RuleEvent::Ended, RuleAction::Violation, {&b}, 0, RuleGuard::NotStarted,
         "A ends during B");
  f.net->activate(s);
  f.net->runUntil(seconds(3));
  EXPECT_TRUE(hasViolation(f, "B"));
}

// [b1, b2, b3)  all s(bi) equal.
TEST(Temporal, StartAlignedList) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& b1 = f.timed("b1", 0.1);
  auto& b2 = f.timed("b2", 0.6);
  auto& b3 = f.add("Forever", "b3");
  f.clock->set(seconds(2));
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&b1, &b2, &b3});
  f.net->activate(s);
  f.net->runUntil(seconds(3));
  EXPECT_DOUBLE_EQ(startOf(b1), 2.0);
  EXPECT_DOUBLE_EQ(startOf(b2), 2.0);
  EXPECT_DOUBLE_EQ(startOf(b3), 2.0);
}

// (b1, b2, b3]  the list ends when its last terminating member ends;
// continuous members are stopped then; with duration estimates, starts are
// staggered so that they finish together (delays from the list's Start).
TEST(Temporal, EndAlignedListStaggersAndStops) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  auto& e = f.add(kEndBehaviour, "E");
  auto& b1 = f.timed("b1", 0.5);
  auto& b2 = f.timed("b2", 1.5);
  auto& c = f.add("Forever", "c");
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&b2, &c});
  f.rule({&s}, RuleEvent::Started, RuleAction::Activate, {&b1}, 1.0);  // 1.5 - 0.5
  f.rule({&b1, &b2}, RuleEvent::Ended, RuleAction::Stop, {&c});
  f.rule({&b1, &b2, &c}, RuleEvent::Ended, RuleAction::Activate, {&e});
  f.net->activate(s);
  f.net->runUntil(seconds(5));
  EXPECT_DOUBLE_EQ(startOf(b1), 1.0);
  EXPECT_DOUBLE_EQ(endOf(b1), 1.5);
  EXPECT_DOUBLE_EQ(endOf(b2), 1.5);
  EXPECT_DOUBLE_EQ(endOf(c), 1.5);
  EXPECT_TRUE(c.status().stopped);
  EXPECT_EQ(e.state(), BehaviourState::Succeeded);
  EXPECT_DOUBLE_EQ(endOf(e), 1.5);
}

// Start/End pseudo-behaviours are instant: start and end share one timestamp
// and never run a cycle.
TEST(Temporal, PseudoBehavioursAreInstant) {
  Fixture f;
  auto& s = f.add(kStartBehaviour, "S");
  f.clock->set(seconds(7));
  f.net->activate(s);
  f.net->waitIdle();
  EXPECT_EQ(s.state(), BehaviourState::Succeeded);
  EXPECT_DOUBLE_EQ(startOf(s), 7.0);
  EXPECT_DOUBLE_EQ(endOf(s), 7.0);
  EXPECT_EQ(s.status().cycles, 0u);
}

// A failed behaviour counts as ended for ';' and leaves a record.
TEST(Temporal, FailureEndsAndIsRecorded) {
  Fixture f;
  auto& a = f.add("Failing", "A");
  auto& b = f.timed("B", 0.1);
  f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&b});
  f.net->activate(a);
  f.net->runUntil(seconds(1));
  EXPECT_EQ(a.state(), BehaviourState::Failed);
  EXPECT_EQ(b.state(), BehaviourState::Succeeded);
  auto ex = f.exceptions();
  ASSERT_EQ(ex.size(), 1u);
  EXPECT_EQ(ex[0].kind, ExceptionKind::BehaviourFailed);
  EXPECT_EQ(ex[0].source, "A");
}

TEST(Temporal, RulesOnSucceededOrFailedOnly) {
  Fixture f;
  auto& a = f.add("Failing", "A");
  auto& on_ok = f.timed("OnOk", 0.1);
  auto& on_fail = f.timed("OnFail", 0.1);
  f.rule({&a}, RuleEvent::Succeeded, RuleAction::Activate, {&on_ok});
  f.rule({&a}, RuleEvent::Failed, RuleAction::Activate, {&on_fail});
  f.net->activate(a);
  f.net->runUntil(seconds(1));
  EXPECT_EQ(on_ok.state(), BehaviourState::Dormant);
  EXPECT_EQ(on_fail.state(), BehaviourState::Succeeded);
}

TEST(Temporal, RuleValidation) {
  Fixture f;
  auto& a = f.timed("A", 1);
  Fixture other;
  auto& foreign = other.timed("X", 1);
  EXPECT_THROW(f.rule({}, RuleEvent::Ended, RuleAction::Activate, {&a}), ConfigError);
  EXPECT_THROW(f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {}), ConfigError);
  EXPECT_THROW(f.rule({&a}, RuleEvent::Ended, RuleAction::Activate, {&foreign}), ConfigError);
}

}  // namespace
}  // namespace sstar_test

namespace sstar_test {
namespace {

// Stopping a group (a phase that a connector stops): activating its cancel
// marker disarms the rules inside it, so stopping its running member does not
// start the member after it, and a delayed activation in flight is dropped.
TEST(Temporal, UnlessActivatedDisarmsAStoppedGroup) {
  Fixture f;
  auto& x = f.timed("G/x", 1.0);
  auto& y = f.timed("G/y", 1.0);
  auto& z = f.timed("G/z", 1.0);
  auto& cancel = f.add(kEndBehaviour, "G/cancel");
  auto& stopper = f.timed("stopper", 0.5);
  TemporalRule next;
  next.sources = {&x};
  next.event = RuleEvent::Ended;
  next.action = RuleAction::Activate;
  next.targets = {&y};
  next.unless_activated = {&cancel};
  f.net->addRule(next);
  TemporalRule later = next;
  later.targets = {&z};
  later.delay = seconds(2);
  f.net->addRule(later);
  f.rule({&stopper}, RuleEvent::Ended, RuleAction::Activate, {&cancel});
  f.rule({&stopper}, RuleEvent::Ended, RuleAction::Stop, {&x});
  f.net->activate(x);
  f.net->activate(stopper);
  f.net->runUntil(seconds(5));
  EXPECT_EQ(x.state(), BehaviourState::Succeeded);
  EXPECT_TRUE(x.status().stopped);
  EXPECT_DOUBLE_EQ(endOf(x), 0.5);
  EXPECT_EQ(y.state(), BehaviourState::Dormant);
  EXPECT_EQ(z.state(), BehaviourState::Dormant);

  // Without the marker activated the same rules run normally.
  Fixture g;
  auto& x2 = g.timed("G/x", 1.0);
  auto& y2 = g.timed("G/y", 1.0);
  auto& cancel2 = g.add(kEndBehaviour, "G/cancel");
  TemporalRule n2;
  n2.sources = {&x2};
  n2.event = RuleEvent::Ended;
  n2.action = RuleAction::Activate;
  n2.targets = {&y2};
  n2.unless_activated = {&cancel2};
  g.net->addRule(n2);
  g.net->activate(x2);
  g.net->runUntil(seconds(5));
  EXPECT_DOUBLE_EQ(startOf(y2), 1.0);
}

TEST(Temporal, UnlessActivatedMustBeInTheNetwork) {
  Fixture f, other;
  auto& a = f.timed("A", 1.0);
  auto& foreign = other.timed("F", 1.0);
  TemporalRule r;
  r.sources = {&a};
  r.targets = {&a};
  r.unless_activated = {&foreign};
  EXPECT_THROW(f.net->addRule(r), ConfigError);
}

}  // namespace
}  // namespace sstar_test
