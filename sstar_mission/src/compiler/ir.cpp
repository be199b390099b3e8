#include "sstar_mission/ir.h"

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace sstar::mission::ir {

const char* nodeKindName(NodeKind k) {
  switch (k) {
    case NodeKind::Start:
      return "start";
    case NodeKind::End:
      return "end";
    case NodeKind::Phase:
      return "phase";
    case NodeKind::While:
      return "while";
    case NodeKind::Behaviour:
      return "behaviour";
  }
  return "unknown";
}

const char* relationName(Relation r) {
  switch (r) {
    case Relation::FollowedBy:
      return "followed_by";
    case Relation::StartsWith:
      return "starts_with";
    case Relation::EndsWith:
      return "ends_with";
    case Relation::Within:
      return "within";
    case Relation::During:
      return "during";
    case Relation::StartsAfter:
      return "starts_after";
    case Relation::EndsDuring:
      return "ends_during";
  }
  return "unknown";
}

const char* exprOpText(Expr::Op op) {
  switch (op) {
    case Expr::Op::And:
      return "&&";
    case Expr::Op::Or:
      return "||";
    case Expr::Op::Not:
      return "!";
    case Expr::Op::Eq:
      return "==";
    case Expr::Op::Ne:
      return "!=";
    case Expr::Op::Lt:
      return "<";
    case Expr::Op::Le:
      return "<=";
    case Expr::Op::Gt:
      return ">";
    case Expr::Op::Ge:
      return ">=";
    case Expr::Op::Number:
      return "number";
    case Expr::Op::Field:
      return "field";
  }
  return "unknown";
}

namespace {

// ---------------------------------------------------------------------------
// Numbers and text

// Shortest text that reads back as the same double, so exports are exact
// without printing 17 digits for 0.1.
std::string formatNumber(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  if (r.ec != std::errc()) return "0";  // cannot happen: 64 bytes fit any double
  return std::string(buf, r.ptr);
}

// Length of the well-formed UTF-8 sequence at s[i], or 0 if it is not one
// (overlong forms, surrogates and code points above U+10FFFF are rejected,
// as a strict JSON or DOT reader would).
size_t utf8Length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  if (c < 0x80) return 1;
  size_t n;
  unsigned char lo = 0x80, hi = 0xbf;  // bounds of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) lo = 0xa0;
    if (c == 0xed) hi = 0x9f;
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) lo = 0x90;
    if (c == 0xf4) hi = 0x8f;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k) {
    if (b(i + k) < 0x80 || b(i + k) > 0xbf) return 0;
  }
  return n;
}

// A JSON string literal. Valid UTF-8 passes through unchanged; a byte that is
// not part of a valid sequence becomes U+FFFD, because mission text comes
// from outside and the output must parse in any strict JSON reader.
void jsonString(std::ostream& os, std::string_view s) {
  static const char kHex[] = "0123456789abcdef";
  os << '"';
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    switch (c) {
      case '"':
        os << "\\\"";
        break;
      case '\\':
        os << "\\\\";
        break;
      case '\b':
        os << "\\b";
        break;
      case '\f':
        os << "\\f";
        break;
      case '\n':
        os << "\\n";
        break;
      case '\r':
        os << "\\r";
        break;
      case '\t':
        os << "\\t";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          os << "\\u00" << kHex[c >> 4] << kHex[c & 0xf];
        } else if (c < 0x80) {
          os << static_cast<char>(c);
        } else if (size_t n = utf8Length(s, i)) {
          os.write(s.data() + i, static_cast<std::streamsize>(n));
          i += n;
          continue;
        } else {
          os << "\\ufffd";
        }
    }
    ++i;
  }
  os << '"';
}

void jsonNumber(std::ostream& os, double v) {
  // JSON has no inf/nan; null says "no usable value" rather than inventing one.
  if (std::isfinite(v)) {
    os << formatNumber(v);
  } else {
    os << "null";
  }
}

// A DOT double-quoted string. Backslash starts an escape in DOT labels (\n,
// \l, \N), so it is doubled; line breaks become \n; other control characters
// and invalid UTF-8 (graphviz reads UTF-8 and rejects bad bytes) become '?'.
std::string dotString(std::string_view s) {
  std::string out = "\"";
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7f) {
      out += c == '\t' || c == '\r' ? ' ' : '?';
    } else if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (size_t n = utf8Length(s, i)) {
      out.append(s.data() + i, n);
      i += n;
      continue;
    } else {
      out += '?';
    }
    ++i;
  }
  out += '"';
  return out;
}

