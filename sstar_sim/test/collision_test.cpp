// Tests of the collision world (sstar_sim/collision.h): bumpers, swept
// motion, rover against rover, sonar against analytic geometry, seeded
// noise, hostile input, and no heap allocation in steady state.
#include "sstar_sim/collision.h"

#include <LinearMath/btAlignedAllocator.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "rover_parts.h"

// Every heap allocation of the test binary is counted, so a test can check
// that the per-step queries allocate nothing (Bullet's allocations go
// through btAlignedAlloc, hooked below, the rest through operator new).
// (GCC cannot see that the replaced operator new below uses malloc, and
// warns about free() in the replaced operator delete where it inlines them.)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
static void* countingBtAlloc(size_t n) {
  ++g_allocations;
  return std::malloc(n);
}
static void countingBtFree(void* p) { std::free(p); }

namespace sstar::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using namespace fixtures;  // at, box, cylinder, sphere, rover, sonarPose

constexpr int kFront = 0, kRear = 1, kLeft = 2, kRight = 3;

// Sonar i of the rover (its frame in base_footprint), URDF cone.
SonarSpec sonar(int i) {
  SonarSpec s;
  s.pose = sonarPose(i);
  return s;
}

Object cube(double x, double y, double sx, double sy, double sz, double yaw = 0) {
  Object o;
  o.kind = ObjectKind::kCube;
  o.x = x, o.y = y, o.yaw = yaw;
  o.size = Vec3{sx, sy, sz};
  return o;
}
// A wall along y at x (its centre line), as the loader makes it.
Object wallAtX(double x, double thickness, double height = 0.5, double half_length = 5) {
  Object o;
  o.kind = ObjectKind::kWall;
  o.x = x, o.y = 0, o.yaw = kPi / 2;
  o.x1 = x, o.y1 = -half_length, o.x2 = x, o.y2 = half_length;
  o.size = Vec3{2 * half_length, thickness, height};
  return o;
}
Object ball(double x, double y, double z, double r) {
  Object o;
  o.kind = ObjectKind::kSphere;
  o.x = x, o.y = y, o.z = z;
  o.radius = r;
  o.size = Vec3{2 * r, 2 * r, 2 * r};
  return o;
}

World worldWith(std::vector<Object> objects) {
  World w;
  w.ground.size_x = w.ground.size_y = 100;
  w.objects = std::move(objects);
  return w;
}

// Drives `robot` by (dx, dy) per step in the world frame until blocked;
// returns the number of steps taken.
int driveUntilBlocked(CollisionWorld& cw, int robot, double dx, double dy, int max_steps = 2000) {
  for (int i = 0; i < max_steps; ++i) {
    const PlanarPose p = cw.robotPose(robot);
    if (cw.moveRobot(robot, {p.x + dx, p.y + dy, p.yaw}) < 1.0) return i;
  }
  return max_steps;
}

// ---------------------------------------------------------------------------
// Bumpers and motion.

struct Side {
  const char* name;
  double yaw;    // the rover's heading so that this side faces +x
  int bit;       // its bumper
  double reach;  // how far the bumper's outer face is from base_footprint along +x
};

TEST(CollisionBumpers, EachBumperFiresOnItsSideAndStopsWithinTheSkin) {
  const double wall_x = 1.5, thickness = 0.05;
  const Side sides[] = {{"front", 0, kFront, 0.16},
                        {"rear", kPi, kRear, 0.26},
                        {"left", -kPi / 2, kLeft, 0.22},
                        {"right", kPi / 2, kRight, 0.22}};
  for (const Side& s : sides) {
    SCOPED_TRACE(s.name);
    CollisionWorld cw(worldWith({wallAtX(wall_x, thickness)}));
    const int r = cw.addRobot(rover(), "rover", {0, 0.3, s.yaw});
    EXPECT_EQ(cw.bumperContacts(r), 0u);
    // 2 m/s at 10 ms steps, sideways or backwards as needed (the model is kinematic).
    const int steps = driveUntilBlocked(cw, r, 0.02, 0);
    EXPECT_GT(steps, 40);
    EXPECT_LT(steps, 2000);
    // The front and rear plates are 0.44 m wide and cover the corners: their
    // ends are flush with the side plates' outer faces, so a side contact
    // touches them too; a front or rear contact touches only its plate.
    const uint64_t corners = (uint64_t{1} << kFront) | (uint64_t{1} << kRear);
    const uint64_t expected =
        (uint64_t{1} << s.bit) | (s.bit == kLeft || s.bit == kRight ? corners : 0);
    EXPECT_EQ(cw.bumperContacts(r), expected);
    const double gap = (wall_x - thickness / 2) - (cw.robotPose(r).x + s.reach);
    EXPECT_GE(gap, CollisionWorld::kSkin - 1e-4);
    EXPECT_LT(gap, CollisionWorld::kContactMargin);
    EXPECT_GT(cw.clearance(r), CollisionWorld::kSkin - 1e-4);
  }
}

