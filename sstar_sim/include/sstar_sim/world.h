// The simulator's world: what a world file (docs/world.md) describes, and its
// loader. Plain C++17 with yaml-cpp, no ROS.
//
// Units are SI (m, rad) and axes follow REP 103: x forward (east), y left
// (north), z up; yaw is counter-clockwise about z from the x axis.
#ifndef SSTAR_SIM_WORLD_H
#define SSTAR_SIM_WORLD_H

#include <cstdint>
#include <string>
#include <vector>

namespace sstar::sim {

/// One problem in a world file. line and column are 1-based; 0 means the
/// file as a whole (it could not be read, or is too large).
struct WorldError {
  std::string file;
  int line = 0;
  int column = 0;
  std::string message;

  /// "file:line:col: error: message" (or "file: error: message" at line 0).
  std::string str() const;
};

struct Vec3 {
  double x = 0, y = 0, z = 0;
};

/// Linear RGB, each in [0, 1].
struct Colour {
  double r = 0.6, g = 0.6, b = 0.6;
};

enum class TextureKind { kNone, kChecker, kStripes, kNoise, kImage };

/// How a surface is painted: its colour alone (kNone), a built-in pattern
/// in the object's colour and `colour2` with period `scale` (m), or a PNG
/// image (`image`: an absolute path, or relative to the working directory
/// when the world was loaded from a string without a directory).
struct Texture {
  TextureKind kind = TextureKind::kNone;
  std::string image;
  Colour colour2{0.1, 0.1, 0.1};
  double scale = 0.25;
};

/// How an object takes part in the simulation.
struct Interaction {
  bool collides = true;      // solid: bumpers touch it, the rover cannot drive through
  bool sonar = true;         // sonar rays return from it
  bool camera = true;        // the cameras (and the bird's-eye view) render it
  bool traversable = false;  // the rover drives over it (never also collides)
};

enum class ObjectKind { kRock, kCube, kSphere, kCylinder, kWall };

/// "rock", "cube", "sphere", "cylinder", "wall".
const char* kindName(ObjectKind kind);

/// A terrain feature. Every kind has the same placement: (x, y) the centre
/// of its footprint, z the height of its bottom above the ground (0 = it
/// rests on the ground), yaw about z; and `size`, the full extents along
/// its own x, y, z axes. Kind-specific values are kept as written.
struct Object {
  ObjectKind kind = ObjectKind::kCube;
  std::string name;  // empty = unnamed; else unique in the world
  int line = 0;      // where the object starts in the file (1-based)
  int column = 0;
  double x = 0, y = 0, z = 0, yaw = 0;
  Vec3 size;                // full extents (m)
  double radius = 0;        // sphere, cylinder
  double x1 = 0, y1 = 0;    // wall: from
  double x2 = 0, y2 = 0;    // wall: to
  uint32_t seed = 0;        // rock: random generator seed
  int vertices = 24;        // rock: points of its convex hull
  double irregularity = 0;  // rock: 0 = ellipsoid, up to 0.9
  Colour colour;
  Texture texture;
  Interaction interaction;

  /// The height of the object's centre above the ground.
  double centreZ() const { return z + size.z / 2; }
};

struct Ground {
  double size_x = 0, size_y = 0;  // centred on the origin
  Colour colour{0.55, 0.47, 0.38};
  Texture texture;
  double friction = 0.8;  // Coulomb coefficient between wheels and ground
};

struct Sky {
  Colour colour{0.45, 0.62, 0.85};  // at the zenith
  bool gradient = false;            // whether horizon_colour was given
  Colour horizon_colour{0.45, 0.62, 0.85};
};

/// A directional light; `direction` is the way its light travels (unit
/// length after loading; a sun high in the sky points down, z < 0).
struct Light {
  Vec3 direction{0, 0, -1};
  double intensity = 1.0;
  Colour colour{1, 1, 1};
};

/// Where a rover starts. `urdf` is a package:// URL (resolved by the node)
/// or an absolute path.
struct RobotStart {
  std::string name;  // also its ROS namespace
  int line = 0;      // where it starts in the file (1-based)
  int column = 0;
  double x = 0, y = 0, yaw = 0;
  std::string urdf = "package://sstar_description/urdf/sstar_rover.urdf";
  double radius = 0.3;  // clearance checked against solid objects and other robots
};

struct World {
  int version = 1;
  std::string file;       // the name it was loaded under
  std::string directory;  // the directory relative paths are resolved against ("" = none)
  std::string name;
  std::string description;
  Ground ground;
  Sky sky;
  double ambient = 0.3;
  std::vector<Light> lights;
  std::vector<RobotStart> robots;
  std::vector<Object> objects;

  /// The object with this name, or null.
  const Object* find(const std::string& object_name) const;
  /// The robot with this name, or null.
  const RobotStart* findRobot(const std::string& robot_name) const;
};

/// Loads a world file. Every problem found is appended to `errors` (one run
/// reports them all); returns true when there were none, and only then is
/// `out` the file's world. Never throws.
bool loadWorld(const std::string& path, World& out, std::vector<WorldError>& errors);

/// The same from text; `name` is used in errors, and its directory (if it
/// has one) is where relative texture and URDF paths are resolved.
bool loadWorldFromString(const std::string& text, const std::string& name, World& out,
                         std::vector<WorldError>& errors);

/// The points whose convex hull is the rock, in its own frame (centred on
/// its bounding box; inside +-size/2 on every axis). The same object gives
/// the same points on every run.
std::vector<Vec3> rockVertices(const Object& rock);

}  // namespace sstar::sim

#endif  // SSTAR_SIM_WORLD_H
