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

#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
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

struct Edge {
  Relation relation = Relation::FollowedBy;
  NodeId from = kNoNode;
  NodeId to = kNoNode;
  double delay = 0;   ///< seconds: FollowedBy (staggered end-aligned lists), StartsAfter
  bool list = false;  ///< EndsWith: from an end-aligned list (no violation)
  Span span;          ///< the connector or list in the source
};

/// A behaviour argument after checking (5.1.5): what the slot is bound to.
struct Argument {
  enum class Kind : uint8_t {
    Default,         ///< empty or omitted: the manifest's default
    Number,          ///< a number: becomes a SimpleRepresentation (5.1.1)
    Representation,  ///< a representation name (5.1.2)
    Field,           ///< a field of a representation (Rep.field, or a symbol for one)
  };
  Kind kind = Kind::Default;
  std::string param;  ///< the manifest's parameter name
  std::string slot;   ///< the input slot it binds
  double value = 0;   ///< Number: in SI units
  std::string representation;  ///< Representation, Field
  std::string field;           ///< Field
  std::string symbol;          ///< the symbol written, if it came from one
  std::string text;            ///< as written ("10cm", "RED_TARGET", "")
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

struct Node {
  NodeKind kind = NodeKind::Behaviour;
  NodeId index = kNoNode;
  /// Stable readable instance id, unique in the graph: the path of enclosing
  /// phase and while instances, e.g. "W1/P1_2/B2" (a suffix _k when a name
  /// occurs more than once in one group), "W1/start", "start". Valid as a ROS
  /// graph-resource name; traces use it.
  std::string id;
  std::string name;  ///< Behaviour: manifest name; Phase/While: the name ("" = anonymous group)
  std::string written;  ///< Behaviour: the name as written ("raise mast")
  Span span;
  NodeId parent = kNoNode;  ///< enclosing Phase/While node

  // Phase and While: the group's pseudo-nodes and direct members.
  NodeId begin = kNoNode;  ///< its Start node
  NodeId finish = kNoNode;  ///< its End node
  std::vector<NodeId> members;  ///< direct members, in order (ensure behaviours last)

  // Behaviour.
  std::vector<Argument> arguments;  ///< one per manifest parameter, in order
  sstar::Termination termination = sstar::Termination::Terminating;
  std::optional<double> duration_estimate;  ///< seconds
  bool ensure = false;  ///< an ensure behaviour of its parent While

  // While.
  double period = 0.1;  ///< seconds
  std::optional<Expr> predicate;
  std::vector<Prohibition> prohibited;
  std::string predicate_text;  ///< as written

  // Links (doubly linked graph): indices into Graph::edges.
  std::vector<uint32_t> out, in;
};

class Graph {
 public:
  NodeId add(Node n);
  uint32_t link(Edge e);

  const std::vector<Node>& nodes() const { return nodes_; }
  std::vector<Node>& nodes() { return nodes_; }
  const std::vector<Edge>& edges() const { return edges_; }
  const Node& node(NodeId id) const { return nodes_.at(id); }
  Node& node(NodeId id) { return nodes_.at(id); }
  /// The node with that instance id, or null.
  const Node* find(const std::string& id) const;

  NodeId start = kNoNode;  ///< the mission's Start and End nodes
  NodeId end = kNoNode;
  std::string source_name;  ///< the mission file

  /// Fills every node's id from the structure (called by the elaborator).
  void assignIds();
  /// Approximate heap bytes held by the graph (for --stats and benchmarks).
  size_t memoryBytes() const;

 private:
  std::vector<Node> nodes_;
  std::vector<Edge> edges_;
};

/// JSON of the whole graph (docs/ir.md). `source` gives line/column for spans.
void writeJson(std::ostream& os, const Graph& g, const SourceFile& source);
/// Graphviz DOT in the thesis's figure-9 conventions: S/E pseudo-nodes, W and
/// P group nodes (clusters), plain, double and dotted arrows for followed-by,
/// starts-with and ends-with, labelled arrows for the other relations.
void writeDot(std::ostream& os, const Graph& g);

}  // namespace sstar::mission::ir