TEST(CollisionBumpers, LowBoxUnderTheSonarStillTouchesTheBumper) {
  // The cluttered world's low box (0.08 m high): the bumpers reach 0.05 m.
  Object low = cube(1.0, 0, 0.3, 0.6, 0.08);
  low.interaction.sonar = false;
  CollisionWorld cw(worldWith({low}));
  const int r = cw.addRobot(rover());
  EXPECT_LT(driveUntilBlocked(cw, r, 0.01, 0), 2000);
  EXPECT_EQ(cw.bumperContacts(r), uint64_t{1} << kFront);
  EXPECT_EQ(cw.sonarDistance(r, sonar(0)), kInf);  // below the cone... and not sonar-visible anyway
}

TEST(CollisionMotion, NoPassThroughAThinWallAtAnySpeed) {
  for (double thickness : {0.05, 0.002}) {
    SCOPED_TRACE(thickness);
    CollisionWorld cw(worldWith({wallAtX(1.0, thickness)}));
    const int r = cw.addRobot(rover());
    // 2 m/s, 10 ms steps, while turning a little (arcs as well as lines).
    for (int i = 0; i < 300; ++i) {
      const PlanarPose p = cw.robotPose(r);
      cw.moveRobot(r, {p.x + 0.02 * std::cos(p.yaw), p.y + 0.02 * std::sin(p.yaw), p.yaw + 0.002});
    }
    EXPECT_LT(cw.robotPose(r).x, 1.0 - thickness / 2);
    EXPECT_GE(cw.clearance(r), CollisionWorld::kSkin - 1e-4);
    EXPECT_NE(cw.bumperContacts(r), 0u);

    // One giant step straight through the wall, and one spinning through it.
    cw.setRobotPose(r, 0, 0, 0);
    const double f = cw.freeFraction(r, {0, 0, 0}, {10, 0, 0});
    EXPECT_NEAR(f * 10, 1.0 - thickness / 2 - 0.16 - CollisionWorld::kSkin, 1e-3);
    const double g = cw.freeFraction(r, {0, 0, 0}, {3, 0, 3.0});
    EXPECT_GT(g, 0.0);
    const PlanarPose stop = CollisionWorld::interpolate({0, 0, 0}, {3, 0, 3.0}, g);
    cw.setRobotPose(r, stop.x, stop.y, stop.yaw);
    EXPECT_GE(cw.clearance(r), CollisionWorld::kSkin - 1e-4);
    EXPECT_LT(cw.clearance(r), CollisionWorld::kSkin + 0.001);
  }
}

