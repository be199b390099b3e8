// The parser: the thesis's printed missions as printed, every construct's
// shape, and the diagnostics for malformed input (all errors in one run).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sstar_mission/parser.h"

namespace sstar::mission {
namespace {

using ast::Element;

std::string readMission(const std::string& name) {
  std::ifstream in(std::string(SSTAR_MISSION_DIR) + "/missions/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Parsed {
  explicit Parsed(std::string text, std::string name = "m.sstar", ParserLimits limits = {})
      : source(std::move(name), std::move(text)), diags(source) {
    mission = parse(source, diags, LexerLimits{}, limits);
  }
  SourceFile source;
  Diagnostics diags;
  ast::Mission mission;
};

TEST(Parser, ThesisMissionsParseAsPrinted) {
  for (const char* name :
       {"tracking_5_5_3_explicit.sstar", "tracking_5_5_3_phase.sstar",
        "tracking_5_5_3_symbols.sstar", "ensure_5_5_5_behaviour.sstar",
        "ensure_5_5_5_predicate.sstar", "figure9.sstar", "panorama_3_1_5_fixed.sstar",
        "modern_form.sstar"}) {
    Parsed p(readMission(name), name);
    EXPECT_FALSE(p.diags.hasErrors()) << name << "\n" << p.diags.rendered();
    EXPECT_TRUE(p.mission.complete) << name;
  }
}

TEST(Parser, PanoramaAsPrintedIsRejectedAtTheMissingSemicolon) {
  Parsed p(readMission("panorama_3_1_5.sstar"), "panorama_3_1_5.sstar");
  ASSERT_EQ(p.diags.errorCount(), 1u) << p.diags.rendered();
  const Diagnostic& d = p.diags.all().front();
  std::string text = p.source.text();
  // The caret is right after "take snapshot()" on the MAKE_PANORAMA line.
  size_t call = text.find("take snapshot() turn");
  ASSERT_NE(call, std::string::npos);
  EXPECT_EQ(d.span.begin, call + std::string("take snapshot()").size());
  EXPECT_NE(d.message.find("expected ';'"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("'take snapshot()'"), std::string::npos) << d.message;
  std::string rendered = p.diags.rendered();
  EXPECT_NE(rendered.find("panorama_3_1_5.sstar:5:"), std::string::npos) << rendered;
}

TEST(Parser, Figure9Shape) {
  Parsed p(readMission("figure9.sstar"));
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& items = p.mission.body.items;
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0]->kind, Element::Kind::Phase);
  ASSERT_EQ(items[1]->kind, Element::Kind::While);
  const ast::WhileDef& w = *items[1]->while_block;
  EXPECT_EQ(w.name.text(), "W1");
  ASSERT_EQ(w.body.items.size(), 5u);  // B7; P1; B8; phase P2 {...}; B11
  EXPECT_EQ(w.body.items[1]->kind, Element::Kind::Use);
  EXPECT_EQ(w.body.items[3]->kind, Element::Kind::Phase);
  // The ensure clause: B12, B13 required, B14, B15 prohibited, the rest a predicate.
  ASSERT_EQ(w.ensure.behaviours.size(), 4u);
  EXPECT_FALSE(w.ensure.behaviours[0].prohibited);
  EXPECT_TRUE(w.ensure.behaviours[2].prohibited);
  EXPECT_EQ(w.ensure.behaviours[3].call.name.text(), "B15");
  ASSERT_TRUE(w.ensure.predicate);
  EXPECT_EQ(w.ensure.predicate->kind, ast::Predicate::Kind::And);
  const ast::Element& list = *p.mission.body.items[0]->phase->body.items[1];
  EXPECT_EQ(list.kind, Element::Kind::StartList);
  EXPECT_EQ(list.group.items.size(), 3u);
}

// An element's kinds share storage (ast.h): a new element reads as empty
// through every member, and what a kind sets is read back through its own.
TEST(Parser, ElementMembersOfEachKind) {
  const Element fresh;
  EXPECT_EQ(fresh.kind, Element::Kind::Call);
  EXPECT_TRUE(fresh.call.name.words.empty());
  EXPECT_TRUE(fresh.call.args.empty());
  EXPECT_TRUE(fresh.use.words.empty());
  EXPECT_TRUE(fresh.group.items.empty());
  EXPECT_EQ(fresh.phase, nullptr);
  EXPECT_EQ(fresh.while_block, nullptr);
  EXPECT_EQ(fresh.group.delay, nullptr);
  EXPECT_EQ(fresh.group.open.begin, 0u);
  EXPECT_EQ(fresh.group.close.end, 0u);
  EXPECT_EQ(fresh.index, 0u);

  Parsed p(
      "start phase P { a(1) } while W { P } ensure (!b()); W; [c(), d()); "
      "e() starts after 3s f(); go(2, X.y); end");
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& items = p.mission.body.items;
  ASSERT_EQ(items.size(), 6u);
  ASSERT_EQ(items[0]->kind, Element::Kind::Phase);
  ASSERT_NE(items[0]->phase, nullptr);
  EXPECT_EQ(items[0]->phase->name.text(), "P");
  ASSERT_EQ(items[1]->kind, Element::Kind::While);
  ASSERT_NE(items[1]->while_block, nullptr);
  EXPECT_EQ(items[1]->while_block->body.items[0]->use.text(), "P");
  ASSERT_EQ(items[2]->kind, Element::Kind::Use);
  EXPECT_EQ(items[2]->use.text(), "W");
  ASSERT_EQ(items[3]->kind, Element::Kind::StartList);
  ASSERT_EQ(items[3]->group.items.size(), 2u);
  EXPECT_EQ(items[3]->group.items[1]->call.name.text(), "d");
  EXPECT_EQ(p.source.slice(items[3]->group.open), "[");
  EXPECT_EQ(p.source.slice(items[3]->group.close), ")");
  ASSERT_EQ(items[4]->kind, Element::Kind::Binary);
  EXPECT_EQ(items[4]->connector, ast::Connector::StartsAfter);
  EXPECT_EQ(p.source.slice(items[4]->group.connector_span), "starts after");
  ASSERT_TRUE(items[4]->group.delay);
  EXPECT_EQ(items[4]->group.delay->value, 3);
  ASSERT_EQ(items[4]->group.items.size(), 2u);
  EXPECT_EQ(items[4]->group.items[0]->call.name.text(), "e");
  ASSERT_EQ(items[5]->kind, Element::Kind::Call);
  EXPECT_EQ(items[5]->call.name.text(), "go");
  ASSERT_EQ(items[5]->call.args.size(), 2u);
  EXPECT_EQ(items[5]->call.args[0].number.value, 2);
  EXPECT_EQ(items[5]->call.args[1].field, "y");
  EXPECT_EQ(p.source.slice(items[5]->call.close), ")");
  EXPECT_EQ(p.source.slice(items[5]->span), "go(2, X.y)");

  // Calls are numbered in the order they are read, ensure behaviours
  // included (a(1) 0, b() 1, c() 2, d() 3, e() 4, f() 5, go() 6), and uses
  // on their own (P in W 0, W 1): the elaborator's tables go by them.
  EXPECT_EQ(p.mission.calls, 7u);
  EXPECT_EQ(p.mission.uses, 2u);
  EXPECT_EQ(items[0]->phase->body.items[0]->index, 0u);
  const ast::EnsureBehaviour& b = items[1]->while_block->ensure.behaviours[0];
  EXPECT_EQ(b.index, 1u);
  EXPECT_EQ(p.source.slice(b.call_span), "b()");
  EXPECT_EQ(p.source.slice(b.span), "!b()");
  EXPECT_EQ(items[3]->group.items[1]->index, 3u);
  EXPECT_EQ(items[4]->group.items[0]->index, 4u);
  EXPECT_EQ(items[4]->group.items[1]->index, 5u);
  EXPECT_EQ(items[5]->index, 6u);
  EXPECT_EQ(items[1]->while_block->body.items[0]->index, 0u);
  EXPECT_EQ(items[2]->index, 1u);
}

TEST(Parser, MultiWordNamesAndJuxtaposedUses) {
  Parsed p(readMission("panorama_3_1_5_fixed.sstar"));
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& items = p.mission.body.items;
  ASSERT_EQ(items.size(), 5u);
  const auto& panorama = items[0]->phase->body.items;
  EXPECT_EQ(panorama[0]->call.name.text(), "raise mast");
  EXPECT_EQ(panorama[2]->call.name.text(), "turn camera");
  ASSERT_EQ(panorama[2]->call.args.size(), 1u);
  EXPECT_EQ(panorama[2]->call.args[0].number.value, 45);
  const auto& approach = items[2]->phase->body.items;
  ASSERT_EQ(approach.size(), 1u);
  EXPECT_EQ(approach[0]->kind, Element::Kind::Binary);
  EXPECT_EQ(approach[0]->connector, ast::Connector::Within);
  EXPECT_EQ(approach[0]->group.items[0]->call.name.text(), "goto landmark");
  EXPECT_EQ(approach[0]->group.items[1]->call.name.text(), "track landmark");
  // THE_MISSION { while W1{ WHERE_AM_I MAKE_PANORAMA } ensure (speed==0) APPROACH_TARGET while ...}
  const auto& mission = items[4]->while_block->body.items;
  ASSERT_EQ(mission.size(), 3u);
  EXPECT_EQ(mission[0]->kind, Element::Kind::While);
  EXPECT_EQ(mission[0]->while_block->body.items.size(), 2u);
  EXPECT_EQ(mission[1]->kind, Element::Kind::Use);
  EXPECT_EQ(mission[1]->use.text(), "APPROACH_TARGET");
  EXPECT_EQ(mission[2]->kind, Element::Kind::While);
}

TEST(Parser, StraySpaceInEnsureBehaviourName) {
  Parsed p(readMission("ensure_5_5_5_behaviour.sstar"));
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& w = *p.mission.body.items[0]->while_block;
  ASSERT_EQ(w.ensure.behaviours.size(), 1u);
  EXPECT_EQ(w.ensure.behaviours[0].call.name.words.size(), 2u);
  EXPECT_EQ(w.ensure.behaviours[0].call.name.text(), "B_ MaintainSafeDistance");
  EXPECT_FALSE(w.ensure.predicate);
}

TEST(Parser, EveryConnectorLeftAssociative) {
  Parsed p(
      "start a() starts with b(); c() within d(); e() during f(); g() starts after 2s h();"
      " i() ends with j(); k() ends during l(); m() starts after n(); "
      "x() within y() starts with z(); end");
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& items = p.mission.body.items;
  ASSERT_EQ(items.size(), 8u);
  ast::Connector expected[] = {ast::Connector::StartsWith, ast::Connector::Within,
                               ast::Connector::During,     ast::Connector::StartsAfter,
                               ast::Connector::EndsWith,   ast::Connector::EndsDuring,
                               ast::Connector::StartsAfter};
  for (size_t k = 0; k < 7; ++k) {
    ASSERT_EQ(items[k]->kind, Element::Kind::Binary) << k;
    EXPECT_EQ(items[k]->connector, expected[k]) << k;
  }
  ASSERT_TRUE(items[3]->group.delay);
  EXPECT_EQ(items[3]->group.delay->value, 2);
  EXPECT_EQ(items[3]->group.delay->unit, "s");
  EXPECT_FALSE(items[6]->group.delay);
  // (x within y) starts with z
  EXPECT_EQ(items[7]->connector, ast::Connector::StartsWith);
  EXPECT_EQ(items[7]->group.items[0]->kind, Element::Kind::Binary);
  EXPECT_EQ(items[7]->group.items[0]->connector, ast::Connector::Within);
}

TEST(Parser, ArgumentsEmptySlotsUnitsAndFields) {
  Parsed p("start b(10cm, , RED_TARGET, Proximity.min_range, -3,); end");
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& args = p.mission.body.items[0]->call.args;
  ASSERT_EQ(args.size(), 6u);
  EXPECT_EQ(args[0].kind, ast::Arg::Kind::Number);
  EXPECT_EQ(args[0].number.unit, "cm");
  EXPECT_EQ(args[1].kind, ast::Arg::Kind::Empty);
  EXPECT_EQ(args[2].kind, ast::Arg::Kind::Name);
  EXPECT_EQ(args[3].field, "min_range");
  EXPECT_EQ(args[4].number.value, -3);
  EXPECT_EQ(args[5].kind, ast::Arg::Kind::Empty);
}

TEST(Parser, EnsureClausePeriodAndPredicatePrecedence) {
  Parsed p("start while W { a(); } ensure (0.5 x > 1 || y <= 2cm and !(z == 3)) end");
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  const auto& c = p.mission.body.items[0]->while_block->ensure;
  ASSERT_TRUE(c.period);
  EXPECT_EQ(c.period->value, 0.5);
  ASSERT_TRUE(c.predicate);
  // || is the root: && binds tighter.
  EXPECT_EQ(c.predicate->kind, ast::Predicate::Kind::Or);
  EXPECT_EQ(c.predicate->children[1]->kind, ast::Predicate::Kind::And);
  EXPECT_EQ(c.predicate->children[1]->children[1]->kind, ast::Predicate::Kind::Not);
  // A leading number compared is an operand, not a period.
  Parsed q("start while W { a(); } ensure (5 < x) end");
  ASSERT_FALSE(q.diags.hasErrors()) << q.diags.rendered();
  EXPECT_FALSE(q.mission.body.items[0]->while_block->ensure.period);
  Parsed e("start while W { a(); } ensure () end");
  ASSERT_FALSE(e.diags.hasErrors());
  EXPECT_FALSE(e.mission.body.items[0]->while_block->ensure.predicate);
}

TEST(Parser, DeclarationStage) {
  Parsed p(readMission("modern_form.sstar"));
  ASSERT_FALSE(p.diags.hasErrors()) << p.diags.rendered();
  EXPECT_EQ(p.mission.declarations.size(), 2u);
  EXPECT_EQ(p.mission.body.items.size(), 4u);
  EXPECT_EQ(p.mission.body.items[3]->kind, Element::Kind::EndList);
}

TEST(Parser, AllIndependentErrorsInOneRun) {
  Parsed p(
      "start\n"
      "  a() b();\n"             // missing ';'
      "  c(1 2);\n"              // missing ','
      "  [d(), e()];\n"          // wrong closer
      "  f() starts g();\n"      // 'starts' without with/after
      "  while W { h(); } ensure (x > ) ;\n"  // bad predicate
      "  raise mast;\n"          // multi-word name without ()
      "end\n");
  EXPECT_EQ(p.diags.errorCount(), 6u) << p.diags.rendered();
  std::string r = p.diags.rendered();
  EXPECT_NE(r.find("m.sstar:2:6: error: expected ';' or a temporal connector after 'a()'"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("m.sstar:3:7: error: expected ',' or ')'"), std::string::npos) << r;
  EXPECT_NE(r.find("note: to match this '('"), std::string::npos) << r;
  EXPECT_NE(r.find("m.sstar:4:12: error: a start-aligned list '[ ... )' ends with ')'"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("expected 'with' or 'after' after 'starts'"), std::string::npos) << r;
  EXPECT_NE(r.find("m.sstar:6:32: error: expected a representation, a symbol or a number"),
            std::string::npos)
      << r;
  EXPECT_NE(r.find("expected '(' after 'raise mast'"), std::string::npos) << r;
}

TEST(Parser, UnclosedBraceNotesTheOpening) {
  Parsed p("start\nphase P {\n  a();\nend\n");
  ASSERT_TRUE(p.diags.hasErrors());
  std::string r = p.diags.rendered();
  EXPECT_NE(r.find("expected '}' to end the body of phase 'P'"), std::string::npos) << r;
  EXPECT_NE(r.find("to match this '{' at line 2"), std::string::npos) << r;
}

TEST(Parser, StructureErrors) {
  EXPECT_TRUE(Parsed("a();").diags.hasErrors());               // no start
  EXPECT_TRUE(Parsed("start a();").diags.hasErrors());         // no end
  EXPECT_TRUE(Parsed("start a(); end b();").diags.hasErrors());  // after end
  EXPECT_TRUE(Parsed("start while W { a(); } end").diags.hasErrors());  // no ensure
  EXPECT_TRUE(Parsed("start [) end").diags.hasErrors());       // empty list
  EXPECT_TRUE(Parsed("start phase { a(); } end").diags.hasErrors());
  EXPECT_TRUE(Parsed("start while W { a(); } ensure (a < b < c) end").diags.hasErrors());
  EXPECT_TRUE(Parsed("start while W { a(); } ensure (x || b()) end").diags.hasErrors());
  std::string r = Parsed("start while W { a(); } ensure (x || b()) end").diags.rendered();
  EXPECT_NE(r.find("must be joined to the clause with '&&'"), std::string::npos) << r;
  EXPECT_FALSE(Parsed("start end").diags.hasErrors());
  // `!flag` negates a field; `!B()` prohibits a behaviour.
  Parsed neg("start while W { a(); } ensure (!flag && !B()) end");
  ASSERT_FALSE(neg.diags.hasErrors()) << neg.diags.rendered();
  const auto& c = neg.mission.body.items[0]->while_block->ensure;
  EXPECT_EQ(c.behaviours.size(), 1u);
  ASSERT_TRUE(c.predicate);
  EXPECT_EQ(c.predicate->kind, ast::Predicate::Kind::Not);
}

TEST(Parser, NestingDepthIsBounded) {
  std::string deep = "start ";
  for (int k = 0; k < 5000; ++k) deep += "[";
  deep += "a()";
  for (int k = 0; k < 5000; ++k) deep += ")";
  deep += " end";
  ParserLimits limits;
  limits.max_depth = 100;
  Parsed p(deep, "deep.sstar", limits);
  ASSERT_TRUE(p.diags.hasErrors());
  EXPECT_NE(p.diags.rendered().find("more than 100 levels deep"), std::string::npos);
  EXPECT_EQ(p.diags.errorCount(), 1u) << p.diags.rendered();
  // Deep predicates and blocks too, with the default limit, without a crash.
  std::string pred = "start while W { a(); } ensure (";
  for (int k = 0; k < 20000; ++k) pred += "(";
  pred += "x > 1";
  for (int k = 0; k < 20000; ++k) pred += ")";
  pred += ") end";
  EXPECT_TRUE(Parsed(pred).diags.hasErrors());
  std::string blocks = "start ";
  for (int k = 0; k < 20000; ++k) blocks += "phase P { ";
  EXPECT_TRUE(Parsed(blocks).diags.hasErrors());
}

TEST(Parser, GarbageNeverHangs) {
  const char* inputs[] = {"", "}}}}", "start ;;;;; end", "start ( ( ( end", "start ] ) } end",
                          "start while", "start a(", "start a(,,,,", "phase", "while W {",
                          "start a() within", "start !!!", "start while W {} ensure (!",
                          "start x.y.z(); end", "start a() starts after 1e999s b(); end"};
  for (const char* in : inputs) {
    Parsed p(in);
    (void)p;
  }
  SUCCEED();
}

}  // namespace
}  // namespace sstar::mission
