// The syntax tree of a mission, as the parser reads it (docs/language.md).
// Names are still unresolved here: which words are behaviours,
// representations or symbols is decided by the elaborator (elaborate.h),
// which checks the tree against the catalog and builds the intermediate graph.
//
// The nodes of one mission live in its Arena: a big mission has millions of
// them, and allocating and freeing each on its own cost more than parsing.
// They are plain data that view the SourceFile's text (names, units, fields)
// and point into the arena (lists, children), so the source must outlive the
// tree, and a tree is freed a few chunks at a time. Mission owns its arena;
// copies of a Mission share it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "sstar_mission/source.h"

namespace sstar::mission::ast {

/// Storage for the nodes of one tree: bump allocation in chunks, freed all
/// at once. Only trivially destructible types go in it.
class Arena {
 public:
  Arena() = default;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  template <class T, class... A>
  T* make(A&&... args) {
    static_assert(std::is_trivially_destructible_v<T>, "arena objects are never destroyed");
    return new (allocate(sizeof(T), alignof(T))) T{std::forward<A>(args)...};
  }
  /// A copy of `n` objects in the arena.
  template <class T>
  T* copy(const T* from, size_t n) {
    static_assert(std::is_trivially_destructible_v<T>, "arena objects are never destroyed");
    if (n == 0) return nullptr;
    T* to = static_cast<T*>(allocate(sizeof(T) * n, alignof(T)));
    for (size_t i = 0; i < n; ++i) new (to + i) T(from[i]);
    return to;
  }
  /// Bytes taken from the system so far.
  size_t bytes() const { return bytes_; }

 private:
  void* allocate(size_t size, size_t align) {
    uintptr_t at = (reinterpret_cast<uintptr_t>(at_) + align - 1) & ~(uintptr_t{align} - 1);
    if (at_ == nullptr || at + size > reinterpret_cast<uintptr_t>(end_)) return grow(size, align);
    at_ = reinterpret_cast<char*>(at + size);
    return reinterpret_cast<void*>(at);
  }
  void* grow(size_t size, size_t align);
  std::vector<std::unique_ptr<char[]>> chunks_;
  char* at_ = nullptr;
  char* end_ = nullptr;
  size_t bytes_ = 0;
};

/// A list of nodes in the arena (a view: copying it copies two words).
template <class T>
class List {
 public:
  List() = default;
  List(T* data, size_t size) : data_(data), size_(static_cast<uint32_t>(size)) {}
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](size_t i) const { return data_[i]; }
  T& front() const { return data_[0]; }
  T& back() const { return data_[size_ - 1]; }
  T* begin() const { return data_; }
  T* end() const { return data_ + size_; }

 private:
  T* data_ = nullptr;
  uint32_t size_ = 0;
};

/// A name as written: one or more words ("raise mast", "B_ MaintainSafeDistance").
struct Name {
  List<std::string_view> words;
  Span span;
  /// The words joined by one space.
  std::string text() const;
};

/// A number with its optional unit suffix.
struct Number {
  double value = 0;
  std::string_view unit;  ///< "" = none
  Span span;
  Span unit_span;
};

/// One argument of a behaviour call; an empty slot keeps the default (5.1.5).
///
/// Only the member of the argument's kind may be read: a number and a name
/// share storage (an argument is 80 bytes, not 104; most calls of a big
/// mission have one). A new argument reads as empty through both: the
/// constructor value-initialises the number, the larger, which zeroes all
/// of the union's bytes.
struct Arg {
  enum class Kind : uint8_t { Empty, Number, Name };
  Kind kind = Kind::Empty;
  Span span;
  union {
    Number number;  ///< Kind::Number
    Name name;      ///< Kind::Name: a representation, a symbol, or Rep.field
  };
  std::string_view field;  ///< Kind::Name: after a '.', e.g. "min_range" in Proximity.min_range
  Span field_span;
  Arg() : number() {}
};
static_assert(sizeof(Arg) == 80, "a number and a name share storage");
static_assert(std::is_trivially_destructible_v<Arg> && std::is_trivially_copyable_v<Arg>,
              "kept in the arena");

/// A behaviour call: its name, its arguments and the ')'. Where it is in the
/// source is its element's span (or its ensure behaviour's call_span), and
/// its number (for the elaborator's tables) its element's or ensure
/// behaviour's index: a mission of a million calls has a million of these.
struct Call {
  Name name;
  List<Arg> args;
  Span close;  ///< the ')' (where it should be, if missing)
};
static_assert(sizeof(Call) == 48, "a name, a list and a span");

enum class Connector : uint8_t { StartsWith, Within, During, StartsAfter, EndsWith, EndsDuring };
const char* connectorText(Connector c);  ///< "starts with", "within", ...

struct Sequence;
struct PhaseDef;
struct WhileDef;
struct Element;
using ElementPtr = Element*;

