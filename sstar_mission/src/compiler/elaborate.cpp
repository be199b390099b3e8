// Elaboration: name resolution, checks and inlining into the intermediate
// graph. Two passes over the tree:
//
//  1. check: walks the file in text order, keeping the table of phase and
//     while definitions as it stands at each point (a later definition of a
//     name shadows the earlier one from there on), resolves every behaviour
//     call, use and ensure clause once, reports problems, and computes how
//     many graph nodes each definition expands to;
//  2. build: only when pass 1 found no error, instantiates the execution
//     stage, inlining each use from the bindings pass 1 recorded.
#include "sstar_mission/elaborate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <new>
#include <set>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "sstar_core/temporal.h"
#include "sstar_mission/units.h"

namespace sstar::mission {

namespace {

using ast::Element;

uint64_t addSat(uint64_t a, uint64_t b) {
  return a > std::numeric_limits<uint64_t>::max() - b ? std::numeric_limits<uint64_t>::max()
                                                      : a + b;
}

bool atomic(const Element& e) {
  return e.kind == Element::Kind::Call || e.kind == Element::Kind::Use ||
         e.kind == Element::Kind::Phase || e.kind == Element::Kind::While;
}

/// A group's extra nodes: the Phase/While node and its Start and End.
constexpr uint64_t kGroupNodes = 3;

/// The longest delay ('starts after') and ensure period a mission may write:
/// a day, well inside what the runtime accepts (sstar::kMaxDelaySeconds),
/// so that the delays the planner adds together stay inside it too.
constexpr double kMaxDelay = 86400;

struct Def {
  std::string name;
  std::string_view kept_name;  ///< `name` in the graph's text, for the nodes
  const ast::PhaseDef* phase = nullptr;
  const ast::WhileDef* while_block = nullptr;
  Span name_span;
  uint64_t size = 0;   ///< nodes of its body when inlined (without its own group nodes)
  /// Group levels it is when inlined: 1 for its own group, plus the deepest
  /// nesting of groups (uses, inline definitions, wrapped operands) in it.
  uint32_t depth = 0;
  size_t direct = 0;   ///< direct members of its group (see directMembers), ensures included
  bool bad = false;    ///< has errors or is too big: uses are not reported again
  const char* kind() const { return phase ? "phase" : "while"; }
  const ast::Sequence& body() const { return phase ? phase->body : while_block->body; }
};

/// The definitions visible at one point, by name: open addressing with
/// linear probing over (hash, definition) slots. A mission of 100k phases
/// looks names up 200k times, and a node-based map costs a chain of cache
/// misses per lookup (bucket, node, key); here it is the slot, and the
/// definition whose name (in place, short names need no heap) is compared.
class DefTable {
 public:
  void reserve(size_t n) {
    size_t want = 16;
    while (want < n * 2) want *= 2;
    if (want > slots_.size()) rehash(want);
  }
  Def* find(std::string_view name) const {
    if (slots_.empty()) return nullptr;
    const size_t h = std::hash<std::string_view>()(name);
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.def == nullptr) return nullptr;
      if (s.hash == h && s.def->name == name) return s.def;
    }
  }
  /// Enters `d` under its name, replacing what was there; returns what it
  /// replaced (null if the name was new).
  Def* put(Def* d) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.empty() ? 16 : slots_.size() * 2);
    const size_t h = std::hash<std::string_view>()(d->name);
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.def == nullptr) {
        s = {h, d};
        ++size_;
        return nullptr;
      }
      if (s.hash == h && s.def->name == d->name) return std::exchange(s.def, d);
    }
  }
  template <class F>
  void forEach(F f) const {
    for (const Slot& s : slots_) {
      if (s.def != nullptr) f(*s.def);
    }
  }
  /// Asks for the slot where `name` starts probing, ahead of a find() or
  /// put(): in a big table it is a cache miss, and the work in between
  /// hides it.
  void prefetch(std::string_view name) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[std::hash<std::string_view>()(name) & mask_]);
  }

 private:
  struct Slot {
    size_t hash;
    Def* def;
  };
  void rehash(size_t capacity) {
    std::vector<Slot> old(capacity, Slot{0, nullptr});
    old.swap(slots_);
    mask_ = capacity - 1;
    for (const Slot& s : old) {
      if (s.def == nullptr) continue;
      size_t i = s.hash & mask_;
      while (slots_[i].def != nullptr) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

/// What every call of one behaviour shares, made the first time it is
/// found: its names in the graph's text (kept once per behaviour, not once
/// per call) and what its nodes copy from the manifest.
struct Known {
  const sstar::BehaviourManifest* manifest = nullptr;
  std::string_view name;  ///< the manifest name
  /// Per manifest parameter, what every call needs of it.
  struct Param {
    std::string_view name, slot;  ///< its name and the input slot it binds
    int input = -1;               ///< the slot's index in the manifest's inputs, or -1
    bool has_default = false;     ///< an empty or omitted argument is allowed
    const UnitInfo* unit = nullptr;  ///< its unit, if the unit table has it
  };
  std::vector<Param> params;
  std::optional<double> duration_estimate;  ///< seconds
  bool prohibited = false;  ///< some ensure clause prohibits it (set in pass 1)
};

/// Values by name, the names views that outlive the map: open addressing
/// like DefTable, for the lookup every call makes of its behaviour's name
/// (a node-based map divides by a prime and chases a node for it).
template <class T>
class ViewMap {
 public:
  T* find(std::string_view key) const {
    if (slots_.empty()) return nullptr;
    const size_t h = std::hash<std::string_view>()(key);
    for (size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.value == nullptr) return nullptr;
      if (s.hash == h && s.key == key) return s.value;
    }
  }
  /// Enters `value` under `key` (not there yet).
  void insert(std::string_view key, T* value) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.empty() ? 16 : slots_.size() * 2);
    place(Slot{std::hash<std::string_view>()(key), key, value});
    ++size_;
  }

 private:
  struct Slot {
    size_t hash = 0;
    std::string_view key;
    T* value = nullptr;
  };
  void place(const Slot& s) {
    size_t i = s.hash & mask_;
    while (slots_[i].value != nullptr) i = (i + 1) & mask_;
    slots_[i] = s;
  }
  void rehash(size_t capacity) {
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    for (const Slot& s : old) {
      if (s.value != nullptr) place(s);
    }
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t size_ = 0;
};

/// A call resolved once; every inlined copy of it shares what is here (a
/// million calls are a million of these: kept small).
struct ResolvedCall {
  static constexpr uint32_t kAsNamed = 0xffffffffu;
  const Known* known = nullptr;          ///< null if the call has errors
  const ir::Argument* arguments = nullptr;  ///< one per parameter, in the graph
  /// The name as written: the manifest name (most calls), or another text
  /// kept in Elaborator::written_, by index (a view would be 16 bytes more
  /// in every call; see Elaborator::writtenName).
  uint32_t written = kAsNamed;
  bool done = false;                     ///< resolved (once, even if it failed)
  const sstar::BehaviourManifest* manifest() const { return known ? known->manifest : nullptr; }
};
static_assert(sizeof(ResolvedCall) == 24, "one per call of the mission");

struct ResolvedEnsure {
  ir::EnsureClause clause;
  std::vector<const ast::EnsureBehaviour*> behaviours;  ///< the required ones
  std::shared_ptr<const ir::EnsureClause> shared;       ///< `clause`, once checked
};

