// The offscreen renderer: colours, lighting and the sky; the camera model
// (projection, stereo disparity); camera:false objects; textures and their
// orientation; moving bodies; the bird's-eye view; errors; determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sstar_sim/render.h"

namespace sstar::sim {
namespace {

namespace fs = std::filesystem;

const std::string kWorlds = std::string(SSTAR_SIM_DIR) + "/worlds/";

// The rover's cameras (src/urdf/README.md).
const double kHfov = 1.0472;
const double kBaseline = 0.12;

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { pinSoftwareDriver(); }
};

World worldFrom(const std::string& yaml, const std::string& name = "test.world.yaml") {
  World w;
  std::vector<WorldError> errors;
  const bool ok = loadWorldFromString(yaml, name, w, errors);
  std::string all;
  for (const auto& e : errors) all += e.str() + "\n";
  EXPECT_TRUE(ok) << all;
  return w;
}

/// A plain world: green ground, blue sky, one light from behind-above the
/// camera (travelling +x and down), and `objects` (YAML list items).
std::string plainWorld(const std::string& objects, const std::string& extra = "") {
  return "version: 1\n"
         "ground: {size: 40, colour: [0.2, 0.6, 0.2]}\n"
         "sky: {colour: [0.3, 0.5, 0.9]}\n"
         "ambient: 0.3\n"
         "lights: [{direction: [1, 0, -1], intensity: 0.7}]\n" +
         extra + "objects:\n" + objects;
}

/// The camera at `eye` looking at `target` with `up` up (optical frame:
/// z forward, x right, y down).
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ()) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = eye;
  return t;
}

std::array<int, 3> rgbAt(const Image& img, int u, int v) {
  const std::uint8_t* p = img.pixel(u, v);
  return {p[0], p[1], p[2]};
}

int byteOf(double c) { return static_cast<int>(std::lround(c * 255)); }

void expectColour(const Image& img, int u, int v, double r, double g, double b, int tol = 2) {
  const auto c = rgbAt(img, u, v);
  EXPECT_NEAR(c[0], byteOf(r), tol) << "at (" << u << ", " << v << ")";
  EXPECT_NEAR(c[1], byteOf(g), tol) << "at (" << u << ", " << v << ")";
  EXPECT_NEAR(c[2], byteOf(b), tol) << "at (" << u << ", " << v << ")";
}

bool reddish(const std::uint8_t* p) { return p[0] > 2 * p[1] + 20 && p[0] > 2 * p[2] + 20; }

/// The centroid (u, v) of the pixels for which `pred` holds, and their count.
struct Blob {
  double u = 0, v = 0;
  int count = 0;
  int min_u = 1 << 30, max_u = -1, min_v = 1 << 30, max_v = -1;
};
Blob blobOf(const Image& img, const std::function<bool(const std::uint8_t*)>& pred) {
  Blob b;
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      if (!pred(img.pixel(u, v))) continue;
      b.u += u;
      b.v += v;
      ++b.count;
      b.min_u = std::min(b.min_u, u);
      b.max_u = std::max(b.max_u, u);
      b.min_v = std::min(b.min_v, v);
      b.max_v = std::max(b.max_v, v);
    }
  }
  if (b.count) b.u /= b.count, b.v /= b.count;
  return b;
}

/// ambient + intensity * cos(angle to the light) for the plain world's
/// light, on a surface with normal n.
double plainLight(const Eigen::Vector3d& n) {
  const Eigen::Vector3d to_light = Eigen::Vector3d(-1, 0, 1).normalized();
  return 0.3 + 0.7 * std::max(0.0, n.dot(to_light));
}

// ---------------------------------------------------------------------------

TEST_F(RenderTest, UsesLlvmpipe) {
  Renderer r(worldFrom(plainWorld("  []\n")));
  EXPECT_NE(r.glRenderer().find("llvmpipe"), std::string::npos) << r.glRenderer();
}

