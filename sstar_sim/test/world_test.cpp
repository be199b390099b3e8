// The world file loader: the shipped worlds, every key, every kind of error
// with its position, and hostile input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "sstar_sim/world.h"

namespace sstar::sim {
namespace {

namespace fs = std::filesystem;

const std::string kWorlds = std::string(SSTAR_SIM_DIR) + "/worlds/";

/// The rendered errors of loading `text` as "w.yaml".
std::vector<std::string> errorsOf(const std::string& text, World* out = nullptr) {
  World w;
  std::vector<WorldError> errors;
  const bool ok = loadWorldFromString(text, "w.yaml", w, errors);
  EXPECT_EQ(ok, errors.empty());
  if (out) *out = w;
  std::vector<std::string> lines;
  for (const auto& e : errors) lines.push_back(e.str());
  return lines;
}

/// The one error of loading `text`.
std::string errorOf(const std::string& text) {
  std::vector<std::string> e = errorsOf(text);
  EXPECT_EQ(e.size(), 1u) << ::testing::PrintToString(e);
  return e.empty() ? "" : e[0];
}

const std::string kHead = "version: 1\nground: {size: 20}\n";

// ---------------------------------------------------------------------------
// The shipped worlds.

class ShippedWorld : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedWorld, LoadsWithoutErrors) {
  World w;
  std::vector<WorldError> errors;
  EXPECT_TRUE(loadWorld(kWorlds + GetParam(), w, errors));
  for (const auto& e : errors) ADD_FAILURE() << e.str();
  EXPECT_EQ(w.version, 1);
  EXPECT_GT(w.ground.size_x, 0);
  EXPECT_FALSE(w.robots.empty());
  EXPECT_EQ(w.directory, fs::absolute(kWorlds + GetParam()).parent_path().string());
}

INSTANTIATE_TEST_SUITE_P(Worlds, ShippedWorld,
                         ::testing::Values("empty.world.yaml", "target_field.world.yaml", "open_field.world.yaml", "crate_field.world.yaml",
                                           "cluttered.world.yaml", "kerbs.world.yaml"));

TEST(ShippedWorlds, EmptyHasOnlyGroundAndSky) {
  World w;
  std::vector<WorldError> errors;
  ASSERT_TRUE(loadWorld(kWorlds + "empty.world.yaml", w, errors));
  EXPECT_TRUE(w.objects.empty());
  EXPECT_TRUE(w.sky.gradient);
  ASSERT_EQ(w.robots.size(), 1u);
  EXPECT_EQ(w.robots[0].urdf, "package://sstar_description/urdf/sstar_rover.urdf");
}

TEST(ShippedWorlds, TargetFieldHasTheThesisFeatures) {
  World w;
  std::vector<WorldError> errors;
  ASSERT_TRUE(loadWorld(kWorlds + "target_field.world.yaml", w, errors));
  const struct {
    const char* name;
    double r, g, b;
  } targets[] = {{"red_target", 0.9, 0.1, 0.1},
                 {"green_target", 0.1, 0.75, 0.1},
                 {"blue_target", 0.1, 0.2, 0.9}};
  for (const auto& t : targets) {
    const Object* o = w.find(t.name);
    ASSERT_NE(o, nullptr) << t.name;
    EXPECT_EQ(o->kind, ObjectKind::kSphere);
    EXPECT_DOUBLE_EQ(o->colour.r, t.r);
    EXPECT_DOUBLE_EQ(o->colour.g, t.g);
    EXPECT_DOUBLE_EQ(o->colour.b, t.b);
    EXPECT_TRUE(o->interaction.camera && o->interaction.sonar && o->interaction.collides);
  }
  const Object* a = w.find("A");
  const Object* b = w.find("B");
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->texture.kind, TextureKind::kNone);
  EXPECT_NE(a->texture.kind, b->texture.kind);  // told apart by pattern
  int rocks = 0, walls = 0, pebbles = 0;
  for (const Object& o : w.objects) {
    rocks += o.kind == ObjectKind::kRock && o.interaction.collides;
    pebbles += o.kind == ObjectKind::kRock && o.interaction.traversable;
    walls += o.kind == ObjectKind::kWall;
  }
  EXPECT_GE(rocks, 3);
  EXPECT_GE(pebbles, 1);
  EXPECT_EQ(walls, 4);
  const RobotStart* rover = w.findRobot("rover");
  ASSERT_NE(rover, nullptr);
  // The rocks lie between the start and the targets.
  for (const Object& o : w.objects) {
    if (o.kind == ObjectKind::kRock) {
      EXPECT_GT(o.x, rover->x);
      EXPECT_LT(o.x, w.find("red_target")->x);
    }
  }
}

