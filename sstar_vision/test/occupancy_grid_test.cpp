// The occupancy grid: single readings on a small grid (which cells, the
// data's order and values), bounds, bad input, and the map a simulated
// rover builds with its sonar ring and odometry while turning in front of
// a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim_fixture.h"
#include "sstar_vision/occupancy_grid.h"

namespace sstar::vision {
namespace {

using test::messageOf;

constexpr double kInf = std::numeric_limits<double>::infinity();

SonarReading reading(double x, double y, double yaw, double range, double half_angle = 0.1,
                     double max_range = 2.0) {
  SonarReading s;
  s.pose = {x, y, yaw};
  s.range = range;
  s.half_angle = half_angle;
  s.max_range = max_range;
  return s;
}

TEST(OccupancyGridTest, AReadingClearsTheConeAndMarksTheRange) {
  // 10 x 10 cells of 0.1 m from (0, 0). Looking east along row 2 from the
  // centre of cell (0, 2) with a narrow cone (0.05 rad, widened by half a
  // cell), something at 0.5 m: cells (1..4, 2) free, (5, 2) occupied,
  // beyond unknown.
  OccupancyGrid g(0.1, 0.0, 0.0, 10, 10);
  EXPECT_EQ(g.update(reading(0.05, 0.25, 0.0, 0.5, 0.05)), 6);  // its own cell, 4 free, 1 hit
  for (int i = 1; i <= 4; ++i) EXPECT_LT(g.probability(i, 2), 0.5) << i;
  EXPECT_GT(g.probability(5, 2), 0.5);
  for (int i = 6; i < 10; ++i) EXPECT_FALSE(g.known(i, 2)) << i;
  EXPECT_FALSE(g.known(3, 3));  // the cone (0.1 rad) does not reach the next row
  // nav_msgs/OccupancyGrid's data: row-major from the origin, -1 unknown,
  // else 100 p.
  const std::vector<int8_t> data = g.data();
  ASSERT_EQ(data.size(), 100u);
  EXPECT_EQ(data[2 * 10 + 5], std::lround(100 / (1 + std::exp(-0.85))));  // 70
  EXPECT_EQ(data[2 * 10 + 3], std::lround(100 / (1 + std::exp(0.4))));    // 40
  EXPECT_EQ(data[2 * 10 + 7], -1);
  EXPECT_EQ(data[5 * 10 + 2], -1);  // not the transposed cell

  // Looking north up column 3: the hit is in row 5, cell (3, 5).
  OccupancyGrid n(0.1, 0.0, 0.0, 10, 10);
  n.update(reading(0.35, 0.05, M_PI / 2, 0.5));
  EXPECT_GT(n.probability(3, 5), 0.5);
  EXPECT_EQ(n.data()[5 * 10 + 3], 70);
  EXPECT_LT(n.probability(3, 2), 0.5);
  // The origin moves the cells: the same world point in a grid starting at
  // (-1, -1) is cell (13, 15).
  OccupancyGrid shifted(0.1, -1.0, -1.0, 20, 20);
  shifted.update(reading(0.35, 0.05, M_PI / 2, 0.5));
  EXPECT_GT(shifted.probability(13, 15), 0.5);
  int i = 0, j = 0;
  ASSERT_TRUE(shifted.cellOf(0.35, 0.55, i, j));
  EXPECT_EQ(i, 13);
  EXPECT_EQ(j, 15);
  EXPECT_NEAR(shifted.cellCentreX(13), 0.35, 1e-12);
  EXPECT_FALSE(shifted.cellOf(1.5, 0.0, i, j));
}

TEST(OccupancyGridTest, NoReturnOnlyClearsAndTooCloseSaysNothing) {
  OccupancyGrid g(0.1, 0.0, 0.0, 30, 10);
  g.update(reading(0.05, 0.45, 0.0, kInf, 0.1, 2.0));
  int occupied = 0, free = 0;
  for (int i = 0; i < 30; ++i) {
    for (int j = 0; j < 10; ++j) {
      if (!g.known(i, j)) continue;
      occupied += g.probability(i, j) > 0.5;
      free += g.probability(i, j) < 0.5;
      EXPECT_LE(std::hypot(g.cellCentreX(i) - 0.05, g.cellCentreY(j) - 0.45), 2.0 + 1e-9);
    }
  }
  EXPECT_EQ(occupied, 0);
  EXPECT_GT(free, 20);
  EXPECT_TRUE(g.known(19, 4));   // its centre 1.9 m out, within max range
  EXPECT_FALSE(g.known(21, 4));  // 2.1 m out
  // A finite range at or above max_range is no return either.
  OccupancyGrid h(0.1, 0.0, 0.0, 30, 10);
  h.update(reading(0.05, 0.45, 0.0, 2.0, 0.1, 2.0));
  EXPECT_EQ(h.data(), g.data());
  // -inf (closer than min_range): nothing.
  OccupancyGrid c(0.1, 0.0, 0.0, 30, 10);
  EXPECT_EQ(c.update(reading(0.05, 0.45, 0.0, -kInf)), 0);
  SonarReading close = reading(0.05, 0.45, 0.0, 0.05);
  close.min_range = 0.1;
  EXPECT_EQ(c.update(close), 0);
  EXPECT_EQ(c.data(), std::vector<int8_t>(300, -1));
}

TEST(OccupancyGridTest, LogOddsAreClampedAndANarrowConeStillMarksItsAxis) {
  OccupancyGrid g(0.1, 0.0, 0.0, 10, 10);
  for (int k = 0; k < 50; ++k) g.update(reading(0.05, 0.25, 0.0, 0.5, 0.0));  // a laser ray
  EXPECT_FLOAT_EQ(g.logOdds(5, 2), 4.0F);
  EXPECT_FLOAT_EQ(g.logOdds(3, 2), -4.0F);
  EXPECT_EQ(g.data()[2 * 10 + 5], std::lround(100 / (1 + std::exp(-4.0))));  // 98
  EXPECT_FALSE(g.known(5, 3));
  g.clear();
  EXPECT_EQ(g.data(), std::vector<int8_t>(100, -1));
  EXPECT_THROW(g.logOdds(10, 0), std::out_of_range);
  EXPECT_THROW(g.known(0, -1), std::out_of_range);
}

TEST(OccupancyGridTest, ReadingsFromOutsideTheGridWriteOnlyInsideIt) {
  OccupancyGrid g(0.1, 0.0, 0.0, 10, 10);
  // From far outside, looking at the grid through its whole width: only
  // its own cells change.
  EXPECT_GT(g.update(reading(-50.0, 0.5, 0.0, 1e4, 0.2, 1e4)), 0);
  int known = 0;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) known += g.known(i, j);
  }
  EXPECT_EQ(known, 100);
  // From inside, looking out, with a long range: no write beyond the edge
  // (AddressSanitizer would see one) and the cells on the way are free.
  OccupancyGrid h(0.1, 0.0, 0.0, 10, 10);
  h.update(reading(0.55, 0.55, 2.0, 500.0, M_PI / 2, 1e4));
  EXPECT_LT(h.probability(2, 6), 0.5);
  // Far away, facing away, at the edge of what is accepted: nothing, and
  // quickly (the work is bounded by the grid).
  EXPECT_EQ(h.update(reading(1e9, -1e9, 0.0, 1e4, M_PI / 2, 1e4)), 0);
  EXPECT_EQ(h.update(reading(5.0, 0.5, 1e6, 1.0)), 0);  // a large yaw is an angle like any other
}

