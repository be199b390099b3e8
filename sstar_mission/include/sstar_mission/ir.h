// The intermediate graph (thesis 5.1.4-5.1.6): behaviour-network node
// descriptors, doubly linked by temporal relations, with every phase and
// while use inlined. The network builder turns it into an sstar_core network;
// the exports draw it (DOT, figure 9's conventions) or write it as JSON
// (schema in docs/ir.md).
//
// Each relation has one exact meaning for the network builder:
//
//   FollowedBy  a -> b   b is activated once every FollowedBy predecessor of b
//                        has ended (a join), `delay` seconds later
//   StartsWith  a => b   b is activated together with a (same dispatch instant)
//   EndsWith    a ..> b  a is stopped when b ends; a ending before b is a
//                        temporal violation (not for `list` edges: an end-aligned
//                        list stops its continuous members once every member it
//                        points to has ended)
//   Within      a  in b  a is activated when b starts; b (if continuous) is
//                        stopped when a ends; b ending before a is a violation
//   During      a  in b  a is activated when b starts
//   StartsAfter a after b  a is activated `delay` seconds after b ends
//   EndsDuring  a  in b  a is stopped if b ends first; a ending before b has
//                        started is a violation (a and b start together: a => b)
//
// A Phase or While node stands for its whole group: activating it activates
// its Start node, it has started when its Start has, it has ended when its End
// has, and stopping it stops everything inside and ends it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "sstar_core/manifest.h"
#include "sstar_mission/source.h"

namespace sstar::mission::ir {

using NodeId = uint32_t;
constexpr NodeId kNoNode = 0xffffffffu;

enum class NodeKind : uint8_t { Start, End, Phase, While, Behaviour };
const char* nodeKindName(NodeKind k);  ///< "start", "end", "phase", "while", "behaviour"

enum class Relation : uint8_t {
  FollowedBy,
  StartsWith,
  EndsWith,
  Within,
  During,
  StartsAfter,
  EndsDuring,
};
const char* relationName(Relation r);  ///< "followed_by", "starts_with", ...

// The fields are ordered so that an edge has no padding inside (32 bytes,
// not 40): a big mission has millions of them.
struct Edge {
  Relation relation = Relation::FollowedBy;
  bool list = false;  ///< EndsWith: from an end-aligned list (no violation)
  NodeId from = kNoNode;
  NodeId to = kNoNode;
  Span span;          ///< the connector or list in the source
  double delay = 0;   ///< seconds: FollowedBy (staggered end-aligned lists), StartsAfter
};

/// A behaviour argument after checking (5.1.5): what the slot is bound to.
struct Argument {
  enum class Kind : uint8_t {
    Default,         ///< empty or omitted: the manifest's default
    Number,          ///< a number: becomes a SimpleRepresentation (5.1.1)
    Representation,  ///< a representation name (5.1.2)
    Field,           ///< a field of a representation (Rep.field, or a symbol for one)
  };
  // The strings are views (see "Text" at Graph): of the graph's text when
  // the elaborator made the argument, else of text that outlives the graph.
  Kind kind = Kind::Default;
  std::string_view param;  ///< the manifest's parameter name
  std::string_view slot;   ///< the input slot it binds
  double value = 0;        ///< Number: in SI units
  std::string_view representation;  ///< Representation, Field
  std::string_view field;           ///< Field
  std::string_view symbol;          ///< the symbol written, if it came from one
  std::string_view text;            ///< as written ("10cm", "RED_TARGET", "")
  Span span;
};

/// An expression tree of an ensure clause's boolean predicate, leaves resolved.
struct Expr {
  enum class Op : uint8_t { And, Or, Not, Eq, Ne, Lt, Le, Gt, Ge, Number, Field };
  Op op = Op::Number;
  std::vector<Expr> children;
  double number = 0;           ///< Number: in SI units
  std::string representation;  ///< Field
  std::string field;           ///< Field
  std::string text;            ///< as written: "MIN_PROXIMITY", "10.0"
  Span span;
};
const char* exprOpText(Expr::Op op);  ///< "&&", "||", "!", "==", ..., "number", "field"
/// Mission-style text of the expression, e.g. "MIN_PROXIMITY >= 10.0".
std::string exprText(const Expr& e);

/// `!B()` in an ensure clause: every instance of B is inhibited while the block runs.
struct Prohibition {
  std::string behaviour;  ///< manifest name
  std::string text;       ///< as written
  Span span;
};

/// A behaviour's arguments, one per manifest parameter, in order: a view of
/// an immutable list. Every inlined copy of one call in the source has the
/// same arguments, so the elaborator keeps each call's list once in the
/// graph (Graph::keepArguments, newArguments) and its nodes view it: such a view is valid
/// as long as the graph, or a copy of it, is. A list made from a vector or
/// an initializer list owns its elements (shared by its copies).
class ArgumentList {
 public:
  ArgumentList() = default;
  ArgumentList(std::vector<Argument> arguments);  // NOLINT: a list is its vector
  ArgumentList(std::initializer_list<Argument> arguments)
      : ArgumentList(std::vector<Argument>(arguments)) {}
  ArgumentList(const ArgumentList& o) : data_(o.data_), size_(o.size_), owned_(o.owned_) {
    if (owned_) retain();
  }
  ArgumentList& operator=(const ArgumentList& o) {
    if (o.owned_) o.retain();  // first: `o` may be this list
    if (owned_) release();
    data_ = o.data_;
    size_ = o.size_;
    owned_ = o.owned_;
    return *this;
  }
  ArgumentList(ArgumentList&& o) noexcept : data_(o.data_), size_(o.size_), owned_(o.owned_) {
    o.data_ = nullptr;
    o.size_ = 0;
    o.owned_ = false;
  }
  ArgumentList& operator=(ArgumentList&& o) noexcept {
    if (this == &o) return *this;
    if (owned_) release();
    data_ = o.data_;
    size_ = o.size_;
    owned_ = o.owned_;
    o.data_ = nullptr;
    o.size_ = 0;
    o.owned_ = false;
    return *this;
  }
  ~ArgumentList() {
    if (owned_) release();
  }
  /// A view of `size` arguments kept elsewhere (by a graph).
  static ArgumentList view(const Argument* data, size_t size) {
    ArgumentList l;
    l.data_ = data;
    l.size_ = static_cast<uint32_t>(size);
    return l;
  }

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Argument& operator[](size_t i) const { return data_[i]; }
  const Argument* begin() const { return data_; }
  const Argument* end() const { return data_ + size_; }
  /// The heap bytes of a list it owns, divided among the lists that share
  /// it; 0 for a view (its graph counts it).
  size_t ownedHeapBytes() const;

