#include "sstar_mission/ir.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <unordered_map>
#include <unordered_set>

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


void jsonNumber(std::ostream& os, double v) {
  // JSON has no inf/nan; null says "no usable value" rather than inventing one.
  if (std::isfinite(v)) {
    os << formatNumber(v);
  } else {
    os << "null";
  }
}

}  // namespace

// A JSON string literal. Valid UTF-8 passes through unchanged; a byte that is
// not part of a valid sequence becomes U+FFFD, because mission text comes
// from outside and the output must parse in any strict JSON reader.
void writeJsonString(std::ostream& os, std::string_view s) {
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

std::string dotQuote(std::string_view s) {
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

namespace {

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
std::string sanitiseSegment(std::string_view name) {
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

/// Text in chunks that never move once written, so that views of it stay
/// valid as more is added: one allocation per chunk instead of one per
/// string. Chunks double from 512 bytes (a small graph stays small) up to
/// 64 KiB (below malloc's mmap threshold).
class TextChunks {
 public:
  /// `n` bytes to fill, contiguous.
  char* room(size_t n) {
    if (left_ < n) {
      next_ = std::min(kMaxChunk, 2 * next_);
      const size_t size = std::max(next_, n);
      chunks_.emplace_back(new char[size]);
      at_ = chunks_.back().get();
      left_ = size;
      bytes_ += size;
    }
    char* p = at_;
    at_ += n;
    left_ -= n;
    return p;
  }
  std::string_view copy(std::string_view s) {
    if (s.empty()) return {};
    char* p = room(s.size());
    std::memcpy(p, s.data(), s.size());
    return {p, s.size()};
  }
  size_t heapBytes() const { return bytes_ + chunks_.capacity() * sizeof(chunks_[0]); }

 private:
  static constexpr size_t kMaxChunk = 64 * 1024;
  size_t next_ = 256;  ///< the last chunk's size (doubled before use)
  std::vector<std::unique_ptr<char[]>> chunks_;
  char* at_ = nullptr;
  size_t left_ = 0;
  size_t bytes_ = 0;
};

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
    writeJsonString(os_, g_.source_name);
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
      writeJsonString(os_, g_.node(id).id);
    } else {
      os_ << "null";
    }
  }

  void key(const char* k) {
    os_ << ", ";
    writeJsonString(os_, k);
    os_ << ": ";
  }

  void str(const char* k, std::string_view v) {
    key(k);
    writeJsonString(os_, v);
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
    writeJsonString(os_, n.id);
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
      const EnsureClause& c = n.ensureClause();
      num("period", c.period);
      key("predicate");
      if (c.predicate) {
        expr(*c.predicate);
      } else {
        os_ << "null";
      }
      str("predicate_text", c.predicate_text);
      key("prohibited");
      os_ << '[';
      for (size_t i = 0; i < c.prohibited.size(); ++i) {
        if (i) os_ << ", ";
        const Prohibition& p = c.prohibited[i];
        os_ << "{\"behaviour\": ";
        writeJsonString(os_, p.behaviour);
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
    writeJsonString(os_, k < 4 ? kKinds[k] : "unknown");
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
    writeJsonString(os_, exprOpText(e.op));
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
    writeJsonString(os_, relationName(e.relation));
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
    os_ << "  label=" << dotQuote(g_.source_name) << ";\n";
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
        os_ << "shape=box, label=" << dotQuote(nd.name);
        if (nd.ensure) os_ << ", style=bold";
        break;
    }
    os_ << ", tooltip=" << dotQuote(nd.id) << "];\n";
  }

  void cluster(NodeId g, const std::string& indent) {
    const Node& nd = g_.node(g);
    std::string label = nd.kind == NodeKind::Phase ? "P" : "W";
    if (!nd.name.empty()) {
      label += ' ';
      label += nd.name;
    }
    if (nd.kind == NodeKind::While) {
      const EnsureClause& c = nd.ensureClause();
      std::string pred = c.predicate_text;
      if (pred.empty() && c.predicate) pred = exprText(*c.predicate);
      label += "\nensure every " + formatNumber(c.period) + " s";
      if (!pred.empty()) label += ": " + pred;
      if (!c.prohibited.empty()) {
        label += "\nprohibited:";
        for (const Prohibition& p : c.prohibited) {
          label += ' ';
          label += p.behaviour.empty() ? p.text : p.behaviour;
        }
      }
    }
    os_ << indent << "subgraph cluster_" << g << " {\n";
    const std::string inner = indent + "  ";
    os_ << inner << "label=" << dotQuote(label) << ";\n";
    os_ << inner << "tooltip=" << dotQuote(nd.id) << ";\n";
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
        if (e.delay != 0) os_ << ", label=" << dotQuote("+" + formatNumber(e.delay) + "s");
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
            << dotQuote(e.delay != 0 ? "starts after " + formatNumber(e.delay) + "s"
                                      : std::string("starts after"));
        break;
      case Relation::EndsDuring:
        os_ << "label=\"ends during\"";
        break;
    }
    os_ << ", tooltip=" << dotQuote(relationName(e.relation)) << "];\n";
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

/// What the nodes of a graph and of its copies view: the calls' arguments
/// and the text, both in chunks that never move once filled, so that the
/// views stay valid as more are added.
class Graph::Store {
 public:
  ArgumentList keep(std::vector<Argument>& arguments) {
    const size_t n = arguments.size();
    if (n == 0) return {};
    Argument* to = room(n);
    for (size_t k = 0; k < n; ++k) {
      Argument& a = arguments[k];
      for (std::string_view* s :
           {&a.param, &a.slot, &a.representation, &a.field, &a.symbol, &a.text}) {
        *s = text(*s);
      }
      new (to + k) Argument(a);
    }
    return ArgumentList::view(to, n);
  }
  ArgumentList make(size_t n, Argument*& out) {
    out = nullptr;
    if (n == 0) return {};
    out = room(n);
    for (size_t k = 0; k < n; ++k) new (out + k) Argument();
    return ArgumentList::view(out, n);
  }

  /// `n` bytes of text to fill, contiguous and never moved.
  char* text(size_t n) { return text_.room(n); }
  std::string_view text(std::string_view s) { return text_.copy(s); }

  size_t heapBytes() const {
    size_t b = chunks_.capacity() * sizeof(chunks_[0]) + text_.heapBytes();
    for (const auto& c : chunks_) b += c.capacity * sizeof(Argument);
    return b;
  }

 private:
  // Raw storage, each argument constructed as it is handed out (a vector's
  // resize cost a call and its checks per behaviour call). Arguments are
  // trivially destructible, so a chunk is freed without destroying them.
  static_assert(std::is_trivially_destructible_v<Argument>, "freed without destroying them");
  struct Free {
    void operator()(Argument* p) const { ::operator delete(p); }
  };
  struct Chunk {
    std::unique_ptr<Argument, Free> data;
    size_t size = 0, capacity = 0;
  };
  /// Room for n more, contiguous, taken from the last chunk (or a new one).
  Argument* room(size_t n) {
    if (chunks_.empty() || chunks_.back().capacity - chunks_.back().size < n) {
      const size_t capacity = std::max(kChunk, n);
      chunks_.push_back(
          Chunk{std::unique_ptr<Argument, Free>(
                    static_cast<Argument*>(::operator new(capacity * sizeof(Argument)))),
                0, capacity});
    }
    Chunk& c = chunks_.back();
    Argument* at = c.data.get() + c.size;
    c.size += n;
    return at;
  }
  // 256 arguments: a 30 KiB chunk, below malloc's mmap threshold.
  static constexpr size_t kChunk = 256;

  std::vector<Chunk> chunks_;
  TextChunks text_;
};

const EnsureClause& Node::ensureClause() const {
  static const EnsureClause kNone;
  return ensure_clause ? *ensure_clause : kNone;
}

size_t EdgeRange::size() const {
  size_t n = 0;
  for (uint32_t at = first_; at != kEnd; at = next_[at]) ++n;
  return n;
}

NodeId Graph::add(Node n) {
  if (nodes_.size() >= kNoNode) throw std::length_error("ir::Graph: too many nodes");
  n.id = keep(n.id);
  n.name = keep(n.name);
  n.written = n.written == n.name ? n.name : keep(n.written);
  n.index = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(std::move(n));
  out_ends_.resize(nodes_.size());
  in_ends_.resize(nodes_.size());
  return nodes_.back().index;
}

Node& Graph::emplace() {
  if (nodes_.size() >= kNoNode) throw std::length_error("ir::Graph: too many nodes");
  Node& n = nodes_.emplace_back();
  n.index = static_cast<NodeId>(nodes_.size() - 1);
  out_ends_.emplace_back();
  in_ends_.emplace_back();
  return n;
}

void Graph::reserve(size_t nodes, size_t edges) {
  nodes_.reserve(nodes);
  out_ends_.reserve(nodes);
  in_ends_.reserve(nodes);
  edges_.reserve(edges);
  next_out_.reserve(edges);
  next_in_.reserve(edges);
}

uint32_t Graph::link(Edge e) {
  // Check before appending so a bad edge leaves the graph as it was.
  if (e.from >= nodes_.size() || e.to >= nodes_.size()) {
    throw std::out_of_range("ir::Graph::link: no such node");
  }
  if (edges_.size() >= EdgeRange::kEnd) throw std::length_error("ir::Graph: too many edges");
  if (out_ends_.size() < nodes_.size()) {
    out_ends_.resize(nodes_.size());
    in_ends_.resize(nodes_.size());
  }
  const auto idx = static_cast<uint32_t>(edges_.size());
  edges_.push_back(e);
  next_out_.push_back(EdgeRange::kEnd);
  next_in_.push_back(EdgeRange::kEnd);
  // Appended at the tail of both lists, so each stays in edges() order.
  auto append = [idx](Ends& ends, std::vector<uint32_t>& next) {
    if (ends.last == EdgeRange::kEnd) {
      ends.first = idx;
    } else {
      next[ends.last] = idx;
    }
    ends.last = idx;
  };
  append(out_ends_[e.from], next_out_);
  append(in_ends_[e.to], next_in_);
  return idx;
}

EdgeRange Graph::out(NodeId n) const {
  return {next_out_.data(), n < out_ends_.size() ? out_ends_[n].first : EdgeRange::kEnd};
}

EdgeRange Graph::in(NodeId n) const {
  return {next_in_.data(), n < in_ends_.size() ? in_ends_[n].first : EdgeRange::kEnd};
}

const Node* Graph::find(const std::string& id) const {
  for (const Node& n : nodes_) {
    if (n.id == id) return &n;
  }
  return nullptr;
}

namespace {

/// A segment as a view (of the node's name, or of a made-up name) with its
/// hash, so that siblings are compared without touching their nodes again
/// (names of different hash or length are told apart without their text).
/// Naming keeps one per node, and more in its tables: 16 bytes, not the 32
/// of a string_view and a 64-bit hash.
struct Segment {
  const char* data = nullptr;
  uint32_t size = 0;
  uint32_t hash = 0;
  std::string_view text() const { return {data, size}; }
};

uint32_t hashText(std::string_view s) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return static_cast<uint32_t>(h ^ (h >> 32));  // the low bits pick a slot
}

Segment segment(std::string_view s) {
  return Segment{s.data(), static_cast<uint32_t>(s.size()), hashText(s)};
}

bool operator==(const Segment& a, const Segment& b) {
  return a.hash == b.hash && a.size == b.size &&
         (a.data == b.data || std::memcmp(a.data, b.data, a.size) == 0);
}

bool validSegment(std::string_view name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

/// Segments with a number each (a count, a use), by their stored hash: small
/// sets are searched in place, big ones (the top level of a long mission)
/// in an open-addressing table; neither touches the nodes.
class SegmentTable {
 public:
  explicit SegmentTable(size_t expected) {
    if (expected > kLinear - 2) {
      size_t n = 64;
      while (n < 2 * expected + 4) n *= 2;
      slots_.resize(n);
      mask_ = n - 1;
    }
  }
  /// The number for `s`, made 0 if new.
  uint32_t& operator[](const Segment& s) {
    if (slots_.empty()) {
      for (size_t i = 0; i < small_size_; ++i) {
        if (small_[i].first == s) return small_[i].second;
      }
      new (&small_[small_size_]) Entry{s, 0};
      return small_[small_size_++].second;
    }
    size_t i = s.hash & mask_;
    for (; slots_[i].used; i = (i + 1) & mask_) {
      if (slots_[i].key == s) return slots_[i].value;
    }
    slots_[i].used = true;
    slots_[i].key = s;
    return slots_[i].value;
  }
  bool contains(const Segment& s) const {
    if (slots_.empty()) {
      for (size_t i = 0; i < small_size_; ++i) {
        if (small_[i].first == s) return true;
      }
      return false;
    }
    for (size_t i = s.hash & mask_; slots_[i].used; i = (i + 1) & mask_) {
      if (slots_[i].key == s) return true;
    }
    return false;
  }

 private:
  // Up to this many, in place (no allocation: a mission has a set per group).
  static constexpr size_t kLinear = 24;
  struct Slot {
    Segment key;
    uint32_t value = 0;
    bool used = false;
  };
  struct Entry {
    Segment first;
    uint32_t second;
  };
  // Not zeroed: only the first small_size_ are read (a table is made per set).
  union {
    Entry small_[kLinear];
  };
  size_t small_size_ = 0;
  std::vector<Slot> slots_;
  size_t mask_ = 0;
};

/// Gives the members of one sibling set their segments: a segment that
/// occurs once stays as it is, unless it is "start" or "end"; repeated ones
/// get _1, _2, ... in index order; a suffix that would clash gets another
/// _k. Made-up names are kept in `made`.
void nameSiblings(const uint32_t* kids, size_t m, std::vector<Segment>& seg,
                  std::vector<uint32_t>& count, std::vector<size_t>& later,
                  TextChunks& made) {
  auto at = [&](size_t a) -> const Segment& { return seg[kids[a]]; };
  count.assign(m, 0);
  {
    SegmentTable counts(m);
    for (size_t a = 0; a < m; ++a) ++counts[at(a)];
    for (size_t a = 0; a < m; ++a) count[a] = counts[at(a)];
  }
  // "start" and "end" are the pseudo-nodes' in every sibling set.
  SegmentTable taken(m + 2);
  taken[segment("start")] = 1;
  taken[segment("end")] = 1;
  auto take = [&](const Segment& s) {
    uint32_t& t = taken[s];
    if (t != 0) return false;
    t = 1;
    return true;
  };
  later.clear();
  // A name that occurs once keeps its segment, so a node's id changes only
  // when its own name is repeated, not when a sibling happens to be called
  // "X_1".
  for (size_t a = 0; a < m; ++a) {
    if (count[a] == 1 && take(at(a))) continue;
    later.push_back(a);
  }
  if (later.empty()) return;
  // Numbered per segment; the segments of `later` stay as they are until all
  // of them are named (the counts above read them).
  SegmentTable seen(later.size());
  std::vector<Segment> named;
  named.reserve(later.size());
  // `s` + "_<k>" in `out` (both reused: no allocation per name).
  auto numbered = [](std::string& out, std::string_view s, size_t k) {
    char digits[24];
    const auto r = std::to_chars(digits, digits + sizeof digits, k);
    out.assign(s);
    out += '_';
    out.append(digits, r.ptr);
  };
  std::string s, t;
  for (size_t a : later) {
    if (count[a] > 1) {
      numbered(s, at(a).text(), ++seen[at(a)]);
    } else {
      s.assign(at(a).text());
    }
    if (taken.contains(segment(s))) {
      for (size_t j = 1;; ++j) {
        numbered(t, s, j);
        if (!taken.contains(segment(t))) {
          s.swap(t);
          break;
        }
      }
    }
    const Segment kept = segment(made.copy(s));
    take(kept);
    named.push_back(kept);
  }
  for (size_t i = 0; i < later.size(); ++i) seg[kids[later[i]]] = named[i];
}

/// Sibling sets already named that renamed some member. nameSiblings
/// depends only on the segments of a set, in order, so a set with the same
/// segments as one named before gets the same names; every inlined copy of
/// a phase or while is such a set, so each shape is named once. Sets whose
/// members all keep their segments are not kept (naming leaves them as
/// they are).
class NamedSets {
 public:
  /// The names of a set like `in[0..m)` named before, or null.
  const Segment* find(const Segment* in, size_t m) const {
    auto it = first_.find(key(in, m));
    if (it == first_.end()) return nullptr;
    for (uint32_t k = it->second; k != kNone; k = sets_[k].next) {
      const Set& set = sets_[k];
      if (set.size == m && std::equal(in, in + m, in_.begin() + set.at)) {
        return out_.data() + set.at;
      }
    }
    return nullptr;
  }
  /// Remembers that the set `in[0..m)` is named `out[0..m)`.
  void add(const Segment* in, const Segment* out, size_t m) {
    const auto k = static_cast<uint32_t>(sets_.size());
    auto [it, fresh] = first_.emplace(key(in, m), k);
    sets_.push_back({static_cast<uint32_t>(in_.size()), static_cast<uint32_t>(m),
                     fresh ? kNone : it->second});
    if (!fresh) it->second = k;
    in_.insert(in_.end(), in, in + m);
    out_.insert(out_.end(), out, out + m);
  }

 private:
  static constexpr uint32_t kNone = 0xffffffffu;
  struct Set {
    uint32_t at, size;  ///< its members in in_ and out_
    uint32_t next;      ///< an earlier set with the same key, or kNone
  };
  static uint64_t key(const Segment* in, size_t m) {
    uint64_t h = m;
    for (size_t i = 0; i < m; ++i) h = (h ^ in[i].hash) * 1099511628211ull;
    return h;
  }
  std::unordered_map<uint64_t, uint32_t> first_;
  std::vector<Set> sets_;
  std::vector<Segment> in_, out_;
};

}  // namespace

/// What naming needs of the nodes, in small arrays (a node is well over a
/// hundred bytes; these are a few), so that the passes of assignIds stay in
/// cache.
struct IdGather::State {
  std::vector<NodeId> parent;
  std::vector<Segment> seg;
  std::vector<std::pair<NodeId, NodeId>> claims;  // (group, its begin or finish)
  TextChunks made;  // segments that are not a node's name, until the ids are made
  /// The segments of the names seen last, by where the name's text is: the
  /// behaviours of one manifest share one view of its name, so most nodes
  /// find theirs here instead of checking and hashing the name again.
  struct Recent {
    const char* data = nullptr;
    size_t size = 0;
    bool used = false;
    Segment seg;
  };
  std::array<Recent, 16> recent;
  /// The segment of a node's name (a made-up one if the name is not valid).
  Segment named(std::string_view name) {
    Recent& r = recent[((reinterpret_cast<uintptr_t>(name.data()) >> 3) ^ name.size()) %
                       recent.size()];
    if (r.used && r.data == name.data() && r.size == name.size()) return r.seg;
    r.data = name.data();
    r.size = name.size();
    r.used = true;
    r.seg = validSegment(name) ? segment(name) : segment(made.copy(sanitiseSegment(name)));
    return r.seg;
  }
};

IdGather::IdGather() : state_(std::make_unique<State>()) {}
IdGather::~IdGather() = default;
IdGather::IdGather(IdGather&&) noexcept = default;
IdGather& IdGather::operator=(IdGather&&) noexcept = default;

void IdGather::reserve(size_t nodes) {
  state_->parent.reserve(nodes);
  state_->seg.reserve(nodes);
}

void IdGather::add(const Node& nd) {
  State& s = *state_;
  const auto i = static_cast<NodeId>(s.parent.size());
  if (nd.index != i) throw std::logic_error("ir::IdGather: nodes out of order");
  static const Segment kStart = segment("start"), kEnd = segment("end");
  s.parent.push_back(nd.parent);
  if (nd.kind == NodeKind::Start) {
    s.seg.push_back(kStart);
  } else if (nd.kind == NodeKind::End) {
    s.seg.push_back(kEnd);
  } else {
    s.seg.push_back(s.named(nd.name));
  }
  if (isGroup(nd)) {
    s.claims.emplace_back(i, nd.begin);
    s.claims.emplace_back(i, nd.finish);
  }
}

void Graph::assignIds() {
  IdGather gathered;
  gathered.reserve(nodes_.size());
  for (const Node& nd : nodes_) gathered.add(nd);
  assignIds(std::move(gathered));
}

void Graph::assignIds(IdGather gathered) {
  const NodeId n = static_cast<NodeId>(nodes_.size());
  IdGather::State& s = *gathered.state_;
  if (s.parent.size() != n) throw std::logic_error("ir::Graph::assignIds: nodes not gathered");
  std::vector<NodeId> owner(n, kNoNode);  // group whose begin/finish it is
  std::vector<uint8_t> pseudo(n, 0);
  // The parent, or n at the top level (in place of the parents).
  std::vector<NodeId>& key = s.parent;
  for (NodeId i = 0; i < n; ++i) {
    if (key[i] >= i) key[i] = n;
  }
  std::vector<Segment>& seg = s.seg;
  TextChunks& made = s.made;
  const std::vector<std::pair<NodeId, NodeId>>& claims = s.claims;
  if (start < n) pseudo[start] = 1;
  if (end < n) pseudo[end] = 1;
  // Pseudo-nodes named after their owner: the mission's, and each group's
  // (the first group, by index, that names it).
  for (const auto& [g, p] : claims) {
    if (p < n && p != start && p != end && !isGroup(nodes_[p]) && owner[p] == kNoNode) {
      owner[p] = g;
      pseudo[p] = 1;
    }
  }

  // Segments, sibling set by sibling set. A Start/End that nothing owns (only
  // a hand-built graph has one) is named like any sibling so ids stay unique.
  // The sets, as lists of children by parent (n = the top level), in index
  // order.
  std::vector<uint32_t> first(static_cast<size_t>(n) + 2, 0);
  for (NodeId i = 0; i < n; ++i) {
    if (!pseudo[i]) ++first[key[i] + 1];
  }
  for (size_t k = 1; k < first.size(); ++k) first[k] += first[k - 1];
  std::vector<uint32_t> kids(first.back());
  {
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (NodeId i = 0; i < n; ++i) {
      if (!pseudo[i]) kids[fill[key[i]]++] = i;
    }
  }
  std::vector<uint32_t> count;
  std::vector<size_t> later;
  NamedSets named;
  std::vector<Segment> in, out;
  for (size_t k = 0; k + 1 < first.size(); ++k) {
    const size_t m = first[k + 1] - first[k];
    if (m == 0) continue;
    const uint32_t* set = kids.data() + first[k];
    in.resize(m);
    for (size_t a = 0; a < m; ++a) in[a] = seg[set[a]];
    if (const Segment* names = named.find(in.data(), m)) {
      for (size_t a = 0; a < m; ++a) seg[set[a]] = names[a];
      continue;
    }
    nameSiblings(set, m, seg, count, later, made);
    if (later.empty()) continue;  // every member kept its segment
    out.resize(m);
    for (size_t a = 0; a < m; ++a) out[a] = seg[set[a]];
    named.add(in.data(), out.data(), m);
  }

  // Paths, parents first (every parent has a lower index, so its id is set);
  // a group names its Start and End as soon as it is named itself. Each id
  // is written once, straight into the graph's text.
  Store& text = store();
  auto join = [&](std::string_view above, std::string_view own) -> std::string_view {
    char* p = text.text(above.size() + 1 + own.size());
    std::memcpy(p, above.data(), above.size());
    p[above.size()] = '/';
    std::memcpy(p + above.size() + 1, own.data(), own.size());
    return {p, above.size() + 1 + own.size()};
  };
  if (start < n) nodes_[start].id = "start";
  if (end < n) nodes_[end].id = "end";
  for (NodeId i = 0; i < n; ++i) {
    if (i + 24 < n) __builtin_prefetch(&nodes_[i + 24], 1);
    if (pseudo[i]) continue;
    Node& nd = nodes_[i];
    const std::string_view own = seg[i].text();
    if (key[i] != n) {
      nd.id = join(nodes_[key[i]].id, own);
    } else {
      // A top-level segment that is the node's name is its id as it stands.
      nd.id = own.data() == nd.name.data() ? own : text.text(own);
    }
    if (isGroup(nd)) {
      for (NodeId p : {nd.begin, nd.finish}) {
        if (p < n && owner[p] == i) nodes_[p].id = join(nd.id, p == nd.begin ? "start" : "end");
      }
    }
  }
}

NodeList::NodeList(std::initializer_list<NodeId> ids) {
  reserve(ids.size());
  for (NodeId id : ids) push_back(id);
}

NodeList::NodeList(const NodeList& o) {
  if (o.empty()) return;
  resize(o.size());
  std::memcpy(block_->ids(), o.begin(), o.size() * sizeof(NodeId));
  block_->size = o.block_->size;
}

NodeList& NodeList::operator=(const NodeList& o) {
  if (this != &o) *this = NodeList(o);
  return *this;
}

NodeList& NodeList::operator=(NodeList&& o) noexcept {
  if (this != &o) {
    std::free(block_);
    block_ = o.block_;
    o.block_ = nullptr;
  }
  return *this;
}

NodeList::~NodeList() { std::free(block_); }

void NodeList::grow(size_t want) {
  const size_t have = block_ ? block_->capacity : 0;
  resize(std::max({want, 2 * have, size_t{4}}));
}

void NodeList::resize(size_t capacity) {
  if (capacity > 0xffffffffu) throw std::length_error("ir::NodeList: too many members");
  const uint32_t size = block_ ? block_->size : 0;
  // Ids are trivially copyable: realloc moves them with the block.
  void* p = std::realloc(block_, sizeof(Block) + capacity * sizeof(NodeId));
  if (p == nullptr) throw std::bad_alloc();
  block_ = static_cast<Block*>(p);
  block_->size = size;
  block_->capacity = static_cast<uint32_t>(capacity);
}

bool operator==(const NodeList& a, const NodeList& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

/// An owned list's arguments, behind their reference count.
struct ArgumentList::Block {
  mutable std::atomic<size_t> refs{1};
  size_t size = 0;
  Argument* arguments() { return reinterpret_cast<Argument*>(this + 1); }
};

ArgumentList::ArgumentList(std::vector<Argument> arguments) {
  if (arguments.empty()) return;
  void* raw = ::operator new(sizeof(Block) + arguments.size() * sizeof(Argument));
  Block* b = new (raw) Block;
  b->size = arguments.size();
  Argument* to = b->arguments();
  for (size_t i = 0; i < arguments.size(); ++i) new (to + i) Argument(arguments[i]);
  data_ = to;
  size_ = static_cast<uint32_t>(arguments.size());
  owned_ = true;
}

ArgumentList::Block* ArgumentList::block() const {
  static_assert(std::is_trivially_destructible_v<Argument>, "freed without destroying them");
  static_assert(sizeof(Block) % alignof(Argument) == 0, "the arguments follow the block");
  return reinterpret_cast<Block*>(const_cast<Argument*>(data_)) - 1;
}

void ArgumentList::retain() const { block()->refs.fetch_add(1, std::memory_order_relaxed); }

void ArgumentList::release() {
  Block* b = block();
  if (b->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) {
    b->~Block();
    ::operator delete(b);
  }
  data_ = nullptr;
  size_ = 0;
  owned_ = false;
}

size_t ArgumentList::ownedHeapBytes() const {
  if (!owned_) return 0;
  // The shared block: its count, then its elements (whose strings are views
  // of text kept elsewhere).
  const Block* b = block();
  const size_t bytes = sizeof(Block) + b->size * sizeof(Argument);
  return bytes / std::max<size_t>(1, b->refs.load(std::memory_order_relaxed));
}

Graph::Store& Graph::store() {
  if (!store_) store_ = std::make_shared<Store>();
  return *store_;
}

std::string_view Graph::keep(std::string_view s) { return s.empty() ? s : store().text(s); }

ArgumentList Graph::keepArguments(std::vector<Argument>& arguments) {
  return store().keep(arguments);
}

ArgumentList Graph::newArguments(size_t n, Argument*& out) { return store().make(n, out); }

namespace {
size_t clauseHeap(const std::shared_ptr<const EnsureClause>& c) {
  if (!c) return 0;
  size_t b =
      sizeof(*c) + 2 * sizeof(long) + stringHeap(c->predicate_text) + vectorHeap(c->prohibited);
  for (const Prohibition& p : c->prohibited) b += stringHeap(p.behaviour) + stringHeap(p.text);
  if (c->predicate) b += exprHeap(*c->predicate);
  return b / static_cast<size_t>(c.use_count());
}
}  // namespace

size_t Graph::memoryBytes() const {
  size_t b = vectorHeap(nodes_) + vectorHeap(edges_) + vectorHeap(out_ends_) +
             vectorHeap(in_ends_) + vectorHeap(next_out_) + vectorHeap(next_in_) +
             stringHeap(source_name);
  if (store_) b += store_->heapBytes() / static_cast<size_t>(store_.use_count());
  // A block the nodes share is divided among its owners, so that the sum
  // counts it once (when this graph holds every reference to it).
  for (const Node& n : nodes_) {
    b += n.members.heapBytes() + n.arguments.ownedHeapBytes() + clauseHeap(n.ensure_clause);
  }
  return b;
}

void writeJson(std::ostream& os, const Graph& g, const SourceFile& source) {
  JsonWriter(os, g, source).write();
}

void writeDot(std::ostream& os, const Graph& g) { DotWriter(os, g).write(); }

}  // namespace sstar::mission::ir
