// The offscreen renderer (render.h): legacy fixed-function OpenGL through
// OSMesa on llvmpipe.
//
// Why fixed-function GL: per-vertex lighting with directional lights,
// ambient and modulated textures is exactly what the scene needs, Mesa
// turns it into llvmpipe shaders itself, and it needs no shader code to
// maintain. Static geometry lives in one vertex buffer, split into ground
// cells that are culled against the view frustum; the moving bodies are unit
// meshes in the same buffer, scaled and placed by the modelview matrix.
//
// Every GL entry point is fetched with OSMesaGetProcAddress() instead of
// being linked: if anything else in the process pulls in libGL (glvnd),
// linked gl* symbols could resolve to its dispatcher, which knows nothing of
// OSMesa's context and silently draws nothing.
#define GL_GLEXT_PROTOTYPES 1
#include "sstar_sim/render.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace sstar::sim {

// ---------------------------------------------------------------------------
// Camera model.

CameraIntrinsics CameraIntrinsics::fromHfov(double hfov, int width, int height, double near,
                                            double far) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = k.fy = (width / 2.0) / std::tan(hfov / 2.0);
  k.cx = (width - 1) / 2.0;
  k.cy = (height - 1) / 2.0;
  k.near = near;
  k.far = far;
  return k;
}

Eigen::Vector2d CameraIntrinsics::project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Matrix4d projectionMatrix(const CameraIntrinsics& k) {
  // GL eye coordinates (xg, yg, zg) = (X, -Y, -Z) of the optical frame, and
  // w_clip = Z. GL puts the centre of pixel column u at window x = u + 0.5
  // and, because the image is read back top row first (readInto), row v
  // (from the top) at window y = height - v - 0.5. Solving
  // x_ndc = 2 (u + 0.5) / W - 1 with u = fx X / Z + cx (and likewise for y)
  // for the matrix rows gives the entries below; for a centred camera
  // (cx = (W - 1) / 2) the off-centre terms vanish.
  const double w = k.width, h = k.height, n = k.near, f = k.far;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = 2.0 * k.fx / w;
  p(0, 2) = 1.0 - 2.0 * (k.cx + 0.5) / w;
  p(1, 1) = 2.0 * k.fy / h;
  p(1, 2) = 2.0 * (k.cy + 0.5) / h - 1.0;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0 * f * n / (f - n);
  p(3, 2) = -1.0;
  return p;
}

Eigen::Vector2d BirdsEyeView::toPixel(double x, double y) const {
  return {(x - centre_x) / metres_per_pixel + (width - 1) / 2.0,
          (centre_y - y) / metres_per_pixel + (height - 1) / 2.0};
}

void pinSoftwareDriver() { setenv("GALLIUM_DRIVER", "llvmpipe", /*overwrite=*/0); }

namespace {

// ---------------------------------------------------------------------------
// GL entry points, fetched from OSMesa (see the top of the file).

struct Gl {
#define SSTAR_GL_FUNCTIONS(X)                                                                    \
  X(glBindBuffer) X(glBindFramebuffer) X(glBindRenderbuffer) X(glBindTexture) X(glBufferData)   \
  X(glCheckFramebufferStatus) X(glClear) X(glClearColor) X(glColor3f) X(glColorMaterial)         \
  X(glColorPointer) X(glCullFace) X(glDepthFunc) X(glDepthMask) X(glDisable)                     \
  X(glDisableClientState) X(glDrawArrays) X(glEnable) X(glEnableClientState)                     \
  X(glFramebufferRenderbuffer) X(glFrontFace) X(glGenBuffers) X(glGenFramebuffers)               \
  X(glGenRenderbuffers) X(glGenTextures) X(glGenerateMipmap) X(glGetError) X(glGetString)        \
  X(glLightModelfv) X(glLightfv) X(glLoadMatrixd) X(glMatrixMode) X(glNormalPointer)             \
  X(glPixelStorei) X(glReadPixels) X(glRenderbufferStorage) X(glShadeModel) X(glTexCoordPointer) \
  X(glTexEnvi) X(glTexImage2D) X(glTexParameteri) X(glVertexPointer) X(glViewport)
#define SSTAR_GL_MEMBER(name) decltype(&::name) name = nullptr;
  SSTAR_GL_FUNCTIONS(SSTAR_GL_MEMBER)
#undef SSTAR_GL_MEMBER

