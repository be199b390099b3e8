// Elaboration: the thesis missions against the thesis catalog, the graph
// they give (figure 9's two P1 instances), and every check's diagnostic.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sstar_mission/compile.h"

namespace sstar::mission {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string missionPath(const std::string& name) {
  return std::string(SSTAR_MISSION_DIR) + "/missions/" + name;
}

Catalog loadCatalog(const std::string& prefix) {
  Catalog c;
  for (const char* kind : {"manifest", "symbols"}) {
    std::string path = missionPath(prefix + "." + kind + ".yaml");
    SourceFile f(path, readFile(path));
    Diagnostics d(f);
    bool ok = std::string(kind) == "manifest" ? loadManifestFile(f, c, d)
                                              : loadSymbolFile(f, c, d);
    EXPECT_TRUE(ok) << d.rendered();
  }
  return c;
}

struct Compiled {
  Compiled(const std::string& text, const Catalog& catalog, std::string name = "m.sstar",
           CompileOptions options = {})
      : source(std::move(name), text), diags(source) {
    result = compileMission(source, catalog, diags, options);
  }
  bool has(const std::string& text) const {
    return diags.rendered().find(text) != std::string::npos;
  }
  const ir::Node* node(const std::string& id) const { return result.graph.find(id); }
  SourceFile source;
  Diagnostics diags;
  CompileResult result;
};

const Catalog& thesis() {
  static const Catalog c = loadCatalog("thesis");
  return c;
}

TEST(Elaborate, ThesisMissionsCompile) {
  for (const char* name :
       {"tracking_5_5_3_explicit.sstar", "tracking_5_5_3_phase.sstar",
        "tracking_5_5_3_symbols.sstar", "ensure_5_5_5_behaviour.sstar",
        "ensure_5_5_5_predicate.sstar", "panorama_3_1_5_fixed.sstar", "modern_form.sstar"}) {
    Compiled c(readFile(missionPath(name)), thesis(), name);
    EXPECT_TRUE(c.result.ok) << name << "\n" << c.diags.rendered();
  }
  Compiled f(readFile(missionPath("figure9.sstar")), loadCatalog("figure9"), "figure9.sstar");
  EXPECT_TRUE(f.result.ok) << f.diags.rendered();
}

TEST(Elaborate, Figure9Graph) {
  Compiled c(readFile(missionPath("figure9.sstar")), loadCatalog("figure9"));
  ASSERT_TRUE(c.result.ok) << c.diags.rendered();
  const ir::Graph& g = c.result.graph;
  // Box 1: Start -> W1 -> End.
  const ir::Node* w1 = c.node("W1");
  ASSERT_NE(w1, nullptr);
  EXPECT_EQ(w1->kind, ir::NodeKind::While);
  EXPECT_EQ(g.node(g.start).id, "start");
  // Boxes 5 and 7: the two inlined P1 instances, told apart by their ids.
  EXPECT_NE(c.node("W1/P1/B1"), nullptr);
  EXPECT_NE(c.node("W1/P2/P1/B1"), nullptr);
  EXPECT_NE(c.node("W1/P2/B9"), nullptr);
  // Box 2a: ensure behaviours B12, B13 linked starts-with / ends-with.
  const ir::Node* b12 = c.node("W1/B12");
  ASSERT_NE(b12, nullptr);
  EXPECT_TRUE(b12->ensure);
  bool starts_with = false, ends_with = false;
  for (uint32_t e : g.in(b12->index)) {
    if (g.edges()[e].relation == ir::Relation::StartsWith && g.edges()[e].from == w1->begin)
      starts_with = true;
  }
  for (uint32_t e : g.out(b12->index)) {
    if (g.edges()[e].relation == ir::Relation::EndsWith && g.edges()[e].to == w1->finish)
      ends_with = true;
  }
  EXPECT_TRUE(starts_with);
  EXPECT_TRUE(ends_with);
  // Box 2b: the prohibited behaviours; box 3: the predicate tree.
  const ir::EnsureClause& clause = w1->ensureClause();
  ASSERT_EQ(clause.prohibited.size(), 2u);
  EXPECT_EQ(clause.prohibited[0].behaviour, "B14");
  ASSERT_TRUE(clause.predicate);
  EXPECT_EQ(ir::exprText(*clause.predicate), "R1 > V1 && R2 < V2 && R3 >= R4");
  // The list [B2, B3, B4): B2 => B3, B2 => B4.
  const ir::Node* b2 = c.node("W1/P1/B2");
  ASSERT_NE(b2, nullptr);
  size_t sw = 0;
  for (uint32_t e : g.out(b2->index)) sw += g.edges()[e].relation == ir::Relation::StartsWith;
  EXPECT_EQ(sw, 2u);
}

TEST(Elaborate, ThesisRuleAllTopLevelWhilesButTheLastAreDefinitions) {
  Catalog cat = loadCatalog("figure9");
  Compiled c("start while A { B1() } ensure () while Z { B2(); A } ensure () end", cat);
  ASSERT_TRUE(c.result.ok) << c.diags.rendered();
  EXPECT_NE(c.node("Z/B2"), nullptr);
  EXPECT_NE(c.node("Z/A/B1"), nullptr);
  EXPECT_EQ(c.node("A"), nullptr);  // A was only a definition
  // Whiles separated by ';' are a sequence: both run.
  Compiled s("start while A { B1() } ensure (); while Z { B2() } ensure () end", cat);
  ASSERT_TRUE(s.result.ok) << s.diags.rendered();
  EXPECT_NE(s.node("A/B1"), nullptr);
  EXPECT_NE(s.node("Z/B2"), nullptr);
  // With a declaration stage the body is run as written.
  Compiled m("phase P { B1() } start while A { P } ensure () while Z { B2() } ensure () end", cat);
  ASSERT_TRUE(m.result.ok) << m.diags.rendered();
  EXPECT_NE(m.node("A/P/B1"), nullptr);
  EXPECT_NE(m.node("Z/B2"), nullptr);
  // With other statements at the top level, whiles run where they stand.
  Compiled d("start B3(); while A { B1() } ensure () ; A end", cat);
  ASSERT_TRUE(d.result.ok) << d.diags.rendered();
  EXPECT_NE(d.node("A_1/B1"), nullptr);
  EXPECT_NE(d.node("A_2/B1"), nullptr);
}

TEST(Elaborate, PanoramaMissionNamesAndRedefinition) {
  Compiled c(readFile(missionPath("panorama_3_1_5_fixed.sstar")), thesis());
  ASSERT_TRUE(c.result.ok) << c.diags.rendered();
  // Multi-word names resolve to the manifests.
  const ir::Node* raise = c.node("THE_MISSION/W1_1/WHERE_AM_I/RaiseMast");
  ASSERT_NE(raise, nullptr) << c.diags.rendered();
  EXPECT_EQ(raise->written, "raise mast");
  EXPECT_NE(c.node("THE_MISSION/APPROACH_TARGET/GotoLandmark"), nullptr);
  // W1 is defined twice inline: a warning, and both blocks exist.
  EXPECT_TRUE(c.has("warning: redefinition of while 'W1'")) << c.diags.rendered();
  EXPECT_NE(c.node("THE_MISSION/W1_2/ANALYZE_TARGET/MAKE_PANORAMA/TakeSnapshot_1"), nullptr);
  // turn camera (45): the manifest's unit is degrees; the runtime gets radians.
  const ir::Node* turn = c.node("THE_MISSION/W1_1/MAKE_PANORAMA/TurnCamera_1");
  ASSERT_NE(turn, nullptr);
  ASSERT_EQ(turn->arguments.size(), 1u);
  EXPECT_NEAR(turn->arguments[0].value, 0.785398163, 1e-6);
  // ensure (speed==0) on both W1 blocks.
  EXPECT_EQ(c.node("THE_MISSION/W1_2")->ensureClause().predicate_text, "speed==0");
}

TEST(Elaborate, ThesisNumbersAndSymbols) {
  Compiled a(readFile(missionPath("ensure_5_5_5_behaviour.sstar")), thesis());
  ASSERT_TRUE(a.result.ok) << a.diags.rendered();
  const ir::Node* msd = a.node("W1/MaintainSafeDistance");
  ASSERT_NE(msd, nullptr);
  EXPECT_TRUE(msd->ensure);
  EXPECT_NEAR(msd->arguments[0].value, 0.10, 1e-9);  // 10.0 in the manifest's cm
  Compiled b(readFile(missionPath("ensure_5_5_5_predicate.sstar")), thesis());
  ASSERT_TRUE(b.result.ok) << b.diags.rendered();
  const ir::Expr& p = *b.node("W1")->ensureClause().predicate;
  ASSERT_EQ(p.op, ir::Expr::Op::Ge);
  EXPECT_EQ(p.children[0].representation, "ProximitySensor");
  EXPECT_EQ(p.children[0].field, "min_range");
  EXPECT_NEAR(p.children[1].number, 0.10, 1e-9);  // MIN_PROXIMITY is written in cm
  Compiled s(readFile(missionPath("tracking_5_5_3_symbols.sstar")), thesis());
  ASSERT_TRUE(s.result.ok) << s.diags.rendered();
  const ir::Node* scan = s.node("W1/ScanForTarget_2");
  ASSERT_NE(scan, nullptr);
  EXPECT_EQ(scan->arguments[0].kind, ir::Argument::Kind::Field);
  EXPECT_EQ(scan->arguments[0].representation, "TargetList");
  EXPECT_EQ(scan->arguments[0].field, "blue");
  EXPECT_EQ(scan->arguments[0].symbol, "BLUE_TARGET");
}

TEST(Elaborate, UnknownNamesWithDidYouMean) {
  Compiled c(
      "phase LOOK { raise mast() }\n"
      "start\n"
      "  raise mats();\n"
      "  LOK;\n"
      "  find landmark (AA);\n"
      "  ScanForTarget(RED_TARGT);\n"
      "  localize;\n"
      "end\n",
      thesis());
  EXPECT_FALSE(c.result.ok);
  EXPECT_TRUE(c.has("m.sstar:3:3: error: unknown behaviour 'raise mats'")) << c.diags.rendered();
  EXPECT_TRUE(c.has("did you mean 'RaiseMast'?")) << c.diags.rendered();
  EXPECT_TRUE(c.has("m.sstar:4:3: error: unknown phase or while 'LOK'"));
  EXPECT_TRUE(c.has("did you mean 'LOOK'?"));
  EXPECT_TRUE(c.has("m.sstar:5:18: error: unknown representation or symbol 'AA'"));
  EXPECT_TRUE(c.has("did you mean 'RED_TARGET'?"));
  EXPECT_TRUE(c.has("m.sstar:7:3: error: unknown phase or while 'localize'"));
  EXPECT_TRUE(c.has("call it: 'localize()'"));
  EXPECT_EQ(c.diags.errorCount(), 5u) << c.diags.rendered();
}

TEST(Elaborate, ArgumentChecks) {
  Compiled c(
      "start\n"
      "  turn camera (45, 3);\n"    // too many
      "  turn camera (2s);\n"       // wrong dimension
      "  turn camera (45furlongs);\n"  // unknown unit
      "  find landmark (3);\n"      // number where a representation is needed
      "  find landmark (Pose);\n"   // wrong representation type
      "  find landmark ();\n"       // no default
      "  turn camera (0.5rad);\n"   // fine
      "  turn camera (A.x);\n"      // a representation where a number is needed
      "end\n",
      thesis());
  std::string r = c.diags.rendered();
  EXPECT_TRUE(c.has("m.sstar:2:20: error: 'TurnCamera' takes 1 argument (angle), not 2")) << r;
  EXPECT_TRUE(c.has("m.sstar:3:17: error: argument 'angle' of 'TurnCamera': an angle is expected"))
      << r;
  EXPECT_TRUE(c.has("unknown unit 'furlongs'")) << r;
  EXPECT_TRUE(c.has("m.sstar:5:18: error: argument 'landmark' of 'FindLandmark' takes")) << r;
  EXPECT_TRUE(c.has("needs a Landmark representation; 'Pose' is a Pose")) << r;
  EXPECT_TRUE(c.has("m.sstar:7:18: error: argument 'landmark' of 'FindLandmark' has no default"))
      << r;
  EXPECT_TRUE(c.has("m.sstar:9:16: error: argument 'angle' of 'TurnCamera' takes a number"))
      << r;
  EXPECT_EQ(c.diags.errorCount(), 7u) << r;
}

TEST(Elaborate, UseBeforeDefinitionAndRecursion) {
  Catalog cat = loadCatalog("figure9");
  Compiled a("start P; phase P { B1() } end", cat);
  EXPECT_TRUE(a.has("m.sstar:1:7: error: 'P' is used before its definition")) << a.diags.rendered();
  EXPECT_TRUE(a.has("note: it is defined here"));
  Compiled b("phase P { B1(); P } start P end", cat);
  EXPECT_TRUE(b.has("m.sstar:1:17: error: phase 'P' uses itself")) << b.diags.rendered();
  Compiled c("phase P { B1() } phase Q { P; while W { Q } ensure () } start Q end", cat);
  EXPECT_TRUE(c.has("phase 'Q' uses itself")) << c.diags.rendered();
  // A later definition of the same name shadows the earlier one.
  Compiled d("phase P { B1() } phase Q { P } phase P { B2() } start Q; P end", cat);
  ASSERT_TRUE(d.result.ok) << d.diags.rendered();
  EXPECT_NE(d.node("Q/P/B1"), nullptr);
  EXPECT_NE(d.node("P/B2"), nullptr);
  EXPECT_TRUE(d.has("warning: redefinition of phase 'P'"));
}

TEST(Elaborate, EnsureClauseChecks) {
  Catalog cat = loadCatalog("figure9");
  Compiled a("start while W { B1() } ensure (B2() && !B2()) end", cat);
  EXPECT_TRUE(a.has("both requires and prohibits 'B2'")) << a.diags.rendered();
  Compiled b("start while W { B1() } ensure (R1 > 1 && R9 < 2) end", cat);
  EXPECT_TRUE(b.has("unknown representation or symbol 'R9'")) << b.diags.rendered();
  Compiled c("start while W { B1() } ensure (0s R1 > 1) end", cat);
  EXPECT_TRUE(c.has("the period of the ensure clause must be more than 0 s")) << c.diags.rendered();
  Compiled d("start while W { B1() } ensure (2m R1 > 1) end", cat);
  EXPECT_TRUE(d.has("the period of the ensure clause: a time is expected")) << d.diags.rendered();
  Compiled e("start while W { B1() } ensure (R1) end", cat);
  EXPECT_TRUE(e.has("is not a condition")) << e.diags.rendered();
  Compiled f("start while W { B1() } ensure (0.25 R1 >= 2) end", cat);
  ASSERT_TRUE(f.result.ok) << f.diags.rendered();
  EXPECT_DOUBLE_EQ(f.node("W")->ensureClause().period, 0.25);
  Compiled g("start while W { B1() } ensure (!B3(1)) end", cat);
  EXPECT_TRUE(g.has("warning: arguments of a prohibited behaviour are ignored")) << g.diags.rendered();
}

TEST(Elaborate, NestedEnsureContradictionsNameBothBlocks) {
  Catalog cat = loadCatalog("figure9");
  Compiled a("start while OUTER { B1(); while INNER { B2() } ensure (B3()) } ensure (!B3()) end",
             cat);
  EXPECT_TRUE(a.has("error: while 'INNER' requires 'B3', which the enclosing while 'OUTER' "
                    "prohibits"))
      << a.diags.rendered();
  EXPECT_TRUE(a.has("note: prohibited here, in while 'OUTER'"));
  Compiled b("start while OUTER { while INNER { B2() } ensure (!B3()) } ensure (B3()) end", cat);
  EXPECT_TRUE(b.has("error: while 'INNER' prohibits 'B3', which the enclosing while 'OUTER' "
                    "requires"))
      << b.diags.rendered();
  Compiled c("phase P { B4() } start while W { P } ensure (!B4()) end", cat);
  EXPECT_TRUE(c.has("'B4' runs inside while 'W', which prohibits it")) << c.diags.rendered();
}

// All independent errors in one run: the contradiction is found although
// other parts of the mission have errors (the graph is built from what is
// sound, with placeholders, and dropped).
TEST(Elaborate, ContradictionsAreFoundBesideOtherErrors) {
  Catalog cat = loadCatalog("figure9");
  Compiled a(
      "phase BAD { Nope() }\n"
      "start\n"
      "  B1(); Unknown(); BAD; MISSING; [ );\n"
      "  while OUTER { while INNER { B2() } ensure (B3()) } ensure (!B3());\n"
      "  B1() starts with Nope(); B12(); B2()\n"
      "end\n",
      cat);
  EXPECT_FALSE(a.result.ok);
  EXPECT_TRUE(a.result.graph.nodes().empty());
  EXPECT_TRUE(a.has("unknown behaviour 'Nope'")) << a.diags.rendered();
  EXPECT_TRUE(a.has("unknown behaviour 'Unknown'"));
  EXPECT_TRUE(a.has("unknown phase or while 'MISSING'"));
  EXPECT_TRUE(a.has("error: while 'INNER' requires 'B3', which the enclosing while 'OUTER' "
                    "prohibits"))
      << a.diags.rendered();
  EXPECT_TRUE(a.has("warning: this step never ends by itself")) << a.diags.rendered();
  // A contradiction inside a definition with errors waits for the fix.
  Compiled b("phase P { Nope(); while W { B3() } ensure (!B3()) } start P end", cat);
  EXPECT_TRUE(b.has("unknown behaviour 'Nope'"));
  EXPECT_FALSE(b.has("prohibits it")) << b.diags.rendered();
  // Too big to build: no graph, only the size error.
  CompileOptions small;
  small.elaborate.max_nodes = 5;
  Compiled c("start Nope(); while W { B3(); B3(); B3(); B3() } ensure (!B3()) end", cat,
             "m.sstar", small);
  EXPECT_TRUE(c.has("graph nodes")) << c.diags.rendered();
  EXPECT_FALSE(c.has("prohibits it")) << c.diags.rendered();
}

TEST(Elaborate, StepsThatNeverEndWarn) {
  Catalog cat = loadCatalog("figure9");
  Compiled c("start B12(); B1() end", cat);  // B12 is continuous
  ASSERT_TRUE(c.result.ok) << c.diags.rendered();
  EXPECT_TRUE(c.has("warning: this step never ends by itself")) << c.diags.rendered();
  Compiled d("start B1() within B12(); B2() end", cat);  // within stops B12
  EXPECT_FALSE(d.has("never ends")) << d.diags.rendered();
}

TEST(Elaborate, InliningExpansionIsBounded) {
  Catalog cat = loadCatalog("figure9");
  // Each phase uses the previous one twice: 2^30 copies of B1.
  std::string m = "phase P0 { B1() }\n";
  for (int k = 1; k <= 30; ++k) {
    m += "phase P" + std::to_string(k) + " { P" + std::to_string(k - 1) + "; P" +
         std::to_string(k - 1) + " }\n";
  }
  m += "start P30 end\n";
  Compiled c(m, cat);
  EXPECT_FALSE(c.result.ok);
  EXPECT_TRUE(c.has("expands to")) << c.diags.rendered();
  EXPECT_TRUE(c.has("a mission may have at most 4000000")) << c.diags.rendered();
  EXPECT_EQ(c.diags.errorCount(), 1u) << c.diags.rendered();
  // The same with a small budget: the bound is the option.
  CompileOptions small;
  small.elaborate.max_nodes = 100;
  Compiled d("phase P { B1(); B2() } start P; P; P end", cat, "m.sstar", small);
  EXPECT_TRUE(d.result.ok) << d.diags.rendered();
  Compiled e("phase P { B1(); B2() } phase Q { P; P; P; P; P; P; P; P } start Q; Q; Q; Q; Q end",
             cat, "m.sstar", small);
  EXPECT_FALSE(e.result.ok);
  EXPECT_TRUE(e.has("graph nodes")) << e.diags.rendered();
}

/// `levels` phases, each using the one before: never nested in the text,
/// but `levels` groups deep once inlined.
std::string phaseChain(size_t levels, const std::string& use = "") {
  std::string m = "phase P0 { B1() }\n";
  for (size_t k = 1; k < levels; ++k) {
    m += "phase P" + std::to_string(k) + " { P" + std::to_string(k - 1) + " }\n";
  }
  return m + "start " + (use.empty() ? "P" + std::to_string(levels - 1) : use) + " end\n";
}

TEST(Elaborate, DeepChainsOfUsesAreBoundedNotAStackOverflow) {
  Catalog cat = loadCatalog("figure9");
  // At the bound: it compiles, 256 groups one inside another.
  Compiled ok(phaseChain(256), cat);
  ASSERT_TRUE(ok.result.ok) << ok.diags.rendered();
  EXPECT_NE(ok.node("P255/P254/P253"), nullptr);
  // A hundred thousand levels: one error where the chain crosses the bound,
  // at the definition, with the use it goes through; nothing is built.
  Compiled deep(phaseChain(100000), cat);
  EXPECT_FALSE(deep.result.ok);
  EXPECT_EQ(deep.diags.errorCount(), 1u) << deep.diags.rendered().substr(0, 2000);
  EXPECT_TRUE(deep.has("phase 'P256' nests 257 levels of phases and whiles when inlined; at most "
                       "256 are allowed"))
      << deep.diags.rendered().substr(0, 2000);
  EXPECT_TRUE(deep.has("the deepest path goes through phase 'P255'"));
  EXPECT_TRUE(deep.result.graph.nodes().empty());
  // The stage itself can cross it: a while around the deepest allowed phase.
  Compiled stage(phaseChain(256, "while W { P255 } ensure ()"), cat);
  EXPECT_FALSE(stage.result.ok);
  EXPECT_TRUE(stage.has("while 'W' nests 257 levels")) << stage.diags.rendered();
  // Composite operands are groups too: an anonymous one per level.
  Compiled wrapped(phaseChain(256, "B1() starts with [P255, B2())"), cat);
  EXPECT_FALSE(wrapped.result.ok);
  EXPECT_TRUE(wrapped.has("the mission nests 257 levels")) << wrapped.diags.rendered();
  // The bound is an option.
  CompileOptions shallow;
  shallow.elaborate.max_depth = 3;
  Compiled three(phaseChain(3), cat, "m.sstar", shallow);
  EXPECT_TRUE(three.result.ok) << three.diags.rendered();
  Compiled four(phaseChain(4), cat, "m.sstar", shallow);
  EXPECT_FALSE(four.result.ok);
  EXPECT_TRUE(four.has("at most 3 are allowed")) << four.diags.rendered();
}

TEST(Elaborate, IdsAreStableAcrossCompiles) {
  std::string text = readFile(missionPath("tracking_5_5_3_phase.sstar"));
  Compiled a(text, thesis());
  Compiled b(text, thesis());
  ASSERT_TRUE(a.result.ok) << a.diags.rendered();
  ASSERT_EQ(a.result.graph.nodes().size(), b.result.graph.nodes().size());
  for (size_t k = 0; k < a.result.graph.nodes().size(); ++k)
    EXPECT_EQ(a.result.graph.nodes()[k].id, b.result.graph.nodes()[k].id);
  EXPECT_NE(a.node("W1/P1_3/GoToTarget"), nullptr);
}

}  // namespace
}  // namespace sstar::mission
