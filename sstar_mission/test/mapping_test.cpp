// The occupancy map (mapping.h) on a manual clock: synthetic sonar readings
// at known odometry poses, through a real network with BuildMap armed as a
// supporting behaviour, and the executive's map option.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sstar_mission/executive.h"
#include "sstar_mission/mapping.h"
#include "sstar_mission/robot.h"

namespace {

using namespace sstar;
using namespace sstar::robot;

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHalfAngle = 0.2618;  // the S* rover's sonar: +-15 degrees

struct MapRig {
  explicit MapRig(MapOptions options = small()) {
    registerRobotBehaviours(registry);
    registerMapBehaviours(registry);
    NetworkOptions o;
    o.clock = clock;
    o.registry = &registry;
    o.workers = 2;
    net = std::make_unique<Network>(o);
    reps = addRobotRepresentations(*net);
    map = addMapRepresentation(*net, options);
    InstanceConfig c;
    c.id = "BuildMap";
    build = &net->addInstance("BuildMap", std::move(c));  // the executive's group 0
    net->start();
  }
  /// 20 x 20 m at 0.1 m, centred on the odometry origin.
  static MapOptions small() {
    MapOptions m;
    m.enabled = true;
    m.width = m.height = 200;
    return m;
  }
  static SonarMount mount(const std::string& name, double x, double y) {
    SonarMount s;
    s.name = name;
    s.x = x;
    s.y = y;
    s.half_angle = kHalfAngle;
    return s;
  }
  static RangeReading reading(const std::string& name, double bearing, double range) {
    RangeReading r;
    r.name = name;
    r.bearing = bearing;
    r.range = range;
    r.min_range = 0.1;
    r.max_range = 4.0;
    return r;
  }
  void pose(double x, double y, double theta) {
    Pose2D p;
    p.x = x;
    p.y = y;
    p.theta = theta;
    reps.pose->set(p, "odometry", clock->now());
  }
  /// The readings arrive (one ProximitySensor write) and the network settles.
  void sense(std::vector<RangeReading> readings) {
    Proximity p;
    p.readings = std::move(readings);
    reps.proximity->set(std::move(p), "sonar", clock->now());
    net->runFor(seconds(0.1));
  }
  double p(double x, double y) const {
    auto m = map->read();
    int i = 0, j = 0;
    if (!m->grid->cellOf(x, y, i, j)) ADD_FAILURE() << "(" << x << ", " << y << ") outside the grid";
    return m->grid->probability(i, j);
  }
  bool known(double x, double y) const {
    auto m = map->read();
    int i = 0, j = 0;
    if (!m->grid->cellOf(x, y, i, j)) ADD_FAILURE() << "(" << x << ", " << y << ") outside the grid";
    return m->grid->known(i, j);
  }
  uint64_t readings() const { return map->read()->readings; }
  void addMount(const SonarMount& s) {
    auto m = map->write("test", clock->now());
    m->setMount(s);
  }