/// A few values in place (most steps have one or two), more on the heap:
/// lowering makes one per element, and a vector each would be two
/// allocations per graph node.
template <class T>
class Few {
 public:
  Few() = default;
  Few(std::initializer_list<T> values) {
    for (const T& v : values) push_back(v);
  }
  Few(const Few& o) { *this = o; }
  Few& operator=(const Few& o) {
    if (this == &o) return *this;
    std::memcpy(inline_, o.inline_, std::min(o.size_, kInline) * sizeof(T));
    more_ = o.more_;
    size_ = o.size_;
    return *this;
  }
  Few(Few&& o) noexcept { *this = std::move(o); }
  Few& operator=(Few&& o) noexcept {
    std::memcpy(inline_, o.inline_, std::min(o.size_, kInline) * sizeof(T));
    more_ = std::move(o.more_);
    size_ = o.size_;
    o.more_.clear();
    o.size_ = 0;
    return *this;
  }
  void push_back(const T& v) {
    if (size_ < kInline) {
      new (inlined() + size_) T(v);
    } else {
      if (size_ == kInline) more_.assign(inlined(), inlined() + kInline);
      more_.push_back(v);
    }
    ++size_;
  }
  template <class... A>
  void emplace_back(A&&... a) {
    push_back(T{std::forward<A>(a)...});
  }
  const T* begin() const { return size_ <= kInline ? inlined() : more_.data(); }
  const T* end() const { return begin() + size_; }
  const T& front() const { return *begin(); }
  const T& operator[](size_t i) const { return begin()[i]; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

 private:
  static_assert(std::is_trivially_copyable_v<T>, "kept in raw storage");
  static constexpr size_t kInline = 2;
  T* inlined() { return reinterpret_cast<T*>(inline_); }
  const T* inlined() const { return reinterpret_cast<const T*>(inline_); }
  // Not zeroed: a Step is made per element, and only size_ values are read.
  alignas(T) unsigned char inline_[kInline * sizeof(T)];
  size_t size_ = 0;
  std::vector<T> more_;
};

/// What a lowered step looks like from outside: the nodes that start it
/// (with a delay from the step's activation) and the nodes whose ends end it.
/// A node that starts a step, `delay` seconds after the step is activated.
struct Entry {
  ir::NodeId node;
  double delay;
};

struct Step {
  Few<Entry> entries;
  Few<ir::NodeId> exits;
  bool terminates = true;
};

class Elaborator {
 public:
  Elaborator(const Catalog& catalog, Diagnostics& diags, const ElaborateLimits& limits)
      : catalog_(catalog), diags_(diags), limits_(limits) {}

  ir::Graph run(const ast::Mission& m, ElaborateStats* stats) {
    mission_ = &m;
    if (m.stopped) {
      // Cut off at a limit: what is missing where it was cut would be
      // reported as the mission's own mistakes.
      ir::Graph none;
      none.source_name = diags_.source().name();
      return none;
    }
    // The side tables, indexed by the numbers the parser gave the nodes.
    calls_.resize(m.calls);
    use_binding_.assign(m.uses, nullptr);
    def_of_ast_.assign(m.definitions, nullptr);
    ensures_.resize(m.definitions);
    table_.reserve(m.definitions);
    defs_.reserve(m.definitions);
    g_ = &graph_;
    // Pass 1.
    for (const auto& d : m.declarations) {
      if (d.phase) define(nullptr, d.phase, nullptr);
      if (d.while_block) define(nullptr, nullptr, d.while_block);
    }
    uint64_t total = 2;  // the mission's Start and End
    std::vector<const Element*> stage = executionStage(m, total);
    if (m.complete && stage.empty() && !diags_.hasErrors()) {
      diags_.warning(m.start_kw, "the mission runs nothing: every phase and while in it is only "
                                 "a definition");
    }
    // level_ is the execution stage's now (define() keeps its own).
    if (level_.deepest > limits_.max_depth && !too_deep_reported_) {
      tooDeep(level_.deepest_site, "the mission", level_.deepest, level_.deepest_use);
    }
    if (total > limits_.max_nodes && !oversized_reported_) {
      diags_.error(m.start_kw, "the mission expands to " + count(total) +
                                   " graph nodes once its phases and whiles are inlined; at most " +
                                   std::to_string(limits_.max_nodes) + " are allowed");
    }
    if (stats) {
      stats->definitions = defs_.size();
      stats->uses = uses_;
      stats->calls = resolved_calls_;
    }
    // With errors, pass 2 still runs, on what is sound, for the checks that
    // need the graph (nested-ensure contradictions, steps that never end):
    // a call with errors, or a use or an inline definition of a definition
    // with errors, becomes a placeholder node (partial_). Not when the
    // mission is too big or too deep to build at all.
    partial_ = diags_.hasErrors();
    if (partial_ && (oversized_reported_ || too_deep_reported_ || total > limits_.max_nodes)) {
      ir::Graph none;
      none.source_name = diags_.source().name();
      return none;
    }
    // A placeholder where pass 1 counted nothing (a bad use): one node more.
    if (partial_) total = addSat(total, uses_ + m.definitions);
    // Pass 2, into the graph that holds the calls' arguments already. Pass 1
    // counted the nodes; there are a few more edges.
    ir::Graph& g = graph_;
    g.source_name = diags_.source().name();
    g.reserve(total, total + total / 2);
    ids_.reserve(total);
    g.start = newNode(ir::NodeKind::Start, "", m.start_kw, ir::kNoNode).index;
    ids_.add(g.node(g.start));
    g.end = newNode(ir::NodeKind::End, "", m.end_kw, ir::kNoNode).index;
    ids_.add(g.node(g.end));
    if (!lowerSequence(stage, ir::kNoNode, g.start, g.end) && !stage.empty() &&
        warned_stuck_.empty()) {
      diags_.warning(stage.back()->span, "the mission never ends by itself: this last step "
                                         "does not end (a continuous behaviour that nothing "
                                         "stops)");
    }
    g.assignIds(std::move(ids_));
    checkProhibitions();
    g_ = nullptr;
    if (diags_.hasErrors()) return ir::Graph{};
    return std::move(g);
  }

 private:
  // --- definitions ------------------------------------------------------------
  /// Every definition in the file, by name, for "used before its
  /// definition": made the first time a name is not in the table.
  void collectDefinitions(const ast::Mission& m) {
    collected_ = true;
    for (const auto& d : m.declarations) {
      if (d.phase) collect(d.phase->name, d.phase->body);
      if (d.while_block) collect(d.while_block->name, d.while_block->body);
    }
    collect(m.body);
  }
  void collect(const ast::Name& name, const ast::Sequence& body) {
    if (!name.words.empty()) all_definitions_[std::string(name.words.front())].push_back(name.span);
    collect(body);
  }
  void collect(const ast::Sequence& s) {
    for (const auto& e : s.items) collect(*e);
  }
  void collect(const Element& e) {
    switch (e.kind) {
      case Element::Kind::Phase:
        collect(e.phase->name, e.phase->body);
        break;
      case Element::Kind::While:
        collect(e.while_block->name, e.while_block->body);
        break;
      case Element::Kind::StartList:
      case Element::Kind::EndList:
      case Element::Kind::Binary:
        for (const auto& i : e.group.items) collect(*i);
        break;
      default:
        break;
    }
  }

  /// The execution stage, checked in text order (so that a definition is
  /// visible only after it). Without a declaration stage, the thesis's rules
  /// apply (3.1.3, 3.1.4): the body's leading phases are definitions, and if
  /// only whiles (and phases) follow, all whiles but the last are definitions
  /// too. With a declaration stage, the body is the execution stage as written.
  std::vector<const Element*> executionStage(const ast::Mission& m, uint64_t& total) {
    const auto& items = m.body.items;
    std::vector<const Element*> stage;
    auto run = [&](const Element* e) {
      stage.push_back(e);
      total = addSat(total, check(*e, true));
    };
    if (!m.declarations.empty()) {
      for (const auto& e : items) run(e);
      return stage;
    }
    size_t first = 0;
    while (first < items.size() && items[first]->kind == Element::Kind::Phase) {
      define(nullptr, items[first]->phase, nullptr);
      ++first;
    }
    // Only juxtaposed whiles (the Yacc grammar's `whiles: while phases
    // whiles`, no ';'): whiles separated by ';' are a sequence to run.
    bool only_definitions = first < items.size();
    const Element* last_while = nullptr;
    for (size_t k = first; k < items.size(); ++k) {
      if (items[k]->kind == Element::Kind::While) {
        last_while = items[k];
      } else if (items[k]->kind != Element::Kind::Phase) {
        only_definitions = false;
      }
      if (k > first && items[k]->after_semicolon) only_definitions = false;
    }
    if (only_definitions && last_while != nullptr) {
      for (size_t k = first; k < items.size(); ++k) {
        const Element* e = items[k];
        if (e == last_while) {
          run(e);
        } else if (e->kind == Element::Kind::Phase) {
          define(nullptr, e->phase, nullptr);
        } else {
          define(nullptr, nullptr, e->while_block);
        }
      }
      return stage;
    }
    for (size_t k = first; k < items.size(); ++k) run(items[k]);
    return stage;
  }