TEST(CollisionMotion, ABlockedRoverCanBackAwayAndTurnAway) {
  CollisionWorld cw(worldWith({wallAtX(1.0, 0.05)}));
  const int r = cw.addRobot(rover());
  ASSERT_LT(driveUntilBlocked(cw, r, 0.02, 0), 2000);
  const PlanarPose p = cw.robotPose(r);
  // Pushing on is refused, at any speed; backing away and sliding along the
  // wall are free.
  EXPECT_LT(cw.freeFraction(r, p, {p.x + 0.001, p.y, p.yaw}), 0.01);
  EXPECT_LT(cw.freeFraction(r, p, {p.x + 0.05, p.y + 0.01, p.yaw}), 0.01);
  EXPECT_EQ(cw.freeFraction(r, p, {p.x - 0.02, p.y, p.yaw}), 1.0);
  EXPECT_EQ(cw.freeFraction(r, p, {p.x, p.y + 0.02, p.yaw}), 1.0);
  // Flush against it, a turn in place swings a front corner into it.
  EXPECT_LT(cw.freeFraction(r, p, {p.x, p.y, p.yaw + 0.1}), 0.2);
  // Backed off by 0.1 m, a half turn is blocked by the rear corners (0.34 m
  // from the axle); backed off by 0.25 m, it turns round freely.
  EXPECT_LT(cw.freeFraction(r, {p.x - 0.1, p.y, p.yaw}, {p.x - 0.1, p.y, p.yaw + kPi / 2}), 1.0);
  EXPECT_EQ(cw.moveRobot(r, {p.x - 0.25, p.y, p.yaw}), 1.0);
  for (int i = 0; i < 40; ++i) {
    const PlanarPose q = cw.robotPose(r);
    EXPECT_EQ(cw.moveRobot(r, {q.x, q.y, q.yaw + kPi / 40}), 1.0);
  }
  EXPECT_EQ(cw.bumperContacts(r), 0u);

  // Hitting the wall at an angle: the front-right corner touches. Turning
  // so that the corner retreats is free; turning the other way is not.
  cw.setRobotPose(r, 0, 0, 0.5);
  ASSERT_LT(driveUntilBlocked(cw, r, 0.02, 0), 2000);
  const PlanarPose q = cw.robotPose(r);
  EXPECT_NE(cw.bumperContacts(r), 0u);
  EXPECT_EQ(cw.freeFraction(r, q, {q.x, q.y, q.yaw - 0.05}), 1.0);
  EXPECT_LT(cw.freeFraction(r, q, {q.x, q.y, q.yaw + 0.05}), 0.5);
}

TEST(CollisionMotion, TraversableAndNonSolidObjectsDoNotBlock) {
  Object pebble;
  pebble.kind = ObjectKind::kRock;
  pebble.x = 1.0;
  pebble.size = Vec3{0.15, 0.12, 0.04};
  pebble.seed = 3;
  pebble.irregularity = 0.3;
  pebble.interaction.traversable = true;
  pebble.interaction.collides = false;
  Object ghost = cube(2.0, 0, 0.5, 0.5, 0.5);
  ghost.interaction.collides = false;  // sonar sees it, nothing touches it
  CollisionWorld cw(worldWith({pebble, ghost}));
  EXPECT_EQ(cw.solidCount(), 0);
  EXPECT_EQ(cw.sonarVisibleCount(), 2);
  const int r = cw.addRobot(rover());
  for (int i = 0; i < 200; ++i) {
    const PlanarPose p = cw.robotPose(r);
    ASSERT_EQ(cw.moveRobot(r, {p.x + 0.02, p.y, p.yaw}), 1.0) << "step " << i;
    ASSERT_EQ(cw.bumperContacts(r), 0u) << "step " << i;
  }
}

TEST(CollisionMotion, RoverAgainstRover) {
  CollisionWorld cw(worldWith({}));
  const int a = cw.addRobot(rover(), "a", {0, 0, 0});
  const int b = cw.addRobot(rover(), "b", {2, 0.05, 0});  // b faces away from a
  // A robot is not an obstacle to itself: its parts overlap each other.
  EXPECT_EQ(cw.bumperContacts(a), 0u);
  EXPECT_EQ(cw.freeFraction(a, {0, 0, 0}, {0, 0, 1.0}), 1.0);
  ASSERT_LT(driveUntilBlocked(cw, a, 0.02, 0), 2000);
  // a's front bumper meets b's rear bumper.
  EXPECT_EQ(cw.bumperContacts(a), uint64_t{1} << kFront);
  EXPECT_EQ(cw.bumperContacts(b), uint64_t{1} << kRear);
  const double gap = (2 - 0.26) - (cw.robotPose(a).x + 0.16);
  EXPECT_GE(gap, CollisionWorld::kSkin - 1e-4);
  EXPECT_LT(gap, CollisionWorld::kContactMargin);
  // b can drive away; a can then follow.
  EXPECT_EQ(cw.moveRobot(b, {2.1, 0.05, 0}), 1.0);
  EXPECT_EQ(cw.bumperContacts(a), 0u);
  EXPECT_EQ(cw.moveRobot(a, {cw.robotPose(a).x + 0.05, 0, 0}), 1.0);

  // Head-on at 2 m/s each, moved one after the other: they never overlap.
  cw.setRobotPose(a, -3, 0, 0);
  cw.setRobotPose(b, 3, 0.1, kPi);
  for (int i = 0; i < 300; ++i) {
    for (int id : {a, b}) {
      const PlanarPose p = cw.robotPose(id);
      cw.moveRobot(id, {p.x + 0.02 * std::cos(p.yaw), p.y + 0.02 * std::sin(p.yaw), p.yaw});
      ASSERT_GE(cw.clearance(id), CollisionWorld::kSkin - 1e-4) << "step " << i;
    }
  }
  EXPECT_EQ(cw.bumperContacts(a), uint64_t{1} << kFront);
  EXPECT_EQ(cw.bumperContacts(b), uint64_t{1} << kFront);
}