  BehaviourRegistry registry;
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  std::unique_ptr<Network> net;
  RobotRepresentations reps;
  std::shared_ptr<TypedRepresentation<Map>> map;
  BehaviourInstance* build = nullptr;
};

TEST(MapOptions, TheGridIsCentredOnTheOdometryOriginByDefault) {
  MapOptions o;
  EXPECT_DOUBLE_EQ(o.originX(), -20.0);  // 400 cells of 0.1 m
  EXPECT_DOUBLE_EQ(o.originY(), -20.0);
  o.origin_x = 1.5;
  EXPECT_DOUBLE_EQ(o.originX(), 1.5);
  EXPECT_NO_THROW(o.validate());
  Network net;
  auto rep = addMapRepresentation(net, o);
  auto m = rep->read();
  ASSERT_TRUE(m->grid.has_value());
  EXPECT_EQ(m->grid->width(), 400);
  EXPECT_DOUBLE_EQ(m->grid->originX(), 1.5);
  EXPECT_DOUBLE_EQ(m->grid->originY(), -20.0);
  EXPECT_EQ(rep->field("resolution")->number(), 0.1);
  EXPECT_EQ(rep->field("width")->integer(), 400);
  EXPECT_EQ(rep->field("readings")->integer(), 0);
}

TEST(MapOptions, InvalidOptionsAreRefusedSayingWhat) {
  auto refused = [](MapOptions o, const std::string& what) {
    try {
      o.validate();
      ADD_FAILURE() << "accepted; expected: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  MapOptions o;
  o.width = 0;
  refused(o, "width and height");
  o = MapOptions();
  o.width = o.height = 65536;
  refused(o, "2^26");
  o = MapOptions();
  o.resolution = 0;
  refused(o, "resolution");
  o = MapOptions();
  o.min_travel = -1;
  refused(o, "min_travel");
  o = MapOptions();
  o.min_turn = std::nan("");
  refused(o, "min_turn");
  o = MapOptions();
  o.sonars = {MapRig::mount("", 0, 0)};
  refused(o, "needs a name");
  o.sonars = {MapRig::mount("s", 0, 0)};
  o.sonars[0].half_angle = 2;
  refused(o, "half-angle");
  o = MapOptions();
  o.sensor.hit = -1;
  refused(o, "hit");
}

TEST(MapBuild, AReturnMarksTheCellsAtItsRangeOccupiedAndThoseBeforeItFree) {
  MapOptions o = MapRig::small();
  o.sonars = {MapRig::mount("front", 0.15, 0)};
  MapRig rig(o);
  rig.pose(0, 0, 0);
  rig.sense({MapRig::reading("front", 0, 2.0)});
  EXPECT_EQ(rig.readings(), 1u);
  EXPECT_EQ(rig.build->state(), BehaviourState::Running);
  // From the sensor at (0.15, 0): the echo at 2.15 m, free space before it.
  EXPECT_GT(rig.p(2.15, 0), 0.6);
  EXPECT_GT(rig.p(2.15, 0.3), 0.6);  // the whole arc: the echo came from somewhere on it
  for (double x : {0.5, 1.0, 1.5, 1.9}) EXPECT_LT(rig.p(x, 0), 0.45) << x;
  // Outside the cone and beyond the echo nothing is known.
  EXPECT_FALSE(rig.known(-1.0, 0));
  EXPECT_FALSE(rig.known(1.0, 1.5));
  EXPECT_FALSE(rig.known(2.6, 0));
  EXPECT_EQ(rig.map->field("readings")->integer(), 1);
  EXPECT_GT(rig.map->field("cells_changed")->integer(), 50);
  EXPECT_TRUE(rig.net->exceptions().since(0).empty());
}

TEST(MapBuild, NoReturnClearsUpToTheMaximumRange) {
  MapOptions o = MapRig::small();
  o.sonars = {MapRig::mount("front", 0, 0)};
  MapRig rig(o);
  rig.pose(0, 0, 0);
  rig.sense({MapRig::reading("front", 0, kInf)});
  for (double x : {0.5, 2.0, 3.8}) EXPECT_LT(rig.p(x, 0), 0.45) << x;
  EXPECT_FALSE(rig.known(4.3, 0));
}

TEST(MapBuild, TheSensorsPoseIsTheOdometryPoseComposedWithItsMountAndBearing) {
  MapOptions o = MapRig::small();
  // The S* rover's sonar_0 (front) and sonar_2 (left), base_link = base_footprint in x, y.
  o.sonars = {MapRig::mount("sonar_0", 0.15, 0), MapRig::mount("sonar_2", -0.05, 0.15)};
  MapRig rig(o);
  rig.pose(3.0, 2.0, 90 * kDeg);  // facing +y
  rig.sense({MapRig::reading("sonar_0", 0, 1.5), MapRig::reading("sonar_2", 90 * kDeg, 1.0)});
  EXPECT_EQ(rig.readings(), 2u);
  // sonar_0 at (3, 2.15) looking along +y: the echo at y = 3.65.
  EXPECT_GT(rig.p(3.0, 3.65), 0.6);
  EXPECT_LT(rig.p(3.0, 3.0), 0.45);
  // sonar_2 at (2.85, 1.95) looking along -x: the echo at x = 1.85.
  EXPECT_GT(rig.p(1.85, 1.95), 0.6);
  EXPECT_LT(rig.p(2.4, 1.95), 0.45);
  EXPECT_FALSE(rig.known(3.0, 1.0));  // behind the rover: no sensor looks there
}

TEST(MapBuild, AReadingIsFoldedInAgainOnlyWhenItSaysSomethingNew) {
  MapOptions o = MapRig::small();
  o.sonars = {MapRig::mount("front", 0, 0), MapRig::mount("left", 0, 0)};
  MapRig rig(o);
  rig.pose(0, 0, 0);
  std::vector<RangeReading> r = {MapRig::reading("front", 0, 2.0),
                                 MapRig::reading("left", 90 * kDeg, 3.0)};
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 2u);
  // Standing still, the same ranges again (another sensor's message): nothing new.
  for (int k = 0; k < 5; ++k) rig.sense(r);
  EXPECT_EQ(rig.readings(), 2u);
  // Sonar noise below a cell: nothing new either.
  r[0].range = 2.04;
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 2u);
  // One sensor's range changes by a cell: that one is folded in.
  r[0].range = 1.5;
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 3u);
  // A return becomes none: folded in.
  r[1].range = kInf;
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 4u);
  // Moving less than min_travel (5 cm): nothing; more: both.
  rig.pose(0.03, 0, 0);
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 4u);
  rig.pose(0.06, 0, 0);
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 6u);
  // Turning 5 degrees: both again.
  rig.pose(0.06, 0, 6 * kDeg);
  rig.sense(r);
  EXPECT_EQ(rig.readings(), 8u);
}