 private:
  // Every behaviour node has a list, so it is two words, not four (a
  // shared_ptr beside the view): a list that owns its arguments keeps them
  // in one block with a reference count in front, shared by its copies.
  struct Block;
  Block* block() const;
  void retain() const;
  void release();
  const Argument* data_ = nullptr;
  uint32_t size_ = 0;
  bool owned_ = false;  ///< data_ is in a Block (else a view)
};

/// The direct members of a group, in order: a vector of node ids in one
/// word. A graph has a node per occurrence and most are behaviours, which
/// have none: a std::vector would be three words in each of them, this is a
/// null pointer; a group's ids are in one block with their count in front.
class NodeList {
 public:
  NodeList() = default;
  NodeList(std::initializer_list<NodeId> ids);
  NodeList(const NodeList& o);
  NodeList& operator=(const NodeList& o);
  NodeList(NodeList&& o) noexcept : block_(o.block_) { o.block_ = nullptr; }
  NodeList& operator=(NodeList&& o) noexcept;
  ~NodeList();

  size_t size() const { return block_ ? block_->size : 0; }
  bool empty() const { return size() == 0; }
  const NodeId* begin() const { return block_ ? block_->ids() : nullptr; }
  const NodeId* end() const { return begin() + size(); }
  NodeId operator[](size_t i) const { return begin()[i]; }
  NodeId front() const { return begin()[0]; }
  NodeId back() const { return begin()[size() - 1]; }
  void push_back(NodeId id) {
    if (block_ == nullptr || block_->size == block_->capacity) grow(size() + 1);
    block_->ids()[block_->size++] = id;
  }
  /// Room for `n` ids in all.
  void reserve(size_t n) {
    if (n > (block_ ? block_->capacity : 0)) resize(n);
  }
  /// Heap bytes it holds.
  size_t heapBytes() const { return block_ ? sizeof(Block) + block_->capacity * sizeof(NodeId) : 0; }
  friend bool operator==(const NodeList& a, const NodeList& b);
  friend bool operator!=(const NodeList& a, const NodeList& b) { return !(a == b); }