// ---------------------------------------------------------------------------
// Sonar.

TEST(CollisionSonar, PerpendicularWallReadsItsDistance) {
  for (double d : {0.35, 1.234, 3.5}) {
    SCOPED_TRACE(d);
    // Sonar 0 is at x = 0.15; the wall's near face at 0.15 + d.
    CollisionWorld cw(worldWith({wallAtX(0.15 + d + 0.05, 0.1, 2.0)}));
    const int r = cw.addRobot(rover());
    EXPECT_NEAR(cw.sonarDistance(r, sonar(0)), d, 1e-9);  // the axial ray is the nearest
    std::mt19937_64 rng(1);
    const double v = cw.sonarRange(r, sonar(0), rng);
    EXPECT_NEAR(v, d, 0.005 + 1e-9);
    EXPECT_NEAR(v / 0.01, std::round(v / 0.01), 1e-6);  // quantised
    // Sonar 4 looks backwards at nothing.
    EXPECT_EQ(cw.sonarRange(r, sonar(4), rng), kInf);
    // Turned by 0.2 rad (inside the cone), the nearest ray is the one at
    // azimuth -0.2618 from the axis (0.062 rad off the wall's normal).
    cw.setRobotPose(r, 0, 0, 0.2);
    const double sx = 0.15 * std::cos(0.2);
    EXPECT_NEAR(cw.sonarDistance(r, sonar(0)), (0.15 + d - sx) / std::cos(0.2 - 0.2618), 1e-9);
  }
}

// The exact nearest hit of the sonar's 25 rays on a sphere, computed here
// independently of the library.
double coneToSphere(const Eigen::Vector3d& o, double yaw, const Eigen::Vector3d& c, double r) {
  double best = kInf;
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i) {
      const double el = -0.2618 + 0.1309 * j, az = yaw - 0.2618 + 0.1309 * i;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      const Eigen::Vector3d oc = o - c;
      const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - r * r);
      if (disc >= 0 && -b - std::sqrt(disc) > 0) best = std::min(best, -b - std::sqrt(disc));
    }
  }
  return best;
}

TEST(CollisionSonar, SphereOffAxisInsideTheCone) {
  const Eigen::Vector3d o(0.15, 0, 0.17);
  const double r = 0.15;
  const Eigen::Vector3d c = o + 2.0 * Eigen::Vector3d(std::cos(0.2), std::sin(0.2), 0);
  CollisionWorld cw(worldWith({ball(c.x(), c.y(), c.z() - r, r)}));
  const int id = cw.addRobot(rover());
  const double expected = coneToSphere(o, 0, c, r);
  ASSERT_LT(expected, 2.0);  // some ray hits it
  EXPECT_NEAR(cw.sonarDistance(id, sonar(0)), expected, 1e-9);
  // Outside the cone (0.45 rad off the axis: beyond 0.2618 + its angular radius).
  const Eigen::Vector3d c2 = o + 2.0 * Eigen::Vector3d(std::cos(0.45), std::sin(0.45), 0);
  CollisionWorld cw2(worldWith({ball(c2.x(), c2.y(), c2.z() - r, r)}));
  const int id2 = cw2.addRobot(rover());
  EXPECT_EQ(cw2.sonarDistance(id2, sonar(0)), kInf);
  // Sonar 1 (45 degrees) and a sphere 0.1 rad off its axis, a little above
  // it (all of it above the ground, so the rays' ground clipping, which the
  // formula leaves out, cannot matter).
  const SonarSpec s1 = sonar(1);
  const Eigen::Vector3d o1 = s1.pose.translation();
  const Eigen::Vector3d c3 =
      o1 + 1.5 * Eigen::Vector3d(std::cos(kPi / 4 + 0.1), std::sin(kPi / 4 + 0.1), 0.05);
  CollisionWorld cw3(worldWith({ball(c3.x(), c3.y(), c3.z() - r, r)}));
  const int id3 = cw3.addRobot(rover());
  const double expected3 = coneToSphere(o1, kPi / 4, c3, r);
  ASSERT_LT(expected3, 1.5);
  EXPECT_NEAR(cw3.sonarDistance(id3, s1), expected3, 1e-9);
}