TEST(ShippedWorlds, ClutteredIsWalledAndFull) {
  World w;
  std::vector<WorldError> errors;
  ASSERT_TRUE(loadWorld(kWorlds + "cluttered.world.yaml", w, errors));
  EXPECT_GE(w.objects.size(), 30u);
  EXPECT_EQ(w.robots.size(), 2u);
  EXPECT_EQ(w.lights.size(), 2u);
}

// ---------------------------------------------------------------------------
// Every key.

TEST(WorldKeys, EveryKeyIsRead) {
  const fs::path dir = fs::temp_directory_path() / "sstar_world_keys";
  fs::create_directories(dir);
  {
    std::ofstream png(dir / "tex.png", std::ios::binary);
    png << "\x89PNG\r\n\x1a\n rest of the image";
    std::ofstream urdf(dir / "r.urdf");
    urdf << "<robot name='r'/>";
  }
  const std::string text = R"(version: 1
name: all
description: every key
ground:
  size: [30, 10]
  colour: [0.1, 0.2, 0.3]
  texture: checker
  texture_colour: white
  texture_scale: 2
  friction: 0.5
sky:
  colour: black
  horizon_colour: [0.9, 0.8, 0.7]
ambient: 0.25
lights:
  - {direction: [0, 0, -2], intensity: 0.5, colour: [1, 0.5, 0]}
robots:
  - {name: r1, x: -10, y: 0, yaw: 3.5, urdf: r.urdf, radius: 0.5}
  - {name: r2, x: -12, y: 2}
objects:
  - {type: sphere, name: s, x: 1, y: 2, z: 0.5, yaw: 0.1, radius: 0.2, colour: blue,
     texture: tex.png, texture_colour: red, texture_scale: 0.1,
     collides: false, sonar: false, camera: false, traversable: true}
  - {type: cube, x: 3, y: 0, size: [1, 2, 3], texture: stripes}
  - {type: cylinder, x: 5, y: 0, radius: 0.4, height: 2, texture: noise}
  - {type: rock, x: 7, y: 0, size: 0.5, seed: 42, vertices: 12, irregularity: 0.6}
  - {type: wall, from: [0, -3], to: [4, 0], z: 0.1, height: 0.7, thickness: 0.2}
)";
  World w;
  std::vector<WorldError> errors;
  ASSERT_TRUE(loadWorldFromString(text, (dir / "w.yaml").string(), w, errors))
      << (errors.empty() ? "" : errors[0].str());
  EXPECT_EQ(w.name, "all");
  EXPECT_EQ(w.description, "every key");
  EXPECT_DOUBLE_EQ(w.ground.size_x, 30);
  EXPECT_DOUBLE_EQ(w.ground.size_y, 10);
  EXPECT_DOUBLE_EQ(w.ground.colour.g, 0.2);
  EXPECT_EQ(w.ground.texture.kind, TextureKind::kChecker);
  EXPECT_DOUBLE_EQ(w.ground.texture.colour2.r, 1);
  EXPECT_DOUBLE_EQ(w.ground.texture.scale, 2);
  EXPECT_DOUBLE_EQ(w.ground.friction, 0.5);
  EXPECT_DOUBLE_EQ(w.sky.colour.r, 0.02);
  EXPECT_TRUE(w.sky.gradient);
  EXPECT_DOUBLE_EQ(w.sky.horizon_colour.b, 0.7);
  EXPECT_DOUBLE_EQ(w.ambient, 0.25);
  ASSERT_EQ(w.lights.size(), 1u);
  EXPECT_DOUBLE_EQ(w.lights[0].direction.z, -1);  // normalised
  EXPECT_DOUBLE_EQ(w.lights[0].intensity, 0.5);
  EXPECT_DOUBLE_EQ(w.lights[0].colour.g, 0.5);
  ASSERT_EQ(w.robots.size(), 2u);
  EXPECT_EQ(w.robots[0].name, "r1");
  EXPECT_DOUBLE_EQ(w.robots[0].x, -10);
  EXPECT_NEAR(w.robots[0].yaw, 3.5 - 2 * M_PI, 1e-12);  // normalised to [-pi, pi)
  EXPECT_EQ(w.robots[0].urdf, (dir / "r.urdf").string());
  EXPECT_DOUBLE_EQ(w.robots[0].radius, 0.5);
  EXPECT_EQ(w.robots[0].line, 18);
  EXPECT_EQ(w.robots[0].column, 5);
  EXPECT_DOUBLE_EQ(w.robots[1].y, 2);
  EXPECT_DOUBLE_EQ(w.robots[1].radius, 0.3);
  ASSERT_EQ(w.objects.size(), 5u);

  const Object& s = w.objects[0];
  EXPECT_EQ(s.kind, ObjectKind::kSphere);
  EXPECT_EQ(s.name, "s");
  EXPECT_EQ(s.line, 21);
  EXPECT_DOUBLE_EQ(s.x, 1);
  EXPECT_DOUBLE_EQ(s.y, 2);
  EXPECT_DOUBLE_EQ(s.z, 0.5);
  EXPECT_DOUBLE_EQ(s.yaw, 0.1);
  EXPECT_DOUBLE_EQ(s.radius, 0.2);
  EXPECT_DOUBLE_EQ(s.size.z, 0.4);
  EXPECT_DOUBLE_EQ(s.centreZ(), 0.7);
  EXPECT_DOUBLE_EQ(s.colour.b, 0.9);
  EXPECT_EQ(s.texture.kind, TextureKind::kImage);
  EXPECT_EQ(s.texture.image, (dir / "tex.png").string());
  EXPECT_DOUBLE_EQ(s.texture.colour2.r, 0.9);
  EXPECT_DOUBLE_EQ(s.texture.scale, 0.1);
  EXPECT_FALSE(s.interaction.collides);
  EXPECT_FALSE(s.interaction.sonar);
  EXPECT_FALSE(s.interaction.camera);
  EXPECT_TRUE(s.interaction.traversable);

  const Object& c = w.objects[1];
  EXPECT_EQ(c.kind, ObjectKind::kCube);
  EXPECT_DOUBLE_EQ(c.size.y, 2);
  EXPECT_DOUBLE_EQ(c.size.z, 3);
  EXPECT_EQ(c.texture.kind, TextureKind::kStripes);
  EXPECT_TRUE(c.interaction.collides && c.interaction.sonar && c.interaction.camera);
  EXPECT_FALSE(c.interaction.traversable);

  const Object& cy = w.objects[2];
  EXPECT_EQ(cy.kind, ObjectKind::kCylinder);
  EXPECT_DOUBLE_EQ(cy.size.x, 0.8);
  EXPECT_DOUBLE_EQ(cy.size.z, 2);
  EXPECT_EQ(cy.texture.kind, TextureKind::kNoise);

  const Object& r = w.objects[3];
  EXPECT_EQ(r.kind, ObjectKind::kRock);
  EXPECT_DOUBLE_EQ(r.size.y, 0.5);
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.vertices, 12);
  EXPECT_DOUBLE_EQ(r.irregularity, 0.6);

  const Object& wall = w.objects[4];
  EXPECT_EQ(wall.kind, ObjectKind::kWall);
  EXPECT_DOUBLE_EQ(wall.x1, 0);
  EXPECT_DOUBLE_EQ(wall.y1, -3);
  EXPECT_DOUBLE_EQ(wall.x2, 4);
  EXPECT_DOUBLE_EQ(wall.x, 2);
  EXPECT_DOUBLE_EQ(wall.y, -1.5);
  EXPECT_DOUBLE_EQ(wall.z, 0.1);
  EXPECT_DOUBLE_EQ(wall.yaw, std::atan2(3, 4));
  EXPECT_DOUBLE_EQ(wall.size.x, 5);
  EXPECT_DOUBLE_EQ(wall.size.y, 0.2);
  EXPECT_DOUBLE_EQ(wall.size.z, 0.7);
  fs::remove_all(dir);
}