  void load() {
#define SSTAR_GL_LOAD(name)                                                       \
  name = reinterpret_cast<decltype(&::name)>(OSMesaGetProcAddress(#name));        \
  if (!name) throw std::runtime_error("renderer: OSMesa has no entry point " #name);
    SSTAR_GL_FUNCTIONS(SSTAR_GL_LOAD)
#undef SSTAR_GL_LOAD
  }
};

// ---------------------------------------------------------------------------
// Geometry.

/// One vertex of the static buffer: 36 bytes, interleaved.
struct Vertex {
  float p[3];
  float n[3];
  std::uint8_t c[4];
  float t[2];
};

std::uint8_t toByte(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}

/// A vertex in an object's own frame, before it is placed.
struct LocalVertex {
  Eigen::Vector3d p, n;
  Eigen::Vector2d t;
};

/// Triangles in an object's own frame. tri() orders each one counter-
/// clockwise seen from outside (the side `outward` points to), so that back
/// faces can be culled whatever order the generator produced.
struct LocalMesh {
  std::vector<LocalVertex> v;

  void tri(const LocalVertex& a, LocalVertex b, LocalVertex c, const Eigen::Vector3d& outward) {
    const Eigen::Vector3d cross = (b.p - a.p).cross(c.p - a.p);
    if (cross.squaredNorm() == 0.0) return;  // degenerate (a pole of the sphere)
    if (cross.dot(outward) < 0) std::swap(b, c);
    v.push_back(a);
    v.push_back(b);
    v.push_back(c);
  }
};

/// How texture coordinates are made on an object: `per_metre` texture
/// periods a metre for a pattern, or 0 for an image stretched once over
/// each face (a cube face, the cylinder's side once around, the sphere).
struct TexMapping {
  double per_metre = 0;
  bool stretch() const { return per_metre == 0; }
};

/// The right and up axes of a box face with outward normal along axis
/// `axis` (0, 1, 2 = x, y, z) and sign `sign`, such that right x up = normal:
/// seen from outside, a texture is upright (sides) or north-up (top) and
/// never mirrored.
void faceAxes(int axis, int sign, Eigen::Vector3d& n, Eigen::Vector3d& right, Eigen::Vector3d& up) {
  n = Eigen::Vector3d::Zero();
  n[axis] = sign;
  if (axis == 2) {
    right = Eigen::Vector3d::UnitX();
    up = sign > 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d(-Eigen::Vector3d::UnitY());
  } else {
    up = Eigen::Vector3d::UnitZ();
    right = up.cross(n);
  }
}

/// A box of full extents `size`, centred on the origin.
LocalMesh boxMesh(const Eigen::Vector3d& size, const TexMapping& tm) {
  LocalMesh m;
  const Eigen::Vector3d half = size / 2;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3d n, r, u;
      faceAxes(axis, sign, n, r, u);
      const double hr = std::abs(r.dot(half)), hu = std::abs(u.dot(half));
      const Eigen::Vector3d centre = n * std::abs(n.dot(half));
      LocalVertex q[4];
      const int corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (int i = 0; i < 4; ++i) {
        const double a = corner[i][0] * hr, b = corner[i][1] * hu;
        q[i].p = centre + a * r + b * u;
        q[i].n = n;
        q[i].t = tm.stretch() ? Eigen::Vector2d((a + hr) / (2 * hr), (b + hu) / (2 * hu))
                              : Eigen::Vector2d((a + hr) * tm.per_metre, (b + hu) * tm.per_metre);
      }
      m.tri(q[0], q[1], q[2], n);
      m.tri(q[0], q[2], q[3], n);
    }
  }
  return m;
}

/// Whole pattern periods around a circle of radius r, so the seam matches.
double periodsAround(double r, const TexMapping& tm) {
  if (tm.stretch()) return 1.0;
  return std::max(1.0, std::round(2 * M_PI * r * tm.per_metre));
}

/// An upright cylinder (axis z) of radius r and height h, centred.
LocalMesh cylinderMesh(double r, double h, int segments, const TexMapping& tm) {
  LocalMesh m;
  const double around = periodsAround(r, tm);
  auto side = [&](int i, double z) {
    const double phi = 2 * M_PI * i / segments;
    LocalVertex v;
    v.n = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
    v.p = Eigen::Vector3d(r * v.n.x(), r * v.n.y(), z);
    v.t = Eigen::Vector2d(around * i / segments,
                          tm.stretch() ? (z + h / 2) / h : (z + h / 2) * tm.per_metre);
    return v;
  };
  auto cap = [&](double x, double y, double z, double sign) {
    LocalVertex v;
    v.p = Eigen::Vector3d(x, y, z);
    v.n = Eigen::Vector3d(0, 0, sign);
    // As a box's top (north up) and bottom faces.
    const double ty = sign > 0 ? y : -y;
    v.t = tm.stretch() ? Eigen::Vector2d((x + r) / (2 * r), (ty + r) / (2 * r))
                       : Eigen::Vector2d((x + r) * tm.per_metre, (ty + r) * tm.per_metre);
    return v;
  };
  for (int i = 0; i < segments; ++i) {
    const LocalVertex a = side(i, -h / 2), b = side(i + 1, -h / 2), c = side(i + 1, h / 2),
                      d = side(i, h / 2);
    const Eigen::Vector3d out = (a.n + b.n).normalized();
    m.tri(a, b, c, out);
    m.tri(a, c, d, out);
    for (double sign : {-1.0, 1.0}) {
      const double z = sign * h / 2;
      m.tri(cap(0, 0, z, sign), cap(a.p.x(), a.p.y(), z, sign), cap(b.p.x(), b.p.y(), z, sign),
            Eigen::Vector3d(0, 0, sign));
    }
  }
  return m;
}

/// A sphere of radius r, centred; `segments` around, `rings` pole to pole.
LocalMesh sphereMesh(double r, int segments, int rings, const TexMapping& tm) {
  LocalMesh m;
  const double around = periodsAround(r, tm);
  auto at = [&](int i, int j) {
    const double phi = 2 * M_PI * i / segments, theta = M_PI * j / rings;  // theta from the top
    LocalVertex v;
    v.n = Eigen::Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                          std::cos(theta));
    v.p = r * v.n;
    const double up = M_PI - theta;  // from the bottom pole
    v.t = Eigen::Vector2d(around * i / segments,
                          tm.stretch() ? up / M_PI : up * r * tm.per_metre);
    return v;
  };
  for (int j = 0; j < rings; ++j) {
    for (int i = 0; i < segments; ++i) {
      const LocalVertex a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      const Eigen::Vector3d out = (a.p + b.p + c.p + d.p).normalized();
      m.tri(a, b, c, out);
      m.tri(a, c, d, out);
    }
  }
  return m;
}

/// The convex hull of `pts` as outward-facing triangles (incremental
/// algorithm; O(n^2) for the at most 256 points of a rock). Empty if the
/// points are (nearly) coplanar.
std::vector<std::array<int, 3>> convexHull(const std::vector<Eigen::Vector3d>& pts) {
  const int n = static_cast<int>(pts.size());
  std::vector<std::array<int, 3>> out;
  if (n < 4) return out;
  double extent = 0;
  for (const auto& p : pts) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  const double eps = 1e-10 * std::max(extent, 1e-300);

  // A first tetrahedron from well-separated points.
  int i0 = 0, i1 = 0, i2 = -1, i3 = -1;
  for (int i = 1; i < n; ++i)
    if ((pts[i] - pts[i0]).squaredNorm() > (pts[i1] - pts[i0]).squaredNorm()) i1 = i;
  double best = eps;
  for (int i = 0; i < n; ++i) {
    const double d = (pts[i1] - pts[i0]).cross(pts[i] - pts[i0]).norm();
    if (d > best) best = d, i2 = i;
  }
  if (i2 < 0) return out;
  const Eigen::Vector3d pn = (pts[i1] - pts[i0]).cross(pts[i2] - pts[i0]).normalized();
  best = eps;
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(pn.dot(pts[i] - pts[i0]));
    if (d > best) best = d, i3 = i;
  }
  if (i3 < 0) return out;
  const Eigen::Vector3d inside = (pts[i0] + pts[i1] + pts[i2] + pts[i3]) / 4;