  /// Checks a definition's body and enters it in the table. `site` is the
  /// inline element when the definition is also used where it stands.
  Def* define(const Element* site, const ast::PhaseDef* p, const ast::WhileDef* w) {
    (void)site;
    const ast::Name& name = p ? p->name : w->name;
    if (name.words.empty()) return nullptr;
    // At most one per definition in the tree, which run() reserved, so the
    // pointers to them stay valid.
    if (defs_.size() == defs_.capacity()) {
      throw std::logic_error("elaborate: more definitions than the parser counted");
    }
    Def* d = &defs_.emplace_back();
    d->name = name.words.front();
    d->kept_name = graph_.keep(d->name);
    d->phase = p;
    d->while_block = w;
    d->name_span = name.span;
    def_of_ast_.at(p ? p->index : w->index) = d;

    table_.prefetch(d->name);  // put() below, after the body
    size_t errors_before = diags_.errorCount();
    defining_.push_back(d);
    // Its depth is its own: measured from its group, whatever encloses it.
    const Level outer = level_;
    level_ = Level{};
    uint64_t size = checkSequence(d->body());
    if (w) size = addSat(size, checkEnsure(*w));
    // Counted now, while the body is in cache: pass 2 would read every
    // element once more, only to reserve the members.
    d->direct = directMembers(d->body().items) +
                (w && ensures_[w->index] ? ensures_[w->index]->behaviours.size() : 0);
    defining_.pop_back();
    d->depth = level_.deepest + 1;
    const Level inner = level_;
    level_ = outer;
    d->size = size;
    // A definition that uses a bad one is bad too, without an error of its
    // own: one too deep (or too big) chain is reported once, where it
    // first crosses the bound.
    d->bad = diags_.errorCount() > errors_before || inner.uses_bad;
    if (!d->bad && d->depth > limits_.max_depth) {
      tooDeep(name.span, std::string(d->kind()) + " '" + d->name + "'", d->depth,
              inner.deepest_use);
      d->bad = true;
    }
    if (!d->bad && addSat(size, kGroupNodes) > limits_.max_nodes) {
      Diagnostic& diag = diags_.error(
          name.span, std::string(d->kind()) + " '" + d->name + "' expands to " + count(size) +
                         " graph nodes when inlined; a mission may have at most " +
                         std::to_string(limits_.max_nodes));
      Diagnostics::note(diag, name.span,
                        "every use of a phase or while is a copy of its body (5.1.4), so uses "
                        "of uses multiply");
      d->bad = true;
      oversized_reported_ = true;
    }

    if (const Def* earlier = table_.put(d)) {
      Diagnostic& diag = diags_.warning(
          name.span, "redefinition of " + std::string(earlier->kind()) + " '" + d->name +
                         "': uses after this point mean this definition");
      Diagnostics::note(diag, earlier->name_span, "the earlier definition is here");
    }
    return d;
  }

  // --- pass 1: checks and sizes ------------------------------------------------
  uint64_t checkSequence(const ast::Sequence& s) {
    uint64_t size = 0;
    for (const auto& e : s.items) {
      if (e->kind == Element::Kind::Use) table_.prefetch(e->use.words.front());
    }
    for (const auto& e : s.items) size = addSat(size, check(*e, false));
    return size;
  }

  /// Nodes `e` expands to; `wrapped` adds a group when e is not atomic and
  /// must stand as one operand.
  uint64_t operand(const Element& e) {
    if (atomic(e)) return check(e, false);
    ++level_.now;
    reach(level_.now, e.span, nullptr);
    uint64_t n = check(e, false);
    --level_.now;
    return addSat(n, kGroupNodes);
  }

  /// Notes that something reaches `depth` group levels below the current
  /// definition's group (or the mission's top); `use` is the phase or while
  /// used there, if any.
  void reach(uint32_t depth, Span site, const Def* use) {
    if (depth <= level_.deepest) return;
    level_.deepest = depth;
    level_.deepest_site = site;
    level_.deepest_use = use;
  }

  /// The error for nesting deeper than limits_.max_depth.
  void tooDeep(Span where, const std::string& what, uint32_t depth, const Def* through) {
    Diagnostic& diag = diags_.error(
        where, what + " nests " + std::to_string(depth) +
                   " levels of phases and whiles when inlined; at most " +
                   std::to_string(limits_.max_depth) + " are allowed");
    if (through != nullptr) {
      Diagnostics::note(diag, through->name_span,
                        "the deepest path goes through " + std::string(through->kind()) + " '" +
                            through->name + "', defined here");
    }
    too_deep_reported_ = true;
  }

  uint64_t check(const Element& e, bool top_level) {
    (void)top_level;
    switch (e.kind) {
      case Element::Kind::Call:
        resolveCall(e.call, e.index);
        return 1;
      case Element::Kind::Use:
        return checkUse(e);
      case Element::Kind::StartList:
      case Element::Kind::EndList: {
        uint64_t n = 0;
        for (const auto& i : e.group.items) n = addSat(n, operand(*i));
        return n;
      }
      case Element::Kind::Binary: {
        if (e.connector == ast::Connector::StartsAfter && e.group.delay) {
          const ast::Number& delay = *e.group.delay;
          std::string error;
          auto v = convertUnit(delay.value, delay.unit, "s", error);
          if (!v) {
            diags_.error(delay.unit.empty() ? delay.span : delay.unit_span,
                         "the delay of 'starts after': " + error);
          } else if (*v < 0) {
            diags_.error(delay.span, "the delay of 'starts after' cannot be negative");
          } else if (!(*v <= kMaxDelay)) {
            diags_.error(delay.span, "the delay of 'starts after' must be at most a day");
          }
        }
        return addSat(operand(*e.group.items[0]), operand(*e.group.items[1]));
      }
      case Element::Kind::Phase: {
        Def* d = define(&e, e.phase, nullptr);
        if (d) reach(level_.now + d->depth, e.span, nullptr);
        return d ? addSat(d->size, kGroupNodes) : 0;
      }
      case Element::Kind::While: {
        Def* d = define(&e, nullptr, e.while_block);
        if (d) reach(level_.now + d->depth, e.span, nullptr);
        return d ? addSat(d->size, kGroupNodes) : 0;
      }
    }
    return 0;
  }

  uint64_t checkUse(const Element& e) {
    ++uses_;
    const std::string_view key = e.use.words.front();
    for (const Def* d : defining_) {
      if (d->name == key) {
        const std::string name(key);
        Diagnostic& diag = diags_.error(
            e.use.span, std::string(d->kind()) + " '" + name + "' uses itself; phases and " +
                            "whiles are inlined, so they cannot be recursive");
        Diagnostics::note(diag, d->name_span, "its definition starts here");
        return 0;
      }
    }
    if (Def* d = table_.find(key)) {
      use_binding_.at(e.index) = d;
      if (d->bad) {
        level_.uses_bad = true;
        return 0;
      }
      reach(level_.now + d->depth, e.use.span, d);
      return addSat(d->size, kGroupNodes);
    }
    const std::string name(key);
    if (!collected_) collectDefinitions(*mission_);
    auto later = all_definitions_.find(name);
    if (later != all_definitions_.end()) {
      Diagnostic& diag = diags_.error(e.use.span, "'" + name + "' is used before its definition");
      Diagnostics::note(diag, later->second.front(),
                        "it is defined here; a mission is read once, top to bottom (5.1.4), so "
                        "define it before its first use");
      return 0;
    }
    Diagnostic& diag = diags_.error(e.use.span, "unknown phase or while '" + name + "'");
    std::vector<std::string> names;
    table_.forEach([&](const Def& d) { names.push_back(d.name); });
    std::sort(names.begin(), names.end());
    std::string guess = didYouMean(name, names);
    if (!guess.empty()) {
      Diagnostics::note(diag, e.use.span, "did you mean '" + guess + "'?");
    } else if (const auto* m = catalog_.findBehaviour(name)) {
      Diagnostics::note(diag, e.use.span, "to run the behaviour '" + m->name + "', call it: '" +
                                              name + "()'");
    }
    return 0;
  }

  static std::string count(uint64_t n) {
    if (n == std::numeric_limits<uint64_t>::max()) return "more than 1.8e19";
    return std::to_string(n);
  }

