#include "sstar_core/registry.h"

#include "sstar_core/instance.h"

namespace sstar {

namespace {

/// Start and End pseudo-behaviours (5.2.2): synchronisation anchors that end
/// in the instant they start. They never run a cycle.
class PseudoBehaviour final : public PureBehaviour {
 public:
  CycleResult cycle(CycleContext&) override { return CycleResult::Succeeded; }
};

BehaviourManifest pseudoManifest(const char* name, const char* what) {
  BehaviourManifest m;
  m.name = name;
  m.description = what;
  m.termination = Termination::Terminating;
  m.instant = true;
  return m;
}

/// The while-ensure pseudo-behaviour (5.2.3-5.2.4): runs for the block's
/// duration, evaluates the predicate every period and records each failure in
/// the exception queue; the block's prohibited behaviours are its
/// incompatible list, so they stay inhibited while it runs.
class WhileEnsure final : public PureBehaviour {
 public:
  explicit WhileEnsure(const InstanceConfig& cfg) : predicate_(cfg.predicate) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (!predicate_) return CycleResult::Continue;
    Predicate::Result r = predicate_->evaluate();
    if (!r.holds) {
      auto values = std::move(r.values);
      if (!r.error.empty()) values.emplace_back("error", Value(r.error));
      ctx.raise(r.error.empty() ? ExceptionKind::PredicateFailed : ExceptionKind::RuntimeError,
                predicate_->text(), std::move(values));
    }
    return CycleResult::Continue;
  }

 private:
  PredicatePtr predicate_;
};

BehaviourManifest whileEnsureManifest() {
  BehaviourManifest m;
  m.name = kWhileEnsureBehaviour;
  m.description =
      "Evaluates a while block's ensure predicate every period and inhibits its prohibited "
      "behaviours";
  m.termination = Termination::Continuous;
  m.period = seconds(0.1);
  m.prohibits = true;
  return m;
}

void addBuiltins(BehaviourRegistry& r) {
  r.add(pseudoManifest(kStartBehaviour, "Start pseudo-behaviour of a group (synchronisation only)"),
        [](const InstanceConfig&) { return std::make_unique<PseudoBehaviour>(); });
  r.add(pseudoManifest(kEndBehaviour, "End pseudo-behaviour of a group (synchronisation only)"),
        [](const InstanceConfig&) { return std::make_unique<PseudoBehaviour>(); });
  r.add(whileEnsureManifest(),
        [](const InstanceConfig& cfg) { return std::make_unique<WhileEnsure>(cfg); });
}

}  // namespace

BehaviourRegistry::BehaviourRegistry() { addBuiltins(*this); }

BehaviourRegistry& BehaviourRegistry::global() {
  static BehaviourRegistry registry;
  return registry;
}

void BehaviourRegistry::add(BehaviourManifest manifest, Factory factory) {
  std::vector<std::string> problems = manifest.validate();
  if (!factory) problems.emplace_back("no factory");
  if (!problems.empty()) {
    std::string msg = "behaviour '" + manifest.name + "' cannot be registered:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw std::invalid_argument(msg);
  }
  std::lock_guard<std::mutex> lock(lock_);
  if (entries_.count(manifest.name) != 0) {
    throw std::invalid_argument("behaviour '" + manifest.name + "' is already registered");
  }
  std::string name = manifest.name;
  auto added = entries_
                   .emplace(std::move(name),
                            std::make_unique<Entry>(Entry{std::move(manifest), std::move(factory)}))
                   .first;
  try {
    index_.emplace(added->second->manifest.name, added->second.get());
  } catch (...) {
    entries_.erase(added);  // in both or in neither
    throw;
  }
}

const BehaviourRegistry::Entry* BehaviourRegistry::find(const std::string& name) const {
  std::lock_guard<std::mutex> lock(lock_);
  auto it = index_.find(name);
  return it == index_.end() ? nullptr : it->second;
}

std::vector<std::string> BehaviourRegistry::names() const {
  std::lock_guard<std::mutex> lock(lock_);
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.first);
  return out;
}

}  // namespace sstar