TEST(OccupancyGridTest, BadGridsAndReadingsAreRefusedWithAReason) {
  EXPECT_NE(messageOf([] { OccupancyGrid(0.0, 0, 0, 10, 10); }).find("resolution"),
            std::string::npos);
  EXPECT_NE(messageOf([] { OccupancyGrid(0.1, std::nan(""), 0, 10, 10); }).find("origin x"),
            std::string::npos);
  EXPECT_NE(messageOf([] { OccupancyGrid(0.1, 0, 0, 0, 10); }).find("width"), std::string::npos);
  EXPECT_NE(messageOf([] { OccupancyGrid(0.1, 0, 0, 65536, 65536); }).find("larger than"),
            std::string::npos);
  OccupancyParams p;
  p.hit = -1;
  EXPECT_NE(messageOf([&] { OccupancyGrid(0.1, 0, 0, 10, 10, p); }).find("hit"), std::string::npos);
  p = {};
  p.miss = 0.5;
  EXPECT_NE(messageOf([&] { OccupancyGrid(0.1, 0, 0, 10, 10, p); }).find("miss"),
            std::string::npos);

  OccupancyGrid g(0.1, 0.0, 0.0, 10, 10);
  EXPECT_NE(messageOf([&] { g.update(reading(0, 0, 0, std::nan(""))); }).find("range is NaN"),
            std::string::npos);
  EXPECT_NE(
      messageOf([&] { g.update(reading(std::nan(""), 0, 0, 1)); }).find("pose must be finite"),
      std::string::npos);
  EXPECT_NE(messageOf([&] { g.update(reading(0, 0, kInf, 1)); }).find("pose must be finite"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { g.update(reading(0, 0, 0, 1, 2.0)); }).find("half_angle"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { g.update(reading(0, 0, 0, 1, 0.1, -1)); }).find("max_range"),
            std::string::npos);
  SonarReading r = reading(0, 0, 0, 1);
  r.min_range = 3;
  EXPECT_NE(messageOf([&] { g.update(r); }).find("must be below max_range"), std::string::npos);
  EXPECT_EQ(g.data(), std::vector<int8_t>(100, -1));  // nothing was written
}