  struct Face {
    std::array<int, 3> v;
    Eigen::Vector3d n;
    double d;
  };
  std::vector<Face> faces;
  auto addFace = [&](int a, int b, int c) {
    Eigen::Vector3d nn = (pts[b] - pts[a]).cross(pts[c] - pts[a]);
    if (nn.dot(pts[a] - inside) < 0) {
      std::swap(b, c);
      nn = -nn;
    }
    nn.normalize();
    faces.push_back(Face{{a, b, c}, nn, nn.dot(pts[a])});
  };
  addFace(i0, i1, i2);
  addFace(i0, i1, i3);
  addFace(i0, i2, i3);
  addFace(i1, i2, i3);

  for (int p = 0; p < n; ++p) {
    if (p == i0 || p == i1 || p == i2 || p == i3) continue;
    std::set<std::pair<int, int>> edges;  // directed edges of the faces p sees
    std::vector<Face> kept;
    kept.reserve(faces.size());
    for (const Face& f : faces) {
      if (f.n.dot(pts[p]) - f.d > eps) {
        for (int e = 0; e < 3; ++e) edges.insert({f.v[e], f.v[(e + 1) % 3]});
      } else {
        kept.push_back(f);
      }
    }
    if (edges.empty()) continue;  // inside the hull so far
    faces = std::move(kept);
    // The horizon: edges of visible faces whose twin belongs to a hidden
    // face. Each keeps its direction, so the new face is outward too.
    for (const auto& [a, b] : edges) {
      if (!edges.count({b, a})) addFace(a, b, p);
    }
  }
  for (const Face& f : faces) out.push_back(f.v);
  return out;
}

/// A rock: the convex hull of rockVertices(), flat-shaded (a rock has
/// facets). Textures are projected along the axis each facet faces most.
LocalMesh rockMesh(const Object& o, const TexMapping& tm) {
  std::vector<Eigen::Vector3d> pts;
  for (const Vec3& v : rockVertices(o)) pts.emplace_back(v.x, v.y, v.z);
  LocalMesh m;
  const Eigen::Vector3d half(o.size.x / 2, o.size.y / 2, o.size.z / 2);
  for (const auto& f : convexHull(pts)) {
    const Eigen::Vector3d nn =
        (pts[f[1]] - pts[f[0]]).cross(pts[f[2]] - pts[f[0]]).normalized();
    int axis = 0;
    nn.cwiseAbs().maxCoeff(&axis);
    Eigen::Vector3d fn, r, u;
    faceAxes(axis, nn[axis] >= 0 ? 1 : -1, fn, r, u);
    const double hr = std::abs(r.dot(half)), hu = std::abs(u.dot(half));
    LocalVertex v[3];
    for (int i = 0; i < 3; ++i) {
      v[i].p = pts[f[i]];
      v[i].n = nn;
      const double a = r.dot(v[i].p) + hr, b = u.dot(v[i].p) + hu;
      v[i].t = tm.stretch() ? Eigen::Vector2d(a / (2 * hr), b / (2 * hu))
                            : Eigen::Vector2d(a * tm.per_metre, b * tm.per_metre);
    }
    m.tri(v[0], v[1], v[2], nn);
  }
  return m;
}

// Tessellation: modest, since llvmpipe pays about a microsecond for every
// visible triangle.
constexpr int kSphereSegments = 24, kSphereRings = 16, kCylinderSegments = 24;

// ---------------------------------------------------------------------------
// Textures.

constexpr int kPatternSize = 128;  // texels of one pattern tile
constexpr int kNoiseCells = 8;     // noise cells across a tile

/// Hash of a lattice point: the noise is the same on every machine.
double latticeValue(int x, int y, std::uint32_t salt) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^
                    static_cast<std::uint32_t>(y) * 0xd8163841u ^ salt * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return (h >> 8) / 16777216.0;
}

/// Tileable value noise in [0, 1) at texel (x, y) of a tile of `cells` cells.
double valueNoise(int x, int y, int cells, std::uint32_t salt) {
  const double fx = static_cast<double>(x) * cells / kPatternSize;
  const double fy = static_cast<double>(y) * cells / kPatternSize;
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  double tx = fx - ix, ty = fy - iy;
  tx = tx * tx * (3 - 2 * tx);
  ty = ty * ty * (3 - 2 * ty);
  auto v = [&](int i, int j) { return latticeValue(i % cells, j % cells, salt); };
  const double top = v(ix, iy) + (v(ix + 1, iy) - v(ix, iy)) * tx;
  const double bottom = v(ix, iy + 1) + (v(ix + 1, iy + 1) - v(ix, iy + 1)) * tx;
  return top + (bottom - top) * ty;
}

/// The RGB texels of a built-in pattern tile, in `c1` and `c2`.
std::vector<std::uint8_t> patternTexels(TextureKind kind, const Colour& c1, const Colour& c2) {
  std::vector<std::uint8_t> t(kPatternSize * kPatternSize * 3);
  const int half = kPatternSize / 2;
  for (int y = 0; y < kPatternSize; ++y) {
    for (int x = 0; x < kPatternSize; ++x) {
      double mix = 0;  // 0 = c1, 1 = c2
      switch (kind) {
        case TextureKind::kChecker: mix = ((x < half) != (y < half)) ? 1 : 0; break;
        case TextureKind::kStripes: mix = y < half ? 0 : 1; break;  // bands across t
        case TextureKind::kNoise:
          mix = 0.65 * valueNoise(x, y, kNoiseCells, 1) + 0.35 * valueNoise(x, y, 2 * kNoiseCells, 2);
          break;
        default: break;
      }
      std::uint8_t* p = &t[(static_cast<size_t>(y) * kPatternSize + x) * 3];
      p[0] = toByte(c1.r + (c2.r - c1.r) * mix);
      p[1] = toByte(c1.g + (c2.g - c1.g) * mix);
      p[2] = toByte(c1.b + (c2.b - c1.b) * mix);
    }
  }
  return t;
}

