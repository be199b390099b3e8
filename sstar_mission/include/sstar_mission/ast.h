// The syntax tree of a mission, as the parser reads it (docs/language.md).
// Names are still unresolved here: which words are behaviours,
// representations or symbols is decided by the elaborator (elaborate.h),
// which checks the tree against the catalog and builds the intermediate graph.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sstar_mission/source.h"

namespace sstar::mission::ast {

/// A name as written: one or more words ("raise mast", "B_ MaintainSafeDistance").
struct Name {
  std::vector<std::string> words;
  Span span;
  /// The words joined by one space.
  std::string text() const;
};

/// A number with its optional unit suffix.
struct Number {
  double value = 0;
  std::string unit;  ///< "" = none
  Span span;
  Span unit_span;
};

/// One argument of a behaviour call; an empty slot keeps the default (5.1.5).
struct Arg {
  enum class Kind : uint8_t { Empty, Number, Name };
  Kind kind = Kind::Empty;
  Span span;
  Number number;  ///< Kind::Number
  Name name;      ///< Kind::Name: a representation, a symbol, or Rep.field
  std::string field;  ///< Kind::Name: after a '.', e.g. "min_range" in Proximity.min_range
  Span field_span;
};

struct Call {
  Name name;
  std::vector<Arg> args;
  Span span;   ///< name to ')'
  Span close;  ///< the ')'
};

enum class Connector : uint8_t { StartsWith, Within, During, StartsAfter, EndsWith, EndsDuring };
const char* connectorText(Connector c);  ///< "starts with", "within", ...

struct Sequence;
struct PhaseDef;
struct WhileDef;

/// An element of a sequence: a behaviour call, a use of a phase or while, a
/// list, a binary connector, or an inline phase or while definition (which
/// is used where it stands).
struct Element {
  enum class Kind : uint8_t { Call, Use, StartList, EndList, Binary, Phase, While };
  Kind kind = Kind::Call;
  Span span;
  Call call;                                    ///< Call
  Name use;                                     ///< Use (one word)
  std::vector<std::unique_ptr<Element>> items;  ///< lists: members; Binary: {lhs, rhs}
  Connector connector = Connector::StartsWith;  ///< Binary
  Span connector_span;                          ///< Binary
  std::optional<Number> delay;                  ///< Binary StartsAfter: the optional time
  std::unique_ptr<PhaseDef> phase;              ///< Phase
  std::unique_ptr<WhileDef> while_block;        ///< While
  Span open, close;                             ///< lists: the brackets
  /// A ';' separates it from the element before it in its sequence (the
  /// thesis's rule for top-level whiles applies only to juxtaposed ones).
  bool after_semicolon = false;
};
using ElementPtr = std::unique_ptr<Element>;

/// Elements separated by ';' (or juxtaposed after a phase/while use or a
/// definition, as the thesis's printed missions do).
struct Sequence {
  std::vector<ElementPtr> items;
  Span span;
};

struct PhaseDef {
  Name name;
  Sequence body;
  Span span;  ///< 'phase' to '}'
  Span open, close;
};

/// The predicate of an ensure clause, as an expression tree.
struct EnsureBehaviour;
struct Predicate {
  /// Behaviour exists only while parsing: the parser moves top-level
  /// behaviour conjuncts into EnsureClause::behaviours.
  enum class Kind : uint8_t { And, Or, Not, Compare, Operand, Behaviour };
  enum class Op : uint8_t { Eq, Ne, Lt, Le, Gt, Ge };
  Kind kind = Kind::Operand;
  Op op = Op::Eq;
  Span span;
  Span op_span;
  std::vector<std::unique_ptr<Predicate>> children;
  Arg operand;  ///< Operand: a number or a name (never Empty)
  std::unique_ptr<EnsureBehaviour> behaviour;  ///< Behaviour (parsing only)
};
using PredicatePtr = std::unique_ptr<Predicate>;
const char* opText(Predicate::Op op);

/// `B(args)` (must run for the whole block) or `!B(args)` (must not run).
struct EnsureBehaviour {
  Call call;
  bool prohibited = false;
  Span span;  ///< including the '!'
};

struct EnsureClause {
  std::optional<Number> period;  ///< `ensure (0.5 ...)`: seconds unless a unit says otherwise
  std::vector<EnsureBehaviour> behaviours;
  PredicatePtr predicate;  ///< null when the clause has no boolean part
  Span span;               ///< 'ensure' to ')'
};

struct WhileDef {
  Name name;
  Sequence body;
  EnsureClause ensure;
  Span span;  ///< 'while' to the ensure clause's ')'
  Span open, close;
};

/// A top-level definition: before `start` (the declaration stage) or a
/// leading definition inside it.
struct Definition {
  std::unique_ptr<PhaseDef> phase;  ///< one of the two is set
  std::unique_ptr<WhileDef> while_block;
  const Name& name() const { return phase ? phase->name : while_block->name; }
  Span span() const { return phase ? phase->span : while_block->span; }
};

struct Mission {
  /// Definitions before `start` (the modern declaration stage).
  std::vector<Definition> declarations;
  /// Everything between `start` and `end`.
  Sequence body;
  Span start_kw, end_kw;
  bool complete = false;  ///< both `start` and `end` were found
};

}  // namespace sstar::mission::ast