  /// What is shared by the calls of `m`, made on first use.
  Known& known(const sstar::BehaviourManifest* m) {
    std::unique_ptr<Known>& k = known_[m];
    if (!k) {
      k = std::make_unique<Known>();
      k->manifest = m;
      k->name = graph_.keep(m->name);
      k->params.reserve(m->params.size());
      for (const sstar::ParamSpec& p : m->params) {
        Known::Param kp;
        kp.name = graph_.keep(p.name);
        kp.slot = p.slot == p.name ? kp.name : graph_.keep(p.slot);
        kp.input = m->inputIndex(p.slot);
        kp.unit = findUnit(p.unit);
        kp.has_default =
            p.default_number.has_value() ||
            (kp.input >= 0 && !m->inputs[static_cast<size_t>(kp.input)].default_rep.empty());
        k->params.push_back(kp);
      }
      if (m->duration_estimate) k->duration_estimate = toSeconds(*m->duration_estimate);
    }
    return *k;
  }

  /// The behaviour `name` calls (reported if unknown), or null.
  Known* findKnown(const ast::Name& name, Span where) {
    // A mission names few behaviours many times: one-word names found once
    // are remembered (by their text, which decides the lookup).
    const bool one = name.words.size() == 1;
    if (one) {
      if (Known* k = found_.find(name.words.front())) return k;
    }
    const sstar::BehaviourManifest* m = catalog_.findBehaviour(name.text());
    if (m) {
      Known* k = &known(m);
      if (one) found_.insert(name.words.front(), k);
      return k;
    }
    Diagnostic& diag = diags_.error(where, "unknown behaviour '" + name.text() + "'");
    std::vector<std::string> keys;
    std::vector<std::string> names = catalog_.behaviourNames();
    keys.reserve(names.size());
    for (const auto& n : names) keys.push_back(behaviourKey(n));
    std::string guess = didYouMean(behaviourKey(name.text()), keys);
    if (!guess.empty()) {
      auto at = std::find(keys.begin(), keys.end(), guess) - keys.begin();
      Diagnostics::note(diag, where, "did you mean '" + names[at] + "'?");
    } else if (name.words.size() == 1 && table_.find(name.words.front()) != nullptr) {
      Diagnostics::note(
          diag, where,
          "'" + std::string(name.words.front()) + "' is a phase or while: use it without '()'");
    }
    return nullptr;
  }

  std::string paramList(const sstar::BehaviourManifest& m) {
    std::string out;
    for (const auto& p : m.params) out += (out.empty() ? "" : ", ") + p.name;
    return out.empty() ? "none" : out;
  }

  static std::string kindsText(uint8_t kinds) {
    std::vector<std::string> parts;
    if (kinds & sstar::kRepresentationArg) parts.emplace_back("a representation");
    if (kinds & sstar::kNumberArg) parts.emplace_back("a number");
    if (kinds & sstar::kSymbolArg) parts.emplace_back("a symbol");
    std::string out;
    for (size_t k = 0; k < parts.size(); ++k) {
      if (k > 0) out += k + 1 == parts.size() ? " or " : ", ";
      out += parts[k];
    }
    return out.empty() ? "nothing" : out;
  }

  /// The name a resolved call was written with, in the graph's text.
  std::string_view writtenName(const ResolvedCall& r) const {
    return r.written == ResolvedCall::kAsNamed ? r.known->name : written_[r.written];
  }

  /// `index`: the call's number (its element's or ensure behaviour's).
  const ResolvedCall& resolveCall(const ast::Call& c, uint32_t index) {
    ResolvedCall& r = calls_.at(index);
    if (r.done) return r;
    r.done = true;
    ++resolved_calls_;
    const Known* kn = findKnown(c.name, c.name.span);
    if (!kn) return r;
    const sstar::BehaviourManifest* m = kn->manifest;
    // Made in place in the graph (one per parameter); if the call turns out
    // wrong they stay unused there, and the graph is dropped anyway.
    ir::Argument* args = nullptr;
    graph_.newArguments(m->params.size(), args);
    auto who = [&] { return "'" + m->name + "'"; };  // for messages only
    bool ok = true;
    if (c.args.size() > m->params.size()) {
      const ast::Arg& extra = c.args[m->params.size()];
      diags_.error(extra.span.begin == extra.span.end ? c.close : extra.span,
                   who() + " takes " + std::to_string(m->params.size()) + " argument" +
                       (m->params.size() == 1 ? "" : "s") + " (" + paramList(*m) + "), not " +
                       std::to_string(c.args.size()));
      ok = false;
    }
    for (size_t k = 0; k < m->params.size(); ++k) {
      const sstar::ParamSpec& p = m->params[k];
      ir::Argument& a = args[k];
      const Known::Param& kp = kn->params[k];
      a.param = kp.name;
      a.slot = kp.slot;
      const ast::Arg* arg = k < c.args.size() ? &c.args[k] : nullptr;
      if (arg == nullptr || arg->kind == ast::Arg::Kind::Empty) {
        a.kind = ir::Argument::Kind::Default;
        a.span = arg ? arg->span : c.close;
        if (!kp.has_default) {
          diags_.error(arg ? (arg->span.begin == arg->span.end ? c.close : arg->span) : c.close,
                       "argument '" + p.name + "' of " + who() + " has no default; give " +
                           kindsText(p.kinds));
          ok = false;
        }
        continue;
      }
      a.span = arg->span;
      a.text = graph_.keep(diags_.source().slice(arg->span));
      if (!resolveArgument(*m, p, kp, *arg, a)) ok = false;
    }
    if (ok) {
      r.known = kn;
      r.arguments = args;
      if (c.name.words.size() != 1 || c.name.words.front() != kn->name) {
        r.written = static_cast<uint32_t>(written_.size());
        written_.push_back(c.name.words.size() == 1 ? graph_.keep(c.name.words.front())
                                                    : graph_.keep(c.name.text()));  // the words joined
      }
    }
    return r;
  }

  bool numberArgument(const sstar::BehaviourManifest& m, const sstar::ParamSpec& p,
                      const Known::Param& kp, double value, std::string_view unit, Span span,
                      Span unit_span, ir::Argument& a) {
    if ((p.kinds & sstar::kNumberArg) == 0) {
      diags_.error(span, "argument '" + p.name + "' of '" + m.name + "' takes " +
                             kindsText(p.kinds) + ", not a number");
      return false;
    }
    // The common case, without looking the parameter's unit up again: no
    // unit, or one of the parameter's dimension. The arithmetic is
    // convertUnit's and then toSI's, so the value is the same to the bit.
    if (const UnitInfo* to = kp.unit) {
      const UnitInfo* from = unit.empty() ? nullptr : findUnit(unit);
      if (unit.empty() || (from != nullptr && std::strcmp(from->dimension, to->dimension) == 0)) {
        const double v = unit.empty() ? value : value * from->to_si / to->to_si;
        if (std::isfinite(v)) {
          a.kind = ir::Argument::Kind::Number;
          a.value = v * to->to_si;
          return true;
        }
      }
    }
    std::string error;
    auto v = convertUnit(value, unit, p.unit, error);
    if (!v) {
      Diagnostic& d = diags_.error(unit.empty() ? span : unit_span,
                                   "argument '" + p.name + "' of '" + m.name + "': " + error);
      if (!unit.empty() && findUnit(unit) == nullptr) {
        std::string guess = didYouMean(std::string(unit), unitNames());
        if (!guess.empty()) Diagnostics::note(d, unit_span, "did you mean '" + guess + "'?");
      }
      return false;
    }
    a.kind = ir::Argument::Kind::Number;
    a.value = toSI(*v, p.unit);
    return true;
  }

  /// `slot`: the parameter's input (Known::Param::input).
  bool slotTypeOk(const sstar::BehaviourManifest& m, const sstar::ParamSpec& p, int slot,
                  const RepresentationInfo& rep, Span span) {
    if (slot < 0) return true;
    const std::string& want = m.inputs[static_cast<size_t>(slot)].type;
    if (want.empty() || want == rep.type) return true;
    diags_.error(span, "argument '" + p.name + "' of '" + m.name + "' needs a " + want +
                           " representation; '" + rep.name + "' is a " + rep.type);
    return false;
  }