/// Texture periods a metre for a pattern of `scale` m: a checker or stripes
/// tile is one period; a noise tile holds kNoiseCells cells of `scale` m.
double perMetre(const Texture& tex) {
  const double period = tex.kind == TextureKind::kNoise ? tex.scale * kNoiseCells : tex.scale;
  return 1.0 / period;
}

// ---------------------------------------------------------------------------
// The static scene's layout in the vertex buffer.

struct Range {
  GLuint texture = 0;  // 0 = untextured
  GLint first = 0;
  GLsizei count = 0;
};

/// A square of the ground and the objects whose footprint centre is on it,
/// culled as one against the view frustum.
struct Cell {
  Eigen::AlignedBox3d box;
  size_t begin = 0, end = 0;  // its ranges
};

}  // namespace

// ---------------------------------------------------------------------------

class Renderer::Impl {
 public:
  explicit Impl(const World& world);
  ~Impl();

  void makeCurrent();
  void bindTarget(int width, int height);
  void drawScene(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& view, bool sky);
  void readInto(Image& out);

  Gl gl;
  OSMesaContext ctx = nullptr;
  // OSMesa's own framebuffer is only there to make the context current:
  // every image is drawn into a framebuffer object of its size (see
  // bindTarget), so cameras and the bird's-eye view of other sizes can
  // alternate without OSMesa reallocating its buffers each time.
  std::array<std::uint8_t, 4> window{};
  struct Target {
    int width = 0, height = 0;
    GLuint fbo = 0, colour = 0, depth = 0;
    std::uint64_t used = 0;  // for least-recently-used replacement
  };
  std::array<Target, 4> targets{};
  std::uint64_t frame = 0;
  const Target* current = nullptr;

  GLuint vbo = 0;
  std::vector<GLuint> textures;
  std::vector<Range> ranges;
  std::vector<Cell> cells;
  Range sky_dome, unit_box, unit_cylinder, unit_sphere;
  size_t triangles = 0;
  double z_min = 0, z_max = 0;  // of the static scene

  Colour clear_colour;  // the sky (or its horizon) behind everything
  bool sky_gradient = false;
  std::vector<std::array<float, 4>> light_dirs;  // towards each light, w = 0

  std::vector<VisualShape> bodies;
  std::string renderer_name;
};

namespace {

/// Builds the static scene's vertices: cells of ground and objects, the sky
/// dome, and the unit meshes of the moving bodies.
class SceneBuilder {
 public:
  SceneBuilder(const World& w, Renderer::Impl& r) : world_(w), r_(r) {}

  void build();

 private:
  GLuint texture(const Texture& tex, const Colour& colour, const std::string& owner);
  GLuint upload(const std::uint8_t* rgb, int width, int height);
  void add(int cell, GLuint tex, const LocalMesh& m, const Eigen::Isometry3d& pose,
           const Colour& colour);
  int cellOf(double x, double y) const;
  void addGround();
  void addObject(const Object& o);
  Range addLocal(const LocalMesh& m, std::vector<Vertex>& out);

