#include "sstar_mission/catalog.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sstar_core/registry.h"

namespace sstar::mission {
namespace {

BehaviourManifest behaviour(const std::string& name, const std::string& description = "") {
  BehaviourManifest m;
  m.name = name;
  m.description = description;
  return m;
}

RepresentationInfo representation(const std::string& name, std::vector<FieldInfo> fields = {}) {
  RepresentationInfo r;
  r.name = name;
  r.type = name;
  r.fields = std::move(fields);
  return r;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// One file read into a catalog; `catalog` may be filled beforehand through
// the constructor's `base`.
struct Loaded {
  SourceFile src;
  Diagnostics diags;
  Catalog catalog;
  bool ok;
  enum Kind { kManifest, kSymbols };
  Loaded(std::string text, Kind kind = kManifest, Catalog base = {})
      : src(kind == kManifest ? "m.yaml" : "s.yaml", std::move(text)),
        diags(src),
        catalog(std::move(base)),
        ok(kind == kManifest ? loadManifestFile(src, catalog, diags)
                             : loadSymbolFile(src, catalog, diags)) {}
  std::string text() const { return diags.rendered(); }
};

// Expects exactly one error, at `where` ("m.yaml:3:5"), saying `says`.
#define EXPECT_ONE_ERROR(loaded, where, says)                                                     \
  do {                                                                                            \
    EXPECT_FALSE((loaded).ok);                                                                    \
    EXPECT_EQ((loaded).diags.errorCount(), 1u) << (loaded).text();                                \
    EXPECT_NE((loaded).text().find(std::string(where) + ": error: " + (says)), std::string::npos) \
        << (loaded).text();                                                                       \
  } while (0)

// Expects every one of `expected` in the rendered diagnostics; prints them once if not.
void expectAll(const Loaded& l, const std::vector<std::string>& expected) {
  const std::string t = l.text();
  std::string missing;
  for (const auto& e : expected) {
    if (t.find(e) == std::string::npos) missing += "  " + e + "\n";
  }
  EXPECT_TRUE(missing.empty()) << "missing:\n" << missing << "in:\n" << t;
}

// --- Names ----------------------------------------------------------------

// 3.1.5 writes "raise mast()", 5.5 writes "B_RaiseMastBehaviour()": one key.
TEST(CatalogKey, BehaviourSpellingsMeet) {
  EXPECT_EQ(behaviourKey("raise mast"), "raisemast");
  EXPECT_EQ(behaviourKey("RaiseMast"), "raisemast");
  EXPECT_EQ(behaviourKey("B_RaiseMastBehaviour"), "raisemast");
  EXPECT_EQ(behaviourKey("b_raise_mast_behavior"), "raisemast");
  EXPECT_EQ(behaviourKey("B_ MaintainSafeDistance"), "maintainsafedistance");  // 5.5.5's space
  EXPECT_EQ(behaviourKey("goto  landmark"), behaviourKey("GotoLandmark"));
  EXPECT_EQ(behaviourKey("turn\tcamera"), "turncamera");
}

TEST(CatalogKey, BehaviourEdgeCases) {
  // The suffix or prefix alone is a name, not nothing.
  EXPECT_EQ(behaviourKey("Behaviour"), "behaviour");
  EXPECT_EQ(behaviourKey("B_Behavior"), "behavior");
  EXPECT_EQ(behaviourKey("B_"), "b");
  // Only a leading prefix and a trailing suffix go.
  EXPECT_EQ(behaviourKey("BehaviourTree"), "behaviourtree");
  EXPECT_EQ(behaviourKey("AB_C"), "abc");
  EXPECT_EQ(behaviourKey("B12"), "b12");
  EXPECT_EQ(behaviourKey(""), "");
}

TEST(CatalogKey, Representations) {
  EXPECT_EQ(representationKey("R_CurrentTarget"), "currenttarget");
  EXPECT_EQ(representationKey("current target"), "currenttarget");
  EXPECT_EQ(representationKey("r_current_target"), "currenttarget");
  EXPECT_EQ(representationKey("A"), "a");
  EXPECT_EQ(representationKey("R1"), "r1");
  EXPECT_EQ(representationKey("R_"), "r");
  // No suffix rule for representations, and the behaviour prefix stays.
  EXPECT_EQ(representationKey("TargetBehaviour"), "targetbehaviour");
  EXPECT_EQ(representationKey("B_Pose"), "bpose");
}

// --- The catalog ------------------------------------------------------------

TEST(Catalog, FindsBehavioursAndRepresentationsAsMissionsWriteThem) {
  Catalog c;
  EXPECT_EQ(c.addBehaviour(behaviour("RaiseMast")), "");
  EXPECT_EQ(c.addBehaviour(behaviour("MaintainSafeDistance")), "");
  c.addRepresentation(representation("CurrentTarget"));
  SymbolInfo s;
  s.name = "RED_TARGET";
  c.addSymbol(s);

  for (const char* written : {"raise mast", "RaiseMast", "B_RaiseMastBehaviour", "raisemast"}) {
    const BehaviourManifest* b = c.findBehaviour(written);
    ASSERT_NE(b, nullptr) << written;
    EXPECT_EQ(b->name, "RaiseMast");
  }
  ASSERT_NE(c.findBehaviour("B_ MaintainSafeDistance"), nullptr);
  EXPECT_EQ(c.findBehaviour("lower mast"), nullptr);
  ASSERT_NE(c.findRepresentation("R_CurrentTarget"), nullptr);
  EXPECT_EQ(c.findRepresentation("current_target")->name, "CurrentTarget");
  EXPECT_EQ(c.findRepresentation("TargetList"), nullptr);
  // Symbols are exact: MIN_PROXIMITY and min_proximity could both exist.
  EXPECT_NE(c.findSymbol("RED_TARGET"), nullptr);
  EXPECT_EQ(c.findSymbol("red_target"), nullptr);

  EXPECT_EQ(c.behaviourNames(), (std::vector<std::string>{"RaiseMast", "MaintainSafeDistance"}));
  EXPECT_EQ(c.representationNames(), (std::vector<std::string>{"CurrentTarget"}));
  EXPECT_EQ(c.symbolNames(), (std::vector<std::string>{"RED_TARGET"}));
}

TEST(Catalog, ReportsBehavioursItCannotTellApart) {
  Catalog c;
  EXPECT_EQ(c.addBehaviour(behaviour("GoToTarget", "first")), "");
  EXPECT_EQ(c.addBehaviour(behaviour("B_GoToTargetBehaviour")), "GoToTarget");
  EXPECT_EQ(c.behaviours().size(), 2u);
  // The key keeps meaning the first; each exact name still finds its own.
  EXPECT_EQ(c.findBehaviour("go to target")->name, "GoToTarget");
  EXPECT_EQ(c.findBehaviour("B_GoToTargetBehaviour")->name, "B_GoToTargetBehaviour");
  EXPECT_EQ(c.findBehaviour("GoToTarget")->name, "GoToTarget");
  // The same name again replaces the manifest: no clash, no new entry.
  EXPECT_EQ(c.addBehaviour(behaviour("GoToTarget", "second")), "");
  EXPECT_EQ(c.behaviours().size(), 2u);
  EXPECT_EQ(c.findBehaviour("goto target")->description, "second");
  // Replacing the second still reports the clash.
  EXPECT_EQ(c.addBehaviour(behaviour("B_GoToTargetBehaviour")), "GoToTarget");
}

TEST(Catalog, ReplacesRepresentationsAndSymbolsByName) {
  Catalog c;
  c.addRepresentation(representation("Pose"));
  RepresentationInfo again = representation("Pose", {{"x", "double", "m", ""}});
  c.addRepresentation(again);
  ASSERT_EQ(c.representations().size(), 1u);
  EXPECT_EQ(c.findRepresentation("pose")->fields.size(), 1u);
  c.addRepresentation(representation("R_Pose"));  // same key: the first keeps it
  EXPECT_EQ(c.findRepresentation("pose")->name, "Pose");
  EXPECT_EQ(c.findRepresentation("R_Pose")->name, "R_Pose");

  SymbolInfo v;
  v.name = "V1";
  v.kind = SymbolInfo::Kind::Number;
  v.number = 1;
  c.addSymbol(v);
  v.number = 2;
  c.addSymbol(v);
  ASSERT_EQ(c.symbols().size(), 1u);
  EXPECT_EQ(c.findSymbol("V1")->number, 2);
}

TEST(Catalog, FromRegistryLeavesOutThePseudoBehaviours) {
  BehaviourRegistry registry;
  auto factory = [](const InstanceConfig&) { return std::unique_ptr<PureBehaviour>(); };
  BehaviourManifest wander = behaviour("Wander");
  wander.termination = Termination::Continuous;
  registry.add(wander, factory);
  registry.add(behaviour("B_GoToTargetBehaviour"), factory);
  Catalog c = Catalog::fromRegistry(registry);
  EXPECT_EQ(c.behaviours().size(), 2u);
  EXPECT_EQ(c.findBehaviour(kStartBehaviour), nullptr);
  EXPECT_EQ(c.findBehaviour(kEndBehaviour), nullptr);
  EXPECT_EQ(c.findBehaviour(kWhileEnsureBehaviour), nullptr);
  ASSERT_NE(c.findBehaviour("wander"), nullptr);
  EXPECT_EQ(c.findBehaviour("wander")->termination, Termination::Continuous);
  EXPECT_EQ(c.findBehaviour("go to target")->name, "B_GoToTargetBehaviour");
  EXPECT_TRUE(c.representations().empty());
  EXPECT_EQ(c.default_behaviour, "");
}

// --- Files: the thesis catalogs ----------------------------------------------

struct Files {
  SourceFile manifest_src, symbols_src;
  Diagnostics manifest_diags, symbols_diags;
  Catalog catalog;
  Files(const std::string& stem)
      : manifest_src(stem + ".manifest.yaml", readFile(std::string(SSTAR_MISSION_DIR) +
                                                       "/missions/" + stem + ".manifest.yaml")),
        symbols_src(stem + ".symbols.yaml", readFile(std::string(SSTAR_MISSION_DIR) + "/missions/" +
                                                     stem + ".symbols.yaml")),
        manifest_diags(manifest_src),
        symbols_diags(symbols_src) {
    EXPECT_FALSE(manifest_src.text().empty()) << stem;
    EXPECT_TRUE(loadManifestFile(manifest_src, catalog, manifest_diags));
    EXPECT_TRUE(loadSymbolFile(symbols_src, catalog, symbols_diags));
    // Not even a warning.
    EXPECT_TRUE(manifest_diags.all().empty()) << manifest_diags.rendered();
    EXPECT_TRUE(symbols_diags.all().empty()) << symbols_diags.rendered();
  }
};

TEST(CatalogFile, LoadsTheThesisCatalog) {
  Files f("thesis");
  const Catalog& c = f.catalog;
  EXPECT_EQ(c.default_behaviour, "Wander");
  EXPECT_EQ(c.behaviours().size(), 18u);
  for (const char* written :
       {"wander", "collide", "B_SelectCurrentTargetBehaviour", "B_ScanForTargetBehaviour",
        "B_GoToTargetBehaviour", "B_TrackTargetBehaviour", "B_UpdateTargetListBehaviour",
        "B_ MaintainSafeDistance", "raise mast", "lower mast", "take snapshot", "turn camera",
        "find landmark", "localize", "goto landmark", "track landmark", "move forward", "turn"}) {
    EXPECT_NE(c.findBehaviour(written), nullptr) << written;
  }
  const BehaviourManifest* msd = c.findBehaviour("maintain safe distance");
  ASSERT_NE(msd, nullptr);
  EXPECT_EQ(msd->termination, Termination::Continuous);
  ASSERT_EQ(msd->params.size(), 1u);
  EXPECT_EQ(msd->params[0].unit, "cm");
  EXPECT_EQ(msd->params[0].kinds, kNumberArg);
  EXPECT_EQ(msd->params[0].default_number, 10.0);
  const BehaviourManifest* collide = c.findBehaviour("Collide");
  ASSERT_NE(collide, nullptr);
  EXPECT_TRUE(collide->reactive);
  EXPECT_EQ(collide->start_mode, StartMode::OnTrigger);
  EXPECT_EQ(collide->incompatible, (std::vector<std::string>{"GoToTarget", "Wander"}));
  ASSERT_EQ(collide->inputs.size(), 1u);
  EXPECT_TRUE(collide->inputs[0].trigger);
  EXPECT_EQ(collide->duration_estimate, seconds(2.0));
  EXPECT_EQ(c.findBehaviour("scan for target")->params[0].kinds, kSymbolArg | kRepresentationArg);
  EXPECT_EQ(c.findBehaviour("turn camera")->params[0].unit, "deg");

  const RepresentationInfo* prox = c.findRepresentation("ProximitySensor");
  ASSERT_NE(prox, nullptr);
  EXPECT_EQ(prox->type, "Proximity");
  EXPECT_EQ(prox->role, RepresentationRole::Sensor);
  EXPECT_EQ(c.findRepresentation("CameraMast")->role, RepresentationRole::Actuator);
  EXPECT_EQ(c.findRepresentation("Pose")->role, RepresentationRole::Internal);
  EXPECT_EQ(c.findRepresentation("A")->type, "Landmark");
  EXPECT_EQ(c.findRepresentation("R_A")->name, "A");

  const SymbolInfo* red = c.findSymbol("RED_TARGET");
  ASSERT_NE(red, nullptr);
  EXPECT_EQ(red->kind, SymbolInfo::Kind::Field);
  EXPECT_EQ(red->representation, "TargetList");
  EXPECT_EQ(red->field, "red");
  EXPECT_EQ(red->unit, "");
  EXPECT_NE(c.findSymbol("GREEN_TARGET"), nullptr);
  EXPECT_NE(c.findSymbol("BLUE_TARGET"), nullptr);
  EXPECT_EQ(c.findSymbol("MIN_PROXIMITY")->unit, "cm");
  EXPECT_EQ(c.findSymbol("MIN_PROXIMITY")->field, "min_range");
  EXPECT_EQ(c.findSymbol("speed")->unit, "m/s");
}

TEST(CatalogFile, LoadsTheFigure9Catalog) {
  Files f("figure9");
  const Catalog& c = f.catalog;
  EXPECT_EQ(c.behaviours().size(), 15u);
  EXPECT_EQ(c.representations().size(), 4u);
  for (int i = 1; i <= 15; ++i) {
    const BehaviourManifest* b = c.findBehaviour("B" + std::to_string(i));
    ASSERT_NE(b, nullptr) << i;
    EXPECT_EQ(b->termination,
              i == 12 || i == 13 ? Termination::Continuous : Termination::Terminating);
    EXPECT_TRUE(b->params.empty());
  }
  ASSERT_EQ(c.findRepresentation("R3")->fields.size(), 1u);
  EXPECT_EQ(c.findRepresentation("R3")->fields[0].name, "value");
  EXPECT_EQ(c.findSymbol("V1")->kind, SymbolInfo::Kind::Number);
  EXPECT_EQ(c.findSymbol("V2")->number, 2.0);
  EXPECT_EQ(c.findSymbol("V2")->unit, "");
}

// --- Files: what each key becomes ---------------------------------------------

TEST(CatalogFile, ReadsEveryKey) {
  Loaded l(R"(representations:
  - name: ProximitySensorOfRover
    type: Proximity
    role: sensor
    description: the range finders
    fields:
      - {name: min_range, type: double, unit: m, description: nearest}
      - {name: ok, type: bool}
  - {name: Locomotor}
behaviours:
  - name: Keep
    description: keeps its distance
    termination: continuous
    start_mode: on_trigger
    reactive: true
    prohibits: true
    period: 0.25
    duration_estimate: 3
    incompatible: [other]
    inputs:
      - {name: distance, type: number}
      - {name: proximity, type: Proximity, default: R_ProximitySensorOfRover, trigger: true,
         description: what it watches}
    outputs:
      - {name: velocity, type: Locomotor, default: locomotor}
    params:
      - {name: distance, kinds: [number, symbol], unit: cm, default: 10, description: how far}
  - {name: Other, instant: true}
default_behaviour: keep
)");
  ASSERT_TRUE(l.ok) << l.text();
  EXPECT_TRUE(l.diags.all().empty()) << l.text();
  const Catalog& c = l.catalog;
  EXPECT_EQ(c.default_behaviour, "Keep");
  const RepresentationInfo* p = c.findRepresentation("ProximitySensorOfRover");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->type, "Proximity");
  EXPECT_EQ(p->role, RepresentationRole::Sensor);
  EXPECT_EQ(p->description, "the range finders");
  ASSERT_EQ(p->fields.size(), 2u);
  EXPECT_EQ(p->fields[0].unit, "m");
  EXPECT_EQ(p->fields[0].description, "nearest");
  EXPECT_EQ(p->fields[1].type, "bool");
  EXPECT_EQ(l.src.lineCol(p->where.begin).line, 2u);
  const RepresentationInfo* loco = c.findRepresentation("Locomotor");
  ASSERT_NE(loco, nullptr);
  EXPECT_EQ(loco->type, "Locomotor");  // the name
  EXPECT_EQ(loco->role, RepresentationRole::Internal);

  const BehaviourManifest* b = c.findBehaviour("keep");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->description, "keeps its distance");
  EXPECT_EQ(b->termination, Termination::Continuous);
  EXPECT_EQ(b->start_mode, StartMode::OnTrigger);
  EXPECT_TRUE(b->reactive);
  EXPECT_TRUE(b->prohibits);
  EXPECT_FALSE(b->instant);
  EXPECT_EQ(b->period, seconds(0.25));
  EXPECT_EQ(b->duration_estimate, seconds(3));
  // Names found by key are written as declared: the runtime matches exact names.
  EXPECT_EQ(b->incompatible, (std::vector<std::string>{"Other"}));
  ASSERT_EQ(b->inputs.size(), 2u);
  EXPECT_EQ(b->inputs[0].type, "number");
  EXPECT_EQ(b->inputs[0].default_rep, "");
  EXPECT_FALSE(b->inputs[0].trigger);
  EXPECT_EQ(b->inputs[1].default_rep, "ProximitySensorOfRover");
  EXPECT_TRUE(b->inputs[1].trigger);
  EXPECT_EQ(b->inputs[1].description, "what it watches");
  ASSERT_EQ(b->outputs.size(), 1u);
  EXPECT_EQ(b->outputs[0].default_rep, "Locomotor");
  ASSERT_EQ(b->params.size(), 1u);
  EXPECT_EQ(b->params[0].slot, "distance");  // defaults to the parameter's name
  EXPECT_EQ(b->params[0].kinds, kNumberArg | kSymbolArg);
  EXPECT_EQ(b->params[0].unit, "cm");
  EXPECT_EQ(b->params[0].default_number, 10.0);
  EXPECT_EQ(b->params[0].description, "how far");