TEST(WorldKeys, Defaults) {
  World w;
  EXPECT_TRUE(errorsOf(kHead + "objects:\n  - {type: rock, x: 1, y: 1, size: 0.3}\n", &w).empty());
  EXPECT_TRUE(w.name.empty());
  EXPECT_FALSE(w.sky.gradient);
  ASSERT_EQ(w.lights.size(), 1u);  // a default sun
  EXPECT_LT(w.lights[0].direction.z, 0);
  EXPECT_TRUE(w.robots.empty());  // the launch file gives them
  ASSERT_EQ(w.objects.size(), 1u);
  EXPECT_EQ(w.objects[0].vertices, 24);
  EXPECT_DOUBLE_EQ(w.objects[0].irregularity, 0.3);
  EXPECT_DOUBLE_EQ(w.objects[0].z, 0);
  EXPECT_TRUE(errorsOf(kHead + "lights: []\n", &w).empty());
  EXPECT_TRUE(w.lights.empty());
}

TEST(WorldKeys, TraversableObjectsDoNotCollideByDefault) {
  World w;
  EXPECT_TRUE(errorsOf(kHead + "objects:\n  - {type: rock, x: 0, y: 0, size: [0.2, 0.2, 0.03], "
                               "traversable: true}\nrobots: [{name: r, x: 0, y: 0}]\n",
                       &w)
                  .empty());
  EXPECT_FALSE(w.objects[0].interaction.collides);
}