  const World& world_;
  Renderer::Impl& r_;
  std::map<std::string, GLuint> texture_cache_;
  // Cells: a grid of nx x ny squares of side cell_ from (x0_, y0_).
  double x0_ = 0, y0_ = 0, cell_ = 4;
  int nx_ = 1, ny_ = 1;
  std::vector<std::map<GLuint, std::vector<Vertex>>> cell_vertices_;
};

GLuint SceneBuilder::upload(const std::uint8_t* rgb, int width, int height) {
  Gl& gl = r_.gl;
  GLuint id = 0;
  gl.glGenTextures(1, &id);
  gl.glBindTexture(GL_TEXTURE_2D, id);
  gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, width, height, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  // Mipmaps: a distant checker averages out instead of shimmering, and
  // sampling small levels is faster. Bilinear in the nearest level, not
  // trilinear: on llvmpipe that is about a quarter of a textured frame's
  // time, and the level changes do not show on these patterns.
  gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  gl.glGenerateMipmap(GL_TEXTURE_2D);
  r_.textures.push_back(id);
  return id;
}

GLuint SceneBuilder::texture(const Texture& tex, const Colour& colour, const std::string& owner) {
  if (tex.kind == TextureKind::kNone) return 0;
  std::string key;
  if (tex.kind == TextureKind::kImage) {
    key = "image:" + tex.image;
  } else {
    key = std::to_string(static_cast<int>(tex.kind));
    for (double c : {colour.r, colour.g, colour.b, tex.colour2.r, tex.colour2.g, tex.colour2.b})
      key += ":" + std::to_string(toByte(c));
  }
  auto it = texture_cache_.find(key);
  if (it != texture_cache_.end()) return it->second;

  GLuint id = 0;
  if (tex.kind == TextureKind::kImage) {
    const cv::Mat bgr = cv::imread(tex.image, cv::IMREAD_COLOR);
    if (bgr.empty() || bgr.depth() != CV_8U || bgr.channels() != 3) {
      throw std::runtime_error(owner + ": cannot read the texture image '" + tex.image + "'");
    }
    if (bgr.cols > 16384 || bgr.rows > 16384) {
      throw std::runtime_error(owner + ": the texture image '" + tex.image + "' is larger than " +
                               "16384 pixels");
    }
    // GL's texture row 0 is t = 0, the bottom of a face: upload the image's
    // last row first so that it stands upright. OpenCV's BGR becomes RGB.
    std::vector<std::uint8_t> rgb(static_cast<size_t>(bgr.cols) * bgr.rows * 3);
    for (int y = 0; y < bgr.rows; ++y) {
      const std::uint8_t* src = bgr.ptr<std::uint8_t>(bgr.rows - 1 - y);
      std::uint8_t* dst = &rgb[static_cast<size_t>(y) * bgr.cols * 3];
      for (int x = 0; x < bgr.cols; ++x) {
        dst[3 * x] = src[3 * x + 2];
        dst[3 * x + 1] = src[3 * x + 1];
        dst[3 * x + 2] = src[3 * x];
      }
    }
    id = upload(rgb.data(), bgr.cols, bgr.rows);
  } else {
    const std::vector<std::uint8_t> t = patternTexels(tex.kind, colour, tex.colour2);
    id = upload(t.data(), kPatternSize, kPatternSize);
  }
  texture_cache_[key] = id;
  return id;
}

int SceneBuilder::cellOf(double x, double y) const {
  const int i = std::clamp(static_cast<int>(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>(std::floor((y - y0_) / cell_)), 0, ny_ - 1);
  return j * nx_ + i;
}

void SceneBuilder::add(int cell, GLuint tex, const LocalMesh& m, const Eigen::Isometry3d& pose,
                       const Colour& colour) {
  // A textured surface is white under its texture: the texture holds the
  // colours and GL_MODULATE applies the lighting to them.
  const std::uint8_t c[4] = {tex ? std::uint8_t{255} : toByte(colour.r),
                             tex ? std::uint8_t{255} : toByte(colour.g),
                             tex ? std::uint8_t{255} : toByte(colour.b), 255};
  std::vector<Vertex>& out = cell_vertices_[static_cast<size_t>(cell)][tex];
  Cell& box = r_.cells[static_cast<size_t>(cell)];
  for (const LocalVertex& lv : m.v) {
    const Eigen::Vector3d p = pose * lv.p, n = pose.linear() * lv.n;
    Vertex v;
    for (int k = 0; k < 3; ++k) {
      v.p[k] = static_cast<float>(p[k]);
      v.n[k] = static_cast<float>(n[k]);
      v.c[k] = c[k];
    }
    v.c[3] = 255;
    v.t[0] = static_cast<float>(lv.t.x());
    v.t[1] = static_cast<float>(lv.t.y());
    out.push_back(v);
    box.box.extend(p);
  }
}

void SceneBuilder::addGround() {
  const Ground& g = world_.ground;
  const GLuint tex = texture(g.texture, g.colour, "the ground");
  // On the ground an image is a tile of `scale` metres, like a pattern.
  const double per_metre =
      g.texture.kind == TextureKind::kImage ? 1.0 / g.texture.scale : perMetre(g.texture);
  // One quad a cell. Texture coordinates restart near 0 in every cell (an
  // integer number of periods is subtracted, which a repeating texture does
  // not show), so they stay precise in floats on a large ground.
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const double xa = x0_ + i * cell_, ya = y0_ + j * cell_;
      const double xb = std::min(xa + cell_, g.size_x / 2), yb = std::min(ya + cell_, g.size_y / 2);
      if (xb <= xa || yb <= ya) continue;
      const double su = xa * per_metre - std::floor(xa * per_metre);
      const double sv = ya * per_metre - std::floor(ya * per_metre);
      auto at = [&](double x, double y) {
        LocalVertex v;
        v.p = Eigen::Vector3d(x, y, 0);
        v.n = Eigen::Vector3d::UnitZ();
        v.t = Eigen::Vector2d(su + (x - xa) * per_metre, sv + (y - ya) * per_metre);
        return v;
      };
      LocalMesh m;
      m.tri(at(xa, ya), at(xb, ya), at(xb, yb), Eigen::Vector3d::UnitZ());
      m.tri(at(xa, ya), at(xb, yb), at(xa, yb), Eigen::Vector3d::UnitZ());
      add(j * nx_ + i, tex, m, Eigen::Isometry3d::Identity(), g.colour);
    }
  }
}

void SceneBuilder::addObject(const Object& o) {
  if (!o.interaction.camera) return;  // invisible: not even built
  std::string owner = std::string(kindName(o.kind)) + (o.name.empty() ? "" : " '" + o.name + "'") +
                      " at line " + std::to_string(o.line);
  const GLuint tex = texture(o.texture, o.colour, owner);
  TexMapping tm;
  if (o.texture.kind != TextureKind::kImage && o.texture.kind != TextureKind::kNone)
    tm.per_metre = perMetre(o.texture);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(Eigen::Vector3d(o.x, o.y, o.centreZ()));
  pose.rotate(Eigen::AngleAxisd(o.yaw, Eigen::Vector3d::UnitZ()));
  LocalMesh m;
  switch (o.kind) {
    case ObjectKind::kCube:
    case ObjectKind::kWall: m = boxMesh(Eigen::Vector3d(o.size.x, o.size.y, o.size.z), tm); break;
    case ObjectKind::kSphere: m = sphereMesh(o.radius, kSphereSegments, kSphereRings, tm); break;
    case ObjectKind::kCylinder: m = cylinderMesh(o.radius, o.size.z, kCylinderSegments, tm); break;
    case ObjectKind::kRock: m = rockMesh(o, tm); break;
  }
  add(cellOf(o.x, o.y), tex, m, pose, o.colour);
}

Range SceneBuilder::addLocal(const LocalMesh& m, std::vector<Vertex>& out) {
  Range r;
  r.first = static_cast<GLint>(out.size());
  for (const LocalVertex& lv : m.v) {
    Vertex v{};
    for (int k = 0; k < 3; ++k) {
      v.p[k] = static_cast<float>(lv.p[k]);
      v.n[k] = static_cast<float>(lv.n[k]);
    }
    out.push_back(v);
  }
  r.count = static_cast<GLsizei>(out.size()) - r.first;
  return r;
}

