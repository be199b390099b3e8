// What the compiler checks a mission against: the behaviours (their
// sstar_core manifests), the representations the robot and the mission's
// behaviours provide, and the symbol table (5.1.3). The executive fills a
// catalog from the behaviour registry and the robot binding; the
// command-line tool reads it from a manifest file and a symbol file
// (docs/catalog.md has both formats).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sstar_core/manifest.h"
#include "sstar_mission/diagnostics.h"

namespace sstar {
class BehaviourRegistry;
}

namespace sstar::mission {

struct FieldInfo {
  std::string name;
  std::string type;  ///< "bool", "int", "double" or "string"
  std::string unit;  ///< SI unit of the value ("m", "rad", "s", "m/s"; "" = none)
  std::string description;
};

enum class RepresentationRole : uint8_t { Internal, Sensor, Actuator };

/// A representation instance a mission may name (singleton by name, 5.1.2).
struct RepresentationInfo {
  std::string name;  ///< e.g. "CurrentTarget", "A" (a landmark)
  std::string type;  ///< type name as the manifests' SlotSpec::type
  std::vector<FieldInfo> fields;
  RepresentationRole role = RepresentationRole::Internal;
  std::string description;
  Span where;  ///< in the manifest file, when it came from one
};

/// A mission-level symbol (5.1.3): a name standing for a representation, a
/// field of one, or a number with a unit.
struct SymbolInfo {
  enum class Kind : uint8_t { Representation, Field, Number };
  std::string name;  ///< e.g. "RED_TARGET", "MIN_PROXIMITY", "speed"
  Kind kind = Kind::Representation;
  std::string representation;  ///< Representation, Field
  std::string field;           ///< Field
  double number = 0;           ///< Number: the value in `unit`
  /// Number: the value's unit. Field: the unit in which bare numbers compared
  /// with this symbol are written (`MIN_PROXIMITY >= 10` with unit "cm" means
  /// 10 cm); optional in a symbol file, where it defaults to the field's unit.
  /// Representation: unused ("").
  std::string unit;
  std::string description;
  Span where;
};

/// Normalised lookup key of a behaviour name as written: the words joined,
/// an optional `B_` prefix and `Behaviour`/`Behavior` suffix dropped, case
/// and underscores ignored. "raise mast", "RaiseMast" and "B_RaiseMastBehaviour"
/// all give "raisemast"; "B_ MaintainSafeDistance" gives "maintainsafedistance".
std::string behaviourKey(const std::string& written);
/// The same for representations: an optional `R_` prefix dropped, case and
/// underscores ignored.
std::string representationKey(const std::string& written);

class Catalog {
 public:
  /// Adds (or replaces, by exact name) a behaviour type. Returns the name of
  /// an existing different behaviour with the same key, if there is one (two
  /// manifests the mission could not tell apart), else "". The key keeps
  /// meaning the behaviour that took it first.
  std::string addBehaviour(BehaviourManifest manifest);
  /// Adds (or replaces, by exact name); a key taken by another name keeps
  /// meaning that one, as for behaviours.
  void addRepresentation(RepresentationInfo rep);
  /// Adds (or replaces, by exact name).
  void addSymbol(SymbolInfo symbol);

  /// The behaviour a mission name means (by behaviourKey), or null. An exact
  /// name match wins over a key match.
  const BehaviourManifest* findBehaviour(const std::string& written) const;
  /// The representation of that name (by representationKey, exact name
  /// first), or null.
  const RepresentationInfo* findRepresentation(const std::string& written) const;
  /// The symbol of that name (exact, case-sensitive), or null.
  const SymbolInfo* findSymbol(const std::string& name) const;

  /// Exact names in the order added (candidates for didYouMean).
  std::vector<std::string> behaviourNames() const;
  std::vector<std::string> representationNames() const;
  std::vector<std::string> symbolNames() const;

  const std::vector<BehaviourManifest>& behaviours() const { return behaviours_; }
  const std::vector<RepresentationInfo>& representations() const { return representations_; }
  const std::vector<SymbolInfo>& symbols() const { return symbols_; }

  /// The system's default behaviour (5.3), placed in every network; "" = none.
  std::string default_behaviour;

  /// Every behaviour of `registry` (the pseudo-behaviours of sstar_core,
  /// sstar::Start/End/WhileEnsure, excluded).
  static Catalog fromRegistry(const BehaviourRegistry& registry);

 private:
  std::vector<BehaviourManifest> behaviours_;
  std::vector<RepresentationInfo> representations_;
  std::vector<SymbolInfo> symbols_;
  // Exact names first, then keys: an exact name always finds its own entry,
  // even when another entry took its key first.
  std::map<std::string, size_t> behaviour_keys_, representation_keys_, symbol_names_;
  std::map<std::string, size_t> behaviour_names_, representation_names_;
};

/// Reads a manifest file (YAML, docs/catalog.md): behaviours, representations
/// and the default behaviour, into `into`. Every problem goes to `diags`
/// (whose source is `file`) with its line and column; returns false if any
/// error (warnings do not count). Never throws. Entries with problems of
/// their own are left out; the rest of the file is added.
bool loadManifestFile(const SourceFile& file, Catalog& into, Diagnostics& diags);

/// Reads a symbol file (YAML, docs/catalog.md) into `into`; as above.
bool loadSymbolFile(const SourceFile& file, Catalog& into, Diagnostics& diags);

}  // namespace sstar::mission