TEST(Rock, VerticesAreReproducibleAndInsideTheBox) {
  Object rock;
  rock.kind = ObjectKind::kRock;
  rock.size = Vec3{0.8, 0.5, 0.3};
  rock.seed = 7;
  rock.vertices = 30;
  rock.irregularity = 0.5;
  const std::vector<Vec3> a = rockVertices(rock), b = rockVertices(rock);
  ASSERT_EQ(a.size(), 30u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].z, b[i].z);
    EXPECT_LE(std::abs(a[i].x), 0.4);
    EXPECT_LE(std::abs(a[i].y), 0.25);
    EXPECT_LE(std::abs(a[i].z), 0.15);
  }
  rock.seed = 8;
  EXPECT_NE(rockVertices(rock)[0].x, a[0].x);
}

// ---------------------------------------------------------------------------
// Errors: each names file:line:col and what is wrong.

TEST(WorldErrors, Format) {
  EXPECT_EQ((WorldError{"f.yaml", 3, 7, "bad"}).str(), "f.yaml:3:7: error: bad");
  EXPECT_EQ((WorldError{"f.yaml", 0, 0, "bad"}).str(), "f.yaml: error: bad");
}

TEST(WorldErrors, UnknownKeyWithSuggestion) {
  EXPECT_EQ(errorsOf(kHead + "objects:\n  - type: sphere\n    x: 0\n    y: 1\n    radus: 1\n"),
            (std::vector<std::string>{
                "w.yaml:4:5: error: a sphere needs a 'radius'",
                "w.yaml:7:5: error: unknown key 'radus' in a sphere; did you mean 'radius'?"}));
  EXPECT_EQ(errorOf(kHead + "gravity: 9.8\n"),
            "w.yaml:3:1: error: unknown key 'gravity' in the world (its keys: 'version', 'name', "
            "'description', 'ground', 'sky', 'ambient', 'lights', 'robots', 'objects')");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: 0, y: 1, radius: 1, size: 2}]\n"),
            "w.yaml:3:49: error: unknown key 'size' in a sphere (only for rock, cube)");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: wall, x: 0, from: [0, 0], to: [1, 0]}]\n"),
            "w.yaml:3:24: error: unknown key 'x' in a wall (a wall is placed by 'from' and "
            "'to')");
}