  const BehaviourManifest* other = c.findBehaviour("Other");
  ASSERT_NE(other, nullptr);
  EXPECT_TRUE(other->instant);
  EXPECT_EQ(other->termination, Termination::Terminating);
  EXPECT_EQ(other->start_mode, StartMode::Immediate);
  EXPECT_FALSE(other->reactive);
  EXPECT_FALSE(other->period.has_value());
  EXPECT_FALSE(other->duration_estimate.has_value());
}

TEST(CatalogFile, ParamsDefaultToNumbersAndEmptyFilesAreEmpty) {
  Loaded l("behaviours:\n  - name: Move\n    inputs: [{name: d}]\n    params: [{name: d}]\n");
  ASSERT_TRUE(l.ok) << l.text();
  EXPECT_EQ(l.catalog.findBehaviour("move")->params[0].kinds, kNumberArg);
  EXPECT_EQ(l.catalog.findBehaviour("move")->params[0].unit, "");
  for (const char* empty : {"", "# nothing\n", "---\n", "behaviours:\nrepresentations: []\n"}) {
    Loaded e(empty);
    EXPECT_TRUE(e.ok) << empty;
    EXPECT_TRUE(e.diags.all().empty()) << e.text();
  }
  for (const char* empty : {"", "# nothing\n", "---\n", "symbols:\n", "symbols: []\n"}) {
    Loaded s(empty, Loaded::kSymbols);
    EXPECT_TRUE(s.ok) << empty;
    EXPECT_TRUE(s.diags.all().empty()) << s.text();
  }
}

// --- Files: errors -------------------------------------------------------------

TEST(CatalogFileError, YamlSyntax) {
  Loaded l("behaviours:\n  - {name: Wander, inputs: [a, b}\n");
  EXPECT_FALSE(l.ok);
  EXPECT_EQ(l.diags.errorCount(), 1u);
  EXPECT_NE(l.text().find("m.yaml:2:"), std::string::npos) << l.text();
  EXPECT_NE(l.text().find(": error: invalid YAML: "), std::string::npos) << l.text();
  Loaded s("symbols:\n\t- {name: X}\n", Loaded::kSymbols);
  EXPECT_ONE_ERROR(s, "s.yaml:2:2", "invalid YAML: illegal block entry");
}

TEST(CatalogFileError, UnknownKeysWithSuggestions) {
  Loaded l(R"(behaviours:
  - name: Wander
    termnation: continuous
    outputs:
      - {name: v, tpye: Locomotor}
    colour: red
represntations: []
)");
  EXPECT_FALSE(l.ok);
  EXPECT_EQ(l.diags.errorCount(), 4u) << l.text();
  const std::string t = l.text();
  EXPECT_NE(t.find("m.yaml:3:5: error: unknown key 'termnation' in a behaviour; did you mean "
                   "'termination'?"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("m.yaml:5:19: error: unknown key 'tpye' in an output; did you mean 'type'?"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("m.yaml:6:5: error: unknown key 'colour' in a behaviour (its keys: 'name', "),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("m.yaml:7:1: error: unknown key 'represntations' in a manifest file; did you "
                   "mean 'representations'?"),
            std::string::npos)
      << t;
  // The caret is under the whole key.
  EXPECT_NE(t.find("    termnation: continuous\n        ^~~~~~~~~~\n"), std::string::npos) << t;
}

TEST(CatalogFileError, WrongTypes) {
  Loaded l(R"(behaviours:
  - name: Wander
    reactive: maybe
    period: "0.1"
    duration_estimate: [1]
    inputs: {name: x}
    incompatible: Collide
  - name: [Collide]
  - Turn
representations:
  - name: Pose
    fields: [{name: x, type: double, description: {a: 1}}]
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 8u) << t;
  expectAll(
      l, {
             "m.yaml:3:15: error: 'reactive' must be true or false, found 'maybe'",
             "m.yaml:4:13: error: 'period' must be a number of seconds, found the string '0.1'",
             "m.yaml:5:24: error: 'duration_estimate' must be a number of seconds, found a list",
             "m.yaml:6:13: error: 'inputs' must be a list ('- ...' lines or [a, b]), found a map",
             "m.yaml:7:19: error: 'incompatible' must be a list ('- ...' lines or [a, b]), found "
             "'Collide'",
             "m.yaml:8:11: error: 'name' must be text, found a list",
             "m.yaml:9:5: error: a behaviour must be a map of keys (such as 'name: ...'), found "
             "'Turn'",
             "m.yaml:12:51: error: 'description' must be text, found a map",
         });
  EXPECT_EQ(l.catalog.findBehaviour("Wander"), nullptr);  // entries with problems are left out
  EXPECT_EQ(l.catalog.findRepresentation("Pose"), nullptr);
}

TEST(CatalogFileError, MissingRequiredKeys) {
  Loaded l(R"(representations:
  - {name: Pose, fields: [{name: x, unit: m}, {type: int}]}
  - role: sensor
behaviours:
  - description: nameless
    inputs: [{type: Pose}]
    params: [{kinds: [number]}]
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 5u) << t;
  expectAll(l, {
                   "m.yaml:2:47: error: a field needs a 'name'",
                   "m.yaml:3:5: error: a representation needs a 'name'",
                   "m.yaml:5:5: error: a behaviour needs a 'name'",
                   "m.yaml:6:14: error: an input needs a 'name'",
                   "m.yaml:7:14: error: a parameter needs a 'name'",
               });
}

TEST(CatalogFileError, DuplicateNames) {
  Loaded l(R"(representations:
  - {name: Pose}
  - {name: Pose}
  - {name: R_Pose}
behaviours:
  - {name: GoToTarget}
  - {name: GoToTarget}
  - {name: B_GoToTargetBehaviour}
  - {name: Turn, name: Turn}
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 5u) << t;
  expectAll(
      l, {
             "m.yaml:3:12: error: representation 'Pose' is declared twice",
             "m.yaml:2:12: note: first declared here",
             "m.yaml:4:12: error: representation 'R_Pose' cannot be told apart from 'Pose'",
             "m.yaml:7:12: error: behaviour 'GoToTarget' is declared twice",
             "m.yaml:8:12: error: behaviour 'B_GoToTargetBehaviour' cannot be told apart from "
             "'GoToTarget' (spaces, case, '_', a 'B_' prefix and a 'Behaviour' suffix are ignored",
             "m.yaml:6:12: note: 'GoToTarget' is declared here",
             "m.yaml:9:18: error: key 'name' appears twice in a behaviour",
             "m.yaml:9:6: note: first given here",
         });
  EXPECT_EQ(l.catalog.representations().size(), 1u);
  EXPECT_EQ(l.catalog.behaviours().size(), 1u);
}

TEST(CatalogFileError, ClashesWithTheCatalogAlreadyThere) {
  Catalog base;
  base.addBehaviour(behaviour("GoToTarget"));
  base.addRepresentation(representation("Pose"));
  Loaded l(
      "behaviours: [{name: B_GoToTargetBehaviour}, {name: GoToTarget}]\n"
      "representations: [{name: R_Pose}]\n",
      Loaded::kManifest, base);
  EXPECT_FALSE(l.ok);
  EXPECT_EQ(l.diags.errorCount(), 2u) << l.text();
  EXPECT_NE(l.text().find("m.yaml:1:21: error: behaviour 'B_GoToTargetBehaviour' cannot be told "
                          "apart from 'GoToTarget', already in the catalog"),
            std::string::npos)
      << l.text();
  EXPECT_NE(l.text().find("m.yaml:2:26: error: representation 'R_Pose' cannot be told apart"),
            std::string::npos)
      << l.text();
  EXPECT_EQ(l.catalog.behaviours().size(), 1u);  // GoToTarget itself replaced, not added
}

TEST(CatalogFileError, UnknownEnumValues) {
  Loaded l(R"(representations:
  - {name: Pose, role: sensr, fields: [{name: x, type: float}]}
behaviours:
  - name: Wander
    termination: continous
    start_mode: later
    inputs: [{name: d}]
    params: [{name: d, kinds: [numbr, 3]}]
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 6u) << t;
  expectAll(
      l, {
             "m.yaml:2:24: error: unknown role 'sensr'; did you mean 'sensor'?",
             "m.yaml:2:56: error: unknown type 'float' (one of 'bool', 'int', 'double', 'string')",
             "m.yaml:5:18: error: unknown termination 'continous'; did you mean 'continuous'?",
             "m.yaml:6:17: error: unknown start_mode 'later' (one of 'immediate', 'on_trigger')",
             "m.yaml:8:32: error: unknown kind 'numbr'; did you mean 'number'?",
             "m.yaml:8:39: error: unknown kind '3' (kinds: 'representation', 'number', 'symbol')",
         });
}

TEST(CatalogFileError, ParameterSlotThatIsNotAnInput) {
  Loaded l(R"(behaviours:
  - name: Turn
    inputs: [{name: angle}]
    outputs: [{name: locomotor}]
    params:
      - {name: to, slot: locomotor}
      - {name: by, slot: angel}
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 2u) << t;
  EXPECT_NE(t.find("m.yaml:6:26: error: behaviour 'Turn': parameter 'to' binds input slot "
                   "'locomotor', which is not declared ('locomotor' is an output; a parameter "
                   "binds an input)"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("m.yaml:7:26: error: behaviour 'Turn': parameter 'by' binds input slot "
                   "'angel', which is not declared; did you mean 'angle'?"),
            std::string::npos)
      << t;
}

// BehaviourManifest::validate()'s findings, each at the entry it is about.
TEST(CatalogFileError, ManifestValidation) {
  Loaded l(R"(behaviours:
  - name: Collide
    reactive: true
    outputs:
      - {name: locomotor, trigger: true}
  - name: Tick
    period: -0.1
    duration_estimate: -1
  - name: Twice
    inputs: [{name: a}, {name: a}]
    params: [{name: p, slot: a, default: 1, kinds: [symbol]}, {name: p, slot: a}]
  - {name: Now, instant: true, termination: continuous}
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  expectAll(
      l, {
             "m.yaml:5:27: error: behaviour 'Collide': output slot 'locomotor' cannot be a trigger",
             "m.yaml:3:5: error: behaviour 'Collide': a reactive, terminating behaviour must start "
             "on a trigger",
             "m.yaml:7:13: error: behaviour 'Tick': the period must be positive",
             "m.yaml:8:24: error: behaviour 'Tick': the duration estimate is negative",
             "m.yaml:10:25: error: behaviour 'Twice': input slot 'a' is declared twice",
             "m.yaml:11:63: error: behaviour 'Twice': parameter 'p' is declared twice",
             "m.yaml:11:79: error: behaviour 'Twice': input slot 'a' is bound by two parameters",
             "m.yaml:11:33: error: behaviour 'Twice': parameter 'p' has a default number but does "
             "not accept numbers",
             "m.yaml:12:17: error: behaviour 'Now': an instant behaviour must be terminating",
         });
  EXPECT_EQ(l.diags.errorCount(), 9u) << t;
  EXPECT_TRUE(l.catalog.behaviours().empty());
}

TEST(CatalogFileError, Units) {
  Loaded l(R"(representations:
  - name: Pose
    fields:
      - {name: x, type: double, unit: cm}
      - {name: y, type: double, unit: metre}
      - {name: seen, type: bool, unit: s}
behaviours:
  - name: Turn
    inputs: [{name: angle}]
    params: [{name: angle, unit: degs}]
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 4u) << t;
  expectAll(l, {
                   "m.yaml:4:39: error: a field's unit is the SI unit its value is stored in: 'cm' "
                   "measures length, write 'm'",
                   "m.yaml:5:39: error: unknown unit 'metre' (units: 'm', 'cm',",
                   "m.yaml:6:40: error: a bool field cannot have a unit",
                   "m.yaml:10:34: error: unknown unit 'degs'; did you mean 'deg'?",
               });
}

TEST(CatalogFileError, References) {
  Loaded l(R"(default_behaviour: Wandr
representations:
  - {name: ProximitySensor, type: Proximity}
  - {name: Locomotor}
behaviours:
  - name: Wander
    inputs:
      - {name: proximity, type: Proximity, default: ProximitySenser}
      - {name: speed, type: Speed, default: Locomotor}
      - {name: distance, type: Proximity}
    params: [{name: distance}]
    incompatible: [Colide]
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 4u) << t;
  expectAll(
      l, {
             "m.yaml:8:53: error: the default of input 'proximity' of 'Wander' is "
             "'ProximitySenser', which is not a representation of the catalog; did you mean "
             "'ProximitySensor'?",
             "m.yaml:9:45: error: the default of 'speed' of 'Wander' is 'Locomotor', a "
             "'Locomotor', but the slot needs a 'Speed'",
             "m.yaml:4:12: note: 'Locomotor' is declared here",
             "m.yaml:11:14: error: parameter 'distance' of 'Wander' accepts numbers, which are "
             "representations of type 'number', but its slot 'distance' needs a 'Proximity'",
             // Another package may provide it: a warning only.
             "m.yaml:12:20: warning: 'Wander' is incompatible with 'Colide', which is not a "
             "behaviour of the catalog",
             "m.yaml:1:20: error: the default behaviour 'Wandr' is not a behaviour of the catalog; "
             "did you mean 'Wander'?",
         });
}

TEST(CatalogFileError, UnknownIncompatibleIsOnlyAWarning) {
  Loaded l("behaviours:\n  - {name: Collide, incompatible: [Wander]}\n");
  EXPECT_TRUE(l.ok);
  ASSERT_EQ(l.diags.all().size(), 1u);
  EXPECT_EQ(l.diags.all()[0].severity, Severity::Warning);
  EXPECT_NE(l.catalog.findBehaviour("Collide"), nullptr);
}

TEST(CatalogFileError, OnTriggerWithoutTriggerWarns) {
  Loaded l("behaviours:\n  - {name: Wander, start_mode: on_trigger}\n");
  EXPECT_TRUE(l.ok);
  EXPECT_NE(l.text().find("m.yaml:2:32: warning: behaviour 'Wander' starts on a trigger but has "
                          "no trigger input, so it never starts"),
            std::string::npos)
      << l.text();
}

TEST(CatalogFileError, NamesAMissionCannotWrite) {
  Loaded l(R"(representations:
  - {name: "current target"}
  - {name: start}
behaviours:
  - {name: 3D}
  - {name: ""}
)");
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  EXPECT_EQ(l.diags.errorCount(), 4u) << t;
  expectAll(l, {
                   "m.yaml:2:12: error: 'current target' is not a name a mission can write",
                   "m.yaml:3:12: error: 'start' is a keyword of the mission language",
                   "m.yaml:5:12: error: '3D' is not a name a mission can write",
                   "m.yaml:6:12: error: 'name' must not be empty",
               });
  // A quoted scalar is underlined with its quotes.
  EXPECT_NE(t.find("          ^~~~~~~~~~~~~~~~\n"), std::string::npos) << t;
}

TEST(CatalogFileError, FileShape) {
  Loaded list("- {name: Wander}\n");
  EXPECT_ONE_ERROR(list, "m.yaml:1:1", "a manifest file must be a map of keys");
  Loaded two("behaviours: []\n---\nbehaviours: []\n");
  EXPECT_ONE_ERROR(two, "m.yaml:2:1", "a manifest file holds one YAML document");
  // yaml-cpp 0.7 alone would hang on this one.
  Loaded comma("  ,\n");
  EXPECT_ONE_ERROR(comma, "m.yaml:1:3", "invalid YAML: unexpected ','");
  Loaded late_comma("---\n,\n");
  EXPECT_ONE_ERROR(late_comma, "m.yaml:2:1", "invalid YAML: unexpected ','");
  std::string line = "#" + std::string(1022, ' ') + "\n";
  std::string huge;
  while (huge.size() <= (16u << 20)) huge += line;
  Loaded big(huge);
  EXPECT_ONE_ERROR(big, "m.yaml:1:1", "the manifest file is too large");
  Loaded scalar("symbols: 3\n", Loaded::kSymbols);
  EXPECT_ONE_ERROR(scalar, "s.yaml:1:10", "'symbols' must be a list");
}

// Aliases can make a small file name a big list many times over.
TEST(CatalogFileError, AliasesCannotBlowUpTheReader) {
  std::string text = "behaviours:\n  - &b {name: B, inputs: [";
  for (int i = 0; i < 1000; ++i) text += (i ? ", {name: i" : "{name: i") + std::to_string(i) + "}";
  text += "]}\n";
  for (int i = 0; i < 1000; ++i) text += "  - *b\n";
  SourceFile src("m.yaml", text);
  Diagnostics diags(src, 100000);
  Catalog c;
  EXPECT_FALSE(loadManifestFile(src, c, diags));
  EXPECT_NE(diags.rendered().find("error: the file is too complex"), std::string::npos);
  EXPECT_LT(diags.errorCount(), 1000u);
}

TEST(CatalogFileError, EveryProblemInOneRun) {
  Loaded l(R"(behaviours:
  - {name: A, termination: sometimes}
  - {name: B, period: soon}
  - {name: C, inputs: [{name: x, trigger: yes}]}
  - {name: D, termination: contnuous, params: [{name: p}]}
  - {name: E, reactive: true, termination: bad}
)");
  expectAll(l, {
                   "m.yaml:2:28: error: unknown termination 'sometimes' (one of 'terminating', "
                   "'continuous')",
                   "m.yaml:3:23: error: 'period' must be a number of seconds, found 'soon'",
                   "m.yaml:4:43: error: 'trigger' must be true or false, found 'yes'",
                   // A wrong key does not hide an independent problem of the same behaviour...
                   "m.yaml:5:28: error: unknown termination 'contnuous'; did you mean "
                   "'continuous'?",
                   "m.yaml:5:55: error: behaviour 'D': parameter 'p' binds input slot 'p', which "
                   "is not declared",
                   "m.yaml:6:44: error: unknown termination 'bad'",
               });
  // ... but what validate() would say about the default that stands in for
  // E's termination is not told.
  EXPECT_EQ(l.diags.errorCount(), 6u) << l.text();
}

// An entry with a problem is left out of the catalog, but its other
// problems still show, and references to it are not reported as unknown.
TEST(CatalogFileError, BrokenEntriesAreStillChecked) {
  Loaded l(R"(representations:
  - {name: ProximitySensor, type: Proximity, role: sensr}
behaviours:
  - name: MaintainSafeDistance
    termination: continous
    inputs:
      - {name: proximity, type: Proximity, default: ProximitySensor, trigger: true}
      - {name: range, type: Proximity, default: ProximitySenser}
    params:
      - {name: distance, unit: cm, default: 10}
)");
  expectAll(l, {
                   "m.yaml:2:52: error: unknown role 'sensr'; did you mean 'sensor'?",
                   "m.yaml:5:18: error: unknown termination 'continous'; did you mean "
                   "'continuous'?",
                   "m.yaml:10:16: error: behaviour 'MaintainSafeDistance': parameter 'distance' "
                   "binds input slot 'distance', which is not declared",
                   "m.yaml:8:49: error: the default of input 'range' of 'MaintainSafeDistance' is "
                   "'ProximitySenser', which is not a representation of the catalog; did you mean "
                   "'ProximitySensor'?",
               });
  EXPECT_EQ(l.diags.errorCount(), 4u) << l.text();
  EXPECT_TRUE(l.catalog.behaviours().empty());
  EXPECT_TRUE(l.catalog.representations().empty());
}

TEST(CatalogFileError, NeverThrows) {
  for (const char* text :
       {"\xff\xfe\x00", "[", "{", "a: &x *x", "? [a]\n: b\n", "behaviours: [[[[[[[[[[]]]]]]]]]]",
        "behaviours:\n  - {? [a]: b}\n", "!!binary AAAA", "behaviours: [{name: !!int x}]",
        "behaviours: [{name: X, period: 1e400}]", "behaviours: [{name: X, period: 1e300}]",
        "symbols: [{name: X, number: .nan}]"}) {
    EXPECT_NO_THROW({
      Loaded m(text);
      Loaded s(text, Loaded::kSymbols);
      (void)m.text();
      (void)s.text();
    }) << text;
  }
  std::string deep(100000, '[');
  EXPECT_NO_THROW(Loaded(deep).text());
}

// --- Symbol files -----------------------------------------------------------------

Catalog withRepresentations() {
  Catalog c;
  c.addRepresentation(representation("ProximitySensor",
                                     {{"min_range", "double", "m", ""}, {"ok", "bool", "", ""}}));
  c.addRepresentation(representation("TargetList", {{"red", "string", "", ""}}));
  return c;
}

TEST(CatalogSymbols, Kinds) {
  Loaded l(R"(symbols:
  - {name: TARGETS, representation: R_TargetList, description: all of them}
  - {name: RED, representation: TargetList, field: red}
  - {name: NEAR, representation: ProximitySensor, field: min_range}
  - {name: NEAR_CM, representation: ProximitySensor, field: min_range, unit: cm}
  - {name: V1, number: 3.5, unit: m}
  - {name: V2, number: -2}
)",
           Loaded::kSymbols, withRepresentations());
  ASSERT_TRUE(l.ok) << l.text();
  const Catalog& c = l.catalog;
  EXPECT_EQ(c.findSymbol("TARGETS")->kind, SymbolInfo::Kind::Representation);
  EXPECT_EQ(c.findSymbol("TARGETS")->representation, "TargetList");  // as declared
  EXPECT_EQ(c.findSymbol("TARGETS")->description, "all of them");
  EXPECT_EQ(c.findSymbol("RED")->kind, SymbolInfo::Kind::Field);
  EXPECT_EQ(c.findSymbol("NEAR")->unit, "m");  // the field's
  EXPECT_EQ(c.findSymbol("NEAR_CM")->unit, "cm");
  EXPECT_EQ(c.findSymbol("V1")->kind, SymbolInfo::Kind::Number);
  EXPECT_EQ(c.findSymbol("V1")->number, 3.5);
  EXPECT_EQ(c.findSymbol("V1")->unit, "m");
  EXPECT_EQ(c.findSymbol("V2")->number, -2);
  EXPECT_EQ(c.findSymbol("V2")->unit, "");
  EXPECT_EQ(l.src.lineCol(c.findSymbol("V2")->where.begin).line, 7u);
}

TEST(CatalogSymbols, Errors) {
  Loaded l(R"(symbols:
  - {name: A, representation: TargetLst}
  - {name: B, representation: ProximitySensor, field: min_rang}
  - {name: C, representation: ProximitySensor, field: min_range, unit: s}
  - {name: D, representation: ProximitySensor, field: ok, unit: m}
  - {name: E, representation: TargetList, unit: m}
  - {name: F, number: 1, representation: TargetList}
  - {name: G, number: one}
  - {name: H, number: 1, unit: furlong}
  - {name: I}
  - {name: A, number: 2}
  - {name: J, field: red}
)",
           Loaded::kSymbols, withRepresentations());
  EXPECT_FALSE(l.ok);
  const std::string t = l.text();
  expectAll(
      l,
      {
          "s.yaml:2:31: error: unknown representation 'TargetLst'; did you mean 'TargetList'?",
          "s.yaml:3:55: error: representation 'ProximitySensor' has no field 'min_rang'; did "
          "you mean 'min_range'?",
          "s.yaml:4:72: error: unit 's' measures time, but field 'ProximitySensor.min_range' is "
          "in m (a length)",
          "s.yaml:5:65: error: unit 'm' measures length, but field 'ProximitySensor.ok' has no "
          "unit",
          "s.yaml:6:43: error: a symbol that stands for a whole representation has no unit",
          "s.yaml:7:26: error: a symbol is a number or names a representation, not both",
          "s.yaml:8:23: error: 'number' must be a number, found 'one'",
          "s.yaml:9:32: error: unknown unit 'furlong'",
          "s.yaml:10:5: error: a symbol needs a 'representation' (with an optional 'field') or a "
          "'number'",
          "s.yaml:11:12: error: symbol 'A' is declared twice",
          "s.yaml:2:12: note: first declared here",
          "s.yaml:12:15: error: a field symbol needs a 'representation'",
      });
  EXPECT_EQ(l.diags.errorCount(), 11u) << t;
  EXPECT_TRUE(l.catalog.symbols().empty());
}

// Read before any manifest, references cannot be checked and are kept as written.
TEST(CatalogSymbols, WithoutRepresentationsReferencesAreNotChecked) {
  Loaded l(
      "symbols:\n  - {name: RED, representation: TargetLst, field: red}\n"
      "  - {name: X, representation: T, field: f, unit: cm}\n",
      Loaded::kSymbols);
  ASSERT_TRUE(l.ok) << l.text();
  EXPECT_EQ(l.catalog.findSymbol("RED")->representation, "TargetLst");
  EXPECT_EQ(l.catalog.findSymbol("RED")->unit, "");
  EXPECT_EQ(l.catalog.findSymbol("X")->unit, "cm");
}

}  // namespace
}  // namespace sstar::mission
