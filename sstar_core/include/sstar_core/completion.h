// Building the complete behaviour network (thesis 5.3): from the mission's
// behaviours and the robot's sensor and actuator representations, find the
// supporting reactive behaviours and the representations they all need.
//
// Candidates are the registry's *reactive* behaviour types (those armed at
// all times, 5.4); behaviours that are not reactive run only where a mission
// names them. Starting from the sensors and actuators and from what the
// mission's behaviours read and write (through their manifests' default
// representations), the closure adds every reactive behaviour that reads or
// writes (or is triggered by) a representation already included, then the
// representations those read and write, until nothing changes.
#pragma once

#include <string>
#include <vector>

#include "sstar_core/registry.h"

namespace sstar {

struct CompleteNetwork {
  /// Reactive behaviour types to add, in the order they were found.
  std::vector<std::string> supporting;
  /// Every representation the mission and supporting behaviours use by
  /// default, sensors and actuators included, sorted.
  std::vector<std::string> representations;
  /// Mission behaviour types the registry does not know (for diagnostics).
  std::vector<std::string> unknown;
};

CompleteNetwork completeNetwork(const BehaviourRegistry& registry,
                                const std::vector<std::string>& sensors_and_actuators,
                                const std::vector<std::string>& mission_behaviours);

/// The same over a list of manifests (e.g. a mission compiler's catalog read
/// from a manifest file, with no behaviour implementations behind it).
CompleteNetwork completeNetwork(const std::vector<const BehaviourManifest*>& manifests,
                                const std::vector<std::string>& sensors_and_actuators,
                                const std::vector<std::string>& mission_behaviours);

}  // namespace sstar