 private:
  struct Block {
    uint32_t size, capacity;
    NodeId* ids() { return reinterpret_cast<NodeId*>(this + 1); }
    const NodeId* ids() const { return reinterpret_cast<const NodeId*>(this + 1); }
  };
  void grow(size_t want);      ///< at least `want`, doubling
  void resize(size_t capacity);  ///< exactly `capacity` (at least size())
  Block* block_ = nullptr;
};

/// A While's ensure clause (5.1.6). Every inlined copy of one while block
/// shares it, like the arguments of a call.
struct EnsureClause {
  double period = 0.1;  ///< seconds
  std::optional<Expr> predicate;
  std::vector<Prohibition> prohibited;
  std::string predicate_text;  ///< as written
};

struct Node {
  NodeKind kind = NodeKind::Behaviour;
  sstar::Termination termination = sstar::Termination::Terminating;  ///< Behaviour, groups
  bool ensure = false;  ///< Behaviour: an ensure behaviour of its parent While
  NodeId index = kNoNode;
  NodeId parent = kNoNode;  ///< enclosing Phase/While node
  // Phase and While: the group's pseudo-nodes.
  NodeId begin = kNoNode;   ///< its Start node
  NodeId finish = kNoNode;  ///< its End node
  Span span;
  /// Stable readable instance id, unique in the graph: the path of enclosing
  /// phase and while instances, e.g. "W1/P1_2/B2" (a suffix _k when a name
  /// occurs more than once in one group), "W1/start", "start". Valid as a ROS
  /// graph-resource name; traces use it.
  /// id, name and written are views of the graph's text (see Graph).
  std::string_view id;
  std::string_view name;  ///< Behaviour: manifest name; Phase/While: the name ("" = anonymous group)
  std::string_view written;  ///< Behaviour: the name as written ("raise mast")
  /// Phase and While: direct members, in order (ensure behaviours last).
  NodeList members;

  // Behaviour.
  ArgumentList arguments;
  std::optional<double> duration_estimate;  ///< seconds

  // While: the ensure clause; null reads as the default clause (period 0.1 s,
  // no predicate, nothing prohibited).
  std::shared_ptr<const EnsureClause> ensure_clause;
  const EnsureClause& ensureClause() const;
};

class Graph;

/// What Graph::assignIds needs of each node (its parent, its name as a path
/// segment, a group's Start and End), noted as the nodes are made. Naming
/// reads it instead of the nodes: the elaborator notes each node while it is
/// still in cache, which spares a big graph one more pass over its nodes
/// (they are most of the bytes an elaboration moves).
class IdGather {
 public:
  IdGather();
  ~IdGather();
  IdGather(IdGather&&) noexcept;
  IdGather& operator=(IdGather&&) noexcept;
  /// Room for this many nodes.
  void reserve(size_t nodes);
  /// Notes `n` once its kind, name, parent and (a group's) begin and finish
  /// are final: every node of the graph once, in index order.
  void add(const Node& n);

 private:
  friend class Graph;
  struct State;
  std::unique_ptr<State> state_;
};

/// The edges (indices into Graph::edges()) that leave or enter one node, in
/// the order they were linked. A view: it walks lists threaded through the
/// graph, so a node holds no vector of its own.
class EdgeRange {
 public:
  class iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = uint32_t;
    using difference_type = std::ptrdiff_t;
    using pointer = const uint32_t*;
    using reference = uint32_t;
    iterator(const uint32_t* next, uint32_t at) : next_(next), at_(at) {}
    uint32_t operator*() const { return at_; }
    iterator& operator++() {
      at_ = next_[at_];
      return *this;
    }
    iterator operator++(int) {
      iterator before = *this;
      ++*this;
      return before;
    }
    bool operator==(const iterator& o) const { return at_ == o.at_; }
    bool operator!=(const iterator& o) const { return at_ != o.at_; }

   private:
    const uint32_t* next_;
    uint32_t at_;
  };
  static constexpr uint32_t kEnd = 0xffffffffu;
  EdgeRange(const uint32_t* next, uint32_t first) : next_(next), first_(first) {}
  iterator begin() const { return {next_, first_}; }
  iterator end() const { return {next_, kEnd}; }
  bool empty() const { return first_ == kEnd; }
  size_t size() const;
  /// The edge indices, e.g. for comparing in tests.
  std::vector<uint32_t> toVector() const { return {begin(), end()}; }