TEST_F(RenderTest, UnusableDriverIsAClearError) {
  const World w = worldFrom(plainWorld("  []\n"));
  const std::string saved = std::getenv("GALLIUM_DRIVER") ? std::getenv("GALLIUM_DRIVER") : "";
  setenv("GALLIUM_DRIVER", "swrast", 1);
  try {
    Renderer r(w);
    ADD_FAILURE() << "no error for GALLIUM_DRIVER=swrast";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("GALLIUM_DRIVER='swrast'"), std::string::npos) << e.what();
  }
  if (saved.empty()) unsetenv("GALLIUM_DRIVER");
  else setenv("GALLIUM_DRIVER", saved.c_str(), 1);
  Renderer ok(w);  // and llvmpipe again
  EXPECT_NE(ok.glRenderer().find("llvmpipe"), std::string::npos);
}

TEST_F(RenderTest, SphereAheadIsRedSkyAboveGroundBelow) {
  // A red sphere 5 m ahead at the camera's height.
  Renderer r(worldFrom(plainWorld("  - {type: sphere, x: 5, y: 0, z: 0.5, radius: 0.5, "
                                  "colour: [0.9, 0.1, 0.1]}\n")));
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  Image img;
  r.render(lookAt({0, 0, 1}, {5, 0, 1}), k, img);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  ASSERT_EQ(img.data.size(), 640u * 480 * 3);

  // The sphere's nearest point faces the camera (normal -x).
  const double lit = plainLight({-1, 0, 0});
  expectColour(img, 320, 240, 0.9 * lit, 0.1 * lit, 0.1 * lit, 3);
  // The sky (unlit, no gradient) at the top, the flat lit ground at the bottom.
  expectColour(img, 320, 0, 0.3, 0.5, 0.9);
  const double ground = plainLight({0, 0, 1});
  expectColour(img, 320, 479, 0.2 * ground, 0.6 * ground, 0.2 * ground);
  // The sphere's outline is where its radius says: 0.5 m at 5 m.
  const Blob b = blobOf(img, reddish);
  const double f = k.fx;
  const double expected_radius = f * std::tan(std::asin(0.5 / 5.0));
  EXPECT_NEAR((b.max_u - b.min_u + 1) / 2.0, expected_radius, 1.5);
  EXPECT_NEAR((b.max_v - b.min_v + 1) / 2.0, expected_radius, 1.5);
}

TEST_F(RenderTest, ProjectionMatrixMatchesPinholeModel) {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 500;
  k.fy = 520;
  k.cx = 300.25;
  k.cy = 262.5;
  k.near = 0.1;
  k.far = 30;
  const Eigen::Matrix4d p = projectionMatrix(k);
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, -0.2, 2),
                                   Eigen::Vector3d(-1.5, 0.7, 7), Eigen::Vector3d(2, 2, 29)}) {
    // Optical -> GL eye -> clip -> window -> pixel (row 0 at the top).
    const Eigen::Vector4d clip = p * Eigen::Vector4d(q.x(), -q.y(), -q.z(), 1);
    const double xw = (clip.x() / clip.w() + 1) / 2 * k.width;
    const double yw = (clip.y() / clip.w() + 1) / 2 * k.height;
    const Eigen::Vector2d uv(xw - 0.5, k.height - yw - 0.5);
    EXPECT_LT((uv - k.project(q)).norm(), 1e-9) << q.transpose();
    const double z_ndc = clip.z() / clip.w();
    EXPECT_GT(z_ndc, -1 - 1e-12);
    EXPECT_LT(z_ndc, 1 + 1e-12);
  }
  // Depth: near maps to -1, far to +1.
  auto ndcZ = [&](double z) {
    const Eigen::Vector4d c = p * Eigen::Vector4d(0, 0, -z, 1);
    return c.z() / c.w();
  };
  EXPECT_NEAR(ndcZ(k.near), -1, 1e-9);
  EXPECT_NEAR(ndcZ(k.far), 1, 1e-9);
  // fromHfov: the field of view spans the image edge to edge.
  const CameraIntrinsics c = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  EXPECT_NEAR(c.cx, 319.5, 1e-12);
  EXPECT_NEAR(c.cy, 239.5, 1e-12);
  EXPECT_NEAR(2 * std::atan((c.width / 2.0) / c.fx), kHfov, 1e-12);
}