void SceneBuilder::build() {
  const Ground& g = world_.ground;
  // Cells of at least 4 m, at most 64 x 64 of them over the ground.
  cell_ = std::max(4.0, std::max(g.size_x, g.size_y) / 64);
  x0_ = -g.size_x / 2;
  y0_ = -g.size_y / 2;
  nx_ = std::max(1, static_cast<int>(std::ceil(g.size_x / cell_ - 1e-9)));
  ny_ = std::max(1, static_cast<int>(std::ceil(g.size_y / cell_ - 1e-9)));
  r_.cells.assign(static_cast<size_t>(nx_ * ny_), Cell{});
  cell_vertices_.resize(r_.cells.size());

  addGround();
  for (const Object& o : world_.objects) addObject(o);

  std::vector<Vertex> all;
  for (size_t c = 0; c < r_.cells.size(); ++c) {
    Cell& cell = r_.cells[c];
    cell.begin = r_.ranges.size();
    for (auto& [tex, verts] : cell_vertices_[c]) {
      Range range;
      range.texture = tex;
      range.first = static_cast<GLint>(all.size());
      range.count = static_cast<GLsizei>(verts.size());
      all.insert(all.end(), verts.begin(), verts.end());
      r_.ranges.push_back(range);
    }
    cell.end = r_.ranges.size();
  }
  r_.z_min = 0;
  r_.z_max = 0;
  for (const Cell& c : r_.cells) {
    if (c.box.isEmpty()) continue;
    r_.z_min = std::min(r_.z_min, c.box.min().z());
    r_.z_max = std::max(r_.z_max, c.box.max().z());
  }
  r_.triangles = all.size() / 3;

  // The sky dome: the upper half of a sphere about the camera, coloured
  // from the horizon colour at elevation 0 to the zenith colour, linearly
  // in sin(elevation); below the horizon the clear colour (the horizon's)
  // shows. Radius 1: it is drawn without depth test and with depth clamping,
  // so neither near nor far clips it (see drawScene).
  if (world_.sky.gradient) {
    const int segments = 32, rings = 12;
    const Colour& zc = world_.sky.colour;
    const Colour& hc = world_.sky.horizon_colour;
    auto at = [&](int i, int j) {
      const double phi = 2 * M_PI * i / segments, elev = M_PI / 2 * j / rings;
      Vertex v{};
      v.p[0] = static_cast<float>(std::cos(elev) * std::cos(phi));
      v.p[1] = static_cast<float>(std::cos(elev) * std::sin(phi));
      v.p[2] = static_cast<float>(std::sin(elev));
      const double s = std::sin(elev);
      v.c[0] = toByte(hc.r + (zc.r - hc.r) * s);
      v.c[1] = toByte(hc.g + (zc.g - hc.g) * s);
      v.c[2] = toByte(hc.b + (zc.b - hc.b) * s);
      v.c[3] = 255;
      return v;
    };
    r_.sky_dome.first = static_cast<GLint>(all.size());
    for (int j = 0; j < rings; ++j) {
      for (int i = 0; i < segments; ++i) {
        const Vertex a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
        for (const Vertex* v : {&a, &b, &c, &a, &c, &d}) all.push_back(*v);
      }
    }
    r_.sky_dome.count = static_cast<GLsizei>(all.size()) - r_.sky_dome.first;
    r_.triangles += static_cast<size_t>(r_.sky_dome.count) / 3;
  }

  // Unit meshes for the moving bodies (no texture coordinates needed).
  const TexMapping none;
  r_.unit_box = addLocal(boxMesh(Eigen::Vector3d::Ones(), none), all);
  r_.unit_cylinder = addLocal(cylinderMesh(1.0, 1.0, kCylinderSegments, none), all);
  r_.unit_sphere = addLocal(sphereMesh(1.0, kSphereSegments, kSphereRings, none), all);

  Gl& gl = r_.gl;
  gl.glGenBuffers(1, &r_.vbo);
  gl.glBindBuffer(GL_ARRAY_BUFFER, r_.vbo);
  gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(Vertex)),
                  all.data(), GL_STATIC_DRAW);
}

/// The six planes (a, b, c, d; inside where a x + b y + c z + d >= 0) of
/// the clip volume of `m` = projection * view (Gribb and Hartmann).
std::array<Eigen::Vector4d, 6> frustumPlanes(const Eigen::Matrix4d& m) {
  std::array<Eigen::Vector4d, 6> planes;
  for (int i = 0; i < 3; ++i) {
    planes[2 * i] = (m.row(3) + m.row(i)).transpose();
    planes[2 * i + 1] = (m.row(3) - m.row(i)).transpose();
  }
  return planes;
}

bool outside(const std::array<Eigen::Vector4d, 6>& planes, const Eigen::AlignedBox3d& box) {
  for (const Eigen::Vector4d& pl : planes) {
    // The corner furthest along the plane's normal.
    const Eigen::Vector3d p(pl.x() >= 0 ? box.max().x() : box.min().x(),
                            pl.y() >= 0 ? box.max().y() : box.min().y(),
                            pl.z() >= 0 ? box.max().z() : box.min().z());
    if (pl.head<3>().dot(p) + pl.w() < 0) return true;
  }
  return false;
}

}  // namespace

