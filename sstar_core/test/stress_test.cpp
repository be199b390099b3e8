// 10k behaviours, random inhibition from several threads, triggers and
// stops in between: every counter must come back to zero, nothing may hang,
// and (in the ThreadSanitizer build) no race may be reported.
#include <random>

#include "test_support.h"

namespace sstar_test {
namespace {

TEST(Stress, TenThousandBehavioursRandomInhibition) {
#ifdef SSTAR_UNDER_TSAN
  const int kOpsPerThread = 10000;
#else
  const int kOpsPerThread = 40000;
#endif
  const int kBehaviours = 10000;
  Fixture f(2);
  std::vector<BehaviourInstance*> all;
  for (int i = 0; i < kBehaviours; ++i) {
    // Every 50th is triggered by "Input"; the rest are continuous without triggers.
    all.push_back(&f.add(i % 50 == 0 ? "Counter" : "Forever", "S" + std::to_string(i)));
  }
  // A few inhibitors by type, so inhibitions also arrive through mutual inhibition.
  std::vector<BehaviourInstance*> inhibitors;
  for (int i = 0; i < 4; ++i) {
    InstanceConfig cfg;
    cfg.id = "Inhibitor" + std::to_string(i);
    cfg.incompatible_types = {"Counter"};
    inhibitors.push_back(&f.net->addInstance("Forever", cfg));
  }
  for (auto* b : all) f.net->activate(*b);
  f.net->waitIdle();

  std::atomic<int> done{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      std::mt19937 rng(1234 + t);
      std::uniform_int_distribution<int> pick(0, kBehaviours - 1);
      std::vector<BehaviourInstance*> held;
      auto input = f.net->representationAs<double>("Input");
      for (int op = 0; op < kOpsPerThread; ++op) {
        int r = static_cast<int>(rng() % 100);
        if (r < 45 || held.empty()) {
          BehaviourInstance* b = all[pick(rng)];
          f.net->inhibit(*b);
          held.push_back(b);
        } else if (r < 90) {
          size_t i = rng() % held.size();
          f.net->release(*held[i]);
          held[i] = held.back();
          held.pop_back();
        } else if (r < 92) {
          input->set(op, "stress", f.clock->now());
        } else {
          BehaviourInstance* inh = inhibitors[rng() % inhibitors.size()];
          if (inh->status().lifecycle == BehaviourState::Running) {
            f.net->stop(*inh);
          } else {
            f.net->activate(*inh);
          }
        }
      }
      for (auto* b : held) f.net->release(*b);
      ++done;
    });
  }
  for (auto& t : threads) t.join();
  for (auto* inh : inhibitors) f.net->stop(*inh);
  f.net->waitIdle();
  EXPECT_EQ(done, 3);
  size_t nonzero = 0;
  for (auto* b : all) {
    auto s = b->status();
    if (s.inhibitions != 0) ++nonzero;
    EXPECT_EQ(s.lifecycle, BehaviourState::Running) << b->id();
  }
  EXPECT_EQ(nonzero, 0u);
  EXPECT_TRUE(f.exceptions().empty()) << f.exceptions().front().what;
  // The trace lost nothing: one event per transition, contiguous.
  auto records = f.trace.drain();
  EXPECT_EQ(records.size(), f.net->stats().trace_seq);
  for (size_t i = 0; i < records.size(); ++i) ASSERT_EQ(records[i].seq, i + 1);
}

}  // namespace
}  // namespace sstar_test

namespace sstar_test {
namespace {

// A triggered behaviour's first cycle after each activation is marked first
// (CycleContext::firstCycle), even when a trigger wakes it before the
// activation's own wake-up arrives, and no later cycle is.
class FirstCycleProbe final : public PureBehaviour {
 public:
  static std::atomic<int> firsts, not_first;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "FirstCycleProbe";
    m.inputs = {{"input", "", "Input", /*trigger=*/true}};
    return m;
  }
  explicit FirstCycleProbe(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    (ctx.firstCycle() ? firsts : not_first).fetch_add(1);
    // Two cycles per activation: the first, and one more on a trigger.
    return ++cycles_ % 2 == 0 ? CycleResult::Succeeded : CycleResult::Continue;
  }

 private:
  int cycles_ = 0;
};
std::atomic<int> FirstCycleProbe::firsts{0};
std::atomic<int> FirstCycleProbe::not_first{0};

// Inhibited by the probe: sending hundreds of inhibitions when it starts
// widens the moment between its start and its activation's wake-up, in
// which the writer's triggers land.
class Sink final : public PureBehaviour {
 public:
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Sink";
    m.termination = Termination::Continuous;
    return m;
  }
  explicit Sink(const InstanceConfig&) {}
  CycleResult cycle(CycleContext&) override { return CycleResult::Continue; }
};

TEST(Stress, FirstCycleIsMarkedWhateverWakesIt) {
#ifdef SSTAR_UNDER_TSAN
  const int kActivations = 100;
#else
  const int kActivations = 300;
#endif
  BehaviourRegistry registry;
  registry.add<FirstCycleProbe>();
  registry.add<Sink>();
  NetworkOptions o;
  o.registry = &registry;
  o.workers = 2;
  Network net(o);
  auto input = net.addNumber("Input", 0);
  for (int i = 0; i < 300; ++i) net.activate(net.addInstance("Sink", InstanceConfig{}));
  InstanceConfig cfg;
  cfg.incompatible_types = {"Sink"};
  BehaviourInstance& probe = net.addInstance("FirstCycleProbe", cfg);
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    double v = 0;
    while (!stop) input->set(++v, "writer", net.clock().now());
  });
  for (int k = 0; k < kActivations; ++k) {
    net.activate(probe);
    // Waits for the end (the writer's triggers give the second cycle).
    while (!probe.status().ended()) std::this_thread::yield();
    net.waitIdle();
  }
  stop = true;
  writer.join();
  EXPECT_EQ(FirstCycleProbe::firsts.load(), kActivations);
  EXPECT_EQ(FirstCycleProbe::not_first.load(), kActivations);
}

}  // namespace
}  // namespace sstar_test