TEST_F(RenderTest, SmallObjectsAppearWhereTheIntrinsicsSay) {
  // Small spheres at known points, a tilted and rolled camera and an
  // off-centre principal point with non-square pixels.
  const std::vector<Eigen::Vector3d> points = {{4, 0.5, 1.2}, {3.5, -0.9, 0.6}, {5, 1.4, 1.9}};
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 500;
  k.fy = 540;
  k.cx = 290.3;
  k.cy = 255.8;
  Eigen::Isometry3d cam = lookAt({0, 0, 1}, {4, 0.2, 1.3});
  cam.rotate(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));  // roll about the optical axis
  for (const Eigen::Vector3d& p : points) {
    const double radius = 0.04;
    const std::string obj = "  - {type: sphere, x: " + std::to_string(p.x()) +
                            ", y: " + std::to_string(p.y()) +
                            ", z: " + std::to_string(p.z() - radius) +
                            ", radius: " + std::to_string(radius) + ", colour: red}\n";
    Renderer r(worldFrom(plainWorld(obj)));
    Image img;
    r.render(cam, k, img);
    const Eigen::Vector3d q = cam.inverse() * p;
    ASSERT_GT(q.z(), 0);
    const Eigen::Vector2d want = k.project(q);
    const Blob b = blobOf(img, reddish);
    ASSERT_GT(b.count, 10) << "the sphere at " << p.transpose() << " is not in the image";
    EXPECT_NEAR(b.u, want.x(), 1.0) << p.transpose();
    EXPECT_NEAR(b.v, want.y(), 1.0) << p.transpose();
  }
}

TEST_F(RenderTest, StereoDisparityIsFocalTimesBaselineOverDepth) {
  // A cube's west face at depth Z, its centre at the cameras' height: the
  // cameras (inside its width and height) see that face only, a plane
  // parallel to the image, so its centroid projects exactly.
  for (const double depth : {1.5, 3.0, 6.0}) {
    const double size = 0.4;
    Renderer r(worldFrom(plainWorld("  - {type: cube, x: " + std::to_string(depth + size / 2) +
                                    ", y: 0, z: 0.8, size: 0.4, colour: red}\n")));
    const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
    // Both cameras look along +x from 1 m up, the left one north (+y) of
    // the right one; same orientation.
    const Eigen::Isometry3d left = lookAt({0, kBaseline / 2, 1}, {1, kBaseline / 2, 1});
    const Eigen::Isometry3d right = lookAt({0, -kBaseline / 2, 1}, {1, -kBaseline / 2, 1});
    Image l, rr;
    r.render(left, k, l);
    r.render(right, k, rr);
    const Blob bl = blobOf(l, reddish), br = blobOf(rr, reddish);
    ASSERT_GT(bl.count, 50);
    ASSERT_GT(br.count, 50);
    EXPECT_NEAR(bl.u - br.u, k.fx * kBaseline / depth, 1.0) << "Z = " << depth;
    EXPECT_NEAR(bl.v, br.v, 0.25);
    // The face is right of the left camera's axis and left of the right's,
    // each by half the disparity.
    EXPECT_NEAR(bl.u - k.cx, k.fx * kBaseline / 2 / depth, 0.5);
    EXPECT_NEAR(k.cx - br.u, k.fx * kBaseline / 2 / depth, 0.5);
    // Its width is f * size / Z.
    EXPECT_NEAR(bl.max_u - bl.min_u + 1, k.fx * size / depth, 1.0);
  }
}

TEST_F(RenderTest, ObjectsWithCameraFalseAreInvisible) {
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
  const Eigen::Isometry3d cam = lookAt({0, 0, 1}, {5, 0, 1});
  Image empty, hidden, shown;
  Renderer(worldFrom(plainWorld("  []\n"))).render(cam, k, empty);
  Renderer(worldFrom(plainWorld("  - {type: cube, x: 5, y: 0, size: 2, colour: red, "
                                "camera: false}\n")))
      .render(cam, k, hidden);
  Renderer(worldFrom(plainWorld("  - {type: cube, x: 5, y: 0, size: 2, colour: red}\n")))
      .render(cam, k, shown);
  EXPECT_EQ(hidden.data, empty.data);
  EXPECT_NE(shown.data, empty.data);
  EXPECT_TRUE(reddish(shown.pixel(160, 120)));
}

