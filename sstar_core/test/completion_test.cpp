// The complete-network closure (thesis 5.3, 5.5.4): the collision sensor
// brings in Collide, which then inhibits GoToTarget in the mission.
#include "sstar_core/completion.h"

#include "target_tracking.h"
#include "test_support.h"

namespace sstar_test {
namespace {

TEST(Completion, SensorsBringInTheirReactiveBehaviours) {
  BehaviourRegistry r;
  sstar_examples::registerTargetTracking(r);
  auto c = completeNetwork(r, {"CollisionSensor", "Locomotor"}, {"GoToTarget", "TrackTarget"});
  EXPECT_TRUE(c.unknown.empty());
  auto has = [&](const std::string& b) {
    return std::find(c.supporting.begin(), c.supporting.end(), b) != c.supporting.end();
  };
  EXPECT_TRUE(has("Collide"));
  // Reactive behaviours connected through the mission's representations.
  EXPECT_TRUE(has("ScanForTarget"));
  EXPECT_TRUE(has("UpdateTargetList"));
  EXPECT_TRUE(has("SelectCurrentTarget"));
  EXPECT_FALSE(has("GoToTarget"));  // named by the mission, not supporting
  // Wander is not reactive: only a mission (or the controller) places it.
  EXPECT_FALSE(has("Wander"));
  for (const char* rep :
       {"CollisionSensor", "Locomotor", "CurrentTarget", "StereoCameraImage", "TargetList"}) {
    EXPECT_TRUE(std::binary_search(c.representations.begin(), c.representations.end(), rep)) << rep;
  }
}

// A reactive behaviour that is not `enumerated` is never added on its own,
// however connected: only a mission that names it runs it.
TEST(Completion, ANotEnumeratedReactiveBehaviourIsNotAdded) {
  BehaviourManifest avoid;
  avoid.name = "Avoid";
  avoid.reactive = true;
  avoid.start_mode = StartMode::OnTrigger;
  avoid.inputs = {SlotSpec{"sonar", "", "Sonar", true, ""}};
  BehaviourManifest same = avoid;
  same.name = "AvoidToo";
  same.enumerated = false;
  auto c = completeNetwork({&avoid, &same}, {"Sonar"}, {});
  EXPECT_EQ(c.supporting, (std::vector<std::string>{"Avoid"}));
}

TEST(Completion, NothingConnectedNothingAdded) {
  BehaviourRegistry r;
  sstar_examples::registerBumpAndTurn(r);
  auto c = completeNetwork(r, {"Sonar"}, {"NoSuchBehaviour"});
  EXPECT_TRUE(c.supporting.empty());
  EXPECT_EQ(c.unknown, (std::vector<std::string>{"NoSuchBehaviour"}));
  EXPECT_EQ(c.representations, (std::vector<std::string>{"Sonar"}));
}

}  // namespace
}  // namespace sstar_test