TEST(MapBuild, AReadingWithoutAMountIsNotUsedUntilTheMountIsKnown) {
  MapRig rig;  // no mounts
  rig.pose(0, 0, 0);
  rig.sense({MapRig::reading("sonar_0", 0, 2.0)});
  EXPECT_EQ(rig.readings(), 0u);
  EXPECT_FALSE(rig.known(1.0, 0));
  EXPECT_EQ(rig.map->field("sonars")->integer(), 0);
  rig.addMount(MapRig::mount("sonar_0", 0.15, 0));  // what the node does once tf has it
  EXPECT_EQ(rig.map->field("sonars")->integer(), 1);
  rig.sense({MapRig::reading("sonar_0", 0, 2.0)});
  EXPECT_EQ(rig.readings(), 1u);
  EXPECT_GT(rig.p(2.15, 0), 0.6);
}

TEST(MapBuild, NothingIsFoldedInBeforeTheFirstOdometry) {
  MapOptions o = MapRig::small();
  o.sonars = {MapRig::mount("front", 0, 0)};
  MapRig rig(o);
  rig.sense({MapRig::reading("front", 0, 2.0)});
  EXPECT_EQ(rig.readings(), 0u);
  rig.pose(0, 0, 0);
  rig.sense({MapRig::reading("front", 0, 2.0)});
  EXPECT_EQ(rig.readings(), 1u);
}

TEST(MapBuild, AReadingTheGridRefusesIsReportedOnceAndSkipped) {
  MapOptions o = MapRig::small();
  o.sonars = {MapRig::mount("front", 0, 0), MapRig::mount("left", 0, 0)};
  MapRig rig(o);
  rig.pose(0, 0, 0);
  RangeReading bad = MapRig::reading("front", 0, 2.0);
  bad.max_range = 0;  // a sensor that reports no limits
  rig.sense({bad, MapRig::reading("left", 90 * kDeg, 1.0)});
  EXPECT_EQ(rig.readings(), 1u);  // the good one
  rig.pose(0.5, 0, 0);
  rig.sense({bad, MapRig::reading("left", 90 * kDeg, 1.0)});
  EXPECT_EQ(rig.readings(), 2u);
  const auto records = rig.net->exceptions().since(0);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].source, "BuildMap");
  EXPECT_NE(records[0].what.find("front"), std::string::npos) << records[0].what;
  EXPECT_EQ(rig.build->state(), BehaviourState::Running);  // goes on
}

TEST(MapBuild, DrivingAlongAWallMapsTheWallOccupiedAndThePathFree) {
  // A wall whose face is at y = 1.55 (a row of cell centres), the rover driving from x = 0 to 5
  // along y = 0 with a front and a left sonar; ranges from the cone's axis.
  MapOptions o = MapRig::small();
  o.sonars = {MapRig::mount("front", 0.15, 0), MapRig::mount("left", -0.05, 0.15)};
  MapRig rig(o);
  for (double x = 0; x <= 5.0 + 1e-9; x += 0.1) {
    rig.pose(x, 0, 0);
    const double left = 1.55 - 0.15;
    rig.sense({MapRig::reading("front", 0, kInf), MapRig::reading("left", 90 * kDeg, left)});
  }
  EXPECT_GT(rig.readings(), 60u);
  for (double x = 0.5; x <= 4.5; x += 0.5) {
    EXPECT_GT(rig.p(x, 1.55), 0.9) << "wall at x = " << x;
    // Near the sonar its cone is narrow: fewer readings cross a cell.
    EXPECT_LT(rig.p(x, 0.7), 0.35) << "between at x = " << x;
    EXPECT_LT(rig.p(x, 1.1), 0.2) << "between at x = " << x;
  }
  for (double x = 1.0; x <= 8.0; x += 1.0) EXPECT_LT(rig.p(x, 0), 0.2) << "path at x = " << x;
  EXPECT_FALSE(rig.known(2.0, 2.5));  // behind the wall
  // In nav_msgs/OccupancyGrid's convention.
  auto m = rig.map->read();
  const std::vector<int8_t> data = m->grid->data();
  int i = 0, j = 0;
  ASSERT_TRUE(m->grid->cellOf(2.0, 1.55, i, j));
  EXPECT_GT(data[static_cast<size_t>(j) * m->grid->width() + i], 90);
  ASSERT_TRUE(m->grid->cellOf(2.0, 2.5, i, j));
  EXPECT_EQ(data[static_cast<size_t>(j) * m->grid->width() + i], -1);
}