TEST_F(RenderTest, CheckerOnTheGroundAlternates) {
  // Seen from 2 m straight above (image up = north). Period 1 m: squares of
  // 0.5 m, colour on [0, 0.5) x [0, 0.5), texture_colour beside it.
  const std::string ground_checker =
      "version: 1\n"
      "ground: {size: 40, colour: white, texture: checker, texture_colour: black, "
      "texture_scale: 1.0}\n"
      "ambient: 1.0\nlights: []\n";
  const std::string ground_plain = "version: 1\nground: {size: 40, colour: white}\n"
                                   "ambient: 1.0\nlights: []\n";
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
  const Eigen::Isometry3d cam = lookAt({0.5, 0.5, 2}, {0.5, 0.5, 0}, Eigen::Vector3d::UnitY());
  auto at = [&](const Image& img, double x, double y) {
    const Eigen::Vector2d uv = k.project(cam.inverse() * Eigen::Vector3d(x, y, 0));
    return rgbAt(img, static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
  };
  Image checker, plain;
  const World w = worldFrom(ground_checker);
  const int dark = byteOf(w.ground.texture.colour2.r);  // "black"
  Renderer(w).render(cam, k, checker);
  Renderer(worldFrom(ground_plain)).render(cam, k, plain);
  for (const auto& [x, y, white] :
       std::vector<std::tuple<double, double, bool>>{{0.25, 0.25, true},
                                                     {0.75, 0.25, false},
                                                     {0.75, 0.75, true},
                                                     {0.25, 0.75, false},
                                                     {1.25, 0.25, true},
                                                     {-0.25, 0.25, false}}) {
    const auto c = at(checker, x, y);
    EXPECT_NEAR(c[0], white ? 255 : dark, 2) << x << ", " << y;
    EXPECT_NEAR(c[2], white ? 255 : dark, 2) << x << ", " << y;
    const auto p = at(plain, x, y);
    EXPECT_EQ(p[0], 255);
  }
}

TEST_F(RenderTest, StripesAndNoiseChangeTheImage) {
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
  const Eigen::Isometry3d cam = lookAt({0, 0, 1}, {4, 0, 0.5});
  auto spread = [&](const std::string& texture) {
    Image img;
    World w = worldFrom(plainWorld("  - {type: cube, x: 4, y: 0, size: 2.5, colour: white" +
                                   texture + "}\n"));
    Renderer(w).render(cam, k, img);
    // The range of the red channel over the middle of the cube's face.
    int lo = 255, hi = 0;
    for (int v = 100; v < 140; ++v)
      for (int u = 140; u < 180; ++u) {
        lo = std::min<int>(lo, img.pixel(u, v)[0]);
        hi = std::max<int>(hi, img.pixel(u, v)[0]);
      }
    return hi - lo;
  };
  EXPECT_LE(spread(""), 2);
  EXPECT_GT(spread(", texture: stripes, texture_colour: black, texture_scale: 0.2"), 100);
  EXPECT_GT(spread(", texture: noise, texture_colour: black, texture_scale: 0.1"), 30);
}

/// An 8 x 8 PNG of four quadrants: red top left, green top right, blue
/// bottom left, white bottom right.
std::string writeQuadrantPng(const fs::path& dir) {
  cv::Mat m(8, 8, CV_8UC3);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      cv::Vec3b bgr;
      if (y < 4 && x < 4) bgr = {0, 0, 255};
      if (y < 4 && x >= 4) bgr = {0, 255, 0};
      if (y >= 4 && x < 4) bgr = {255, 0, 0};
      if (y >= 4 && x >= 4) bgr = {255, 255, 255};
      m.at<cv::Vec3b>(y, x) = bgr;
    }
  const fs::path p = dir / "quadrants.png";
  EXPECT_TRUE(cv::imwrite(p.string(), m));
  return p.string();
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("sstar_render_test_" + name + "_" +
                                                  std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST_F(RenderTest, ImageTexturesAreUprightAndNotMirrored) {
  const fs::path dir = tempDir("image");
  writeQuadrantPng(dir);
  const std::string text =
      "version: 1\n"
      "ground: {size: 40, colour: grey, texture: quadrants.png, texture_scale: 2.0}\n"
      "ambient: 1.0\nlights: []\n"
      "objects:\n"
      "  - {type: cube, x: 10, y: 10, size: 2, texture: quadrants.png}\n";
  const World w = worldFrom(text, (dir / "w.world.yaml").string());
  Renderer r(w);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
  Image img;
  auto expectQuadrants = [&](const Image& im, const Eigen::Vector2d& tl, const Eigen::Vector2d& br) {
    // Pixels at the centres of the image's quadrants, as seen.
    const Eigen::Vector2d mid = (tl + br) / 2, q = (br - tl) / 4;
    auto c = [&](double du, double dv) {
      return rgbAt(im, static_cast<int>(std::lround(mid.x() + du * q.x())),
                   static_cast<int>(std::lround(mid.y() + dv * q.y())));
    };
    EXPECT_EQ(c(-1, -1), (std::array<int, 3>{255, 0, 0})) << "top left";
    EXPECT_EQ(c(1, -1), (std::array<int, 3>{0, 255, 0})) << "top right";
    EXPECT_EQ(c(-1, 1), (std::array<int, 3>{0, 0, 255})) << "bottom left";
    EXPECT_EQ(c(1, 1), (std::array<int, 3>{255, 255, 255})) << "bottom right";
  };
  // The ground tile [0, 2] x [0, 2] from above, north up: the image's top is
  // north.
  const Eigen::Isometry3d down = lookAt({1, 1, 2}, {1, 1, 0}, Eigen::Vector3d::UnitY());
  r.render(down, k, img);
  auto px = [&](const Eigen::Isometry3d& cam, double x, double y, double z) {
    return k.project(cam.inverse() * Eigen::Vector3d(x, y, z));
  };
  expectQuadrants(img, px(down, 0, 2, 0), px(down, 2, 0, 0));
  // The cube's west face (normal -x) seen from the west: upright, with the
  // image's left on the viewer's left (north).
  const Eigen::Isometry3d west = lookAt({6, 10, 1}, {9, 10, 1});
  r.render(west, k, img);
  expectQuadrants(img, px(west, 9, 11, 2), px(west, 9, 9, 0));
  fs::remove_all(dir);
}

TEST_F(RenderTest, UnreadableTextureImageIsAClearError) {
  World w = worldFrom(plainWorld("  - {type: cube, name: crate, x: 3, y: 0, size: 1}\n"));
  w.objects[0].texture.kind = TextureKind::kImage;
  w.objects[0].texture.image = "/nonexistent/dir/crate.png";
  try {
    Renderer r(w);
    FAIL() << "no error for a missing texture image";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cube 'crate'"), std::string::npos) << m;
    EXPECT_NE(m.find("/nonexistent/dir/crate.png"), std::string::npos) << m;
  }
  // A file that is there but is not an image.
  const fs::path dir = tempDir("bad");
  const fs::path bad = dir / "bad.png";
  std::ofstream(bad) << "\x89PNG\r\n\x1a\nnot really";
  World g = worldFrom(plainWorld("  []\n"));
  g.ground.texture.kind = TextureKind::kImage;
  g.ground.texture.image = bad.string();
  try {
    Renderer r(g);
    FAIL() << "no error for a broken texture image";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ground"), std::string::npos) << m;
    EXPECT_NE(m.find(bad.string()), std::string::npos) << m;
  }
  fs::remove_all(dir);
}

TEST_F(RenderTest, SkyGradientRunsFromHorizonToZenith) {
  World w = worldFrom(
      "version: 1\nground: {size: 40, colour: grey}\n"
      "sky: {colour: [0.1, 0.2, 0.9], horizon_colour: [0.9, 0.9, 0.9]}\n");
  Renderer r(w);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
  Image img;
  r.render(lookAt({0, 0, 1}, {0, 0, 10}, Eigen::Vector3d::UnitX()), k, img);  // straight up
  expectColour(img, 160, 120, 0.1, 0.2, 0.9, 3);
  // Looking at the horizon: above it the sky gets bluer upwards.
  r.render(lookAt({0, 0, 1}, {10, 0, 1}), k, img);
  const auto low = rgbAt(img, 160, 110), high = rgbAt(img, 160, 0);
  EXPECT_NEAR(low[0], 230, 12);  // about 1 degree up: nearly the horizon colour
  EXPECT_LT(high[0], low[0] - 40);
  EXPECT_GT(high[2], 200);
}

TEST_F(RenderTest, LightingFollowsTheLight) {
  // A sphere lit from the west (the light travels +x, down): its west side,
  // seen from the south, is brighter than its east side.
  Renderer r(worldFrom(plainWorld("  - {type: sphere, x: 0, y: 5, z: 0.5, radius: 1, "
                                  "colour: white}\n")));
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
  Image img;
  r.render(lookAt({0, 0, 1.5}, {0, 5, 1.5}), k, img);
  // West (-x) is on the left when looking north.
  const Blob b = blobOf(img, [](const std::uint8_t* p) { return p[0] > 60 && p[1] > 60 && p[2] > 60 && !(p[2] > p[0] + 30); });
  ASSERT_GT(b.count, 100);
  const int v = static_cast<int>(b.v);
  const int west = rgbAt(img, b.min_u + 6, v)[0], east = rgbAt(img, b.max_u - 6, v)[0];
  EXPECT_GT(west, east + 60) << "west " << west << ", east " << east;
  // The shadowed side gets the ambient light only.
  EXPECT_NEAR(east, byteOf(0.3), 8);
}

TEST_F(RenderTest, MovingBodiesAreDrawnWithTheirShapeAndPose) {
  Renderer r(worldFrom(plainWorld("  []\n")));
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  const Eigen::Isometry3d cam = lookAt({0, 0, 1}, {5, 0, 1});
  Image before, img;
  r.render(cam, k, before);

  // A long thin box across the view (2 m along y), red.
  VisualShape box;
  box.kind = VisualShape::Kind::kBox;
  box.size = Eigen::Vector3d(0.1, 2.0, 0.1);
  box.pose.translation() = Eigen::Vector3d(5, 0, 1);
  box.colour = Colour{0.9, 0.1, 0.1};
  r.setBodies({box});
  r.render(cam, k, img);
  Blob b = blobOf(img, reddish);
  EXPECT_NEAR(b.max_u - b.min_u + 1, k.fx * 2.0 / 4.95, 3);
  EXPECT_NEAR(b.max_v - b.min_v + 1, k.fy * 0.1 / 4.95, 3);
  EXPECT_NEAR(b.u, k.cx, 0.5);

  // A cylinder (axis along its z) turned to lie along y looks the same.
  VisualShape cyl;
  cyl.kind = VisualShape::Kind::kCylinder;
  cyl.radius = 0.05;
  cyl.length = 2.0;
  cyl.pose = Eigen::Translation3d(5, 0, 1) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  cyl.colour = box.colour;
  r.setBodies({cyl});
  r.render(cam, k, img);
  b = blobOf(img, reddish);
  EXPECT_NEAR(b.max_u - b.min_u + 1, k.fx * 2.0 / 4.95, 3);
  EXPECT_NEAR(b.max_v - b.min_v + 1, k.fy * 0.1 / 4.95, 3);

  // A sphere up and to the left of the centre.
  VisualShape ball;
  ball.kind = VisualShape::Kind::kSphere;
  ball.radius = 0.2;
  ball.pose.translation() = Eigen::Vector3d(5, 1, 1.5);
  ball.colour = box.colour;
  r.setBodies({ball});
  r.render(cam, k, img);
  b = blobOf(img, reddish);
  const Eigen::Vector2d want = k.project(cam.inverse() * Eigen::Vector3d(5, 1, 1.5));
  EXPECT_NEAR(b.u, want.x(), 1.0);
  EXPECT_NEAR(b.v, want.y(), 1.0);
  EXPECT_LT(b.u, k.cx);
  EXPECT_LT(b.v, k.cy);

  // Without bodies, the image is the one before.
  r.setBodies({});
  r.render(cam, k, img);
  EXPECT_EQ(img.data, before.data);
}

TEST_F(RenderTest, BirdsEyeShowsObjectsAndBodiesWhereTheyAre) {
  Renderer r(worldFrom(plainWorld("  - {type: cube, x: 3, y: -2, size: 0.5, colour: red}\n"
                                  "  - {type: sphere, x: -1, y: 3, radius: 0.3, colour: blue}\n")));
  VisualShape rover;
  rover.kind = VisualShape::Kind::kBox;
  rover.size = Eigen::Vector3d(0.4, 0.3, 0.15);
  rover.pose.translation() = Eigen::Vector3d(-2, -1, 0.115);
  rover.colour = Colour{1, 1, 0};
  r.setBodies({rover});
  BirdsEyeView view;
  view.centre_x = 1;
  view.centre_y = 1;
  view.metres_per_pixel = 0.05;
  view.width = 200;
  view.height = 160;
  Image img;
  r.renderBirdsEye(view, img);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 160);
  auto expectAt = [&](const std::function<bool(const std::uint8_t*)>& pred, double x, double y,
                      double size_m, const char* what) {
    const Blob b = blobOf(img, pred);
    const Eigen::Vector2d want = view.toPixel(x, y);
    EXPECT_NEAR(b.u, want.x(), 1.0) << what;
    EXPECT_NEAR(b.v, want.y(), 1.0) << what;
    EXPECT_NEAR(b.max_u - b.min_u + 1, size_m / view.metres_per_pixel, 1.5) << what;
  };
  expectAt(reddish, 3, -2, 0.5, "the red cube");
  expectAt([](const std::uint8_t* p) { return p[2] > 2 * p[0] + 20 && p[2] > 2 * p[1] + 20; },
           -1, 3, 0.6, "the blue sphere");
  expectAt([](const std::uint8_t* p) { return p[0] > 150 && p[1] > 150 && p[2] < 60; }, -2, -1,
           0.4, "the yellow rover");
  // The view's corner is lit ground.
  const double g = plainLight({0, 0, 1});
  expectColour(img, 0, 0, 0.2 * g, 0.6 * g, 0.2 * g);
}

TEST_F(RenderTest, RocksAreClosedHullsWithinTheirSize) {
  // Seen from above and from the side, a rock (the convex hull of its
  // points) covers its footprint without holes and stays inside its size;
  // a wrongly wound or missing facet would be culled and show the ground.
  for (const int vertices : {4, 24, 256}) {
    for (const double irregularity : {0.0, 0.9}) {
      const std::string rock = "  - {type: rock, x: 0, y: 0, size: [1.0, 0.6, 0.4], seed: 11, "
                               "colour: red, vertices: " + std::to_string(vertices) +
                               ", irregularity: " + std::to_string(irregularity) + "}\n";
      const World w = worldFrom(plainWorld(rock));
      Renderer r(w);
      BirdsEyeView view;
      view.metres_per_pixel = 0.01;
      view.width = 140;
      view.height = 100;
      Image img;
      r.renderBirdsEye(view, img);
      const Blob b = blobOf(img, reddish);
      const std::string what =
          std::to_string(vertices) + " vertices, irregularity " + std::to_string(irregularity);
      ASSERT_GT(b.count, 0) << what;
      EXPECT_GE(b.min_u, view.toPixel(-0.5, 0).x() - 1) << what;
      EXPECT_LE(b.max_u, view.toPixel(0.5, 0).x() + 1) << what;
      EXPECT_GE(b.min_v, view.toPixel(0, 0.3).y() - 1) << what;
      EXPECT_LE(b.max_v, view.toPixel(0, -0.3).y() + 1) << what;
      // No holes: every pixel between the blob's leftmost and rightmost
      // red pixels on its middle row is red (a convex shape).
      const int v = static_cast<int>(std::lround(b.v));
      int first = -1, last = -1;
      for (int u = 0; u < img.width; ++u) {
        if (!reddish(img.pixel(u, v))) continue;
        if (first < 0) first = u;
        last = u;
      }
      for (int u = first; u <= last; ++u) EXPECT_TRUE(reddish(img.pixel(u, v))) << what << " u " << u;
      if (vertices == 256 && irregularity == 0.0) {
        // Dense points on the ellipsoid: the hull is nearly the ellipsoid.
        EXPECT_NEAR(b.max_u - b.min_u + 1, 100, 4) << what;
        EXPECT_NEAR(b.max_v - b.min_v + 1, 60, 4) << what;
      }
      // From the side, looking north at it: also no hole in the middle row.
      const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 320, 240);
      r.render(lookAt({0, -3, 0.2}, {0, 0, 0.2}), k, img);
      const Blob side = blobOf(img, reddish);
      ASSERT_GT(side.count, 0) << what;
      const int sv = static_cast<int>(std::lround(side.v));
      first = last = -1;
      for (int u = 0; u < img.width; ++u) {
        if (!reddish(img.pixel(u, sv))) continue;
        if (first < 0) first = u;
        last = u;
      }
      for (int u = first; u <= last; ++u) EXPECT_TRUE(reddish(img.pixel(u, sv))) << what;
    }
  }
}