/// An element of a sequence: a behaviour call, a use of a phase or while, a
/// list, a binary connector, or an inline phase or while definition (which
/// is used where it stands).
///
/// Only the members of the element's kind may be read: most elements of a
/// big mission are calls, and the other kinds' members share storage with a
/// call's (an element is 64 bytes, not 168; a mission of a million calls
/// has one and a half million elements, and the elaborator reads them
/// twice). A new element reads as empty through every member: the
/// constructor value-initialises the call, the largest member, which zeroes
/// all of the union's bytes.
struct Element {
  enum class Kind : uint8_t { Call, Use, StartList, EndList, Binary, Phase, While };
  /// Lists and Binary.
  struct Group {
    List<Element*> items;  ///< lists: members; Binary: {lhs, rhs}
    union {
      Span open;            ///< lists: the '[' or '('
      Span connector_span;  ///< Binary
    };
    union {
      Span close;  ///< lists: the ')' or ']'
      /// Binary StartsAfter: the optional time (in the arena; a pointer,
      /// not an optional, as most elements have none).
      const Number* delay;
    };
  };
  Kind kind = Kind::Call;
  Connector connector = Connector::StartsWith;  ///< Binary
  /// A ';' separates it from the element before it in its sequence (the
  /// thesis's rule for top-level whiles applies only to juxtaposed ones).
  bool after_semicolon = false;
  /// Call: the call's number in the file (parse order, Mission::calls);
  /// Use: the use's (Mission::uses); the elaborator's tables go by them.
  uint32_t index = 0;
  Span span;
  union {
    Call call;            ///< Call
    Name use;             ///< Use (one word)
    Group group;          ///< StartList, EndList, Binary
    PhaseDef* phase;      ///< Phase
    WhileDef* while_block;  ///< While
  };
  Element() : call() {}
};
static_assert(sizeof(Element) == 64, "an element is a call's size and two words more");
static_assert(std::is_trivially_destructible_v<Element> && std::is_trivially_copyable_v<Element>,
              "kept in the arena");

/// Elements separated by ';' (or juxtaposed after a phase/while use or a
/// definition, as the thesis's printed missions do).
struct Sequence {
  List<ElementPtr> items;
  Span span;
};

struct PhaseDef {
  Name name;
  Sequence body;
  Span span;  ///< 'phase' to '}'
  Span open, close;
  uint32_t index = 0;  ///< the definition's number in the file (phases and whiles)
};

/// The predicate of an ensure clause, as an expression tree.
struct EnsureBehaviour;
struct Predicate;
using PredicatePtr = Predicate*;
struct Predicate {
  /// Behaviour exists only while parsing: the parser moves top-level
  /// behaviour conjuncts into EnsureClause::behaviours.
  enum class Kind : uint8_t { And, Or, Not, Compare, Operand, Behaviour };
  enum class Op : uint8_t { Eq, Ne, Lt, Le, Gt, Ge };
  Kind kind = Kind::Operand;
  Op op = Op::Eq;
  Span span;
  Span op_span;
  List<PredicatePtr> children;
  Arg operand;  ///< Operand: a number or a name (never Empty)
  EnsureBehaviour* behaviour = nullptr;  ///< Behaviour (parsing only)
};
const char* opText(Predicate::Op op);

/// `B(args)` (must run for the whole block) or `!B(args)` (must not run).
struct EnsureBehaviour {
  Call call;
  bool prohibited = false;
  uint32_t index = 0;  ///< the call's number in the file (as Element::index for a call)
  Span span;       ///< including the '!'
  Span call_span;  ///< name to ')'
};

struct EnsureClause {
  std::optional<Number> period;  ///< `ensure (0.5 ...)`: seconds unless a unit says otherwise
  List<EnsureBehaviour> behaviours;
  PredicatePtr predicate = nullptr;  ///< null when the clause has no boolean part
  Span span;                         ///< 'ensure' to ')'
};

struct WhileDef {
  Name name;
  Sequence body;
  EnsureClause ensure;
  Span span;  ///< 'while' to the ensure clause's ')'
  Span open, close;
  uint32_t index = 0;  ///< the definition's number in the file (phases and whiles)
};

/// A top-level definition: before `start` (the declaration stage) or a
/// leading definition inside it.
struct Definition {
  PhaseDef* phase = nullptr;  ///< one of the two is set
  WhileDef* while_block = nullptr;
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
  /// The lexer stopped at a limit (input size, token count), which it
  /// reported: the tree ends where the text was cut, so it is not checked
  /// (elaborate() reports nothing more and makes no graph).
  bool stopped = false;
  /// How many calls, uses and definitions the parser read: the `index` of
  /// each is below its count.
  uint32_t calls = 0, uses = 0, definitions = 0;
  /// Where the nodes are.
  std::shared_ptr<Arena> arena;
};

}  // namespace sstar::mission::ast