// ---------------------------------------------------------------------------
// Expression text

// Binding strength when printed: Or < And < Not < comparison < leaf. Not sits
// below the comparisons because the mission grammar reads `!(a > b)` only
// with the parentheses (`!a` is a prohibited behaviour there).
int precedence(const Expr& e) {
  switch (e.op) {
    case Expr::Op::Or:
      return 1;
    case Expr::Op::And:
      return 2;
    case Expr::Op::Not:
      return 3;
    case Expr::Op::Eq:
    case Expr::Op::Ne:
    case Expr::Op::Lt:
    case Expr::Op::Le:
    case Expr::Op::Gt:
    case Expr::Op::Ge:
      return 4;
    case Expr::Op::Number:
    case Expr::Op::Field:
      return 5;
  }
  return 5;
}

void appendExpr(std::string& out, const Expr& e);

void appendOperand(std::string& out, const Expr& child, bool parens) {
  if (parens) out += '(';
  appendExpr(out, child);
  if (parens) out += ')';
}

void appendExpr(std::string& out, const Expr& e) {
  const int p = precedence(e);
  switch (e.op) {
    case Expr::Op::Number:
      out += e.text.empty() ? formatNumber(e.number) : e.text;
      return;
    case Expr::Op::Field:
      if (!e.text.empty()) {
        out += e.text;
      } else {
        out += e.representation;
        if (!e.field.empty()) out += '.' + e.field;
      }
      return;
    case Expr::Op::Not:
      out += '!';
      for (const Expr& c : e.children) {
        appendOperand(out, c, precedence(c) < 5 && precedence(c) != 3);
      }
      return;
    default:
      break;
  }
  // Binary operators, read left-associatively: a left operand needs
  // parentheses only when it binds more loosely, a later one also when it
  // binds equally, so that the text parses back into the same tree.
  const std::string sep = std::string(" ") + exprOpText(e.op) + " ";
  for (size_t i = 0; i < e.children.size(); ++i) {
    if (i > 0) out += sep;
    const int cp = precedence(e.children[i]);
    appendOperand(out, e.children[i], i == 0 ? cp < p : cp <= p);
  }
}

// ---------------------------------------------------------------------------
// Ids

// A ROS graph-resource name segment: [A-Za-z0-9_], not starting with a digit.
std::string sanitiseSegment(const std::string& name) {
  if (name.empty()) return "group";
  std::string s;
  s.reserve(name.size() + 1);
  if (name[0] >= '0' && name[0] <= '9') s += '_';
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    s += ok ? c : '_';
  }
  return s;
}

bool isGroup(const Node& n) { return n.kind == NodeKind::Phase || n.kind == NodeKind::While; }

// ---------------------------------------------------------------------------
// Memory

size_t stringHeap(const std::string& s) {
  // Capacity beyond the small-string buffer lives on the heap (+1 for the NUL).
  static const size_t kSso = std::string().capacity();
  return s.capacity() > kSso ? s.capacity() + 1 : 0;
}

