#include "sstar_mission/ir.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace sstar::mission::ir {
namespace {

// ---------------------------------------------------------------------------
// Building graphs by hand, the way the elaborator does: parents first, each
// group with its Start and End.

NodeId addNode(Graph& g, NodeKind kind, const std::string& name, NodeId parent) {
  Node n;
  n.kind = kind;
  n.name = name;
  n.written = name;
  n.parent = parent;
  const NodeId id = g.add(std::move(n));
  if (parent != kNoNode) g.node(parent).members.push_back(id);
  return id;
}

NodeId addGroup(Graph& g, NodeKind kind, const std::string& name, NodeId parent) {
  const NodeId grp = addNode(g, kind, name, parent);
  Node s;
  s.kind = NodeKind::Start;
  s.parent = grp;
  g.node(grp).begin = g.add(std::move(s));
  Node e;
  e.kind = NodeKind::End;
  e.parent = grp;
  g.node(grp).finish = g.add(std::move(e));
  return grp;
}

uint32_t link(Graph& g, NodeId from, Relation r, NodeId to) {
  Edge e;
  e.relation = r;
  e.from = from;
  e.to = to;
  return g.link(e);
}

NodeId behaviour(Graph& g, const std::string& name, NodeId parent) {
  return addNode(g, NodeKind::Behaviour, name, parent);
}

// Links a sequence with FollowedBy: the group's Start, the nodes, its End.
void chain(Graph& g, NodeId grp, std::initializer_list<NodeId> seq) {
  NodeId prev = g.node(grp).begin;
  for (NodeId n : seq) {
    link(g, prev, Relation::FollowedBy, n);
    prev = n;
  }
  link(g, prev, Relation::FollowedBy, g.node(grp).finish);
}

// phase P1 { B1(); [B2(), B3(), B4()); B5(); B6(); }
NodeId phaseP1(Graph& g, NodeId parent) {
  const NodeId p = addGroup(g, NodeKind::Phase, "P1", parent);
  const NodeId b1 = behaviour(g, "B1", p), b2 = behaviour(g, "B2", p);
  const NodeId b3 = behaviour(g, "B3", p), b4 = behaviour(g, "B4", p);
  const NodeId b5 = behaviour(g, "B5", p), b6 = behaviour(g, "B6", p);
  link(g, g.node(p).begin, Relation::FollowedBy, b1);
  for (NodeId b : {b2, b3, b4}) link(g, b1, Relation::FollowedBy, b);
  link(g, b2, Relation::StartsWith, b3);
  link(g, b2, Relation::StartsWith, b4);
  for (NodeId b : {b2, b3, b4}) link(g, b, Relation::FollowedBy, b5);
  link(g, b5, Relation::FollowedBy, b6);
  link(g, b6, Relation::FollowedBy, g.node(p).finish);
  return p;
}

Expr field(const std::string& rep) {
  Expr e;
  e.op = Expr::Op::Field;
  e.representation = rep;
  e.text = rep;
  return e;
}

Expr number(double v, const std::string& text = "") {
  Expr e;
  e.op = Expr::Op::Number;
  e.number = v;
  e.text = text;
  return e;
}

Expr op(Expr::Op o, std::initializer_list<Expr> children) {
  Expr e;
  e.op = o;
  e.children = children;
  return e;
}

// Figure 9: start while W1 { B7(); P1; B8(); phase P2 { B9(); P1; B10(); };
// B11(); } ensure (B12() && B13() && !B14() && !B15() && R1>V1 && R2<V2 &&
// R3>=R4) end
Graph figure9() {
  Graph g;
  g.source_name = "figure9.sstar";
  Node s;
  s.kind = NodeKind::Start;
  g.start = g.add(s);
  const NodeId w1 = addGroup(g, NodeKind::While, "W1", kNoNode);
  const NodeId b7 = behaviour(g, "B7", w1);
  const NodeId p1 = phaseP1(g, w1);
  const NodeId b8 = behaviour(g, "B8", w1);
  const NodeId p2 = addGroup(g, NodeKind::Phase, "P2", w1);
  const NodeId b9 = behaviour(g, "B9", p2);
  const NodeId p1b = phaseP1(g, p2);
  const NodeId b10 = behaviour(g, "B10", p2);
  chain(g, p2, {b9, p1b, b10});
  const NodeId b11 = behaviour(g, "B11", w1);
  const NodeId b12 = behaviour(g, "B12", w1), b13 = behaviour(g, "B13", w1);
  for (NodeId b : {b12, b13}) {
    g.node(b).ensure = true;
    g.node(b).termination = sstar::Termination::Continuous;
    link(g, w1, Relation::StartsWith, b);
    link(g, b, Relation::EndsWith, w1);
  }
  chain(g, w1, {b7, p1, b8, p2, b11});
  EnsureClause clause;
  clause.prohibited = {{"B14", "!B14()", {}}, {"B15", "!B15()", {}}};
  clause.predicate =
      op(Expr::Op::And, {op(Expr::Op::And, {op(Expr::Op::Gt, {field("R1"), field("V1")}),
                                            op(Expr::Op::Lt, {field("R2"), field("V2")})}),
                         op(Expr::Op::Ge, {field("R3"), field("R4")})});
  clause.predicate_text = "R1>V1 && R2<V2 && R3>=R4";
  g.node(w1).ensure_clause = std::make_shared<const EnsureClause>(std::move(clause));
  Node e;
  e.kind = NodeKind::End;
  g.end = g.add(e);
  link(g, g.start, Relation::FollowedBy, w1);
  link(g, w1, Relation::FollowedBy, g.end);
  g.assignIds();
  return g;
}

std::string idOf(const Graph& g, NodeId n) { return std::string(g.node(n).id); }

// ---------------------------------------------------------------------------
// A strict JSON syntax checker (RFC 8259): enough to know the export parses.

class JsonChecker {
 public:
  explicit JsonChecker(const std::string& s) : s_(s) {}
  bool ok() {
    ws();
    if (!value(0)) return false;
    ws();
    return i_ == s_.size();
  }

