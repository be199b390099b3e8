// Network files (network_file.h): the shipped figure 10 and 11 networks
// against the robot's catalog, every key, and every kind of error with
// where it is.
#include "sstar_mission/network_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sstar_core/registry.h"
#include "sstar_mission/robot.h"
#include "sstar_mission/targets.h"

namespace sstar::mission {
namespace {

const std::string kNetworks = SSTAR_MISSION_DIR "/networks/";

const Catalog& robotCatalog() {
  static const Catalog catalog = [] {
    static BehaviourRegistry registry;
    robot::registerRobotBehaviours(registry);
    robot::registerTargetBehaviours(registry);
    Catalog c = Catalog::fromRegistry(registry);
    robot::addRobotToCatalog(c);
    robot::addTargetsToCatalog(c, robot::targetFieldTargets());
    return c;
  }();
  return catalog;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Loaded {
  bool ok = false;
  NetworkFile file;
  std::string rendered;
};

Loaded load(const std::string& text, const std::string& name = "t.network.yaml") {
  SourceFile src(name, text);
  Diagnostics diags(src);
  Loaded l;
  l.ok = loadNetworkFile(src, robotCatalog(), l.file, diags);
  l.rendered = diags.rendered();
  return l;
}

/// The first error, as `line:col: error: message`.
std::string firstError(const std::string& text) {
  SourceFile src("t.network.yaml", text);
  Diagnostics diags(src);
  NetworkFile out;
  EXPECT_FALSE(loadNetworkFile(src, robotCatalog(), out, diags));
  if (diags.all().empty()) return "";
  const Diagnostic& d = diags.all().front();
  const LineCol lc = src.lineCol(d.span.begin);
  return std::to_string(lc.line) + ":" + std::to_string(lc.column) + ": " + d.message;
}

const std::string kHead = "version: 1\ninstances:\n";

TEST(NetworkFile, Figure10LoadsAsReactiveInstancesThatStartOnTriggers) {
  Loaded l = load(readFile(kNetworks + "target_tracking_fig10.network.yaml"));
  ASSERT_TRUE(l.ok) << l.rendered;
  EXPECT_EQ(l.file.name, "target_tracking_fig10");
  const auto& in = l.file.plan.instances;
  ASSERT_EQ(in.size(), 5u);
  const char* order[] = {"SelectCurrentTarget", "ScanForTarget", "TrackTarget", "GoToTarget",
                         "UpdateTargetList"};
  for (size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ(in[k].behaviour, order[k]);
    EXPECT_EQ(in[k].id, order[k]);  // ids default to the behaviour's name
    EXPECT_EQ(in[k].role, PlanInstance::Role::Mission);
    EXPECT_EQ(in[k].reactive, std::optional<bool>(true));
    EXPECT_EQ(in[k].start_mode, std::optional<StartMode>(StartMode::OnTrigger));
  }
  // GoToTarget's distance: 1 m (its parameters: target, distance, speed).
  ASSERT_EQ(in[3].arguments.size(), 3u);
  EXPECT_FALSE(in[3].arguments[0]);
  ASSERT_TRUE(in[3].arguments[1] && in[3].arguments[1]->number);
  EXPECT_DOUBLE_EQ(*in[3].arguments[1]->number, 1.0);
  EXPECT_TRUE(l.file.plan.rules.empty());
  EXPECT_EQ(l.file.initialise, (std::vector<std::string>{"CurrentTarget", "TargetList"}));
  ASSERT_TRUE(l.file.until);
  EXPECT_EQ(exprText(*l.file.until), "TargetList.analysed == TargetList.count");
  EXPECT_EQ(l.file.plan.representations, (std::vector<std::string>{"CurrentTarget", "TargetList"}));
}

TEST(NetworkFile, Figure11AddsCollide) {
  Loaded l = load(readFile(kNetworks + "target_tracking_fig11.network.yaml"));
  ASSERT_TRUE(l.ok) << l.rendered;
  ASSERT_EQ(l.file.plan.instances.size(), 6u);
  EXPECT_EQ(l.file.plan.instances.back().behaviour, "Collide");
}

TEST(NetworkFile, EveryKey) {
  Loaded l = load(
      "version: 1\nname: n\ndescription: what it is\n"
      "instances:\n"
      "  - {behaviour: B_GoToTargetBehaviour, id: go/1, arguments: {target: RED_TARGET, "
      "distance: 150 cm, speed: 0.2}, reactive: false, start: immediate, period: 0.25}\n"
      "  - {behaviour: go to target}\n"
      "  - {behaviour: GoToTarget}\n"
      "  - {behaviour: TurnCamera, arguments: {angle: 90 deg}}\n"
      "until: \"TargetList.analysed >= 1 && !(CurrentTarget.acquired == 1) || MIN_PROXIMITY < 0.2\"\n");
  ASSERT_TRUE(l.ok) << l.rendered;
  EXPECT_EQ(l.file.description, "what it is");
  const auto& in = l.file.plan.instances;
  ASSERT_EQ(in.size(), 4u);
  EXPECT_EQ(in[0].id, "go/1");
  EXPECT_EQ(in[0].behaviour, "GoToTarget");
  EXPECT_EQ(in[0].reactive, std::optional<bool>(false));
  EXPECT_EQ(in[0].start_mode, std::optional<StartMode>(StartMode::Immediate));
  EXPECT_EQ(in[0].period, std::optional<double>(0.25));
  ASSERT_TRUE(in[0].arguments[0]);
  EXPECT_EQ(in[0].arguments[0]->representation, "TargetList");
  EXPECT_EQ(in[0].arguments[0]->field, "red");
  EXPECT_DOUBLE_EQ(*in[0].arguments[1]->number, 1.5);  // in m
  EXPECT_DOUBLE_EQ(*in[0].arguments[2]->number, 0.2);
  // Repeats get #2, #3 (the first keeps the name).
  EXPECT_EQ(in[1].id, "GoToTarget");
  EXPECT_EQ(in[2].id, "GoToTarget#2");
  ASSERT_TRUE(in[3].arguments[0] && in[3].arguments[0]->number);
  EXPECT_NEAR(*in[3].arguments[0]->number, M_PI / 2, 1e-12);  // in rad
  ASSERT_TRUE(l.file.until);
  EXPECT_EQ(l.file.until->op, ir::Expr::Op::Or);
  EXPECT_EQ(exprText(*l.file.until),
            "TargetList.analysed >= 1 && !(CurrentTarget.acquired == 1) || MIN_PROXIMITY < 0.2");
  EXPECT_TRUE(load(kHead + "  - {behaviour: Wait, arguments: {duration: 2}}\n").ok);
}

TEST(NetworkFile, ErrorsSayWhereAndWhat) {
  EXPECT_EQ(firstError(""), "1:1: the network file is empty: it needs 'instances'");
  EXPECT_EQ(firstError("version: 1\n"), "1:1: a network file needs a 'instances'");
  EXPECT_EQ(firstError("version: 2\ninstances: [{behaviour: Wait}]\n"),
            "1:10: this executive reads network files of version 1");
  EXPECT_EQ(firstError("version: 1\ninstance: []\n"),
            "2:1: unknown key 'instance' in a network file; did you mean 'instances'?");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: GoToTarge}\n"),
            "3:17: unknown behaviour 'GoToTarge'; did you mean 'GoToTarget'?");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: GoToTarget, arguments: {distanse: 1}}\n"),
            "3:41: unknown key 'distanse' in the arguments of 'GoToTarget'; did you mean "
            "'distance'?");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: GoToTarget, arguments: {distance: 2 s}}\n"),
            "3:51: parameter 'distance' of 'GoToTarget': a length is expected here (in 'm'), not a "
            "time in 's'");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: GoToTarget, arguments: {target: PURPLE_TARGET}}\n"),
            "3:49: parameter 'target' of 'GoToTarget' takes a symbol or a representation; "
            "'PURPLE_TARGET' is none");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: GoToTarget, arguments: {target: 3}}\n"),
            "3:49: parameter 'target' of 'GoToTarget' takes a representation or a symbol, not a "
            "number");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: Wait, id: a}\n  - {behaviour: Wait, id: a}\n"),
            "4:27: instance id 'a' is given twice");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: Wait, id: 'a b'}\n"),
            "3:27: an instance id is 1 to 256 letters, digits and '_', '#', '.', '/', '-'");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: Wait, period: 0}\n"),
            "3:31: 'period' must be more than 0 and at most 86400 s");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: Wait, start: soon}\n"),
            "3:30: unknown start 'soon' (one of 'on_trigger', 'immediate')");
  EXPECT_EQ(firstError(kHead + "  - {behaviour: Wait, start: immediate}\n"),
            "3:30: 'Wait' ends by itself: armed again at once after each end ('reactive: true', "
            "'start: immediate'), it would restart the moment it ends; start it 'on_trigger' or "
            "make it 'reactive: false'");
  EXPECT_EQ(firstError("version: 1\ninstances: []\n"), "2:12: 'instances' lists no instance");
  EXPECT_EQ(firstError("version: 1\ninstances: [{behaviour: Wait}]\ninitialise: [Targets]\n"),
            "3:14: 'Targets' is no representation of this robot");
  EXPECT_EQ(firstError("version: 1\ninstances: [{behaviour: Wait}]\nuntil: [a]\n"),
            "3:8: 'until' must be a condition written as text, found a list");
  EXPECT_EQ(firstError("version: 1\ninstances: [{behaviour: Wait: x}\n").substr(0, 20),
            "2:29: invalid YAML: ");
}