  bool resolveArgument(const sstar::BehaviourManifest& m, const sstar::ParamSpec& p,
                       const Known::Param& kp, const ast::Arg& arg, ir::Argument& a) {
    const int input = kp.input;
    if (arg.kind == ast::Arg::Kind::Number) {
      return numberArgument(m, p, kp, arg.number.value, arg.number.unit, arg.span,
                            arg.number.unit_span, a);
    }
    const std::string name(arg.name.words.front());
    if (const SymbolInfo* s = catalog_.findSymbol(name); s && arg.field.empty()) {
      a.symbol = graph_.keep(s->name);
      if (s->kind == SymbolInfo::Kind::Number) {
        return numberArgument(m, p, kp, s->number, s->unit, arg.span, arg.span, a);
      }
      if ((p.kinds & (sstar::kSymbolArg | sstar::kRepresentationArg)) == 0) {
        diags_.error(arg.span, "argument '" + p.name + "' of '" + m.name + "' takes " +
                                   kindsText(p.kinds) + ", not the symbol '" + name + "'");
        return false;
      }
      const RepresentationInfo* rep = catalog_.findRepresentation(s->representation);
      if (rep && !slotTypeOk(m, p, input, *rep, arg.span)) return false;
      a.representation = graph_.keep(rep ? rep->name : s->representation);
      if (s->kind == SymbolInfo::Kind::Field) {
        a.kind = ir::Argument::Kind::Field;
        a.field = graph_.keep(s->field);
      } else {
        a.kind = ir::Argument::Kind::Representation;
      }
      return true;
    }
    const RepresentationInfo* rep = catalog_.findRepresentation(name);
    if (!rep) {
      if (catalog_.findSymbol(name)) {
        diags_.error(arg.field_span, "'" + name + "' is a symbol, not a representation: it has "
                                     "no fields");
        return false;
      }
      unknownName(arg.name.span, name, "representation or symbol");
      return false;
    }
    if ((p.kinds & sstar::kRepresentationArg) == 0) {
      diags_.error(arg.span, "argument '" + p.name + "' of '" + m.name + "' takes " +
                                 kindsText(p.kinds) + ", not the representation '" + rep->name +
                                 "'");
      return false;
    }
    if (!slotTypeOk(m, p, input, *rep, arg.span)) return false;
    a.representation = graph_.keep(rep->name);
    a.kind = ir::Argument::Kind::Representation;
    if (!arg.field.empty()) {
      if (!fieldOk(*rep, arg.field, arg.field_span)) return false;
      a.kind = ir::Argument::Kind::Field;
      a.field = graph_.keep(arg.field);
    }
    return true;
  }

  bool fieldOk(const RepresentationInfo& rep, std::string_view field_view, Span span) {
    const std::string field(field_view);
    if (rep.fields.empty()) return true;  // structure not declared: checked at run time
    for (const auto& f : rep.fields) {
      if (f.name == field) return true;
    }
    Diagnostic& d = diags_.error(span, "'" + rep.name + "' has no field '" + field + "'");
    std::vector<std::string> names;
    for (const auto& f : rep.fields) names.push_back(f.name);
    std::string guess = didYouMean(field, names);
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    Diagnostics::note(d, span, guess.empty() ? "its fields are " + list
                                             : "did you mean '" + guess + "'?");
    return false;
  }

  void unknownName(Span span, const std::string& name, const char* what) {
    Diagnostic& d = diags_.error(span, std::string("unknown ") + what + " '" + name + "'");
    std::vector<std::string> names = catalog_.symbolNames();
    for (auto& r : catalog_.representationNames()) names.push_back(r);
    std::string guess = didYouMean(name, names);
    if (!guess.empty()) Diagnostics::note(d, span, "did you mean '" + guess + "'?");
  }

  // --- ensure clauses -----------------------------------------------------------
  uint64_t checkEnsure(const ast::WhileDef& w) {
    auto& slot = ensures_.at(w.index);
    if (!slot) slot = std::make_unique<ResolvedEnsure>();
    ResolvedEnsure& r = *slot;
    const ast::EnsureClause& c = w.ensure;
    if (c.period) {
      std::string error;
      auto v = convertUnit(c.period->value, c.period->unit, "s", error);
      if (!v) {
        diags_.error(c.period->span, "the period of the ensure clause: " + error);
      } else if (!(*v > 0) || *v > kMaxDelay) {
        diags_.error(c.period->span, "the period of the ensure clause must be more than 0 s and "
                                     "at most a day");
      } else {
        r.clause.period = *v;
      }
    }
    std::unordered_map<std::string, const ast::EnsureBehaviour*> required, prohibited;
    uint64_t nodes = 0;
    for (const auto& b : c.behaviours) {
      if (b.prohibited) {
        Known* kn = findKnown(b.call.name, b.call.name.span);
        if (!kn) continue;
        const sstar::BehaviourManifest* m = kn->manifest;
        if (!b.call.args.empty()) {
          diags_.warning(b.call_span, "arguments of a prohibited behaviour are ignored: every "
                                      "instance of '" +
                                          m->name + "' is inhibited while '" +
                                          w.name.text() + "' runs");
        }
        if (auto it = required.find(m->name); it != required.end()) {
          bothRequiredAndProhibited(w, *it->second, b);
        }
        prohibited.emplace(m->name, &b);
        r.clause.prohibited.push_back(
            {m->name, std::string(diags_.source().slice(b.span)), b.span});
        kn->prohibited = true;
        continue;
      }
      const ResolvedCall& rc = resolveCall(b.call, b.index);
      const sstar::BehaviourManifest* rm = rc.manifest();
      if (!rm) continue;
      if (rm->termination == sstar::Termination::Terminating) {
        diags_.warning(b.call_span, "'" + rm->name +
                                        "' ends by itself, but an ensure behaviour must run for "
                                        "the whole block: its end is a temporal violation");
      }
      if (auto it = prohibited.find(rm->name); it != prohibited.end()) {
        bothRequiredAndProhibited(w, b, *it->second);
      }
      required.emplace(rm->name, &b);
      r.behaviours.push_back(&b);
      ++nodes;
    }
    if (c.predicate) {
      r.clause.predicate_text = std::string(diags_.source().slice(c.predicate->span));
      auto e = expr(*c.predicate, true);
      if (e) r.clause.predicate = std::move(*e);
    }
    r.shared = std::make_shared<const ir::EnsureClause>(r.clause);
    return nodes;
  }

  void bothRequiredAndProhibited(const ast::WhileDef& w, const ast::EnsureBehaviour& req,
                                 const ast::EnsureBehaviour& pro) {
    const ast::EnsureBehaviour& later = req.span.begin > pro.span.begin ? req : pro;
    const ast::EnsureBehaviour& earlier = &later == &req ? pro : req;
    Diagnostic& d = diags_.error(later.span, "the ensure clause of while '" + w.name.text() +
                                                 "' both requires and prohibits '" +
                                                 req.call.name.text() + "'");
    Diagnostics::note(d, earlier.span, &earlier == &req ? "required here" : "prohibited here");
  }

  /// An operand of the predicate, with the unit that bare numbers compared
  /// with it are written in (`display`) and the unit of its values (`si`).
  struct Operand {
    ir::Expr expr;
    bool is_field = false;
    std::string display, si, type;
    bool has_unit = false;  ///< a number written with a unit
  };