TEST(CollisionSonar, CylinderBoxAndRockAgreeWithTheirGeometry) {
  // A pillar straight ahead: the axial ray meets its surface at x - r.
  Object pillar;
  pillar.kind = ObjectKind::kCylinder;
  pillar.x = 2.0;
  pillar.radius = 0.2;
  pillar.size = Vec3{0.4, 0.4, 1.5};
  CollisionWorld cw(worldWith({pillar}));
  const int id = cw.addRobot(rover());
  EXPECT_NEAR(cw.sonarDistance(id, sonar(0)), 2.0 - 0.2 - 0.15, 1e-9);

  // A box turned 45 degrees: its edge points at the sonar.
  CollisionWorld cw2(worldWith({cube(2.0, 0, 0.4, 0.4, 1.0, kPi / 4)}));
  const int id2 = cw2.addRobot(rover());
  EXPECT_NEAR(cw2.sonarDistance(id2, sonar(0)), 2.0 - 0.2 * std::sqrt(2.0) - 0.15, 1e-9);

  // A rock: the reading lies between its hull's nearest and farthest extent
  // along the axis, and the rover cannot drive into it either.
  Object rock;
  rock.kind = ObjectKind::kRock;
  rock.x = 2.0;
  rock.size = Vec3{0.5, 0.4, 0.4};
  rock.seed = 7;
  rock.irregularity = 0.3;
  CollisionWorld cw3(worldWith({rock}));
  const int id3 = cw3.addRobot(rover());
  double min_x = kInf;
  for (const Vec3& v : rockVertices(rock)) min_x = std::min(min_x, 2.0 + v.x);
  const double dist = cw3.sonarDistance(id3, sonar(0));
  EXPECT_GE(dist, min_x - 0.15 - 1e-9);
  EXPECT_LT(dist, 2.0 - 0.15);
  EXPECT_LT(driveUntilBlocked(cw3, id3, 0.02, 0), 2000);
  EXPECT_GT(cw3.robotPose(id3).x + 0.16, min_x - 0.3);
  EXPECT_LE(cw3.robotPose(id3).x + 0.16, 2.0);
}

TEST(CollisionSonar, NothingReadsInfinityAndTheGroundIsNoEcho) {
  CollisionWorld cw(worldWith({}));
  const int id = cw.addRobot(rover());
  std::mt19937_64 rng(5);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cw.sonarRange(id, sonar(i), rng), kInf) << "sonar " << i;
  // Beyond the maximum range: nothing either.
  CollisionWorld cw2(worldWith({wallAtX(0.15 + 4.2, 0.1, 2.0)}));
  const int id2 = cw2.addRobot(rover());
  EXPECT_EQ(cw2.sonarRange(id2, sonar(0), rng), kInf);
  // The ground stops a downward ray: something under the ground beyond where
  // the ray meets it is not heard. (A sphere sunk into the ground 1.5 m
  // ahead, its top 5 cm under the surface: the lowest rays, 15 degrees
  // down, reach the ground at 0.63 m.)
  CollisionWorld cw3(worldWith({ball(1.65, 0, -0.45, 0.2)}));
  const int id3 = cw3.addRobot(rover());
  EXPECT_EQ(cw3.sonarDistance(id3, sonar(0)), kInf);
}

TEST(CollisionSonar, TooCloseReadsMinusInfinity) {
  CollisionWorld cw(worldWith({wallAtX(0.15 + 0.05 + 0.05, 0.1, 2.0)}));
  const int id = cw.addRobot(rover());
  std::mt19937_64 rng(5);
  EXPECT_NEAR(cw.sonarDistance(id, sonar(0)), 0.05, 1e-9);
  EXPECT_EQ(cw.sonarRange(id, sonar(0), rng), -kInf);
}