TEST(OccupancyGridTest, ASonarSweepMapsAWall) {
  // The rover at the origin turns in place twice in front of a wall whose
  // near face is at x = 1.95 (from y = -3 to 3); its eight sonars (30
  // degree cones, 4 m) fire at 10 Hz each. The map (in the odometry frame,
  // which starts at the rover's start) comes from their ranges and the
  // rover's odometry, with the simulator's encoder and sonar noise.
  sim::pinSoftwareDriver();
  const sim::World world = test::plainWorld(
      "  - {type: wall, name: wall, from: [2, -3], to: [2, 3], height: 0.5, thickness: 0.1}\n");
  sim::Simulator simulator(world, {});
  sim::Rover& rover = simulator.addRover("rover", test::roverModel(), {0, 0, 0});
  const sim::RoverModel& model = rover.model();
  ASSERT_EQ(model.sonars.size(), 8u);

  OccupancyGrid grid(0.05, -5.0, -5.0, 200, 200);
  sim::DriveCommand turn;
  turn.mode = sim::DriveMode::kVelocity;
  turn.angular = 0.5;  // rad/s: two turns in 25 s
  int readings = 0;
  for (int step = 0; step < 2500; ++step) {
    if (step % 20 == 0) {  // well within cmd_timeout
      ASSERT_TRUE(rover.drive().command(turn).accepted());
    }
    simulator.step();
    const sim::Pose2 odom = rover.drive().odometry().pose;
    for (size_t k = 0; k < model.sonars.size(); ++k) {
      if (!rover.sonarFresh(k)) continue;
      const sim::SonarModel& sonar = model.sonars[k];
      const Eigen::Isometry3d mount =
          rover.linkPoses()[sonar.link] * sonar.origin;  // in base_footprint
      const double mx = mount.translation().x(), my = mount.translation().y();
      const double myaw = std::atan2(mount.linear()(1, 0), mount.linear()(0, 0));
      SonarReading s;
      s.pose = {odom.x + mx * std::cos(odom.yaw) - my * std::sin(odom.yaw),
                odom.y + mx * std::sin(odom.yaw) + my * std::cos(odom.yaw), odom.yaw + myaw};
      s.range = rover.sonarRanges()[k];
      s.half_angle = sonar.fieldOfView() / 2;
      s.min_range = sonar.range_min;
      s.max_range = sonar.range_max;
      grid.update(s);
      ++readings;
    }
  }
  EXPECT_NEAR(readings, 2000, 10);  // 8 sonars at 10 Hz for 25 s

  // Within a metre of the wall's middle, each row of cells: the wall's
  // face (x in [1.85, 2.05]) occupied; the floor between the rover and the
  // wall (x in [0.4, 1.7]) free; behind the wall (x in [2.15, 3.5])
  // unknown, as the wall shadows it.
  const std::vector<int8_t> data = grid.data();
  int rows = 0, wall_rows = 0, free_cells = 0, floor_cells = 0, behind_known = 0;
  for (int j = 0; j < grid.height(); ++j) {
    const double y = grid.cellCentreY(j);
    if (std::fabs(y) > 1.0) continue;
    ++rows;
    int best = -1;
    for (int i = 0; i < grid.width(); ++i) {
      const double x = grid.cellCentreX(i);
      const int8_t v = data[static_cast<size_t>(j) * grid.width() + i];
      if (x >= 1.85 && x <= 2.05) best = std::max<int>(best, v);
      if (x >= 0.4 && x <= 1.7) {
        ++floor_cells;
        free_cells += v >= 0 && v < 50;
      }
      if (x >= 2.15 && x <= 3.5) behind_known += v != -1;
    }
    wall_rows += best > 50;
  }
  EXPECT_EQ(rows, 40);
  EXPECT_GE(wall_rows, 0.9 * rows);
  EXPECT_GE(free_cells, 0.95 * floor_cells);
  EXPECT_EQ(behind_known, 0);
}

}  // namespace
}  // namespace sstar::vision