  std::optional<Operand> operandOf(const ast::Arg& a) {
    Operand o;
    o.expr.span = a.span;
    o.expr.text = std::string(diags_.source().slice(a.span));
    if (a.kind == ast::Arg::Kind::Number) {
      o.expr.op = ir::Expr::Op::Number;
      o.expr.number = a.number.value;
      o.display = a.number.unit;
      o.has_unit = !a.number.unit.empty();
      if (o.has_unit && findUnit(a.number.unit) == nullptr) {
        Diagnostic& d =
            diags_.error(a.number.unit_span, "unknown unit '" + std::string(a.number.unit) + "'");
        std::string guess = didYouMean(std::string(a.number.unit), unitNames());
        if (!guess.empty()) Diagnostics::note(d, a.number.unit_span, "did you mean '" + guess + "'?");
        return std::nullopt;
      }
      return o;
    }
    const std::string name(a.name.words.front());
    const RepresentationInfo* rep = nullptr;
    std::string field(a.field);
    Span field_span = a.field_span;
    std::string display;
    if (const SymbolInfo* s = catalog_.findSymbol(name); s && a.field.empty()) {
      if (s->kind == SymbolInfo::Kind::Number) {
        o.expr.op = ir::Expr::Op::Number;
        o.expr.number = s->number;
        o.display = s->unit;
        o.has_unit = !s->unit.empty();
        return o;
      }
      rep = catalog_.findRepresentation(s->representation);
      if (s->kind == SymbolInfo::Kind::Field) field = s->field;
      display = s->unit;
      o.expr.representation = rep ? rep->name : s->representation;
      field_span = a.span;
    } else {
      rep = catalog_.findRepresentation(name);
      if (!rep) {
        if (catalog_.findSymbol(name)) {
          diags_.error(a.field_span, "'" + name + "' is a symbol, not a representation: it has "
                                     "no fields");
          return std::nullopt;
        }
        unknownName(a.name.span, name, "representation or symbol");
        return std::nullopt;
      }
      o.expr.representation = rep->name;
    }
    if (rep) {
      if (field.empty()) {
        if (rep->fields.size() == 1) {
          field = rep->fields.front().name;
        } else if (!rep->fields.empty()) {
          bool has_value = std::any_of(rep->fields.begin(), rep->fields.end(),
                                       [](const FieldInfo& f) { return f.name == "value"; });
          if (!has_value) {
            std::string list;
            for (const auto& f : rep->fields) list += (list.empty() ? "" : ", ") + f.name;
            diags_.error(a.span, "which field of '" + rep->name + "'? Write '" + rep->name +
                                     ".<field>' (" + list + ")");
            return std::nullopt;
          }
          field = "value";
        }
      } else if (!fieldOk(*rep, field, field_span)) {
        return std::nullopt;
      }
      for (const auto& f : rep->fields) {
        if (f.name == field) {
          o.si = f.unit;
          o.type = f.type;
        }
      }
    }
    o.expr.op = ir::Expr::Op::Field;
    o.expr.field = field.empty() ? "value" : field;
    o.is_field = true;
    o.display = display.empty() ? o.si : display;
    return o;
  }

  /// Converts a number compared with a field into the field's unit.
  bool scaleNumber(Operand& number, const Operand& field, Span op_span) {
    std::string error;
    if (number.has_unit) {
      auto v = convertUnit(number.expr.number, number.display, field.si, error);
      if (!v) {
        diags_.error(number.expr.span, "comparing " + field.expr.text + ": " + error);
        return false;
      }
      number.expr.number = *v;
      return true;
    }
    if (!field.display.empty() && findUnit(field.display) && findUnit(field.si)) {
      auto v = convertUnit(number.expr.number, field.display, field.si, error);
      if (!v) {
        diags_.error(op_span, "comparing " + field.expr.text + ": " + error);
        return false;
      }
      number.expr.number = *v;
    }
    return true;
  }

  std::optional<ir::Expr> expr(const ast::Predicate& p, bool boolean_context) {
    ir::Expr out;
    out.span = p.span;
    switch (p.kind) {
      case ast::Predicate::Kind::And:
      case ast::Predicate::Kind::Or:
      case ast::Predicate::Kind::Not: {
        out.op = p.kind == ast::Predicate::Kind::And  ? ir::Expr::Op::And
                 : p.kind == ast::Predicate::Kind::Or ? ir::Expr::Op::Or
                                                      : ir::Expr::Op::Not;
        bool ok = true;
        for (const auto& ch : p.children) {
          auto e = expr(*ch, true);
          if (e) {
            out.children.push_back(std::move(*e));
          } else {
            ok = false;
          }
        }
        if (!ok) return std::nullopt;
        return out;
      }
      case ast::Predicate::Kind::Compare: {
        auto lhs = operandOf(p.children[0]->operand);
        auto rhs = operandOf(p.children[1]->operand);
        if (!lhs || !rhs) return std::nullopt;
        if (lhs->is_field && !rhs->is_field && !scaleNumber(*rhs, *lhs, p.op_span))
          return std::nullopt;
        if (rhs->is_field && !lhs->is_field && !scaleNumber(*lhs, *rhs, p.op_span))
          return std::nullopt;
        if (!lhs->is_field && !rhs->is_field) {
          lhs->expr.number = toSI(lhs->expr.number, lhs->display);
          rhs->expr.number = toSI(rhs->expr.number, rhs->display);
        }
        if (lhs->is_field && rhs->is_field) {
          const UnitInfo* a = findUnit(lhs->si);
          const UnitInfo* b = findUnit(rhs->si);
          if (a && b && std::string(a->dimension) != b->dimension) {
            diags_.warning(p.op_span, "comparing a " + std::string(a->dimension) + " (" +
                                          lhs->expr.text + ") with a " + b->dimension + " (" +
                                          rhs->expr.text + ")");
          }
        }
        bool string_side = lhs->type == "string" || rhs->type == "string";
        bool number_side = (!lhs->is_field) || (!rhs->is_field);
        if (string_side && number_side) {
          diags_.error(p.op_span, "cannot compare the text field " +
                                      (lhs->type == "string" ? lhs->expr.text : rhs->expr.text) +
                                      " with a number");
          return std::nullopt;
        }
        static const ir::Expr::Op kOps[] = {ir::Expr::Op::Eq, ir::Expr::Op::Ne, ir::Expr::Op::Lt,
                                            ir::Expr::Op::Le, ir::Expr::Op::Gt, ir::Expr::Op::Ge};
        out.op = kOps[static_cast<int>(p.op)];
        out.children.push_back(std::move(lhs->expr));
        out.children.push_back(std::move(rhs->expr));
        return out;
      }
      case ast::Predicate::Kind::Operand: {
        auto o = operandOf(p.operand);
        if (!o) return std::nullopt;
        if (boolean_context && (!o->is_field || (!o->type.empty() && o->type != "bool"))) {
          diags_.error(p.span, o->expr.text + " is not a condition; compare it, e.g. '" +
                                   o->expr.text + " == 0'");
          return std::nullopt;
        }
        return std::move(o->expr);
      }
      case ast::Predicate::Kind::Behaviour:
        return std::nullopt;  // the parser reported it
    }
    return std::nullopt;
  }

  // --- pass 2: the graph ---------------------------------------------------------
  /// A node made in place in the graph; a member of `parent` when `member`.
  /// `name` is a view of the graph's text (or ""). Whoever makes it notes it
  /// in ids_ once its structure is final (a group's after its Start and End).
  ir::Node& newNode(ir::NodeKind kind, std::string_view name, Span span, ir::NodeId parent,
                    bool member = true) {
    ir::Node& n = g_->emplace();
    n.kind = kind;
    n.name = name;
    n.span = span;
    n.parent = parent;
    if (member && parent != ir::kNoNode) g_->node(parent).members.push_back(n.index);
    return n;
  }

  void link(ir::Relation r, ir::NodeId from, ir::NodeId to, Span span, double delay = 0,
            bool list = false) {
    ir::Edge e;
    e.relation = r;
    e.from = from;
    e.to = to;
    e.span = span;
    e.delay = delay;
    e.list = list;
    g_->link(e);
  }

  /// A group node with its Start and End; returns the group.
  /// A group node with its Start and End, and room for `members` members.
  ir::NodeId newGroup(ir::NodeKind kind, std::string_view name, Span span, ir::NodeId parent,
                      size_t members) {
    const ir::NodeId gnode = newNode(kind, name, span, parent).index;
    // Start/End are structural, not members in the sequence sense.
    const ir::NodeId b = newNode(ir::NodeKind::Start, "", span, gnode, false).index;
    const ir::NodeId f = newNode(ir::NodeKind::End, "", span, gnode, false).index;
    ir::Node& g = g_->node(gnode);
    g.begin = b;
    g.finish = f;
    g.members.reserve(members);
    ids_.add(g);
    ids_.add(g_->node(b));
    ids_.add(g_->node(f));
    return gnode;
  }

  /// The direct members that lowering `items` makes (see lower()): one node
  /// per call, use or definition, one per list member, two per connector.
  template <class Items>
  static size_t directMembers(const Items& items) {
    size_t n = 0;
    for (const auto& item : items) {
      const Element& e = *item;
      switch (e.kind) {
        case Element::Kind::StartList:
        case Element::Kind::EndList:
          n += e.group.items.size();
          break;
        case Element::Kind::Binary:
          n += 2;
          break;
        default:
          n += 1;
      }
    }
    return n;
  }