// --- the executive's option ----------------------------------------------------------

mission::ExecutiveOptions executiveOptions(BehaviourRegistry& registry,
                                           const std::shared_ptr<ManualClock>& clock) {
  registerRobotBehaviours(registry);
  registerMapBehaviours(registry);
  mission::ExecutiveOptions o;
  o.clock = clock;
  o.workers = 2;
  o.registry = &registry;
  return o;
}

TEST(MapExecutive, OffByDefault) {
  BehaviourRegistry registry;
  auto clock = std::make_shared<ManualClock>();
  mission::Executive exec(executiveOptions(registry, clock));
  EXPECT_EQ(exec.map(), nullptr);
  EXPECT_EQ(exec.network().representation(kMap), nullptr);
  EXPECT_EQ(exec.network().instance("executive/BuildMap"), nullptr);
  EXPECT_EQ(exec.catalog().findRepresentation(kMap), nullptr);
  // A mission naming BuildMap is rejected, saying why, before anything
  // changes: the robot has no Map.
  const mission::MissionReport r = exec.submit("m", "start build map() end");
  EXPECT_EQ(r.state, mission::MissionState::Rejected);
  EXPECT_NE(r.diagnostics_text.find("'BuildMap' needs representation 'Map', which this robot "
                                    "does not have"),
            std::string::npos)
      << r.diagnostics_text;
}

TEST(MapExecutive, EnabledTheMapIsBuiltBySupportingBehaviourInGroupZero) {
  BehaviourRegistry registry;
  auto clock = std::make_shared<ManualClock>();
  mission::ExecutiveOptions o = executiveOptions(registry, clock);
  o.map.enabled = true;
  o.map.width = o.map.height = 100;
  o.map.sonars = {MapRig::mount("front", 0, 0)};
  mission::Executive exec(std::move(o));
  ASSERT_NE(exec.map(), nullptr);
  EXPECT_EQ(exec.network().representation(kMap), exec.map());
  ASSERT_NE(exec.catalog().findRepresentation(kMap), nullptr);
  BehaviourInstance* build = exec.network().instance("executive/BuildMap");
  ASSERT_NE(build, nullptr);
  EXPECT_NE(std::find(exec.supporting().begin(), exec.supporting().end(), build),
            exec.supporting().end());
  EXPECT_EQ(build->state(), BehaviourState::Active);  // armed, waiting for the sonar

  // A mission replaced leaves it running, as every supporting behaviour.
  ASSERT_EQ(exec.submit("one", "start wait (10) end").state, mission::MissionState::Running);
  Pose2D p;
  exec.robot().pose->set(p, "odometry", clock->now());
  Proximity prox;
  prox.readings = {MapRig::reading("front", 0, 2.0)};
  exec.robot().proximity->set(prox, "sonar", clock->now());
  exec.network().runFor(seconds(0.1));
  EXPECT_EQ(exec.map()->read()->readings, 1u);
  ASSERT_EQ(exec.submit("two", "start wait (10) end").state, mission::MissionState::Running);
  exec.network().runFor(seconds(0.1));
  EXPECT_EQ(build->state(), BehaviourState::Running);
  p.x = 1.0;
  exec.robot().pose->set(p, "odometry", clock->now());
  exec.robot().proximity->set(prox, "sonar", clock->now());
  exec.network().runFor(seconds(0.1));
  EXPECT_EQ(exec.map()->read()->readings, 2u);
}

TEST(MapExecutive, InvalidOptionsOrAMissingBehaviourAreRefused) {
  BehaviourRegistry registry;
  auto clock = std::make_shared<ManualClock>();
  mission::ExecutiveOptions o = executiveOptions(registry, clock);
  o.map.enabled = true;
  o.map.resolution = -1;
  EXPECT_THROW(mission::Executive{o}, std::invalid_argument);
  BehaviourRegistry without;
  registerRobotBehaviours(without);
  mission::ExecutiveOptions w = executiveOptions(registry, clock);
  w.registry = &without;
  w.map.enabled = true;
  EXPECT_THROW(mission::Executive{w}, std::invalid_argument);
}

}  // namespace