TEST(CollisionSonar, OnlySonarVisibleThingsAndOtherRobotsAreSeen) {
  Object glass = wallAtX(1.5, 0.1, 2.0);
  glass.interaction.sonar = false;  // solid, but sonar sees through it
  Object pebble = cube(1.0, 0, 0.3, 0.3, 0.3);
  pebble.interaction.traversable = true;
  pebble.interaction.collides = false;  // driven over, but heard
  CollisionWorld cw(worldWith({glass}));
  const int id = cw.addRobot(rover());
  EXPECT_EQ(cw.sonarDistance(id, sonar(0)), kInf);
  EXPECT_LT(cw.freeFraction(id, {0, 0, 0}, {2, 0, 0}), 1.0);  // it still blocks

  CollisionWorld cw2(worldWith({pebble}));
  const int id2 = cw2.addRobot(rover());
  EXPECT_NEAR(cw2.sonarDistance(id2, sonar(0)), 1.0 - 0.15 - 0.15, 1e-9);
  EXPECT_EQ(cw2.freeFraction(id2, {0, 0, 0}, {2, 0, 0}), 1.0);

  // Another rover is heard (at the sonar's height, the nearest thing is its
  // rear sonar's disc, 0.2575 m behind its base), the sonar's own rover is not.
  CollisionWorld cw3(worldWith({}));
  const int a = cw3.addRobot(rover(), "a");
  const int b = cw3.addRobot(rover(), "b", {2.0, 0, 0});
  EXPECT_NEAR(cw3.sonarDistance(a, sonar(0)), 2.0 - 0.2575 - 0.15, 1e-9);
  EXPECT_EQ(cw3.sonarDistance(b, sonar(0)), kInf);
  EXPECT_NEAR(cw3.sonarDistance(b, sonar(4)), (2.0 - 0.25) - 0.1575, 1e-9);
}

