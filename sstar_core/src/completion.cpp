#include "sstar_core/completion.h"

#include <algorithm>
#include <set>

namespace sstar {

namespace {
void defaultsOf(const BehaviourManifest& m, std::set<std::string>& out) {
  for (const auto& s : m.inputs) {
    if (!s.default_rep.empty()) out.insert(s.default_rep);
  }
  for (const auto& s : m.outputs) {
    if (!s.default_rep.empty()) out.insert(s.default_rep);
  }
}
}  // namespace

CompleteNetwork completeNetwork(const std::vector<const BehaviourManifest*>& manifests,
                                const std::vector<std::string>& sensors_and_actuators,
                                const std::vector<std::string>& mission_behaviours) {
  CompleteNetwork result;
  std::set<std::string> reps(sensors_and_actuators.begin(), sensors_and_actuators.end());
  std::set<std::string> included;
  auto find = [&](const std::string& name) -> const BehaviourManifest* {
    for (const auto* m : manifests) {
      if (m->name == name) return m;
    }
    return nullptr;
  };
  for (const auto& name : mission_behaviours) {
    const auto* m = find(name);
    if (m == nullptr) {
      if (std::find(result.unknown.begin(), result.unknown.end(), name) == result.unknown.end()) {
        result.unknown.push_back(name);
      }
      continue;
    }
    included.insert(name);
    defaultsOf(*m, reps);
  }
  std::vector<const BehaviourManifest*> candidates;
  for (const auto* m : manifests) {
    if (m->reactive && m->enumerated) candidates.push_back(m);
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto* m : candidates) {
      if (included.count(m->name) != 0) continue;
      std::set<std::string> used;
      defaultsOf(*m, used);
      bool touches = std::any_of(used.begin(), used.end(),
                                 [&](const std::string& r) { return reps.count(r) != 0; });
      if (!touches) continue;
      included.insert(m->name);
      result.supporting.push_back(m->name);
      reps.insert(used.begin(), used.end());
      changed = true;
    }
  }
  result.representations.assign(reps.begin(), reps.end());
  return result;
}

CompleteNetwork completeNetwork(const BehaviourRegistry& registry,
                                const std::vector<std::string>& sensors_and_actuators,
                                const std::vector<std::string>& mission_behaviours) {
  std::vector<const BehaviourManifest*> manifests;
  for (const auto& name : registry.names()) {
    if (const auto* e = registry.find(name)) manifests.push_back(&e->manifest);
  }
  return completeNetwork(manifests, sensors_and_actuators, mission_behaviours);
}

}  // namespace sstar