 private:
  const uint32_t* next_;
  uint32_t first_;
};

/// Text. A node's id, name and written name, and an argument's strings, are
/// string_views, most of them of the graph's own text: one arena of chunks
/// that never move, which copies of the graph share (like the arguments), so
/// that a million nodes are not three million strings to allocate, copy and
/// free. Graph::keep copies text into it; Graph::add keeps the strings of the
/// node it adds.
class Graph {
 public:
  /// Adds `n`, its id, name and written name copied into the graph's text.
  NodeId add(Node n);
  /// Adds a default node (its index set) and returns it, to be filled in
  /// place (its strings must be views of the graph's text, see keep(), or
  /// of text that outlives the graph); the reference is valid until the
  /// next node is added.
  Node& emplace();
  /// A copy of `s` in the graph's text, valid as long as the graph or a copy
  /// of it is ("" needs no copy).
  std::string_view keep(std::string_view s);
  uint32_t link(Edge e);
  /// Room for this many nodes and edges (the elaborator knows how many).
  void reserve(size_t nodes, size_t edges);

  const std::vector<Node>& nodes() const { return nodes_; }
  std::vector<Node>& nodes() { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const Node& node(NodeId id) const { return nodes_.at(id); }
  Node& node(NodeId id) { return nodes_.at(id); }
  /// The node with that instance id, or null.
  const Node* find(const std::string& id) const;
  /// The edges whose `from` (out) or `to` (in) is node `n`, in edges() order.
  EdgeRange out(NodeId n) const;
  EdgeRange in(NodeId n) const;

  NodeId start = kNoNode;  ///< the mission's Start and End nodes
  NodeId end = kNoNode;
  std::string source_name;  ///< the mission file

  /// Fills every node's id from the structure, in the graph's text.
  void assignIds();
  /// The same from what `gathered` noted of every node (the elaborator's
  /// way, see IdGather).
  void assignIds(IdGather gathered);
  /// Approximate heap bytes held by the graph (for --stats and benchmarks);
  /// what nodes share (arguments, ensure clauses) counts once.
  size_t memoryBytes() const;

  /// Keeps a call's arguments in the graph (their strings in its text), for
  /// its nodes to view; the view stays valid as the graph grows, and in
  /// copies of the graph.
  ArgumentList keepArguments(std::vector<Argument>& arguments);
  /// The same for `n` arguments made in place: fill them through `out`
  /// (strings kept with keep()) before the list is given to a node.
  ArgumentList newArguments(size_t n, Argument*& out);

 private:
  struct Ends {
    uint32_t first = EdgeRange::kEnd, last = EdgeRange::kEnd;
  };
  class Store;
  Store& store();
  std::shared_ptr<Store> store_;  ///< arguments and text, shared by copies of the graph
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
  // Per node, its first and last out and in edges; per edge, the next edge
  // out of its `from` and into its `to`.
  std::vector<Ends> out_ends_, in_ends_;
  std::vector<uint32_t> next_out_, next_in_;
};

/// A DOT double-quoted string: '"' and '\' escaped (a backslash starts a
/// label escape such as \N), line breaks as \n, other control characters
/// and invalid UTF-8 (graphviz rejects it) as '?'. Shared by both DOT exports.
std::string dotQuote(std::string_view s);

/// Writes `s` as a JSON string literal (quotes included). Valid UTF-8 passes
/// through; a byte that is not part of a valid sequence becomes U+FFFD, so
/// the output parses in any strict JSON reader whatever the input was.
void writeJsonString(std::ostream& os, std::string_view s);

/// JSON of the whole graph (docs/ir.md). `source` gives line/column for spans.
void writeJson(std::ostream& os, const Graph& g, const SourceFile& source);
/// Graphviz DOT in the thesis's figure-9 conventions: S/E pseudo-nodes, W and
/// P group nodes (clusters), plain, double and dotted arrows for followed-by,
/// starts-with and ends-with, labelled arrows for the other relations.
void writeDot(std::ostream& os, const Graph& g);

}  // namespace sstar::mission::ir