TEST(WorldErrors, WrongTypes) {
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: 0, y: 1, radius: big}]\n"),
            "w.yaml:3:46: error: 'radius' must be a number (m), found 'big'");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: '0', y: 1, radius: 1}]\n"),
            "w.yaml:3:29: error: 'x' must be a number (m), found the text '0'");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: cube, x: 0, y: 1, size: 1, sonar: maybe}]\n"),
            "w.yaml:3:52: error: 'sonar' must be true or false, found 'maybe'");
  EXPECT_EQ(errorOf(kHead + "objects: {type: cube}\n"),
            "w.yaml:3:10: error: 'objects' must be a list ('- ...' lines or [a, b]), found a map");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: cube, x: 0, y: 1, size: [1, 2]}]\n"),
            "w.yaml:3:42: error: 'size' must be a length or [x, y, z] (m), found a list of 2");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: blob, x: 0}]\n"),
            "w.yaml:3:18: error: unknown object type 'blob' (one of 'rock', 'cube', 'sphere', "
            "'cylinder', 'wall')");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphre, x: 0}]\n"),
            "w.yaml:3:18: error: unknown object type 'sphre'; did you mean 'sphere'?");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: rock, x: 0, y: 1, size: 1, seed: -1}]\n"),
            "w.yaml:3:51: error: 'seed' must be a whole number from 0 to 4294967295, found '-1'");
  EXPECT_EQ(errorOf(kHead + "sky: {colour: gren}\n"),
            "w.yaml:3:15: error: unknown colour 'gren'; did you mean 'green'?");
  EXPECT_EQ(errorOf(kHead + "sky: {colour: skyblue}\n"),
            "w.yaml:3:15: error: unknown colour 'skyblue' (write [r, g, b] with each in [0, 1], "
            "or one of 'red', 'green', 'blue', 'yellow', 'cyan', 'magenta', 'orange', 'white', "
            "'black', 'grey', 'gray', 'brown', 'sand', 'rock')");
  EXPECT_EQ(errorOf(kHead + "sky: {colour: [1, 2, 0]}\n"),
            "w.yaml:3:19: error: each number of 'colour' must be at most 1, found 2");
}

TEST(WorldErrors, MissingRequiredKeys) {
  EXPECT_EQ(errorOf(kHead + "objects:\n  - {type: sphere, x: 0, y: 1}\n"),
            "w.yaml:4:5: error: a sphere needs a 'radius'");
  EXPECT_EQ(errorOf(kHead + "objects:\n  - {x: 0, y: 1}\n"),
            "w.yaml:4:5: error: an object needs a 'type'");
  EXPECT_EQ(errorOf("version: 1\n"), "w.yaml:1:1: error: the world needs a 'ground'");
  EXPECT_EQ(errorOf("ground: {size: 1}\n"), "w.yaml:1:1: error: the world needs a 'version'");
  EXPECT_EQ(errorOf("version: 1\nground: {colour: red}\n"),
            "w.yaml:2:9: error: the ground needs a 'size'");
  EXPECT_EQ(errorOf(kHead + "robots: [{x: 0, y: 0}]\n"),
            "w.yaml:3:10: error: a robot needs a 'name'");
}

TEST(WorldErrors, AllProblemsInOneRun) {
  const std::vector<std::string> e = errorsOf(kHead +
                                              "objects:\n"
                                              "  - {type: sphere, x: 0, y: 1, radius: -1}\n"
                                              "  - {type: cube, x: 0, y: 5, size: 0}\n"
                                              "  - {type: wall, from: [1, 1], to: [1, 1]}\n");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0], "w.yaml:4:40: error: 'radius' must be at least 0.001 m, found -1");
  EXPECT_EQ(e[1], "w.yaml:5:36: error: 'size' must be at least 0.001 m, found 0");
  EXPECT_EQ(e[2], "w.yaml:6:36: error: a wall's 'from' and 'to' must be at least 0.001 m apart");
}

TEST(WorldErrors, NonFiniteAndHugeNumbers) {
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: .nan, y: 1, radius: 1}]\n"),
            "w.yaml:3:29: error: 'x' must be a finite number, found '.nan'");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: 0, y: -.inf, radius: 1}]\n"),
            "w.yaml:3:35: error: 'y' must be a finite number, found '-.inf'");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: 0, y: 0, radius: 1e300}]\n"),
            "w.yaml:3:46: error: 'radius' must be at most 10000 m, found 1e+300");
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, x: 0, y: 0, radius: 1e400}]\n"),
            "w.yaml:3:46: error: 'radius' must be a finite number, found '1e400'");
  EXPECT_EQ(errorOf("version: 1\nground: {size: 1e300}\n"),
            "w.yaml:2:16: error: 'size' must be at most 10000 m, found 1e+300");
  EXPECT_EQ(errorOf("version: 99999999999999999999\nground: {size: 1}\n"),
            "w.yaml:1:10: error: 'version' must be a whole number from 0 to 1000000, found "
            "'99999999999999999999'");
}