template <typename T>
size_t vectorHeap(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

size_t exprHeap(const Expr& e) {
  size_t b = vectorHeap(e.children) + stringHeap(e.representation) + stringHeap(e.field) +
             stringHeap(e.text);
  for (const Expr& c : e.children) b += exprHeap(c);
  return b;
}

// ---------------------------------------------------------------------------
// JSON

class JsonWriter {
 public:
  JsonWriter(std::ostream& os, const Graph& g, const SourceFile& src) : os_(os), g_(g), src_(src) {}

  void write() {
    os_ << "{\n  \"schema\": \"sstar_ir/1\",\n  \"source\": ";
    jsonString(os_, g_.source_name);
    os_ << ",\n  \"start\": ";
    ref(g_.start);
    os_ << ",\n  \"end\": ";
    ref(g_.end);
    os_ << ",\n  \"nodes\": [";
    const auto& nodes = g_.nodes();
    for (size_t i = 0; i < nodes.size(); ++i) {
      os_ << (i ? ",\n    " : "\n    ");
      node(nodes[i]);
    }
    os_ << (nodes.empty() ? "]" : "\n  ]");
    os_ << ",\n  \"edges\": [";
    const auto& edges = g_.edges();
    for (size_t i = 0; i < edges.size(); ++i) {
      os_ << (i ? ",\n    " : "\n    ");
      edge(edges[i]);
    }
    os_ << (edges.empty() ? "]" : "\n  ]");
    os_ << "\n}\n";
  }

 private:
  // A node reference: its id, or null for none (or an index out of range,
  // which only a hand-built graph can hold).
  void ref(NodeId id) {
    if (id < g_.nodes().size()) {
      jsonString(os_, g_.node(id).id);
    } else {
      os_ << "null";
    }
  }

  void key(const char* k) {
    os_ << ", ";
    jsonString(os_, k);
    os_ << ": ";
  }

  void str(const char* k, const std::string& v) {
    key(k);
    jsonString(os_, v);
  }

  void num(const char* k, double v) {
    key(k);
    jsonNumber(os_, v);
  }

  void span(const Span& s) {
    key("span");
    const LineCol lc = src_.lineCol(s.begin);
    os_ << "{\"begin\": " << s.begin << ", \"end\": " << s.end << ", \"line\": " << lc.line
        << ", \"column\": " << lc.column << "}";
  }

  void node(const Node& n) {
    os_ << "{\"id\": ";
    jsonString(os_, n.id);
    str("kind", nodeKindName(n.kind));
    str("name", n.name);
    if (n.kind == NodeKind::Behaviour) str("written", n.written);
    key("parent");
    ref(n.parent);
    span(n.span);
    if (isGroup(n)) {
      key("begin");
      ref(n.begin);
      key("end");
      ref(n.finish);
      key("members");
      os_ << '[';
      for (size_t i = 0; i < n.members.size(); ++i) {
        if (i) os_ << ", ";
        ref(n.members[i]);
      }
      os_ << ']';
    }
    if (n.kind == NodeKind::Behaviour) {
      key("arguments");
      os_ << '[';
      for (size_t i = 0; i < n.arguments.size(); ++i) {
        if (i) os_ << ", ";
        argument(n.arguments[i]);
      }
      os_ << ']';
      str("termination",
          n.termination == sstar::Termination::Continuous ? "continuous" : "terminating");
      key("duration_estimate");
      if (n.duration_estimate) {
        jsonNumber(os_, *n.duration_estimate);
      } else {
        os_ << "null";
      }
      key("ensure");
      os_ << (n.ensure ? "true" : "false");
    }
    if (n.kind == NodeKind::While) {
      num("period", n.period);
      key("predicate");
      if (n.predicate) {
        expr(*n.predicate);
      } else {
        os_ << "null";
      }
      str("predicate_text", n.predicate_text);
      key("prohibited");
      os_ << '[';
      for (size_t i = 0; i < n.prohibited.size(); ++i) {
        if (i) os_ << ", ";
        const Prohibition& p = n.prohibited[i];
        os_ << "{\"behaviour\": ";
        jsonString(os_, p.behaviour);
        str("text", p.text);
        span(p.span);
        os_ << '}';
      }
      os_ << ']';
    }
    os_ << '}';
  }

  void argument(const Argument& a) {
    static const char* const kKinds[] = {"default", "number", "representation", "field"};
    const auto k = static_cast<size_t>(a.kind);
    os_ << "{\"kind\": ";
    jsonString(os_, k < 4 ? kKinds[k] : "unknown");
    str("param", a.param);
    str("slot", a.slot);
    num("value", a.value);
    str("representation", a.representation);
    str("field", a.field);
    str("symbol", a.symbol);
    str("text", a.text);
    span(a.span);
    os_ << '}';
  }

  void expr(const Expr& e) {
    os_ << "{\"op\": ";
    jsonString(os_, exprOpText(e.op));
    key("children");
    os_ << '[';
    for (size_t i = 0; i < e.children.size(); ++i) {
      if (i) os_ << ", ";
      expr(e.children[i]);
    }
    os_ << ']';
    if (e.op == Expr::Op::Number) num("number", e.number);
    if (e.op == Expr::Op::Field) {
      str("representation", e.representation);
      str("field", e.field);
    }
    str("text", e.text);
    span(e.span);
    os_ << '}';
  }

  void edge(const Edge& e) {
    os_ << "{\"relation\": ";
    jsonString(os_, relationName(e.relation));
    key("from");
    ref(e.from);
    key("to");
    ref(e.to);
    num("delay", e.delay);
    key("list");
    os_ << (e.list ? "true" : "false");
    span(e.span);
    os_ << '}';
  }

  std::ostream& os_;
  const Graph& g_;
  const SourceFile& src_;
};

// ---------------------------------------------------------------------------
// DOT

class DotWriter {
 public:
  DotWriter(std::ostream& os, const Graph& g) : os_(os), g_(g) {}

  void write() {
    const auto& nodes = g_.nodes();
    const NodeId n = static_cast<NodeId>(nodes.size());
    // Which cluster each node is drawn in. A group node sits in its own
    // cluster (figure 9 draws W and P inside their boxes), so do its Start
    // and End whatever their parent says; everything else sits in its
    // parent's cluster. Only parents with a lower index count, which keeps a
    // malformed hand-built graph from nesting clusters in a cycle.
    container_.assign(n, kNoNode);
    for (NodeId i = 0; i < n; ++i) {
      const NodeId p = nodes[i].parent;
      if (p < i && isGroup(nodes[p])) container_[i] = p;
    }
    for (NodeId i = 0; i < n; ++i) {
      if (!isGroup(nodes[i])) continue;
      container_[i] = i;
      for (NodeId pseudo : {nodes[i].begin, nodes[i].finish}) {
        if (pseudo < n && !isGroup(nodes[pseudo])) container_[pseudo] = i;
      }
    }
    // A cluster nests in the cluster its group node's parent is drawn in.
    contents_.assign(n, {});
    subclusters_.assign(n, {});
    std::vector<NodeId> top_nodes, top_clusters;
    for (NodeId i = 0; i < n; ++i) {
      if (container_[i] == kNoNode) {
        top_nodes.push_back(i);
      } else {
        contents_[container_[i]].push_back(i);
      }
      if (isGroup(nodes[i])) {
        const NodeId p = nodes[i].parent;
        // Only an enclosing cluster with a lower index, so nesting is a tree.
        NodeId outer = p < i ? container_[p] : kNoNode;
        if (outer != kNoNode && outer >= i) outer = kNoNode;
        (outer == kNoNode ? top_clusters : subclusters_[outer]).push_back(i);
      }
    }

    os_ << "digraph sstar_ir {\n";
    os_ << "  label=" << dotString(g_.source_name) << ";\n";
    os_ << "  labelloc=t;\n  rankdir=LR;\n  fontname=\"Helvetica\";\n";
    os_ << "  node [fontname=\"Helvetica\", fontsize=10];\n";
    os_ << "  edge [fontname=\"Helvetica\", fontsize=9];\n";
    for (NodeId i : top_nodes) nodeLine(i, "  ");
    for (NodeId c : top_clusters) cluster(c, "  ");
    for (const Edge& e : g_.edges()) edgeLine(e);
    os_ << "}\n";
  }

 private:
  static std::string name(NodeId i) { return "n" + std::to_string(i); }

  void nodeLine(NodeId i, const std::string& indent) {
    const Node& nd = g_.node(i);
    os_ << indent << name(i) << " [";
    switch (nd.kind) {
      case NodeKind::Start:
      case NodeKind::End:
        os_ << "shape=circle, fixedsize=true, width=0.3, label="
            << (nd.kind == NodeKind::Start ? "\"S\"" : "\"E\"");
        break;
      case NodeKind::Phase:
      case NodeKind::While:
        os_ << "shape=box, style=\"rounded,filled\", fillcolor=lightgrey, fixedsize=true, "
               "width=0.35, height=0.3, label="
            << (nd.kind == NodeKind::Phase ? "\"P\"" : "\"W\"");
        break;
      case NodeKind::Behaviour:
        os_ << "shape=box, label=" << dotString(nd.name);
        if (nd.ensure) os_ << ", style=bold";
        break;
    }
    os_ << ", tooltip=" << dotString(nd.id) << "];\n";
  }

  void cluster(NodeId g, const std::string& indent) {
    const Node& nd = g_.node(g);
    std::string label = nd.kind == NodeKind::Phase ? "P" : "W";
    if (!nd.name.empty()) label += " " + nd.name;
    if (nd.kind == NodeKind::While) {
      std::string pred = nd.predicate_text;
      if (pred.empty() && nd.predicate) pred = exprText(*nd.predicate);
      label += "\nensure every " + formatNumber(nd.period) + " s";
      if (!pred.empty()) label += ": " + pred;
      if (!nd.prohibited.empty()) {
        label += "\nprohibited:";
        for (const Prohibition& p : nd.prohibited) {
          label += ' ';
          label += p.behaviour.empty() ? p.text : p.behaviour;
        }
      }
    }
    os_ << indent << "subgraph cluster_" << g << " {\n";
    const std::string inner = indent + "  ";
    os_ << inner << "label=" << dotString(label) << ";\n";
    os_ << inner << "tooltip=" << dotString(nd.id) << ";\n";
    os_ << inner << "style=" << (nd.kind == NodeKind::While ? "solid" : "dashed") << ";\n";
    for (NodeId i : contents_[g]) nodeLine(i, inner);
    // Lay the group node out just before its Start, where figure 9 puts it,
    // without claiming a relation the graph does not have.
    if (nd.begin < g_.nodes().size() && container_[nd.begin] == g) {
      os_ << inner << name(g) << " -> " << name(nd.begin) << " [style=invis];\n";
    }
    for (NodeId c : subclusters_[g]) cluster(c, inner);
    os_ << indent << "}\n";
  }

  void edgeLine(const Edge& e) {
    const NodeId n = static_cast<NodeId>(g_.nodes().size());
    if (e.from >= n || e.to >= n) return;  // dangling (only hand-built graphs)
    os_ << "  " << name(e.from) << " -> " << name(e.to) << " [";
    switch (e.relation) {
      case Relation::FollowedBy:
        os_ << "style=solid";
        if (e.delay != 0) os_ << ", label=" << dotString("+" + formatNumber(e.delay) + "s");
        break;
      case Relation::StartsWith:
        os_ << "color=\"black:invis:black\"";
        break;
      case Relation::EndsWith:
        // Dotted as in figure 9; an end-aligned list's edges (no violation,
        // the list waits for all) dashed so the two read differently.
        os_ << (e.list ? "style=dashed" : "style=dotted");
        break;
      case Relation::Within:
        os_ << "label=\"within\"";
        break;
      case Relation::During:
        os_ << "label=\"during\"";
        break;
      case Relation::StartsAfter:
        os_ << "label="
            << dotString(e.delay != 0 ? "starts after " + formatNumber(e.delay) + "s"
                                      : std::string("starts after"));
        break;
      case Relation::EndsDuring:
        os_ << "label=\"ends during\"";
        break;
    }
    os_ << ", tooltip=" << dotString(relationName(e.relation)) << "];\n";
  }

  std::ostream& os_;
  const Graph& g_;
  std::vector<NodeId> container_;
  std::vector<std::vector<NodeId>> contents_;
  std::vector<std::vector<NodeId>> subclusters_;
};

}  // namespace

