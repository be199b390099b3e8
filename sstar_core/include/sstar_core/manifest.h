// The static manifest of a behaviour type (thesis figure 7): what it reads
// and writes (with default representations), what triggers it, what it
// inhibits, whether it terminates by itself, and the kinds of the parameters
// a mission may pass. The mission compiler checks missions against
// manifests; the network binds representations from them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sstar_core/time.h"

namespace sstar {

enum class Termination : uint8_t {
  Terminating,  ///< finishes by itself (move forward 10, take snapshot)
  Continuous,   ///< runs until stopped (track, wander, maintain safe distance)
};

enum class StartMode : uint8_t {
  Immediate,  ///< starts at the instant it is activated (mission behaviours)
  OnTrigger,  ///< starts at the first relevant trigger after activation (reactive behaviours)
};

/// Kinds of argument a mission may pass for a parameter (bit set).
enum ParamKind : uint8_t {
  kRepresentationArg = 1,  ///< a representation name: binds the slot to it
  kNumberArg = 2,          ///< a number: becomes a SimpleRepresentation (5.1.1)
  kSymbolArg = 4,          ///< a symbol: resolved through the symbol table (5.1.3)
};

/// One input or output representation of a behaviour.
struct SlotSpec {
  std::string name;         ///< the slot's name, e.g. "proximity"
  std::string type;         ///< required representation type; empty = any
  std::string default_rep;  ///< representation bound when no argument overrides it
  bool trigger = false;     ///< inputs only: a change wakes the daemon
  std::string description;
};

/// A mission-visible parameter: binds the input slot `slot`.
struct ParamSpec {
  std::string name;
  std::string slot;
  uint8_t kinds = kNumberArg;
  /// The unit a bare number is in, and the dimension of unit-carrying numbers
  /// (e.g. "m", "rad", "s"; "" = dimensionless). Values reach the runtime in
  /// SI units.
  std::string unit;
  /// Used when the argument is omitted and the slot has no default_rep; in
  /// `unit`, like a bare number in a mission. The compiler converts it to SI;
  /// a network built by hand (no number given) binds it as it is.
  std::optional<double> default_number;
  std::string description;
};

struct BehaviourManifest {
  std::string name;
  std::string description;
  std::vector<SlotSpec> inputs;
  std::vector<SlotSpec> outputs;
  std::vector<ParamSpec> params;
  /// Behaviour types this one inhibits while it executes (4.1.4).
  std::vector<std::string> incompatible;
  Termination termination = Termination::Terminating;
  StartMode start_mode = StartMode::Immediate;
  /// Supporting reactive behaviour: armed when the network starts and armed
  /// again after each end (5.3, 5.4). Such behaviours normally use OnTrigger.
  bool reactive = false;
  /// A reactive behaviour the sensor enumeration of 5.3 may add to a network
  /// as a supporting behaviour (completeNetwork). False: reactive only as a
  /// mission names it (an ensure behaviour that takes over only when its
  /// trigger says so, such as AvoidObstacles), never added on its own.
  bool enumerated = true;
  /// Its incompatible list is a prohibition (a while-ensure block's `!B()`):
  /// sent the moment it starts even if it is itself inhibited, because it
  /// never needs to execute in order to end. Ordinary behaviours send their
  /// inhibitions only once they execute (so two mutually incompatible ones
  /// cannot lock each other out).
  bool prohibits = false;
  /// Ends in the instant it starts without running a cycle (Start/End pseudo-behaviours).
  bool instant = false;
  /// Runs a cycle every period while running (e.g. the while-ensure
  /// predicate); instances may override it.
  std::optional<Duration> period;
  /// Worst-case duration, for staggered end-aligned starts and timing checks.
  std::optional<Duration> duration_estimate;

  /// Index of the input/output slot with that name, or -1.
  int inputIndex(const std::string& slot) const;
  int outputIndex(const std::string& slot) const;

  /// Empty when consistent; otherwise what is wrong, one message per problem.
  std::vector<std::string> validate() const;
};

}  // namespace sstar