TEST(WorldErrors, Version) {
  EXPECT_EQ(errorOf("version: 2\nground: {size: 1}\n"),
            "w.yaml:1:10: error: unsupported world format version 2 (this simulator reads "
            "version 1)");
}

TEST(WorldErrors, DuplicateNamesAndKeys) {
  EXPECT_EQ(errorOf(kHead + "objects:\n  - {type: sphere, name: t, x: 0, y: 1, radius: 1}\n"
                            "  - {type: cube, name: t, x: 3, y: 1, size: 1}\n"),
            "w.yaml:5:5: error: the name 't' is used twice (first at line 4); names must be "
            "unique");
  EXPECT_EQ(errorOf(kHead + "robots: [{name: t, x: 5, y: 5}]\n"
                            "objects: [{type: sphere, name: t, x: 0, y: 1, radius: 1}]\n"),
            "w.yaml:3:10: error: the name 't' is used twice (first at line 4); names must be "
            "unique");
  EXPECT_EQ(errorOf(kHead + "ambient: 0.1\nambient: 0.2\n"),
            "w.yaml:4:1: error: key 'ambient' appears twice in the world (first at line 3)");
}

TEST(WorldErrors, RobotStartsMustBeClear) {
  EXPECT_EQ(errorOf(kHead + "robots:\n  - {name: r, x: 0, y: 0}\n"
                            "objects:\n  - {type: cube, name: box, x: 0.35, y: 0, size: 0.2}\n"),
            "w.yaml:4:5: error: robot 'r' starts inside or against cube 'box' (line 6): its "
            "clearance radius of 0.3 m overlaps it");
  EXPECT_EQ(errorOf(kHead + "robots:\n  - {name: r, x: 0, y: 0}\n"
                            "objects:\n  - {type: wall, from: [-1, 0.25], to: [1, 0.25]}\n"),
            "w.yaml:4:5: error: robot 'r' starts inside or against wall (line 6): its clearance "
            "radius of 0.3 m overlaps it");
  EXPECT_EQ(errorOf(kHead + "robots:\n  - {name: a, x: 0, y: 0}\n  - {name: b, x: 0.5, y: 0}\n"),
            "w.yaml:5:5: error: robots 'a' (line 4) and 'b' start too close together (0.5 m "
            "apart; their clearance radii add up to 0.6 m)");
  // Clear of a solid object, over a traversable one, under a high one: fine.
  EXPECT_TRUE(errorsOf(kHead + "robots:\n  - {name: r, x: 0, y: 0}\n"
                               "objects:\n  - {type: cube, x: 0.51, y: 0, size: 0.4}\n"
                               "  - {type: cube, x: 0, y: 0, z: 1, size: 0.4}\n"
                               "  - {type: cube, x: 0, y: 0, size: 0.4, collides: false}\n")
                  .empty());
}

TEST(WorldErrors, OffTheGround) {
  EXPECT_EQ(errorOf(kHead + "objects: [{type: sphere, name: s, x: 10.5, y: 0, radius: 1}]\n"),
            "w.yaml:3:11: error: sphere 's' (line 3) is not on the ground (20 x 20 m, centred "
            "on the origin)");
  EXPECT_EQ(errorOf(kHead + "robots: [{name: r, x: 0, y: -11}]\n"),
            "w.yaml:3:10: error: robot 'r' starts off the ground (20 x 20 m, centred on the "
            "origin)");
}

TEST(WorldErrors, TraversableAndCollides) {
  EXPECT_EQ(errorOf(kHead + "objects: [{type: rock, x: 0, y: 1, size: 1, collides: true, "
                            "traversable: true}]\n"),
            "w.yaml:3:45: error: a rock cannot both collide and be traversable (the rover "
            "drives over a traversable object; leave 'collides' out or set it to false)");
}