TEST_F(RenderTest, TargetFieldRedTargetSeenFromTheStart) {
  World w;
  std::vector<WorldError> errors;
  ASSERT_TRUE(loadWorld(kWorlds + "target_field.world.yaml", w, errors));
  Renderer r(w);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  // The left camera of the rover at its start (-6, 0), mast retracted
  // (0.625 m), looking east.
  const Eigen::Vector3d eye(-6, kBaseline / 2, 0.625);
  const Eigen::Isometry3d cam = lookAt(eye, eye + Eigen::Vector3d::UnitX());
  Image img;
  r.render(cam, k, img);
  const Object* red = w.find("red_target");
  ASSERT_NE(red, nullptr);
  const Eigen::Vector3d centre(red->x, red->y, red->centreZ());
  const Eigen::Vector2d want = k.project(cam.inverse() * centre);
  const Blob b = blobOf(img, reddish);
  ASSERT_GT(b.count, 100);
  EXPECT_NEAR(b.u, want.x(), 1.0);
  EXPECT_NEAR(b.v, want.y(), 1.0);
  EXPECT_GT(r.staticTriangles(), 2000u);
}

TEST_F(RenderTest, RenderingIsDeterministicAndReusesTheBuffer) {
  World w;
  std::vector<WorldError> errors;
  ASSERT_TRUE(loadWorld(kWorlds + "cluttered.world.yaml", w, errors));
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 640, 480);
  const Eigen::Isometry3d cam = lookAt({-4.2, -4.2, 0.8}, {0, 0, 0.3});
  Renderer a(w), b(w);
  Image first, second, other;
  a.render(cam, k, first);
  const std::uint8_t* buffer = first.data.data();
  BirdsEyeView view;
  Image top;
  a.renderBirdsEye(view, top);  // a different size in between
  a.render(cam, k, first);
  EXPECT_EQ(first.data.data(), buffer) << "the image buffer was reallocated";
  a.render(cam, k, second);
  b.render(cam, k, other);
  EXPECT_EQ(first.data, second.data);
  EXPECT_EQ(first.data, other.data);
}

