// The simulator as a whole: rovers from their URDF in the package's worlds,
// stepped with the drive, the mast, collisions, bumpers and sonars together.
#include "sstar_sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sstar_sim/render.h"

namespace sstar::sim {
namespace {

const std::string kUrdf = SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover.urdf";
const std::string kAckermannUrdf = SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover_ackermann.urdf";

RoverModel rover(const std::string& path = kUrdf) {
  RoverModel m;
  std::vector<std::string> errors;
  EXPECT_TRUE(loadRoverModel(path, m, errors)) << (errors.empty() ? "" : errors[0]);
  return m;
}

World world(const std::string& name) {
  World w;
  std::vector<WorldError> errors;
  EXPECT_TRUE(loadWorld(SSTAR_SIM_DIR "/worlds/" + name + ".world.yaml", w, errors))
      << (errors.empty() ? "" : errors[0].str());
  return w;
}

// A world with one wall across the x axis at x = `at`.
World wallAt(double at) {
  World w;
  std::vector<WorldError> errors;
  const std::string text = "version: 1\nname: wall\nground: {size: [40, 40]}\nobjects:\n  - {type: wall, from: [" +
                           std::to_string(at) + ", -3], to: [" + std::to_string(at) +
                           ", 3], height: 0.5, thickness: 0.1}\n";
  EXPECT_TRUE(loadWorldFromString(text, "wall.world.yaml", w, errors)) << (errors.empty() ? "" : errors[0].str());
  return w;
}

DriveCommand velocity(double v, double w = 0) {
  DriveCommand c;
  c.mode = DriveMode::kVelocity;
  c.linear = v;
  c.angular = w;
  return c;
}

DriveCommand move(double distance) {
  DriveCommand c;
  c.mode = DriveMode::kMoveDistance;
  c.distance = distance;
  c.blocking = true;
  return c;
}

TEST(Simulator, DrivesTheCommandedDistance) {
  Simulator sim(world("empty"), {});
  Rover& r = sim.addRover("rover", rover(), {0, 0, 0});
  ASSERT_TRUE(r.drive().command(move(2.0)).accepted());
  for (int i = 0; i < 2000 && r.drive().status().busy; ++i) sim.step();
  EXPECT_FALSE(r.drive().status().busy);
  EXPECT_EQ(r.drive().status().outcome, Outcome::kCompleted);
  EXPECT_NEAR(r.drive().truth().x, 2.0, 0.01);
  EXPECT_NEAR(r.basePose().translation().x(), 2.0, 0.01);
  // The wheels turned by distance / radius.
  EXPECT_NEAR(r.jointPositions()[r.model().left_wheel], 2.0 / 0.08, 0.2);
  EXPECT_NEAR(sim.time(), sim.steps() * 0.01, 1e-12);
}

TEST(Simulator, AWallStopsTheRoverAndPressesTheFrontBumper) {
  Simulator sim(wallAt(2.0), {});
  Rover& r = sim.addRover("rover", rover(), {0, 0, 0});
  EXPECT_EQ(r.bumpers(), 0u);
  r.drive().command(velocity(0.4));
  for (int i = 0; i < 1000; ++i) {
    if (i % 20 == 0) r.drive().command(velocity(0.4));  // keep the command fresh (0.5 s timeout)
    sim.step();
  }
  // The front bumper (x = 0.155 + 0.005 thick / 2) touches the wall's face at 1.95.
  EXPECT_LT(r.drive().truth().x, 1.95 - 0.155);
  EXPECT_GT(r.drive().truth().x, 1.95 - 0.2);
  EXPECT_TRUE(r.blocked());
  const int front = 0;  // bumper_front, the first bumper in the URDF
  ASSERT_EQ(r.model().links[r.model().bumpers[front]], "bumper_front");
  EXPECT_EQ(r.bumpers(), 1u << front);
  // The front sonar sees the wall.
  bool front_sonar_sees = false;
  for (std::size_t i = 0; i < r.model().sonars.size(); ++i)
    if (r.model().sonars[i].name == "sonar_0") front_sonar_sees = r.sonarRanges()[i] < 0.5;
  EXPECT_TRUE(front_sonar_sees);
  // It can back away.
  for (int i = 0; i < 100; ++i) {
    r.drive().command(velocity(-0.3));
    sim.step();
  }
  EXPECT_EQ(r.bumpers(), 0u);
  EXPECT_FALSE(r.blocked());
}

// Figure 8's world: driving straight from the start, the rover runs into the
// kerb across its way within a few seconds, and the front sonar does not
// hear it coming.
TEST(Simulator, TheKerbsWorldsFirstKerbIsFeltNotHeard) {
  const World w = world("kerbs");
  ASSERT_EQ(w.robots.size(), 1u);
  Simulator sim(w, {});
  const RobotStart& s = w.robots[0];
  Rover& r = sim.addRover(s.name, rover(), {s.x, s.y, s.yaw});
  double nearest = INFINITY;
  int steps = 0;
  for (; steps < 600 && r.bumpers() == 0; ++steps) {
    if (steps % 20 == 0) r.drive().command(velocity(0.3));
    sim.step();
    for (std::size_t i = 0; i < r.model().sonars.size(); ++i)
      if (r.model().sonars[i].name == "sonar_0") nearest = std::min(nearest, r.sonarRanges()[i]);
  }
  ASSERT_NE(r.bumpers(), 0u) << "no bump in 6 s";
  EXPECT_EQ(r.bumpers(), 1u) << "the front bumper";
  EXPECT_LT(steps, 400);  // 0.8 m at 0.3 m/s, less the bumper's reach
  EXPECT_GT(nearest, 2.0);  // the front sonar: the kerb was 0.8 m ahead
}

TEST(Simulator, BlockedDistanceCommandAbortsAsStalled) {
  Simulator sim(wallAt(1.0), {});
  Rover& r = sim.addRover("rover", rover(), {0, 0, 0});
  r.drive().command(move(3.0));
  for (int i = 0; i < 3000 && r.drive().status().busy; ++i) sim.step();
  EXPECT_EQ(r.drive().status().outcome, Outcome::kAbortedStalled);
  EXPECT_LT(r.drive().truth().x, 1.0);
}

TEST(Simulator, SonarsFireAtTheirRateInTurn) {
  Simulator sim(world("empty"), {});
  Rover& r = sim.addRover("rover", rover(), {0, 0, 0});
  const std::size_t n = r.model().sonars.size();
  ASSERT_EQ(n, 8u);
  std::vector<int> fired(n, 0);
  int together = 0;
  for (int i = 0; i < 100; ++i) {  // 1 s
    sim.step();
    int now = 0;
    for (std::size_t s = 0; s < n; ++s) {
      fired[s] += r.sonarFresh(s);
      now += r.sonarFresh(s);
    }
    together = std::max(together, now);
  }
  for (std::size_t s = 0; s < n; ++s) EXPECT_EQ(fired[s], 10) << r.model().sonars[s].name;  // 10 Hz
  EXPECT_LE(together, 1);  // staggered: 10 steps a period, 8 sonars
  for (double range : r.sonarRanges()) EXPECT_TRUE(std::isinf(range) && range > 0);  // nothing in range
}

TEST(Simulator, MastMovesTheCameras) {
  Simulator sim(world("empty"), {});
  Rover& r = sim.addRover("rover", rover(), {0, 0, 0});
  ASSERT_NE(r.mast(), nullptr);
  const int cam = r.model().cameras[r.model().left_camera].link;
  const double z0 = r.linkInWorld(cam).translation().z();
  MastCommand up;
  up.joints = kMastHeight | kMastYaw;
  up.height = 0.3;
  up.yaw = M_PI / 2;
  ASSERT_TRUE(r.mast()->command(up).accepted());
  for (int i = 0; i < 1000 && r.mast()->status().busy; ++i) sim.step();
  EXPECT_NEAR(r.linkInWorld(cam).translation().z() - z0, 0.3, 1e-3);
  EXPECT_NEAR(r.jointPositions()[r.model().mast_yaw], M_PI / 2, 1e-3);
  // The optical axis (z) now points along the world's +y.
  EXPECT_NEAR((r.linkInWorld(cam).linear() * Eigen::Vector3d::UnitZ()).y(), 1.0, 1e-3);
}

TEST(Simulator, RoversCollideWithEachOther) {
  Simulator sim(world("empty"), {});
  Rover& a = sim.addRover("a", rover(), {0, 0, 0});
  Rover& b = sim.addRover("b", rover(), {1.5, 0, M_PI});
  for (int i = 0; i < 600; ++i) {
    if (i % 20 == 0) {
      a.drive().command(velocity(0.3));
      b.drive().command(velocity(0.3));
    }
    sim.step();
  }
  // They meet in the middle, front bumper to front bumper, and stop.
  EXPECT_TRUE(a.bumpers() & 1u);
  EXPECT_TRUE(b.bumpers() & 1u);
  EXPECT_LT(a.drive().truth().x, b.drive().truth().x);
  EXPECT_GT(b.drive().truth().x - a.drive().truth().x, 2 * 0.155);
}

TEST(Simulator, RefusesOverlappingAndDuplicateRovers) {
  Simulator sim(world("empty"), {});
  sim.addRover("a", rover(), {0, 0, 0});
  EXPECT_THROW(sim.addRover("a", rover(), {3, 0, 0}), SimError);
  EXPECT_THROW(sim.addRover("b", rover(), {0.1, 0, 0}), SimError);
  EXPECT_THROW(sim.addRover("", rover(), {5, 0, 0}), SimError);
  EXPECT_THROW(sim.addRover("c", rover(), {NAN, 0, 0}), SimError);
  // The refused rover is out of the way: a new one fits where it was.
  EXPECT_NO_THROW(sim.addRover("d", rover(), {0, 2, 0}));
  EXPECT_THROW(Simulator(world("empty"), SimOptions{0.0}), SimError);
}

TEST(Simulator, AckermannRoverDrives) {
  Simulator sim(world("empty"), {});
  Rover& r = sim.addRover("car", rover(kAckermannUrdf), {0, 0, 0});
  EXPECT_EQ(r.drive().params().type, DriveType::kAckermann);
  for (int i = 0; i < 300; ++i) {
    if (i % 20 == 0) r.drive().command(velocity(0.4, 0.3));
    sim.step();
  }
  EXPECT_GT(r.drive().truth().yaw, 0.3);
  EXPECT_GT(std::abs(r.jointPositions()[r.model().left_steer]), 0.05);
}

// Same world, same seed, same commands: the same run, noise included; a
// different seed gives different noise.
TEST(Simulator, Deterministic) {
  auto run = [](uint64_t seed) {
    SimOptions o;
    o.seed = seed;
    o.encoder_noise = 0.02;
    o.sonar_noise = 0.02;
    Simulator sim(world("cluttered"), o);
    std::vector<Rover*> rs;
    for (const RobotStart& s : sim.world().robots) rs.push_back(&sim.addRover(s.name, rover(), {s.x, s.y, s.yaw}));
    std::vector<double> trace;
    for (int i = 0; i < 1500; ++i) {
      if (i % 20 == 0)
        for (std::size_t k = 0; k < rs.size(); ++k) rs[k]->drive().command(velocity(0.5, k ? 0.4 : -0.2));
      sim.step();
    }
    for (Rover* r : rs) {
      trace.insert(trace.end(), {r->drive().truth().x, r->drive().truth().y, r->drive().odometry().pose.x,
                                 static_cast<double>(r->bumpers())});
      trace.insert(trace.end(), r->sonarRanges().begin(), r->sonarRanges().end());
    }
    return trace;
  };
  const auto a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a, c);
}

TEST(Simulator, CameraScheduleAndImage) {
  ASSERT_EQ(setenv("GALLIUM_DRIVER", "llvmpipe", 0), 0);
  Simulator sim(world("target_field"), {});
  const RobotStart& s = sim.world().robots.at(0);
  Rover& r = sim.addRover(s.name, rover(), {s.x, s.y, s.yaw});
  int due = 0;
  for (int i = 0; i < 100; ++i) {
    sim.step();
    due += sim.cameraDue(0, r.model().left_camera);
  }
  EXPECT_EQ(due, 10);  // 10 Hz
  Image left, right;
  sim.renderCamera(0, r.model().left_camera, left);
  sim.renderCamera(0, r.model().right_camera, right);
  EXPECT_EQ(left.width, 640);
  EXPECT_EQ(left.height, 480);
  EXPECT_NE(left.data, right.data);  // 0.12 m apart: not the same view
}

}  // namespace
}  // namespace sstar::sim