TEST(WorldErrors, Textures) {
  EXPECT_EQ(errorOf(kHead + "objects: [{type: cube, x: 0, y: 1, size: 1, texture: chequer}]\n"),
            "w.yaml:3:54: error: unknown texture 'chequer'; did you mean 'checker'?");
  EXPECT_EQ(errorOf("version: 1\nground: {size: 1, texture: wood}\n"),
            "w.yaml:2:28: error: unknown texture 'wood' (built-in textures: 'none', 'checker', "
            "'stripes', 'noise', or a .png file relative to the world file)");
  const fs::path dir = fs::temp_directory_path() / "sstar_world_tex";
  fs::create_directories(dir);
  { std::ofstream(dir / "fake.png") << "not a png"; }
  World w;
  std::vector<WorldError> errors;
  EXPECT_FALSE(loadWorldFromString("version: 1\nground: {size: 1, texture: fake.png}\n",
                                   (dir / "w.yaml").string(), w, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 2);
  EXPECT_EQ(errors[0].column, 28);
  EXPECT_EQ(errors[0].message, "texture file 'fake.png' is not a PNG image");
  errors.clear();
  EXPECT_FALSE(loadWorldFromString("version: 1\nground: {size: 1, texture: gone.png}\n",
                                   (dir / "w.yaml").string(), w, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message,
            "texture file 'gone.png' not found (looked for '" + (dir / "gone.png").string() + "')");
  fs::remove_all(dir);
}

TEST(WorldErrors, Urdf) {
  EXPECT_EQ(errorOf(kHead + "robots: [{name: r, x: 0, y: 0, urdf: 'package://nopath'}]\n"),
            "w.yaml:3:38: error: 'urdf' must be package://<package>/<path>, found the text "
            "'package://nopath'");
  World w;
  EXPECT_TRUE(errorsOf(kHead + "robots: [{name: r, x: 0, y: 0, urdf: 'package://p/a.urdf'}]\n", &w)
                  .empty());
  EXPECT_EQ(w.robots[0].urdf, "package://p/a.urdf");
}

TEST(WorldErrors, Names) {
  EXPECT_EQ(errorOf(kHead + "objects: [{type: cube, name: 'red target', x: 0, y: 1, size: 1}]\n"),
            "w.yaml:3:30: error: 'name' must be a name (a letter or '_', then letters, digits and "
            "'_'), found the text 'red target'");
}

TEST(WorldErrors, YamlSyntax) {
  EXPECT_EQ(errorOf("version: 1\nground: [1, 2\n"),
            "w.yaml:3:1: error: invalid YAML: end of sequence flow not found");
  EXPECT_EQ(errorOf("version: 1\n---\nversion: 1\n"),
            "w.yaml:2:1: error: a world file holds one YAML document; this is a second one");
  EXPECT_EQ(errorOf(""),
            "w.yaml:1:1: error: the world file is empty (it needs at least "
            "'version: 1' and a 'ground')");
  EXPECT_EQ(errorOf("- 1\n- 2\n"),
            "w.yaml:1:1: error: the world must be a map of keys (such as 'key: value'), found a "
            "list");
}

TEST(WorldErrors, Files) {
  World w;
  std::vector<WorldError> errors;
  EXPECT_FALSE(loadWorld("/nonexistent/x.world.yaml", w, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].str(), "/nonexistent/x.world.yaml: error: no such world file");
  errors.clear();
  EXPECT_FALSE(loadWorld(fs::temp_directory_path().string(), w, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].message, "not a regular file");
}

// ---------------------------------------------------------------------------
// Hostile input: clear errors, bounded time and memory, no crash.

/// Loads `text` and returns its errors. That the load ends at all is what
/// the loader's bounds guarantee (a hang would be caught by the test
/// runner's time limit); how fast it ends is not a unit test's business.
std::vector<WorldError> hostile(const std::string& text) {
  World w;
  std::vector<WorldError> errors;
  EXPECT_FALSE(loadWorldFromString(text, "h.yaml", w, errors));
  EXPECT_FALSE(errors.empty());
  EXPECT_LE(errors.size(), 102u);  // the cap, "too complex" and the cap's notice
  return errors;
}

bool anyMentions(const std::vector<WorldError>& errors, const std::string& words) {
  for (const auto& e : errors) {
    if (e.message.find(words) != std::string::npos) return true;
  }
  return false;
}

TEST(Hostile, TooManyObjects) {
  std::string text = kHead + "objects: [";
  for (int i = 0; i < 20001; ++i) text += "{},";
  text += "]\n";
  auto e = hostile(text);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].str(), "h.yaml:3:10: error: too many objects (20001; at most 20000)");
}