Renderer::Impl::Impl(const World& world) {
  // Mesa 22's OSMesa crashes creating a context for any other Gallium
  // driver (GALLIUM_DRIVER=swrast segfaults here): refuse it clearly.
  if (const char* driver = std::getenv("GALLIUM_DRIVER")) {
    if (std::strcmp(driver, "llvmpipe") != 0 && std::strcmp(driver, "softpipe") != 0) {
      throw std::runtime_error(std::string("renderer: GALLIUM_DRIVER='") + driver +
                               "' cannot be used with OSMesa; use llvmpipe (or softpipe)");
    }
  }
  // OSMESA_RGBA only: Gallium's OSMesa accepts OSMESA_RGB but still writes
  // four bytes a pixel. No depth buffer for the window: images are drawn
  // into framebuffer objects with their own.
  ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!ctx) throw std::runtime_error("renderer: cannot create an OSMesa context");
  try {
    gl.load();
    makeCurrent();
    const char* name = reinterpret_cast<const char*>(gl.glGetString(GL_RENDERER));
    renderer_name = name ? name : "";
    const char* ext = reinterpret_cast<const char*>(gl.glGetString(GL_EXTENSIONS));
    // Every Mesa since 7.0 has it; it saves flipping the rows by hand.
    if (!ext || !std::strstr(ext, "GL_MESA_pack_invert"))
      throw std::runtime_error("renderer: the GL has no GL_MESA_pack_invert (" + renderer_name + ")");
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);  // Image rows are not padded
    gl.glPixelStorei(GL_PACK_INVERT_MESA, GL_TRUE);

    gl.glEnable(GL_DEPTH_TEST);
    gl.glDepthFunc(GL_LESS);
    gl.glEnable(GL_CULL_FACE);  // every solid is closed and wound outward
    gl.glCullFace(GL_BACK);
    gl.glFrontFace(GL_CCW);
    gl.glShadeModel(GL_SMOOTH);
    gl.glEnable(GL_LIGHTING);
    gl.glEnable(GL_COLOR_MATERIAL);
    gl.glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
    const float a = static_cast<float>(world.ambient);
    const float ambient[4] = {a, a, a, 1};
    gl.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    const float zero[4] = {0, 0, 0, 1};
    for (size_t i = 0; i < world.lights.size() && i < 8; ++i) {
      const Light& l = world.lights[i];
      const GLenum id = static_cast<GLenum>(GL_LIGHT0 + i);
      const float diffuse[4] = {static_cast<float>(l.colour.r * l.intensity),
                                static_cast<float>(l.colour.g * l.intensity),
                                static_cast<float>(l.colour.b * l.intensity), 1};
      gl.glLightfv(id, GL_DIFFUSE, diffuse);
      gl.glLightfv(id, GL_AMBIENT, zero);
      gl.glLightfv(id, GL_SPECULAR, zero);
      gl.glEnable(id);
      // GL wants the direction towards the light.
      light_dirs.push_back({static_cast<float>(-l.direction.x), static_cast<float>(-l.direction.y),
                            static_cast<float>(-l.direction.z), 0.0f});
    }
    gl.glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);

    sky_gradient = world.sky.gradient;
    clear_colour = sky_gradient ? world.sky.horizon_colour : world.sky.colour;

    SceneBuilder(world, *this).build();

    gl.glEnableClientState(GL_VERTEX_ARRAY);
    gl.glEnableClientState(GL_NORMAL_ARRAY);
    gl.glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    gl.glVertexPointer(3, GL_FLOAT, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, p)));
    gl.glNormalPointer(GL_FLOAT, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, n)));
    gl.glColorPointer(4, GL_UNSIGNED_BYTE, sizeof(Vertex),
                      reinterpret_cast<void*>(offsetof(Vertex, c)));
    gl.glTexCoordPointer(2, GL_FLOAT, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, t)));

    const GLenum err = gl.glGetError();
    if (err != GL_NO_ERROR) {
      throw std::runtime_error("renderer: OpenGL error " + std::to_string(err) +
                               " while building the scene");
    }
  } catch (...) {
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);
    throw;
  }
}

Renderer::Impl::~Impl() {
  // Destroying the context frees its buffers and textures.
  if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(ctx);
}

void Renderer::Impl::makeCurrent() {
  // Current-ness is per thread, and the caller may have moved us to another
  // thread or made another Renderer's context current since the last call:
  // make ours current on every call (it costs no measurable time).
  if (!OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw std::runtime_error("renderer: OSMesaMakeCurrent failed");
  }
}

void Renderer::Impl::bindTarget(int width, int height) {
  ++frame;
  Target* t = nullptr;
  for (Target& c : targets)
    if (c.fbo && c.width == width && c.height == height) t = &c;
  if (!t) {
    // A new size: an unused slot, or the least recently used one.
    t = &targets[0];
    for (Target& c : targets)
      if (c.used < t->used) t = &c;
    if (!t->fbo) {
      gl.glGenFramebuffers(1, &t->fbo);
      gl.glGenRenderbuffers(1, &t->colour);
      gl.glGenRenderbuffers(1, &t->depth);
    }
    gl.glBindRenderbuffer(GL_RENDERBUFFER, t->colour);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl.glBindRenderbuffer(GL_RENDERBUFFER, t->depth);
    gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl.glBindFramebuffer(GL_FRAMEBUFFER, t->fbo);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t->colour);
    gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t->depth);
    const GLenum status = gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      t->width = t->height = 0;
      throw std::runtime_error("renderer: cannot make a " + std::to_string(width) + "x" +
                               std::to_string(height) + " framebuffer (status " +
                               std::to_string(status) + ")");
    }
    t->width = width;
    t->height = height;
  }
  t->used = frame;
  gl.glBindFramebuffer(GL_FRAMEBUFFER, t->fbo);
  gl.glViewport(0, 0, width, height);
  current = t;
}