  bool terminates(ir::NodeId n) const {
    return g_->node(n).termination == sstar::Termination::Terminating;
  }

  /// Links the steps between `begin` and `finish` in sequence; returns whether
  /// the sequence ends by itself.
  template <class Items>
  bool lowerSequence(const Items& items, ir::NodeId parent, ir::NodeId begin, ir::NodeId finish) {
    Few<ir::NodeId> previous = {begin};
    bool ends = true;
    const Element* stuck = nullptr;
    for (const auto& item : items) {
      const Element& e = *item;
      if (!ends && stuck != nullptr && !warned_stuck_.count(stuck)) {
        warned_stuck_.insert(stuck);
        Diagnostic& d = diags_.warning(
            stuck->span, "this step never ends by itself (a continuous behaviour that nothing "
                         "stops), so what follows it never runs");
        Diagnostics::note(d, e.span, "this never starts");
      }
      Step s = lower(e, parent);
      for (ir::NodeId p : previous) {
        for (const auto& [entry, delay] : s.entries) {
          link(ir::Relation::FollowedBy, p, entry, e.span, delay);
        }
      }
      previous = std::move(s.exits);
      if (!s.terminates && ends) stuck = &e;
      ends = ends && s.terminates;
    }
    for (ir::NodeId p : previous) link(ir::Relation::FollowedBy, p, finish, Span{});
    return ends;
  }

  /// One operand of a connector or list: a single node, wrapping a composite
  /// in an anonymous group.
  ir::NodeId operandNode(const Element& e, ir::NodeId parent) {
    if (atomic(e)) return lowerAtom(e, parent);
    const std::array<const Element*, 1> one = {&e};
    ir::NodeId gnode = newGroup(ir::NodeKind::Phase, "", e.span, parent, directMembers(one));
    bool ends = lowerSequence(one, gnode, g_->node(gnode).begin, g_->node(gnode).finish);
    g_->node(gnode).termination = ends ? sstar::Termination::Terminating
                                       : sstar::Termination::Continuous;
    return gnode;
  }

  /// The one node of an atomic element: a call, or a use of a phase or while
  /// (or a definition used where it stands). No Step: most atoms are
  /// operands of a connector or a list, which want only the node.
  ir::NodeId lowerAtom(const Element& e, ir::NodeId parent) {
    switch (e.kind) {
      case Element::Kind::Call:
        if (partial_ && calls_[e.index].known == nullptr) return placeholder(e, parent);
        return behaviourNode(e.index, e.span, parent, false);
      case Element::Kind::Use: {
        const Def* d = use_binding_.at(e.index);
        if (partial_ && (d == nullptr || d->bad)) return placeholder(e, parent);
        return instantiate(*d, e.span, parent);
      }
      default: {
        // A definition used where it stands (Phase or While).
        const uint32_t key = e.kind == Element::Kind::Phase ? e.phase->index : e.while_block->index;
        const Def* d = def_of_ast_.at(key);
        if (partial_ && (d == nullptr || d->bad)) return placeholder(e, parent);
        return instantiate(*d, e.span, parent);
      }
    }
  }

  /// In a graph built despite errors (partial_), what stands for an element
  /// that has them: a behaviour node of no type, which ends, offends no
  /// prohibition and is never planned (the graph is dropped).
  ir::NodeId placeholder(const Element& e, ir::NodeId parent) {
    ir::Node& node = newNode(ir::NodeKind::Behaviour, "", e.span, parent);
    ids_.add(node);
    return node.index;
  }

  // The steps below are filled in place (push_back into a fresh Step), not
  // assigned from temporaries: lowering makes one per element.
  Step lower(const Element& e, ir::NodeId parent) {
    Step s;
    // An empty list is a syntax error, so only a partial graph has one.
    const bool empty_list = (e.kind == Element::Kind::StartList ||
                             e.kind == Element::Kind::EndList) && e.group.items.empty();
    if (atomic(e) || empty_list) {
      const ir::NodeId n = empty_list ? placeholder(e, parent) : lowerAtom(e, parent);
      s.entries.push_back({n, 0});
      s.exits.push_back(n);
      s.terminates = terminates(n);
      return s;
    }
    switch (e.kind) {
      case Element::Kind::StartList: {
        Few<ir::NodeId> nodes;
        for (const auto& i : e.group.items) nodes.push_back(operandNode(*i, parent));
        s.entries.push_back({nodes.front(), 0});
        for (size_t k = 1; k < nodes.size(); ++k)
          link(ir::Relation::StartsWith, nodes.front(), nodes[k], e.span);
        for (ir::NodeId n : nodes) s.terminates = s.terminates && terminates(n);
        s.exits = std::move(nodes);
        return s;
      }
      case Element::Kind::EndList:
        return lowerEndList(e, parent);
      case Element::Kind::Binary:
        return lowerBinary(e, parent);
      default:
        break;  // the atoms, above
    }
    return s;
  }

  Step lowerEndList(const Element& e, ir::NodeId parent) {
    Step s;
    Few<ir::NodeId> nodes;
    for (const auto& i : e.group.items) nodes.push_back(operandNode(*i, parent));
    Few<ir::NodeId> finite, continuous;
    for (ir::NodeId n : nodes) (terminates(n) ? finite : continuous).push_back(n);
    bool stagger = finite.size() >= 2;
    double longest = 0, shortest = std::numeric_limits<double>::infinity();
    for (ir::NodeId n : finite) {
      const auto& est = g_->node(n).duration_estimate;
      if (!est) stagger = false;
      longest = std::max(longest, est.value_or(0));
      shortest = std::min(shortest, est.value_or(0));
    }
    if (stagger && longest - shortest > sstar::kMaxDelaySeconds) {
      // Manifests may estimate up to a year; a rule waits at most 1e6 s.
      // Reported once, however often the list is inlined.
      if (overlong_lists_.insert(&e).second) {
        diags_.error(e.span, "this end-aligned list cannot start its members so that they end "
                             "together: their duration estimates differ by more than " +
                                 std::to_string(static_cast<long long>(sstar::kMaxDelaySeconds)) +
                                 " s, the longest delay a rule can have");
      }
      stagger = false;
    }
    if (stagger) {
      // Start the shorter ones later, so that all finish together (DESIGN 3.1).
      for (ir::NodeId n : nodes) {
        double delay = terminates(n) ? longest - *g_->node(n).duration_estimate : 0;
        s.entries.emplace_back(n, delay);
      }
    } else {
      s.entries.push_back({nodes.front(), 0});
      for (size_t k = 1; k < nodes.size(); ++k)
        link(ir::Relation::StartsWith, nodes.front(), nodes[k], e.span);
    }
    for (ir::NodeId c : continuous) {
      for (ir::NodeId f : finite) link(ir::Relation::EndsWith, c, f, e.span, 0, true);
    }
    s.exits = std::move(nodes);
    s.terminates = !finite.empty();
    return s;
  }

  Step lowerBinary(const Element& e, ir::NodeId parent) {
    Step s;
    // Operands in text order, so instance ids follow the text.
    ir::NodeId a = operandNode(*e.group.items[0], parent);
    ir::NodeId b = operandNode(*e.group.items[1], parent);
    bool ta = terminates(a), tb = terminates(b);
    s.exits.push_back(a);
    s.exits.push_back(b);
    switch (e.connector) {
      case ast::Connector::StartsWith:
        s.entries.push_back({a, 0});
        link(ir::Relation::StartsWith, a, b, e.group.connector_span);
        s.terminates = ta && tb;
        break;
      case ast::Connector::Within:
        s.entries.push_back({b, 0});
        link(ir::Relation::Within, a, b, e.group.connector_span);
        s.terminates = ta;  // b is stopped when a ends
        break;
      case ast::Connector::During:
        s.entries.push_back({b, 0});
        link(ir::Relation::During, a, b, e.group.connector_span);
        s.terminates = ta && tb;
        break;
      case ast::Connector::StartsAfter: {
        double delay = 0;
        if (const ast::Number* d = e.group.delay) {
          std::string error;
          delay = convertUnit(d->value, d->unit, "s", error).value_or(0);
        }
        s.entries.push_back({b, 0});
        link(ir::Relation::StartsAfter, a, b, e.group.connector_span, delay);
        s.terminates = ta && tb;
        break;
      }
      case ast::Connector::EndsWith:
        s.entries.push_back({a, 0});
        link(ir::Relation::StartsWith, a, b, e.group.connector_span);
        link(ir::Relation::EndsWith, a, b, e.group.connector_span);
        s.terminates = tb;  // a is stopped when b ends
        break;
      case ast::Connector::EndsDuring:
        s.entries.push_back({a, 0});
        link(ir::Relation::StartsWith, a, b, e.group.connector_span);
        link(ir::Relation::EndsDuring, a, b, e.group.connector_span);
        s.terminates = tb;
        break;
    }
    return s;
  }