TEST(Hostile, TenMillionObjects) {
  std::string text = kHead + "objects:\n";
  text.reserve(40u << 20);
  for (int i = 0; i < 10000000; ++i) text += "- {}\n";
  auto e = hostile(text);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].message, "the world file is too large (" + std::to_string(text.size()) +
                              " bytes; at most 4194304)");
}

TEST(Hostile, TooManyNodes) {
  std::string text = kHead + "junk: [";
  for (int i = 0; i < 1100000; ++i) text += "0,";
  text += "]\n";
  auto e = hostile(text);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].message, "the world file is too complex (more than 1048576 YAML nodes)");
}

TEST(Hostile, ManyErrorsAreCapped) {
  std::string text = kHead + "objects:\n";
  for (int i = 0; i < 500; ++i) text += "- {type: sphere, x: 0, y: 0, radius: -1}\n";
  auto e = hostile(text);
  ASSERT_EQ(e.size(), 101u);
  EXPECT_EQ(e.back().str(),
            "h.yaml: error: too many errors (more than 100); the rest are not "
            "shown");
}

TEST(Hostile, DeepNesting) {
  for (const char* open : {"[", "{a: "}) {
    std::string text = kHead + "objects: ";
    for (int i = 0; i < 100000; ++i) text += open;
    auto e = hostile(text);
    ASSERT_EQ(e.size(), 1u);
    EXPECT_EQ(e[0].message,
              "invalid YAML: nested too deeply (more than 500 levels of lists and maps)");
  }
  // Deep but within yaml-cpp's limit, in a key the loader does not read.
  std::string text = kHead + "objects: [{type: cube, x: 0, y: 0, size: 1, junk: ";
  for (int i = 0; i < 400; ++i) text += "[";
  for (int i = 0; i < 400; ++i) text += "]";
  text += "}]\n";
  auto e = hostile(text);
  EXPECT_TRUE(anyMentions(e, "unknown key 'junk' in a cube"));
}

TEST(Hostile, AliasBombs) {
  // Billion laughs in a value the loader reads as a list of numbers.
  std::string laughs = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 9; ++i) {
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j)
      laughs += std::string(j ? ", " : "") + "*a" + std::to_string(i - 1);
    laughs += "]\n";
  }
  auto e = hostile(kHead + laughs + "sky: {colour: *a8}\nobjects: *a8\n");
  EXPECT_TRUE(anyMentions(e, "'colour' must be a colour name or [r, g, b]"));
  EXPECT_TRUE(anyMentions(e, "too many objects (10; at most") ||
              anyMentions(e, "must be a map of keys"));
  // One wide map, aliased as every object: the node budget stops it.
  std::string wide = kHead + "m: &m {";
  for (int i = 0; i < 50000; ++i) wide += "k" + std::to_string(i) + ": 1, ";
  wide += "type: cube}\nobjects: [";
  for (int i = 0; i < 20000; ++i) wide += "*m,";
  wide += "]\n";
  e = hostile(wide);
  EXPECT_TRUE(anyMentions(e, "the world is too complex"));
}

TEST(Hostile, BinaryGarbage) {
  std::mt19937 gen(1);
  for (int round = 0; round < 200; ++round) {
    std::string text(1 + gen() % 2000, '\0');
    for (char& c : text) c = static_cast<char>(gen() & 0xff);
    if (round % 2) text = kHead + text;  // garbage after a good start
    World w;
    std::vector<WorldError> errors;
    loadWorldFromString(text, "g.yaml", w, errors);  // must not crash or throw
  }
  hostile(std::string("version: 1\n\0\0\0\xff\xfe", 16));
  hostile(",\n");
  hostile("version: 1\nground: {size: 1}\n,\n");
  hostile("\xef\xbb\xbfversion: [\x80\x81]\n");
}

}  // namespace
}  // namespace sstar::sim