std::string exprText(const Expr& e) {
  std::string out;
  appendExpr(out, e);
  return out;
}

// ---------------------------------------------------------------------------
// Graph

NodeId Graph::add(Node n) {
  if (nodes_.size() >= kNoNode) throw std::length_error("ir::Graph: too many nodes");
  n.index = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(std::move(n));
  return nodes_.back().index;
}

uint32_t Graph::link(Edge e) {
  // Check before appending so a bad edge leaves the graph as it was.
  if (e.from >= nodes_.size() || e.to >= nodes_.size()) {
    throw std::out_of_range("ir::Graph::link: no such node");
  }
  if (edges_.size() >= UINT32_MAX) throw std::length_error("ir::Graph: too many edges");
  const auto idx = static_cast<uint32_t>(edges_.size());
  edges_.push_back(e);
  nodes_[e.from].out.push_back(idx);
  nodes_[e.to].in.push_back(idx);
  return idx;
}

const Node* Graph::find(const std::string& id) const {
  for (const Node& n : nodes_) {
    if (n.id == id) return &n;
  }
  return nullptr;
}

void Graph::assignIds() {
  const NodeId n = static_cast<NodeId>(nodes_.size());

  // Pseudo-nodes named after their owner: the mission's, and each group's.
  std::vector<NodeId> owner(n, kNoNode);  // group whose begin/finish it is
  std::vector<bool> pseudo(n, false);
  if (start < n) pseudo[start] = true;
  if (end < n) pseudo[end] = true;
  for (NodeId i = 0; i < n; ++i) {
    if (!isGroup(nodes_[i])) continue;
    for (NodeId p : {nodes_[i].begin, nodes_[i].finish}) {
      if (p < n && p != start && p != end && !isGroup(nodes_[p]) && owner[p] == kNoNode) {
        owner[p] = i;
        pseudo[p] = true;
      }
    }
  }

  // Segments, sibling set by sibling set. A Start/End that nothing owns (only
  // a hand-built graph has one) is named like any sibling so ids stay unique.
  std::map<NodeId, std::vector<NodeId>> siblings;  // parent -> children in index order
  std::vector<std::string> seg(n);
  for (NodeId i = 0; i < n; ++i) {
    if (pseudo[i]) continue;
    const Node& nd = nodes_[i];
    if (nd.kind == NodeKind::Start) {
      seg[i] = "start";
    } else if (nd.kind == NodeKind::End) {
      seg[i] = "end";
    } else {
      seg[i] = sanitiseSegment(nd.name);
    }
    siblings[nd.parent < i ? nd.parent : kNoNode].push_back(i);
  }
  for (auto& [parent, kids] : siblings) {
    (void)parent;
    std::map<std::string, size_t> count;
    for (NodeId k : kids) ++count[seg[k]];
    // "start" and "end" are the pseudo-nodes' in every sibling set.
    std::set<std::string> taken = {"start", "end"};
    std::vector<NodeId> later;
    // A name that occurs once keeps its segment, so a node's id changes only
    // when its own name is repeated, not when a sibling happens to be called
    // "X_1".
    for (NodeId k : kids) {
      if (count[seg[k]] == 1 && taken.insert(seg[k]).second) continue;
      later.push_back(k);
    }
    std::map<std::string, size_t> seen;
    for (NodeId k : later) {
      std::string s = seg[k];
      if (count[seg[k]] > 1) s += "_" + std::to_string(++seen[seg[k]]);
      if (!taken.insert(s).second) {
        for (size_t j = 1;; ++j) {
          std::string t = s + "_" + std::to_string(j);
          if (taken.insert(t).second) {
            s = std::move(t);
            break;
          }
        }
      }
      seg[k] = std::move(s);
    }
  }

  // Paths, parents first (every parent has a lower index, so its id is set);
  // a group names its Start and End as soon as it is named itself.
  if (start < n) nodes_[start].id = "start";
  if (end < n) nodes_[end].id = "end";
  for (NodeId i = 0; i < n; ++i) {
    if (pseudo[i]) continue;
    Node& nd = nodes_[i];
    nd.id = nd.parent < i ? nodes_[nd.parent].id + "/" + seg[i] : seg[i];
    if (isGroup(nd)) {
      for (NodeId p : {nd.begin, nd.finish}) {
        if (p < n && owner[p] == i) {
          nodes_[p].id = nd.id + (p == nd.begin ? "/start" : "/end");
        }
      }
    }
  }
}

size_t Graph::memoryBytes() const {
  size_t b = vectorHeap(nodes_) + vectorHeap(edges_) + stringHeap(source_name);
  for (const Node& n : nodes_) {
    b += stringHeap(n.id) + stringHeap(n.name) + stringHeap(n.written) +
         stringHeap(n.predicate_text);
    b += vectorHeap(n.members) + vectorHeap(n.arguments) + vectorHeap(n.prohibited) +
         vectorHeap(n.out) + vectorHeap(n.in);
    for (const Argument& a : n.arguments) {
      b += stringHeap(a.param) + stringHeap(a.slot) + stringHeap(a.representation) +
           stringHeap(a.field) + stringHeap(a.symbol) + stringHeap(a.text);
    }
    for (const Prohibition& p : n.prohibited) b += stringHeap(p.behaviour) + stringHeap(p.text);
    if (n.predicate) b += exprHeap(*n.predicate);
  }
  return b;
}

void writeJson(std::ostream& os, const Graph& g, const SourceFile& source) {
  JsonWriter(os, g, source).write();
}

void writeDot(std::ostream& os, const Graph& g) { DotWriter(os, g).write(); }

}  // namespace sstar::mission::ir