  /// The node of call number `index`, written at `span`.
  ir::NodeId behaviourNode(uint32_t index, Span span, ir::NodeId parent, bool ensure) {
    const ResolvedCall& r = calls_[index];
    const Known& k = *r.known;
    ir::Node& node = newNode(ir::NodeKind::Behaviour, k.name, span, parent);
    const ir::NodeId n = node.index;
    node.written = writtenName(r);
    node.arguments = ir::ArgumentList::view(r.arguments, k.params.size());
    node.termination = k.manifest->termination;
    node.duration_estimate = k.duration_estimate;
    node.ensure = ensure;
    ids_.add(node);
    if (k.prohibited) candidates_.push_back(n);
    return n;
  }

  ir::NodeId instantiate(const Def& d, Span use_span, ir::NodeId parent) {
    ir::NodeKind kind = d.phase ? ir::NodeKind::Phase : ir::NodeKind::While;
    const auto& items = d.body().items;
    ir::NodeId gnode = newGroup(kind, d.kept_name, use_span, parent, d.direct);
    ir::NodeId begin = g_->node(gnode).begin;
    ir::NodeId finish = g_->node(gnode).finish;
    bool ends = lowerSequence(items, gnode, begin, finish);
    g_->node(gnode).termination = ends ? sstar::Termination::Terminating
                                       : sstar::Termination::Continuous;
    if (d.while_block) {
      const ResolvedEnsure& r = *ensures_.at(d.while_block->index);
      for (const ast::EnsureBehaviour* b : r.behaviours) {
        ir::NodeId en = behaviourNode(b->index, b->call_span, gnode, true);
        link(ir::Relation::StartsWith, begin, en, b->span);
        link(ir::Relation::EndsWith, en, finish, b->span);
      }
      g_->node(gnode).ensure_clause = r.shared;
      whiles_.push_back(gnode);
      // Its subtree is every node made since it, the last just now.
      whiles_end_.push_back(static_cast<ir::NodeId>(g_->nodes().size() - 1));
    }
    return gnode;
  }

  // --- nested-ensure contradictions ------------------------------------------
  void checkProhibitions() {
    std::set<std::pair<uint32_t, uint32_t>> reported;  // (prohibition, offender) spans
    for (size_t k = 0; k < whiles_.size(); ++k) {
      const ir::NodeId w = whiles_[k];
      const ir::Node& wn = g_->node(w);
      const std::vector<ir::Prohibition>& prohibited = wn.ensureClause().prohibited;
      if (prohibited.empty()) continue;
      // What runs inside w that a prohibition may name: the behaviours of a
      // prohibited type in w's subtree. Nodes are made depth first, so the
      // subtree is an index range and its order is the members' order; only
      // those behaviours can offend, so the others are not visited.
      std::vector<ir::NodeId> inside(
          std::upper_bound(candidates_.begin(), candidates_.end(), w),
          std::upper_bound(candidates_.begin(), candidates_.end(), whiles_end_[k]));
      // What encloses w and must run for its whole duration: the ensure
      // behaviours of every enclosing block.
      std::vector<ir::NodeId> enclosing;
      for (ir::NodeId p = wn.parent; p != ir::kNoNode; p = g_->node(p).parent) {
        for (ir::NodeId m : g_->node(p).members) {
          if (g_->node(m).ensure) enclosing.push_back(m);
        }
      }
      for (const auto& pro : prohibited) {
        auto offend = [&](ir::NodeId n, bool outer) {
          const ir::Node& node = g_->node(n);
          if (node.kind != ir::NodeKind::Behaviour) return;
          // Most names differ in length or first letter: no call to compare.
          if (node.name.size() != pro.behaviour.size() ||
              (!node.name.empty() && node.name[0] != pro.behaviour[0]) ||
              node.name != pro.behaviour)
            return;
          if (node.ensure && node.parent == w) return;  // reported by the clause check
          if (!reported.insert({pro.span.begin, node.span.begin}).second) return;
          const ir::Node& owner = g_->node(node.parent == ir::kNoNode ? w : node.parent);
          const std::string while_name(wn.name), owner_name(owner.name), name(node.name);
          std::string msg;
          if (node.ensure) {
            msg = outer ? "while '" + while_name + "' prohibits '" + name +
                              "', which the enclosing while '" + owner_name + "' requires"
                        : "while '" + owner_name + "' requires '" + name +
                              "', which the enclosing while '" + while_name + "' prohibits";
          } else {
            msg = "'" + std::string(node.written) + "' runs inside while '" + while_name +
                  "', which prohibits it: it would stay inhibited";
          }
          Diagnostic& d = diags_.error(node.span, msg);
          Diagnostics::note(d, pro.span, "prohibited here, in while '" + while_name + "'");
        };
        for (ir::NodeId n : inside) offend(n, false);
        for (ir::NodeId n : enclosing) offend(n, true);
      }
    }
  }

  const Catalog& catalog_;
  Diagnostics& diags_;
  ElaborateLimits limits_;
  ir::Graph* g_ = nullptr;

  std::vector<Def> defs_;  ///< reserved for every definition in the tree: never moves
  /// The definitions visible at this point, by name.
  DefTable table_;
  std::unordered_map<std::string, std::vector<Span>> all_definitions_;
  const ast::Mission* mission_ = nullptr;
  bool collected_ = false;  ///< all_definitions_ is filled
  // Side tables by the parser's numbering of the tree.
  std::vector<Def*> use_binding_;  // by a Use element's index
  std::vector<Def*> def_of_ast_;   // by PhaseDef/WhileDef::index
  std::vector<const Def*> defining_;
  std::vector<ResolvedCall> calls_;                       // by a call's index
  std::vector<std::string_view> written_;  ///< names written unlike the manifest's (ResolvedCall)
  std::vector<std::unique_ptr<ResolvedEnsure>> ensures_;  // by WhileDef::index
  size_t resolved_calls_ = 0;
  /// One-word behaviour names found in the catalog (views of the source).
  ViewMap<Known> found_;
  /// By manifest, what its calls share.
  std::unordered_map<const sstar::BehaviourManifest*, std::unique_ptr<Known>> known_;
  /// The graph; pass 1 keeps the calls' arguments in it.
  ir::Graph graph_;
  /// What naming needs of the nodes made so far (pass 2).
  ir::IdGather ids_;
  /// Pass 1's nesting of group levels (see Def::depth), in the definition
  /// being checked, or at the top.
  struct Level {
    uint32_t now = 0;      ///< levels enclosing the element being checked
    uint32_t deepest = 0;  ///< the most any element reached
    Span deepest_site;     ///< the element that reached it
    const Def* deepest_use = nullptr;  ///< the use that reached it
    bool uses_bad = false;  ///< it uses a definition that is bad
  };
  Level level_;
  bool too_deep_reported_ = false;
  /// Pass 2 runs on a mission with errors (see run()).
  bool partial_ = false;
  std::vector<ir::NodeId> whiles_;
  std::vector<ir::NodeId> whiles_end_;  ///< by while: the last node of its subtree
  /// The behaviour nodes of manifests some ensure clause prohibits
  /// (Known::prohibited).
  std::vector<ir::NodeId> candidates_;
  std::unordered_set<const Element*> warned_stuck_;
  std::unordered_set<const Element*> overlong_lists_;  ///< reported (lowerEndList)
  size_t uses_ = 0;
  bool oversized_reported_ = false;
};

}  // namespace

ir::Graph elaborate(const ast::Mission& mission, const Catalog& catalog, Diagnostics& diags,
                    const ElaborateLimits& limits, ElaborateStats* stats) {
  Elaborator e(catalog, diags, limits);
  return e.run(mission, stats);
}

}  // namespace sstar::mission