TEST(CollisionSonar, NoiseIsSeededQuantisedAndCentred) {
  CollisionWorld cw(worldWith({wallAtX(0.15 + 2.0 + 0.05, 0.1, 2.0)}));
  const int id = cw.addRobot(rover());
  SonarSpec s = sonar(0);
  s.noise_stddev = 0.02;
  auto readings = [&](uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> v;
    for (int i = 0; i < 2000; ++i) v.push_back(cw.sonarRange(id, s, rng));
    return v;
  };
  const std::vector<double> a = readings(42), b = readings(42), c = readings(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double sum = 0, sq = 0;
  for (double v : a) {
    EXPECT_NEAR(v / 0.01, std::round(v / 0.01), 1e-6);
    sum += v;
    sq += (v - 2.0) * (v - 2.0);
  }
  EXPECT_NEAR(sum / a.size(), 2.0, 0.003);
  EXPECT_NEAR(std::sqrt(sq / a.size()), 0.02, 0.004);  // quantisation adds ~0.003
  // The 32-bit engine too, and the same number of draws whatever is seen.
  std::mt19937 g1(9), g2(9);
  CollisionWorld empty(worldWith({}));
  const int e = empty.addRobot(rover());
  cw.sonarRange(id, s, g1);
  empty.sonarRange(e, s, g2);
  EXPECT_EQ(g1(), g2());
}

// ---------------------------------------------------------------------------
// Hostile input.

TEST(CollisionErrors, DegeneratePartsAreRejectedWithAClearError) {
  CollisionWorld cw(worldWith({}));
  auto rejects = [&](std::vector<RobotPart> parts, const std::string& needle) {
    try {
      cw.addRobot(parts, "bad");
      ADD_FAILURE() << "accepted; expected an error mentioning '" << needle << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  rejects({}, "at least one part");
  rejects({box("flat", 0.4, 0.3, 0, at(0, 0, 0.1))}, "'flat'");
  rejects({box("tiny", 1e-5, 0.3, 0.1, at(0, 0, 0.1))}, "box size x");
  rejects({box("nan", 0.4, std::nan(""), 0.1, at(0, 0, 0.1))}, "box size y");
  rejects({box("huge", 0.4, 0.3, 1e9, at(0, 0, 0.1))}, "box size z");
  rejects({cylinder("wheel", -0.08, 0.04, at(0, 0, 0.08))}, "cylinder radius");
  rejects({cylinder("wheel", 0.08, 0, at(0, 0, 0.08))}, "cylinder length");
  rejects({sphere("ball", kInf, at(0, 0, 0.08))}, "sphere radius");
  rejects({box("far", 0.1, 0.1, 0.1, at(1e6, 0, 0))}, "100 m");
  rejects({box("nanpose", 0.1, 0.1, 0.1, at(std::nan(""), 0, 0))}, "not finite");
  Eigen::Isometry3d scaled = at(0, 0, 0.1);
  scaled.linear() *= 2.0;
  rejects({box("scaled", 0.1, 0.1, 0.1, scaled)}, "not a rotation");
  Eigen::Isometry3d mirrored = at(0, 0, 0.1);
  mirrored.linear()(0, 0) = -1;
  rejects({box("mirrored", 0.1, 0.1, 0.1, mirrored)}, "not a rotation");
  std::vector<RobotPart> many(65, box("b", 0.1, 0.1, 0.1, at(0, 0, 0.1), true));
  rejects(many, "64 bumpers");
  RobotPart unknown = box("odd", 0.1, 0.1, 0.1, at(0, 0, 0.1));
  unknown.kind = static_cast<RobotPart::Kind>(42);
  rejects({unknown}, "unknown shape");
  EXPECT_EQ(cw.robotCount(), 0);

  const int r = cw.addRobot(rover());
  EXPECT_THROW(cw.setRobotPose(r, std::nan(""), 0, 0), std::invalid_argument);
  EXPECT_THROW(cw.freeFraction(r, {0, 0, 0}, {kInf, 0, 0}), std::invalid_argument);
  EXPECT_THROW(cw.setRobotPose(7, 0, 0, 0), std::out_of_range);
  EXPECT_THROW(cw.bumperContacts(-1), std::out_of_range);
  EXPECT_THROW(cw.setPartPose(r, 99, at(0, 0, 0)), std::out_of_range);
  EXPECT_THROW(cw.bumperPart(r, 4), std::out_of_range);
  EXPECT_EQ(cw.bumperPart(r, 0), 4);
  SonarSpec s = sonar(0);
  s.h_samples = 0;
  EXPECT_THROW(cw.sonarDistance(r, s), std::invalid_argument);
  s = sonar(0);
  s.range_max = s.range_min;
  EXPECT_THROW(cw.sonarDistance(r, s), std::invalid_argument);
  s = sonar(0);
  s.noise_stddev = -1;
  EXPECT_THROW(cw.sonarDistance(r, s), std::invalid_argument);
  s = sonar(0);
  s.v_max = std::nan("");
  EXPECT_THROW(cw.sonarDistance(r, s), std::invalid_argument);
}

TEST(CollisionErrors, DegenerateWorldObjectsAreRejected) {
  Object flat = cube(1, 1, 0.5, 0.5, 0);
  flat.name = "pancake";
  try {
    CollisionWorld cw(worldWith({flat}));
    ADD_FAILURE() << "accepted a zero-height cube";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'pancake'"), std::string::npos) << e.what();
  }
  Object nan_ball = ball(std::nan(""), 0, 0, 0.2);
  EXPECT_THROW(CollisionWorld(worldWith({nan_ball})), std::invalid_argument);
  Object no_radius = ball(0, 0, 0, 0);
  EXPECT_THROW(CollisionWorld(worldWith({no_radius})), std::invalid_argument);
  // An object nothing can touch or see is not even built (so not checked).
  Object invisible = cube(1, 1, 0.5, 0.5, 0);
  invisible.interaction.collides = false;
  invisible.interaction.sonar = false;
  EXPECT_NO_THROW(CollisionWorld(worldWith({invisible})));
}

// ---------------------------------------------------------------------------
// The shipped worlds.

World load(const std::string& name) {
  World w;
  std::vector<WorldError> errors;
  EXPECT_TRUE(loadWorld(std::string(SSTAR_SIM_DIR) + "/worlds/" + name, w, errors));
  for (const auto& e : errors) ADD_FAILURE() << e.str();
  return w;
}

TEST(CollisionWorlds, ShippedWorldsBuildAndTheirStartsAreClear) {
  for (const char* name : {"empty.world.yaml", "target_field.world.yaml", "cluttered.world.yaml"}) {
    SCOPED_TRACE(name);
    const World w = load(name);
    CollisionWorld cw(w);
    for (const RobotStart& s : w.robots) {
      const int r = cw.addRobot(rover(), s.name, {s.x, s.y, s.yaw});
      EXPECT_GT(cw.clearance(r), 0.01);
      EXPECT_EQ(cw.bumperContacts(r), 0u);
    }
  }
}

// A random drive through the cluttered arena at up to 2 m/s: the rovers
// never end a step closer than the skin to anything (no penetration, no
// tunnelling), are never stuck, get blocked now and then, and once warmed
// up the per-step queries allocate nothing.
TEST(CollisionWorlds, RandomDriveInClutterNeverPenetratesAndDoesNotAllocate) {
  const World w = load("cluttered.world.yaml");
  CollisionWorld cw(w);
  std::vector<int> ids;
  for (const RobotStart& s : w.robots)
    ids.push_back(cw.addRobot(rover(), s.name, {s.x, s.y, s.yaw}));
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> speed(0.0, 2.0), turn(-3.0, 3.0);
  std::vector<double> v(ids.size(), 1.0), omega(ids.size(), 0.0);
  int blocked = 0, touched = 0, heard = 0;
  btAlignedAllocSetCustom(countingBtAlloc, countingBtFree);
  long before = 0;
  for (int step = 0; step < 6000; ++step) {
    if (step == 1000) before = g_allocations.load();
    for (size_t k = 0; k < ids.size(); ++k) {
      const int id = ids[k];
      if (step % 50 == 0) {
        v[k] = (rng() % 4 == 0) ? -speed(rng) / 2 : speed(rng);
        omega[k] = turn(rng);
      }
      const PlanarPose p = cw.robotPose(id);
      const double dt = 0.01;
      const PlanarPose to{p.x + v[k] * dt * std::cos(p.yaw), p.y + v[k] * dt * std::sin(p.yaw),
                          p.yaw + omega[k] * dt};
      if (cw.moveRobot(id, to) < 1.0) {
        ++blocked;
        // Never stuck: from wherever it was stopped, at least one of driving
        // forwards, backwards, turning left or right is free.
        const PlanarPose q = cw.robotPose(id);
        auto free = [&](double ds, double dth) {
          return cw.freeFraction(
                     id, q,
                     {q.x + ds * std::cos(q.yaw), q.y + ds * std::sin(q.yaw), q.yaw + dth}) == 1.0;
        };
        ASSERT_TRUE(free(0.005, 0) || free(-0.005, 0) || free(0, 0.01) || free(0, -0.01))
            << "rover " << id << " stuck at step " << step;
        omega[k] = (omega[k] >= 0 ? 1.5 : -1.5);
        v[k] = -0.3;
      }
      if (cw.bumperContacts(id) != 0) ++touched;
      const double range = cw.sonarRange(id, sonar(step % 8), rng);
      if (std::isfinite(range)) ++heard;
      if (step % 10 == 0) {
        const double c = cw.clearance(id, 0.1);
        ASSERT_GE(c, CollisionWorld::kSkin - 2e-4) << "rover " << id << " step " << step;
      }
    }
  }
  const long after = g_allocations.load();
  btAlignedAllocSetCustom(nullptr, nullptr);
  EXPECT_EQ(after - before, 0) << "heap allocations in 5000 steady-state steps";
  EXPECT_GT(blocked, 10);
  EXPECT_GT(touched, 10);
  EXPECT_GT(heard, 1000);
}

TEST(CollisionMotion, MovingPartsFollowSetPartPose) {
  // An overhead beam at 0.5 m: the retracted mast (top at 0.52 m) hits it;
  // lowered below it (a hypothetical shorter mast), the rover passes under.
  Object beam = cube(1.0, 0, 0.1, 2.0, 0.2);
  beam.z = 0.5;
  CollisionWorld cw(worldWith({beam}));
  std::vector<RobotPart> parts = rover();
  const int mast = static_cast<int>(parts.size()) - 1;
  const int r = cw.addRobot(parts);
  EXPECT_LT(cw.freeFraction(r, {0, 0, 0}, {2, 0, 0}), 1.0);
  cw.setPartPose(r, mast, at(0.05, 0, 0.19 + 0.105 - 0.1));
  EXPECT_EQ(cw.freeFraction(r, {0, 0, 0}, {2, 0, 0}), 1.0);
}

}  // namespace
}  // namespace sstar::sim