TEST_F(RenderTest, RenderersInterleaveAndMoveBetweenThreads) {
  // Two Renderers used in turn on one thread, and one of them then used
  // from another thread: each call makes its own context current.
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 160, 120);
  const Eigen::Isometry3d cam = lookAt({0, 0, 1}, {5, 0, 1});
  Renderer red(worldFrom(plainWorld("  - {type: cube, x: 5, y: 0, size: 2, colour: red}\n")));
  Renderer blue(worldFrom(plainWorld("  - {type: cube, x: 5, y: 0, size: 2, colour: blue}\n")));
  Image r1, b1, r2, b2, r3;
  red.render(cam, k, r1);
  blue.render(cam, k, b1);
  red.render(cam, k, r2);
  blue.render(cam, k, b2);
  EXPECT_TRUE(reddish(r1.pixel(80, 60)));
  EXPECT_FALSE(reddish(b1.pixel(80, 60)));
  EXPECT_EQ(r1.data, r2.data);
  EXPECT_EQ(b1.data, b2.data);
  std::thread other([&] { red.render(cam, k, r3); });
  other.join();
  EXPECT_EQ(r3.data, r1.data);
  blue.render(cam, k, b2);
  EXPECT_EQ(b2.data, b1.data);
}

TEST_F(RenderTest, ImpossibleIntrinsicsAreRefused) {
  Renderer r(worldFrom(plainWorld("  []\n")));
  Image img;
  CameraIntrinsics k = CameraIntrinsics::fromHfov(kHfov, 64, 48);
  k.near = 0;
  EXPECT_THROW(r.render(Eigen::Isometry3d::Identity(), k, img), std::invalid_argument);
  k = CameraIntrinsics::fromHfov(kHfov, 0, 48);
  EXPECT_THROW(r.render(Eigen::Isometry3d::Identity(), k, img), std::invalid_argument);
  BirdsEyeView v;
  v.metres_per_pixel = 0;
  EXPECT_THROW(r.renderBirdsEye(v, img), std::invalid_argument);
}

}  // namespace
}  // namespace sstar::sim