 private:
  bool value(int depth) {
    if (depth > 200 || i_ >= s_.size()) return false;
    switch (s_[i_]) {
      case '{':
        return object(depth);
      case '[':
        return array(depth);
      case '"':
        return string();
      case 't':
        return literal("true");
      case 'f':
        return literal("false");
      case 'n':
        return literal("null");
      default:
        return numberTok();
    }
  }
  bool object(int depth) {
    ++i_;
    ws();
    if (peek('}')) return ++i_, true;
    for (;;) {
      ws();
      if (!string()) return false;
      ws();
      if (!peek(':')) return false;
      ++i_;
      ws();
      if (!value(depth + 1)) return false;
      ws();
      if (peek('}')) return ++i_, true;
      if (!peek(',')) return false;
      ++i_;
    }
  }
  bool array(int depth) {
    ++i_;
    ws();
    if (peek(']')) return ++i_, true;
    for (;;) {
      ws();
      if (!value(depth + 1)) return false;
      ws();
      if (peek(']')) return ++i_, true;
      if (!peek(',')) return false;
      ++i_;
    }
  }
  bool string() {
    if (!peek('"')) return false;
    ++i_;
    while (i_ < s_.size()) {
      const unsigned char c = static_cast<unsigned char>(s_[i_++]);
      if (c == '"') return true;
      if (c < 0x20) return false;
      if (c >= 0x80) {
        // Well-formed UTF-8 only (lead byte, then continuation bytes).
        int n = c >= 0xf0 ? 3 : c >= 0xe0 ? 2 : c >= 0xc2 ? 1 : -1;
        if (n < 0 || c > 0xf4) return false;
        for (int k = 0; k < n; ++k) {
          if (i_ >= s_.size() || (static_cast<unsigned char>(s_[i_++]) & 0xc0) != 0x80) {
            return false;
          }
        }
        continue;
      }
      if (c != '\\') continue;
      if (i_ >= s_.size()) return false;
      const char e = s_[i_++];
      if (e == 'u') {
        for (int k = 0; k < 4; ++k) {
          if (i_ >= s_.size() || !isxdigit(static_cast<unsigned char>(s_[i_++]))) return false;
        }
      } else if (std::string("\"\\/bfnrt").find(e) == std::string::npos) {
        return false;
      }
    }
    return false;
  }
  bool numberTok() {
    const size_t b = i_;
    if (peek('-')) ++i_;
    if (peek('0')) {
      ++i_;
    } else if (!digits()) {
      return false;
    }
    if (peek('.')) {
      ++i_;
      if (!digits()) return false;
    }
    if (peek('e') || peek('E')) {
      ++i_;
      if (peek('+') || peek('-')) ++i_;
      if (!digits()) return false;
    }
    return i_ > b;
  }
  bool digits() {
    const size_t b = i_;
    while (i_ < s_.size() && isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > b;
  }
  bool literal(const char* w) {
    const std::string lit(w);
    if (s_.compare(i_, lit.size(), lit) != 0) return false;
    i_ += lit.size();
    return true;
  }
  bool peek(char c) const { return i_ < s_.size() && s_[i_] == c; }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r'))
      ++i_;
  }
  const std::string& s_;
  size_t i_ = 0;
};

bool validJson(const std::string& s) { return JsonChecker(s).ok(); }

std::string json(const Graph& g, const std::string& text = "") {
  SourceFile src(g.source_name, text);
  std::ostringstream os;
  writeJson(os, g, src);
  return os.str();
}

std::string dot(const Graph& g) {
  std::ostringstream os;
  writeDot(os, g);
  return os.str();
}

// ---------------------------------------------------------------------------
// Names

TEST(IrNames, KindsRelationsAndOperators) {
  EXPECT_STREQ(nodeKindName(NodeKind::Start), "start");
  EXPECT_STREQ(nodeKindName(NodeKind::End), "end");
  EXPECT_STREQ(nodeKindName(NodeKind::Phase), "phase");
  EXPECT_STREQ(nodeKindName(NodeKind::While), "while");
  EXPECT_STREQ(nodeKindName(NodeKind::Behaviour), "behaviour");
  EXPECT_STREQ(relationName(Relation::FollowedBy), "followed_by");
  EXPECT_STREQ(relationName(Relation::StartsWith), "starts_with");
  EXPECT_STREQ(relationName(Relation::EndsWith), "ends_with");
  EXPECT_STREQ(relationName(Relation::Within), "within");
  EXPECT_STREQ(relationName(Relation::During), "during");
  EXPECT_STREQ(relationName(Relation::StartsAfter), "starts_after");
  EXPECT_STREQ(relationName(Relation::EndsDuring), "ends_during");
  EXPECT_STREQ(exprOpText(Expr::Op::And), "&&");
  EXPECT_STREQ(exprOpText(Expr::Op::Or), "||");
  EXPECT_STREQ(exprOpText(Expr::Op::Not), "!");
  EXPECT_STREQ(exprOpText(Expr::Op::Ne), "!=");
  EXPECT_STREQ(exprOpText(Expr::Op::Ge), ">=");
  EXPECT_STREQ(exprOpText(Expr::Op::Number), "number");
  EXPECT_STREQ(exprOpText(Expr::Op::Field), "field");
}

// ---------------------------------------------------------------------------
// Graph structure

TEST(IrGraph, AddSetsIndexAndLinkIsDoublyLinked) {
  Graph g;
  const NodeId a = behaviour(g, "A", kNoNode);
  const NodeId b = behaviour(g, "B", kNoNode);
  const NodeId c = behaviour(g, "C", kNoNode);
  EXPECT_EQ(a, 0u);
  EXPECT_EQ(c, 2u);
  EXPECT_EQ(g.node(b).index, b);
  const uint32_t e0 = link(g, a, Relation::FollowedBy, b);
  const uint32_t e1 = link(g, a, Relation::StartsWith, c);
  const uint32_t e2 = link(g, b, Relation::EndsWith, c);
  EXPECT_EQ(e0, 0u);
  EXPECT_EQ(e2, 2u);
  EXPECT_EQ(g.out(a).toVector(), (std::vector<uint32_t>{e0, e1}));
  EXPECT_TRUE(g.in(a).empty());
  EXPECT_EQ(g.in(b).toVector(), (std::vector<uint32_t>{e0}));
  EXPECT_EQ(g.out(b).toVector(), (std::vector<uint32_t>{e2}));
  EXPECT_EQ(g.in(c).toVector(), (std::vector<uint32_t>{e1, e2}));
  // Every link is consistent both ways.
  for (const Node& n : g.nodes()) {
    for (uint32_t e : g.out(n.index)) EXPECT_EQ(g.edges()[e].from, n.index);
    for (uint32_t e : g.in(n.index)) EXPECT_EQ(g.edges()[e].to, n.index);
  }
}

TEST(IrGraph, LinkToMissingNodeThrowsAndLeavesGraphUnchanged) {
  Graph g;
  const NodeId a = behaviour(g, "A", kNoNode);
  Edge e;
  e.from = a;
  e.to = 7;
  EXPECT_THROW(g.link(e), std::out_of_range);
  EXPECT_TRUE(g.edges().empty());
  EXPECT_TRUE(g.out(a).empty());
}

TEST(IrGraph, FindByInstanceId) {
  const Graph g = figure9();
  const Node* b3 = g.find("W1/P2/P1/B3");
  ASSERT_NE(b3, nullptr);
  EXPECT_EQ(b3->name, "B3");
  EXPECT_EQ(g.node(b3->parent).id, "W1/P2/P1");
  EXPECT_EQ(g.find("start"), &g.node(g.start));
  EXPECT_EQ(g.find("W1/P1/B9"), nullptr);
  EXPECT_EQ(g.find(""), nullptr);
}

TEST(IrGraph, MemoryBytesGrowsWithNodes) {
  Graph g;
  const size_t empty = g.memoryBytes();
  behaviour(g, "A", kNoNode);
  const size_t one = g.memoryBytes();
  EXPECT_GT(one, empty);
  EXPECT_GE(one, sizeof(Node));
  for (int i = 0; i < 100; ++i) {
    behaviour(g, "a behaviour with a long name " + std::to_string(i), 0);
  }
  EXPECT_GE(g.memoryBytes(), one + 99 * sizeof(Node) + 99 * 30);
  const size_t before = g.memoryBytes();
  link(g, 0, Relation::FollowedBy, 1);
  EXPECT_GT(g.memoryBytes(), before);
}

// ---------------------------------------------------------------------------
// Ids

TEST(IrIds, Figure9InlinedPhasesGetPathIds) {
  const Graph g = figure9();
  EXPECT_EQ(idOf(g, g.start), "start");
  EXPECT_EQ(idOf(g, g.end), "end");
  const Node* w1 = g.find("W1");
  ASSERT_NE(w1, nullptr);
  EXPECT_EQ(w1->kind, NodeKind::While);
  EXPECT_EQ(idOf(g, w1->begin), "W1/start");
  EXPECT_EQ(idOf(g, w1->finish), "W1/end");
  std::vector<std::string> members;
  for (NodeId m : w1->members) members.push_back(idOf(g, m));
  EXPECT_EQ(members, (std::vector<std::string>{"W1/B7", "W1/P1", "W1/B8", "W1/P2", "W1/B11",
                                               "W1/B12", "W1/B13"}));
  // The two P1 instances are separate nodes with their own ids.
  ASSERT_NE(g.find("W1/P1/B1"), nullptr);
  ASSERT_NE(g.find("W1/P2/P1/B1"), nullptr);
  EXPECT_NE(g.find("W1/P1/B1"), g.find("W1/P2/P1/B1"));
  EXPECT_NE(g.find("W1/P2/P1/start"), nullptr);
  EXPECT_NE(g.find("W1/P2/P1/end"), nullptr);
  EXPECT_NE(g.find("W1/P2/end"), nullptr);
  // Unique and non-empty everywhere.
  std::set<std::string> ids;
  for (const Node& n : g.nodes()) {
    EXPECT_FALSE(n.id.empty());
    EXPECT_TRUE(ids.emplace(n.id).second) << n.id;
  }
}

TEST(IrIds, RepeatedNamesGetSuffixesInIndexOrder) {
  Graph g;
  const NodeId w = addGroup(g, NodeKind::While, "W1", kNoNode);
  const NodeId p_a = addGroup(g, NodeKind::Phase, "P1", w);
  behaviour(g, "B2", p_a);
  behaviour(g, "B2", p_a);
  const NodeId x = behaviour(g, "X", w);
  const NodeId p_b = addGroup(g, NodeKind::Phase, "P1", w);
  behaviour(g, "B2", p_b);
  g.assignIds();
  EXPECT_EQ(idOf(g, p_a), "W1/P1_1");
  EXPECT_EQ(idOf(g, p_b), "W1/P1_2");
  EXPECT_EQ(idOf(g, x), "W1/X");
  EXPECT_NE(g.find("W1/P1_1/B2_1"), nullptr);
  EXPECT_NE(g.find("W1/P1_1/B2_2"), nullptr);
  EXPECT_NE(g.find("W1/P1_2/B2"), nullptr);  // alone in its own group
  EXPECT_NE(g.find("W1/P1_2/start"), nullptr);
  EXPECT_NE(g.find("W1/P1_1/end"), nullptr);
}

TEST(IrIds, SanitisesForRosNames) {
  Graph g;
  const NodeId p = addGroup(g, NodeKind::Phase, "MAKE_PANORAMA", kNoNode);
  const NodeId raise = behaviour(g, "raise mast", p);
  const NodeId digit = behaviour(g, "9lives", p);
  const NodeId odd = behaviour(g, "a-b.c/d\xc3\xa9", p);
  const NodeId anon = addGroup(g, NodeKind::Phase, "", p);
  g.assignIds();
  EXPECT_EQ(idOf(g, raise), "MAKE_PANORAMA/raise_mast");
  EXPECT_EQ(idOf(g, digit), "MAKE_PANORAMA/_9lives");
  EXPECT_EQ(idOf(g, odd), "MAKE_PANORAMA/a_b_c_d__");  // each byte of 'é' becomes '_'
  EXPECT_EQ(idOf(g, anon), "MAKE_PANORAMA/group");
  EXPECT_EQ(idOf(g, g.node(anon).begin), "MAKE_PANORAMA/group/start");
  for (const Node& n : g.nodes()) {
    for (char c : n.id) {
      EXPECT_TRUE(isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/') << n.id;
    }
  }
}

TEST(IrIds, CollisionsWithSuffixedAndReservedNames) {
  Graph g;
  Node s;
  s.kind = NodeKind::Start;
  g.start = g.add(s);
  const NodeId top_start = behaviour(g, "start", kNoNode);  // the mission's Start is "start"
  const NodeId p = addGroup(g, NodeKind::Phase, "P", kNoNode);
  const NodeId b_a = behaviour(g, "B", p);
  const NodeId b_b = behaviour(g, "B", p);
  const NodeId b_1 = behaviour(g, "B_1", p);  // written by hand, keeps its name
  const NodeId end = behaviour(g, "end", p);  // the group's End is "P/end"
  const NodeId anon_a = addGroup(g, NodeKind::Phase, "", p);
  const NodeId anon_b = addGroup(g, NodeKind::Phase, "", p);
  const NodeId group = behaviour(g, "group", p);
  Node e;
  e.kind = NodeKind::End;
  g.end = g.add(e);
  g.assignIds();
  EXPECT_EQ(idOf(g, g.start), "start");
  EXPECT_EQ(idOf(g, g.end), "end");
  EXPECT_EQ(idOf(g, top_start), "start_1");
  EXPECT_EQ(idOf(g, b_1), "P/B_1");
  EXPECT_EQ(idOf(g, b_a), "P/B_1_1");
  EXPECT_EQ(idOf(g, b_b), "P/B_2");
  EXPECT_EQ(idOf(g, end), "P/end_1");
  // An anonymous group's segment is "group", so it counts as a repeat.
  EXPECT_EQ(idOf(g, anon_a), "P/group_1");
  EXPECT_EQ(idOf(g, anon_b), "P/group_2");
  EXPECT_EQ(idOf(g, group), "P/group_3");
  EXPECT_EQ(idOf(g, g.node(anon_b).finish), "P/group_2/end");
  std::set<std::string> ids;
  for (const Node& n : g.nodes()) EXPECT_TRUE(ids.emplace(n.id).second) << n.id;
  // Deterministic: assigning again gives the same ids.
  std::vector<std::string> first;
  for (const Node& n : g.nodes()) first.emplace_back(n.id);
  g.assignIds();
  for (size_t i = 0; i < first.size(); ++i) EXPECT_EQ(g.nodes()[i].id, first[i]);
}

// ---------------------------------------------------------------------------
// Expressions

TEST(IrExpr, TextParenthesisesOnlyWhereNeeded) {
  const Expr gt = op(Expr::Op::Ge, {field("MIN_PROXIMITY"), number(10, "10.0")});
  EXPECT_EQ(exprText(gt), "MIN_PROXIMITY >= 10.0");
  const Expr lt = op(Expr::Op::Lt, {field("R2"), number(0.1)});
  EXPECT_EQ(exprText(lt), "R2 < 0.1");  // no text: shortest round-trip form
  const Expr eq = op(Expr::Op::Eq, {field("A"), number(1e-7)});
  EXPECT_EQ(exprText(op(Expr::Op::Or, {op(Expr::Op::And, {gt, lt}), eq})),
            "MIN_PROXIMITY >= 10.0 && R2 < 0.1 || A == 1e-07");
  EXPECT_EQ(exprText(op(Expr::Op::And, {op(Expr::Op::Or, {gt, lt}), eq})),
            "(MIN_PROXIMITY >= 10.0 || R2 < 0.1) && A == 1e-07");
  EXPECT_EQ(exprText(op(Expr::Op::And, {eq, op(Expr::Op::Or, {gt, lt})})),
            "A == 1e-07 && (MIN_PROXIMITY >= 10.0 || R2 < 0.1)");
  // Left-nested chains print flat; a right-nested one keeps its shape.
  EXPECT_EQ(exprText(op(Expr::Op::And, {op(Expr::Op::And, {gt, lt}), eq})),
            "MIN_PROXIMITY >= 10.0 && R2 < 0.1 && A == 1e-07");
  EXPECT_EQ(exprText(op(Expr::Op::And, {gt, op(Expr::Op::And, {lt, eq})})),
            "MIN_PROXIMITY >= 10.0 && (R2 < 0.1 && A == 1e-07)");
  EXPECT_EQ(exprText(op(Expr::Op::Not, {lt})), "!(R2 < 0.1)");
  EXPECT_EQ(exprText(op(Expr::Op::Not, {op(Expr::Op::Not, {lt})})), "!!(R2 < 0.1)");
  EXPECT_EQ(exprText(op(Expr::Op::Not, {op(Expr::Op::Or, {gt, lt})})),
            "!(MIN_PROXIMITY >= 10.0 || R2 < 0.1)");
  EXPECT_EQ(exprText(op(Expr::Op::And, {op(Expr::Op::Not, {lt}), eq})),
            "!(R2 < 0.1) && A == 1e-07");
  EXPECT_EQ(exprText(op(Expr::Op::Ne, {field("X"), number(-2.5)})), "X != -2.5");
  Expr f;
  f.op = Expr::Op::Field;
  f.representation = "Pose";
  f.field = "x";
  EXPECT_EQ(exprText(op(Expr::Op::Gt, {f, number(3)})), "Pose.x > 3");
}

// ---------------------------------------------------------------------------
// JSON

TEST(IrJson, SmallGraphExactly) {
  Graph g;
  g.source_name = "tiny.sstar";
  Node s;
  s.kind = NodeKind::Start;
  g.start = g.add(s);
  Node b;
  b.kind = NodeKind::Behaviour;
  b.name = "move_forward";
  b.written = "move forward";
  b.span = {6, 22};
  b.duration_estimate = 2.5;
  Argument a;
  a.kind = Argument::Kind::Number;
  a.param = "distance";
  a.slot = "distance";
  a.value = 0.1;
  a.text = "10cm";
  a.span = {19, 23};
  b.arguments = {a};
  const NodeId bi = g.add(b);
  Node e;
  e.kind = NodeKind::End;
  g.end = g.add(e);
  link(g, g.start, Relation::FollowedBy, bi);
  link(g, bi, Relation::FollowedBy, g.end);
  g.assignIds();
  const std::string out = json(g, "start\nmove forward(10cm);\nend\n");
  EXPECT_EQ(out,
            "{\n"
            "  \"schema\": \"sstar_ir/1\",\n"
            "  \"source\": \"tiny.sstar\",\n"
            "  \"start\": \"start\",\n"
            "  \"end\": \"end\",\n"
            "  \"nodes\": [\n"
            "    {\"id\": \"start\", \"kind\": \"start\", \"name\": \"\", \"parent\": null, "
            "\"span\": {\"begin\": 0, \"end\": 0, \"line\": 1, \"column\": 1}},\n"
            "    {\"id\": \"move_forward\", \"kind\": \"behaviour\", \"name\": \"move_forward\", "
            "\"written\": \"move forward\", \"parent\": null, "
            "\"span\": {\"begin\": 6, \"end\": 22, \"line\": 2, \"column\": 1}, "
            "\"arguments\": [{\"kind\": \"number\", \"param\": \"distance\", \"slot\": "
            "\"distance\", \"value\": 0.1, \"representation\": \"\", \"field\": \"\", "
            "\"symbol\": \"\", \"text\": \"10cm\", "
            "\"span\": {\"begin\": 19, \"end\": 23, \"line\": 2, \"column\": 14}}], "
            "\"termination\": \"terminating\", \"duration_estimate\": 2.5, \"ensure\": false},\n"
            "    {\"id\": \"end\", \"kind\": \"end\", \"name\": \"\", \"parent\": null, "
            "\"span\": {\"begin\": 0, \"end\": 0, \"line\": 1, \"column\": 1}}\n"
            "  ],\n"
            "  \"edges\": [\n"
            "    {\"relation\": \"followed_by\", \"from\": \"start\", \"to\": \"move_forward\", "
            "\"delay\": 0, \"list\": false, "
            "\"span\": {\"begin\": 0, \"end\": 0, \"line\": 1, \"column\": 1}},\n"
            "    {\"relation\": \"followed_by\", \"from\": \"move_forward\", \"to\": \"end\", "
            "\"delay\": 0, \"list\": false, "
            "\"span\": {\"begin\": 0, \"end\": 0, \"line\": 1, \"column\": 1}}\n"
            "  ]\n"
            "}\n");
  EXPECT_TRUE(validJson(out));
}

TEST(IrJson, EmptyGraphIsValid) {
  Graph g;
  const std::string out = json(g);
  EXPECT_TRUE(validJson(out)) << out;
  EXPECT_NE(out.find("\"start\": null"), std::string::npos);
  EXPECT_NE(out.find("\"nodes\": []"), std::string::npos);
}

TEST(IrJson, Figure9IsValidAndDeterministic) {
  const Graph g = figure9();
  const std::string out = json(g);
  EXPECT_TRUE(validJson(out));
  EXPECT_EQ(out, json(figure9()));
  EXPECT_NE(out.find("\"predicate_text\": \"R1>V1 && R2<V2 && R3>=R4\""), std::string::npos);
  EXPECT_NE(out.find("\"prohibited\": [{\"behaviour\": \"B14\", \"text\": \"!B14()\""),
            std::string::npos);
  EXPECT_NE(out.find("\"predicate\": {\"op\": \"&&\", \"children\": [{\"op\": \"&&\""),
            std::string::npos);
  EXPECT_NE(out.find("{\"op\": \"field\", \"children\": [], \"representation\": \"R1\""),
            std::string::npos);
  EXPECT_NE(out.find("\"members\": [\"W1/B7\", \"W1/P1\", \"W1/B8\", \"W1/P2\""),
            std::string::npos);
  EXPECT_NE(out.find("\"begin\": \"W1/P2/P1/start\", \"end\": \"W1/P2/P1/end\""),
            std::string::npos);
  EXPECT_NE(out.find("\"kind\": \"while\", \"name\": \"W1\", \"parent\": null"), std::string::npos);
  EXPECT_NE(out.find("\"period\": 0.1"), std::string::npos);
  EXPECT_NE(out.find("\"termination\": \"continuous\""), std::string::npos);
  EXPECT_NE(out.find("{\"relation\": \"starts_with\", \"from\": \"W1\", \"to\": \"W1/B12\""),
            std::string::npos);
}

TEST(IrJson, EscapesStrings) {
  Graph g;
  g.source_name = "we\"ird\\name\n.sstar";
  Node b;
  b.name = "tab\there\x01\x1f\x7f";
  b.written = "caf\xc3\xa9 \xff\xc3 end";  // valid é, a stray byte, a truncated sequence
  b.duration_estimate = std::numeric_limits<double>::infinity();
  g.add(b);
  g.assignIds();
  const std::string out = json(g);
  EXPECT_TRUE(validJson(out)) << out;
  EXPECT_NE(out.find("\"source\": \"we\\\"ird\\\\name\\n.sstar\""), std::string::npos);
  EXPECT_NE(out.find("\"name\": \"tab\\there\\u0001\\u001f\\u007f\""), std::string::npos);
  EXPECT_NE(out.find("\"written\": \"caf\xc3\xa9 \\ufffd\\ufffd end\""), std::string::npos);
  EXPECT_NE(out.find("\"duration_estimate\": null"), std::string::npos);
}

TEST(IrJson, NumbersRoundTrip) {
  Graph g;
  Node w;
  w.kind = NodeKind::While;
  EnsureClause clause;
  clause.period = 0.1 + 0.2;  // not representable shortly: needs 17 digits
  w.ensure_clause = std::make_shared<const EnsureClause>(clause);
  g.add(w);
  g.assignIds();
  const std::string out = json(g);
  EXPECT_TRUE(validJson(out));
  const std::string key = "\"period\": ";
  const size_t at = out.find(key);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(std::strtod(out.c_str() + at + key.size(), nullptr), 0.1 + 0.2);
}

// ---------------------------------------------------------------------------
// DOT

TEST(IrDot, Figure9Conventions) {
  const Graph g = figure9();
  const std::string out = dot(g);
  EXPECT_EQ(out, dot(figure9()));
  const auto name = [&](const std::string& id) { return "n" + std::to_string(g.find(id)->index); };
  const auto has = [&](const std::string& s) { return out.find(s) != std::string::npos; };
  EXPECT_TRUE(has(name("start") + " [shape=circle, fixedsize=true, width=0.3, label=\"S\""));
  EXPECT_TRUE(has(name("W1/P1/end") + " [shape=circle, fixedsize=true, width=0.3, label=\"E\""));
  EXPECT_TRUE(has("subgraph cluster_" + std::to_string(g.find("W1")->index) + " {"));
  EXPECT_TRUE(
      has("label=\"W W1\\nensure every 0.1 s: R1>V1 && R2<V2 && R3>=R4\\n"
          "prohibited: B14 B15\";"));
  EXPECT_TRUE(has("label=\"P P1\";"));
  EXPECT_TRUE(has("label=\"P P2\";"));
  EXPECT_TRUE(has(name("W1") + " [shape=box, style=\"rounded,filled\""));
  EXPECT_TRUE(has("label=\"W\", tooltip=\"W1\"]"));
  EXPECT_TRUE(has("label=\"B3\", tooltip=\"W1/P2/P1/B3\"]"));
  EXPECT_TRUE(has(name("W1/P1/B2") + " -> " + name("W1/P1/B3") + " [color=\"black:invis:black\""));
  EXPECT_TRUE(has(name("W1/B12") + " -> " + name("W1") + " [style=dotted"));
  EXPECT_TRUE(has(name("start") + " -> " + name("W1") + " [style=solid"));
}

TEST(IrDot, RelationsLabelledAndLabelsEscaped) {
  Graph g;
  g.source_name = "a \"quoted\" \\ name";
  const NodeId a = behaviour(g, "A\"1", kNoNode);
  const NodeId b = behaviour(g, "B\\2\n", kNoNode);
  link(g, a, Relation::Within, b);
  link(g, a, Relation::During, b);
  link(g, a, Relation::EndsDuring, b);
  Edge after;
  after.relation = Relation::StartsAfter;
  after.from = a;
  after.to = b;
  after.delay = 2;
  g.link(after);
  Edge list;
  list.relation = Relation::EndsWith;
  list.from = a;
  list.to = b;
  list.list = true;
  g.link(list);
  g.assignIds();
  const std::string out = dot(g);
  const auto has = [&](const std::string& s) { return out.find(s) != std::string::npos; };
  EXPECT_TRUE(has("label=\"a \\\"quoted\\\" \\\\ name\";"));
  EXPECT_TRUE(has("label=\"A\\\"1\""));
  EXPECT_TRUE(has("label=\"B\\\\2\\n\""));
  EXPECT_TRUE(has("n0 -> n1 [label=\"within\""));
  EXPECT_TRUE(has("n0 -> n1 [label=\"during\""));
  EXPECT_TRUE(has("n0 -> n1 [label=\"ends during\""));
  EXPECT_TRUE(has("n0 -> n1 [label=\"starts after 2s\""));
  EXPECT_TRUE(has("n0 -> n1 [style=dashed"));
}

// Runs `dot -Tsvg` over the output: graphviz is the real judge of syntax.
void expectDotParses(const std::string& text) {
  if (access("/usr/bin/dot", X_OK) != 0) GTEST_SKIP() << "graphviz (/usr/bin/dot) not installed";
  char path[] = "/tmp/ir_test_XXXXXX";
  const int fd = mkstemp(path);
  ASSERT_GE(fd, 0);
  close(fd);
  {
    std::ofstream f(path);
    f << text;
  }
  const std::string cmd = std::string("/usr/bin/dot -Tsvg ") + path + " -o /dev/null 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string messages;
  char buf[256];
  while (fgets(buf, sizeof buf, p)) messages += buf;
  const int rc = pclose(p);
  std::remove(path);
  EXPECT_EQ(rc, 0) << messages << "\n" << text;
  EXPECT_EQ(messages.find("Error"), std::string::npos) << messages;
  EXPECT_EQ(messages.find("Warning"), std::string::npos) << messages;
}

TEST(IrDot, Figure9ParsesWithGraphviz) { expectDotParses(dot(figure9())); }

TEST(IrDot, AwkwardLabelsParseWithGraphviz) {
  Graph g;
  g.source_name = "x\"y\\z\n";
  const NodeId w = addGroup(g, NodeKind::While, "w\"\\{}", kNoNode);
  EnsureClause clause;
  clause.predicate_text = "a > \"b\" \\";
  clause.prohibited = {{"B\xff", "!B()", {}}};
  g.node(w).ensure_clause = std::make_shared<const EnsureClause>(std::move(clause));
  const NodeId b = behaviour(g, "caf\xc3\xa9 \xc3 \x01", w);
  chain(g, w, {b});
  g.assignIds();
  expectDotParses(dot(g));
}

}  // namespace
}  // namespace sstar::mission::ir