void Renderer::Impl::drawScene(const Eigen::Matrix4d& projection, const Eigen::Matrix4d& view,
                               bool sky) {
  // Without the sky (the bird's-eye view), what is beyond the ground is black.
  const Colour c = sky ? clear_colour : Colour{0, 0, 0};
  gl.glClearColor(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), 1.0f);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.glMatrixMode(GL_PROJECTION);
  gl.glLoadMatrixd(projection.data());
  gl.glMatrixMode(GL_MODELVIEW);

  if (sky && sky_gradient && sky_dome.count > 0) {
    // The dome turns with the camera but never moves: only the view's
    // rotation. It lies at distance 1, which may be beyond `far`, so the
    // depth range is ignored (no depth test or write) and its depth is
    // clamped instead of clipped.
    Eigen::Matrix4d rot = Eigen::Matrix4d::Identity();
    rot.topLeftCorner<3, 3>() = view.topLeftCorner<3, 3>();
    gl.glLoadMatrixd(rot.data());
    gl.glDisable(GL_DEPTH_TEST);
    gl.glDepthMask(GL_FALSE);
    gl.glDisable(GL_LIGHTING);
    gl.glDisable(GL_CULL_FACE);
    gl.glEnable(GL_DEPTH_CLAMP);
    gl.glEnableClientState(GL_COLOR_ARRAY);
    gl.glDrawArrays(GL_TRIANGLES, sky_dome.first, sky_dome.count);
    gl.glDisable(GL_DEPTH_CLAMP);
    gl.glEnable(GL_CULL_FACE);
    gl.glEnable(GL_LIGHTING);
    gl.glDepthMask(GL_TRUE);
    gl.glEnable(GL_DEPTH_TEST);
  }

  gl.glLoadMatrixd(view.data());
  for (size_t i = 0; i < light_dirs.size(); ++i)
    gl.glLightfv(static_cast<GLenum>(GL_LIGHT0 + i), GL_POSITION, light_dirs[i].data());

  // The static scene, cell by cell, skipping cells outside the view.
  const std::array<Eigen::Vector4d, 6> planes = frustumPlanes(projection * view);
  gl.glEnableClientState(GL_COLOR_ARRAY);
  GLuint bound = 0;
  bool texturing = false;
  for (const Cell& cell : cells) {
    if (cell.begin == cell.end || outside(planes, cell.box)) continue;
    for (size_t i = cell.begin; i < cell.end; ++i) {
      const Range& r = ranges[i];
      if (r.texture != 0 && !texturing) gl.glEnable(GL_TEXTURE_2D), texturing = true;
      if (r.texture == 0 && texturing) gl.glDisable(GL_TEXTURE_2D), texturing = false;
      if (r.texture != 0 && r.texture != bound) gl.glBindTexture(GL_TEXTURE_2D, bound = r.texture);
      gl.glDrawArrays(GL_TRIANGLES, r.first, r.count);
    }
  }
  if (texturing) gl.glDisable(GL_TEXTURE_2D);

  // The moving bodies: unit meshes, scaled (hence GL_NORMALIZE) and placed.
  if (!bodies.empty()) {
    gl.glDisableClientState(GL_COLOR_ARRAY);
    gl.glEnable(GL_NORMALIZE);
    for (const VisualShape& b : bodies) {
      Eigen::Vector3d scale = Eigen::Vector3d::Zero();
      const Range* mesh = &unit_box;
      switch (b.kind) {
        case VisualShape::Kind::kBox: scale = b.size, mesh = &unit_box; break;
        case VisualShape::Kind::kCylinder:
          scale = Eigen::Vector3d(b.radius, b.radius, b.length), mesh = &unit_cylinder;
          break;
        case VisualShape::Kind::kSphere: scale.setConstant(b.radius), mesh = &unit_sphere; break;
      }
      if (!(scale.minCoeff() > 0)) continue;  // nothing to see (or NaN)
      Eigen::Matrix4d m = view * b.pose.matrix();
      m.leftCols<3>() *= scale.asDiagonal();
      gl.glLoadMatrixd(m.data());
      gl.glColor3f(static_cast<float>(b.colour.r), static_cast<float>(b.colour.g),
                   static_cast<float>(b.colour.b));
      gl.glDrawArrays(GL_TRIANGLES, mesh->first, mesh->count);
    }
    gl.glDisable(GL_NORMALIZE);
  }
}

void Renderer::Impl::readInto(Image& out) {
  // Straight into the image: glReadPixels waits for llvmpipe to finish,
  // converts RGBA to RGB and (GL_PACK_INVERT_MESA) returns the top row
  // first, all in one pass. Resizing to the same size keeps the buffer.
  const int w = current->width, h = current->height;
  out.width = w;
  out.height = h;
  out.data.resize(static_cast<size_t>(w) * h * 3);
  gl.glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, out.data.data());
}

// ---------------------------------------------------------------------------

Renderer::Renderer(const World& world) : impl_(std::make_unique<Impl>(world)) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::setBodies(const std::vector<VisualShape>& bodies) {
  impl_->bodies.assign(bodies.begin(), bodies.end());
}

void Renderer::render(const Eigen::Isometry3d& T_world_optical, const CameraIntrinsics& k,
                      Image& out) {
  if (k.width < 1 || k.width > 8192 || k.height < 1 || k.height > 8192 || !(k.fx > 0) ||
      !(k.fy > 0) || !(k.near > 0) || !(k.far > k.near) || !std::isfinite(k.far) ||
      !std::isfinite(k.cx) || !std::isfinite(k.cy)) {
    throw std::invalid_argument("renderer: impossible camera intrinsics");
  }
  impl_->makeCurrent();
  impl_->bindTarget(k.width, k.height);
  // GL's eye frame is the optical frame turned half a turn about x: x
  // right, y up, looking along -z.
  Eigen::Matrix4d optical_to_gl = Eigen::Matrix4d::Identity();
  optical_to_gl(1, 1) = -1;
  optical_to_gl(2, 2) = -1;
  const Eigen::Matrix4d view = optical_to_gl * T_world_optical.inverse(Eigen::Isometry).matrix();
  impl_->drawScene(projectionMatrix(k), view, /*sky=*/true);
  impl_->readInto(out);
}

void Renderer::renderBirdsEye(const BirdsEyeView& v, Image& out) {
  if (v.width < 1 || v.width > 8192 || v.height < 1 || v.height > 8192 ||
      !(v.metres_per_pixel > 0) || !std::isfinite(v.metres_per_pixel) ||
      !std::isfinite(v.centre_x) || !std::isfinite(v.centre_y)) {
    throw std::invalid_argument("renderer: impossible bird's-eye view");
  }
  impl_->makeCurrent();
  impl_->bindTarget(v.width, v.height);
  // An eye high above the centre looking straight down: GL's x = east,
  // y = north, -z = down. The depth range covers the static scene and
  // leaves room above it for the rovers.
  const double top = impl_->z_max + 20.0, bottom = impl_->z_min - 1.0;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<3, 1>(0, 3) = Eigen::Vector3d(-v.centre_x, -v.centre_y, -top);
  const double hw = v.width * v.metres_per_pixel / 2, hh = v.height * v.metres_per_pixel / 2;
  const double n = 0.0, f = top - bottom;
  Eigen::Matrix4d ortho = Eigen::Matrix4d::Identity();
  ortho(0, 0) = 1.0 / hw;
  ortho(1, 1) = 1.0 / hh;
  ortho(2, 2) = -2.0 / (f - n);
  ortho(2, 3) = -(f + n) / (f - n);
  impl_->drawScene(ortho, view, /*sky=*/false);
  impl_->readInto(out);
}

const std::string& Renderer::glRenderer() const { return impl_->renderer_name; }
size_t Renderer::staticTriangles() const { return impl_->triangles; }

}  // namespace sstar::sim
