// Temporal rules between behaviour instances: the runtime primitives from
// which the mission compiler expresses every connector of DESIGN section 3.1.
//
//   A ; B              activate B when A has ended            {A} Ended -> Activate {B}
//   A starts with B    both activated by one event            X  ...    -> Activate {A, B}
//   A within B         A once B runs; B (continuous) stopped when A ends;
//                      B ending first is a violation          {B} Started -> Activate {A}
//                                                             {A} Ended -> Stop {B}
//                                                             {B} Ended -> Violation if A not ended
//   A during B         A once B runs                          {B} Started -> Activate {A}
//   A starts after t B activate A t seconds after B ends      {B} Ended, delay t -> Activate {A}
//   A ends with B      A stopped when B ends; A ending first is a violation
//   A ends during B    started together; A stopped if B ends first;
//                      A ending before B started is a violation
//   [b1, ..., bn)      one rule activates all
//   (b1, ..., bn]      continuous members stopped when all terminating members ended
//
// A rule watches the status of its sources. When every source has had the
// event since the rule last fired (a join), the rule fires once, at the time
// of the event that completed it, and acts on every target in that same
// dispatch instant (so they share one timestamp in the trace).
#pragma once

#include <string>
#include <vector>

#include "sstar_core/time.h"

namespace sstar {

class BehaviourInstance;

enum class RuleEvent : uint8_t {
  Started,    ///< the source started (entered Running)
  Ended,      ///< the source ended, by itself or stopped, successfully or not
  Succeeded,  ///< the source ended with success (incl. stopped)
  Failed,     ///< the source ended with failure
};

enum class RuleAction : uint8_t {
  Activate,   ///< activate the targets (after `delay`)
  Stop,       ///< stop the targets that are active or running
  Violation,  ///< record a temporal-violation exception if the guard holds for a target
};

enum class RuleGuard : uint8_t {
  Always,      ///< always record
  NotEnded,    ///< ... if a target has not ended yet
  NotStarted,  ///< ... if a target has not started yet
};

/// The longest delay a rule may have, in seconds (Network::addRule refuses
/// a longer one), and the longest period of an instance.
constexpr double kMaxDelaySeconds = 1e6;

struct TemporalRule {
  std::vector<BehaviourInstance*> sources;
  RuleEvent event = RuleEvent::Ended;
  RuleAction action = RuleAction::Activate;
  std::vector<BehaviourInstance*> targets;
  Duration delay{0};
  RuleGuard guard = RuleGuard::Always;
  /// The rule does nothing once any of these has ever been activated. The
  /// mission compiler uses it to stop a group (a phase or while that a
  /// connector stops): activating the group's cancel marker disarms every
  /// rule inside the group, so stopping one member does not start the next.
  std::vector<BehaviourInstance*> unless_activated;
  /// For the trace and violation records, e.g. "B_Track within B_GoTo".
  std::string description;
};

}  // namespace sstar
