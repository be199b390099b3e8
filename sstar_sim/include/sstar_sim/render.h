// The simulator's offscreen renderer: the stereo cameras' images and the
// bird's-eye view of a World, drawn with Mesa's OSMesa on the llvmpipe
// software rasteriser (no GPU, no window system, no ROS).
//
// Camera model (the pinhole model of ROS sensor_msgs/CameraInfo and OpenCV):
// a point (X, Y, Z) in the camera's optical frame (z forward, x right, y
// down, REP 103) is seen at pixel
//     u = fx * X / Z + cx,   v = fy * Y / Z + cy,
// where (u, v) = (0, 0) is the CENTRE of the top-left pixel, u grows to the
// right and v downwards. The projection matrix is built from exactly these
// numbers (see projectionMatrix()), so a point is drawn where K says.
// Thread rules: see class Renderer.
#ifndef SSTAR_SIM_RENDER_H
#define SSTAR_SIM_RENDER_H

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sstar_sim/world.h"

namespace sstar::sim {

/// Pinhole intrinsics and clip distances of one camera (pixels, m).
struct CameraIntrinsics {
  int width = 640;
  int height = 480;
  double fx = 0, fy = 0;  // focal lengths (px)
  double cx = 0, cy = 0;  // principal point (px; (0, 0) = centre of the top-left pixel)
  double near = 0.05;     // clip distances along the optical axis (m)
  double far = 50.0;

  /// A centred camera with square pixels whose horizontal field of view
  /// `hfov` (rad) spans the image from the left edge of its first column to
  /// the right edge of its last: fx = fy = (width / 2) / tan(hfov / 2),
  /// cx = (width - 1) / 2, cy = (height - 1) / 2.
  static CameraIntrinsics fromHfov(double hfov, int width, int height, double near = 0.05,
                                   double far = 50.0);

  /// Where a point of the optical frame is seen (u right, v down); only
  /// meaningful for Z > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_optical) const;
};

/// The OpenGL projection matrix (column vectors; maps GL eye coordinates,
/// x right, y up, z backwards, to clip coordinates) that draws every point
/// at the pixel `project()` gives, with depth clipped to [near, far].
Eigen::Matrix4d projectionMatrix(const CameraIntrinsics& k);

/// An RGB8 image: row-major, 3 bytes a pixel, row 0 is the top of the image,
/// no padding between rows. Rendering into the same Image again reuses its
/// buffer (it is only reallocated when the size grows).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  // width * height * 3 bytes: r, g, b

  std::uint8_t* pixel(int u, int v) { return &data[(static_cast<size_t>(v) * width + u) * 3]; }
  const std::uint8_t* pixel(int u, int v) const {
    return &data[(static_cast<size_t>(v) * width + u) * 3];
  }
};

/// One visual of a moving body (a rover's link), in world coordinates. The
/// shapes are URDF's: a box centred on its pose, a cylinder centred on its
/// pose with its axis along the pose's z, a sphere centred on its pose.
struct VisualShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents along its x, y, z (m)
  double radius = 0;                               // cylinder, sphere (m)
  double length = 0;                               // cylinder, along its z (m)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // world <- shape
  Colour colour;
};

/// The bird's-eye view: an orthographic image looking straight down, centred
/// on (centre_x, centre_y), with x (east) to the right and y (north) up.
struct BirdsEyeView {
  double centre_x = 0, centre_y = 0;  // m
  double metres_per_pixel = 0.05;
  int width = 400;
  int height = 400;

  /// The pixel (u right, v down; (0, 0) = centre of the top-left pixel) at
  /// which the world point (x, y) is drawn.
  Eigen::Vector2d toPixel(double x, double y) const;
};

/// Renders one World. It owns an OSMesa context (RGBA, 24-bit depth), builds
/// the static scene (ground, sky, every object with `camera: true`) into GPU
/// buffers once, in the constructor, and then draws camera images and the
/// bird's-eye view of it, with the moving bodies set by setBodies().
///
/// Thread rules: every call makes the Renderer's context current on the
/// calling thread, so a Renderer may be used from any thread, but from one
/// thread at a time (it is not locked). Different Renderers have different
/// contexts and do not share GL state.
///
/// Driver: OSMesa picks its Gallium driver from the environment variable
/// GALLIUM_DRIVER when the first context is created; call
/// pinSoftwareDriver() before constructing the first Renderer (the sim node
/// does, first thing in main()) so that every run uses llvmpipe.
class Renderer {
 public:
  /// Builds the scene. Throws std::runtime_error if the context cannot be
  /// created (also when GALLIUM_DRIVER names a driver other than llvmpipe
  /// or softpipe, with which Mesa 22's OSMesa crashes), or a texture image
  /// cannot be read (the message names the object or the ground, and the
  /// file).
  explicit Renderer(const World& world);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  /// The moving bodies (every rover's visuals) drawn by the following
  /// render calls, until the next setBodies(). Copies them (into a buffer
  /// kept between calls).
  void setBodies(const std::vector<VisualShape>& bodies);

  /// Renders what a camera at `T_world_optical` (world <- optical frame:
  /// z forward, x right, y down) with intrinsics `k` sees into `out`
  /// (resized to k.width x k.height). Throws std::invalid_argument for
  /// impossible intrinsics (size not in 1..8192, fx or fy <= 0,
  /// not 0 < near < far).
  void render(const Eigen::Isometry3d& T_world_optical, const CameraIntrinsics& k, Image& out);

  /// Renders the bird's-eye view: the world and the bodies seen from
  /// straight above, lit like the camera images; beyond the ground is black.
  void renderBirdsEye(const BirdsEyeView& view, Image& out);

  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& glRenderer() const;
  /// Triangles in the static scene (ground, sky dome and objects).
  size_t staticTriangles() const;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// Sets GALLIUM_DRIVER=llvmpipe unless it is already set (a user may ask
/// for softpipe to compare), so that the renderer is the same on every run.
/// It must be called before the first Renderer is created, and while no
/// other thread reads the environment (setenv is not thread-safe).
void pinSoftwareDriver();

}  // namespace sstar::sim

#endif  // SSTAR_SIM_RENDER_H