TEST(NetworkFile, UntilErrorsPointIntoTheCondition) {
  const std::string head = "version: 1\ninstances: [{behaviour: Wait}]\nuntil: ";
  EXPECT_EQ(firstError(head + "TargetList.analysed = 3\n"),
            "3:28: expected a comparison (==, !=, <, <=, >, >=) after 'TargetList.analysed' in "
            "'until'");
  EXPECT_EQ(firstError(head + "TargetList.analysd == 3\n"),
            "3:19: 'TargetList' has no field 'analysd'; did you mean 'analysed'?");
  EXPECT_EQ(firstError(head + "\"TargetLst.count == 3\"\n"),
            "3:9: 'TargetLst' is no representation of this robot; did you mean 'TargetList'?");
  EXPECT_EQ(firstError(head + "(TargetList.count == 3\n"),
            "3:8: this '(' in 'until' is not closed");
  EXPECT_EQ(firstError(head + "TargetList.count == 3 )\n"), "3:30: unexpected ')' in 'until'");
  EXPECT_EQ(firstError(head + "TargetList.count == 1e\n"), "3:28: '1e' is not a number");
  EXPECT_EQ(firstError(head + "TargetList.count ==\n"), "3:27: 'until' ends where a value should be");
  EXPECT_EQ(firstError(head + "''\n"),
            "3:9: 'until' is empty: write a condition such as 'TargetList.analysed == "
            "TargetList.count'");
  // Deep nesting is an error, not a crash.
  EXPECT_EQ(firstError(head + std::string(300, '(') + "\n").substr(0, 40),
            "3:108: 'until' is nested too deeply (mor");
}

// Hostile input: arbitrary bytes, aliases that expand, huge lists.
TEST(NetworkFile, HostileInputIsAnErrorNotACrash) {
  std::string bomb = "a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'j'; ++c) {
    bomb += std::string(1, c) + ": &" + c + " [*" + static_cast<char>(c - 1);
    for (int k = 0; k < 9; ++k) bomb += ", *" + std::string(1, static_cast<char>(c - 1));
    bomb += "]\n";
  }
  bomb += "instances: [*j]\n";
  EXPECT_FALSE(load(bomb).ok);
  EXPECT_FALSE(load(std::string("\0\xff\x01{[", 5)).ok);
  EXPECT_FALSE(load(kHead + "  - behaviour: [Wait]\n").ok);
  EXPECT_FALSE(load(kHead + "  - 42\n").ok);
  std::string many = kHead;
  for (int k = 0; k < 10001; ++k) many += "  - {behaviour: Wait}\n";
  Loaded l = load(many);
  EXPECT_FALSE(l.ok);
  EXPECT_NE(l.rendered.find("too many instances"), std::string::npos);
}

}  // namespace
}  // namespace sstar::mission
