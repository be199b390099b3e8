// The collision world on Bullet: see sstar_sim/collision.h and
// docs/simulator.md ("Collision and sonar").
//
// Bullet is used in its double-precision build (bullet-float64): in single
// precision, GJK between a rover's 1 cm plate and a 10 m wall is off by up
// to 1.4 mm (measured), as much as the motion's whole skin.
//
// What Bullet does here: the shapes (btBoxShape, btSphereShape,
// btCylinderShapeZ, btConvexHullShape for rocks), the broadphase (a
// btDbvtBroadphase in a btCollisionWorld, one proxy per world object and
// one per robot, with filter groups for solid and sonar-visible things) and
// the narrow phase (btGjkPairDetector distances, EPA for penetration).
// What is done here on top: the motion sweep (conservative advancement
// with GJK distances), the bumper margin test, and the sonar rays, which are
// intersected analytically with the exact shapes (see rayLocal()).
#include "sstar_sim/collision.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <LinearMath/btConvexHullComputer.h>
#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sstar::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Filter groups of the broadphase proxies. A world object is in kSolid when
// it collides (and is not traversable), in kSonar when sonar sees it (both
// when both); a robot is in kRobot, which motion, bumpers and sonar all
// query. Bits above Bullet's predefined groups, so nothing of Bullet's own
// filtering applies by accident.
constexpr int kSolid = 1 << 8;
constexpr int kSonar = 1 << 9;
constexpr int kRobot = 1 << 10;
constexpr int kRobotTag = 1;  // userIndex2 of a robot's collision object

// Motion: conservative advancement stops when the gap is within
// [kSkin, kSkin + kStopBand); a pair whose gap starts below that is "in
// contact" and may only move in ways that do not close it further.
constexpr double kStopBand = 0.0005;
constexpr int kMaxAdvance =
    32;  // advancement iterations per pair (convergence is fast; a cap for safety)
// Bullet's collision margin of boxes and cylinders: inside their extents
// (Bullet keeps the outer size), so it only rounds edges, by at most 1 mm;
// it keeps GJK away from the degenerate zero-margin case.
constexpr double kShapeMargin = 0.001;
constexpr double kProxyPad =
    0.001;  // broadphase AABBs are padded (the tree is only a filter), then tested exactly

double wrapAngle(double a) { return std::remainder(a, 2 * kPi); }

std::string describe(const Object& o, int index) {
  std::ostringstream s;
  s << kindName(o.kind) << " #" << index;
  if (!o.name.empty()) s << " '" << o.name << "'";
  if (o.line > 0) s << " (line " << o.line << ")";
  return s.str();
}

// ---------------------------------------------------------------------------
// Shapes.

enum class GeoKind { kBox, kSphere, kCylinder, kHull };

struct Plane {
  Eigen::Vector3d n;  // outward, unit
  double d;           // n.x + d <= 0 inside
};

// A convex shape in its own frame: Bullet's shape for the narrow phase and
// the exact dimensions for the rays and AABBs.
struct Geometry {
  GeoKind kind = GeoKind::kBox;
  std::unique_ptr<btConvexShape> shape;
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    // box half extents; sphere (r, r, r); cylinder
                                                     // (r, r, h/2); hull: of its AABB
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the local AABB (hulls; 0 otherwise)
  std::vector<Plane> planes;                         // hulls
};

// A shape placed in the world (double precision).
struct Body {
  const Geometry* geo = nullptr;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // exact AABB
};

void computeAabb(Body& b) {
  const Geometry& g = *b.geo;
  Eigen::Vector3d e;
  switch (g.kind) {
    case GeoKind::kSphere:
      e = g.half;
      break;
    case GeoKind::kCylinder: {
      // Exact for any orientation: the axis contributes h|a_i|, the disc r sqrt(1 - a_i^2).
      const Eigen::Vector3d a = b.R.col(2);
      for (int i = 0; i < 3; ++i)
        e[i] =
            g.half.z() * std::abs(a[i]) + g.half.x() * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
      break;
    }
    default:
      e = b.R.cwiseAbs() * g.half;
  }
  const Eigen::Vector3d c = b.R * g.centre + b.t;
  b.lo = c - e;
  b.hi = c + e;
}

bool overlaps(const Eigen::Vector3d& alo, const Eigen::Vector3d& ahi, const Eigen::Vector3d& blo,
              const Eigen::Vector3d& bhi) {
  return alo.x() <= bhi.x() && blo.x() <= ahi.x() && alo.y() <= bhi.y() && blo.y() <= ahi.y() &&
         alo.z() <= bhi.z() && blo.z() <= ahi.z();
}

double boxMargin(const Eigen::Vector3d& half) {
  return std::min(kShapeMargin, 0.1 * half.minCoeff());
}

std::unique_ptr<Geometry> makeBox(const Eigen::Vector3d& half) {
  auto g = std::make_unique<Geometry>();
  g->kind = GeoKind::kBox;
  g->half = half;
  auto s = std::make_unique<btBoxShape>(btVector3(half.x(), half.y(), half.z()));
  s->setMargin(boxMargin(half));  // btBoxShape keeps its outer extents when the margin changes
  g->shape = std::move(s);
  return g;
}

std::unique_ptr<Geometry> makeSphere(double r) {
  auto g = std::make_unique<Geometry>();
  g->kind = GeoKind::kSphere;
  g->half = Eigen::Vector3d(r, r, r);
  g->shape = std::make_unique<btSphereShape>(r);  // a sphere is all margin in Bullet: exact
  return g;
}

std::unique_ptr<Geometry> makeCylinder(double r, double length) {
  auto g = std::make_unique<Geometry>();
  g->kind = GeoKind::kCylinder;
  g->half = Eigen::Vector3d(r, r, length / 2);
  auto s = std::make_unique<btCylinderShapeZ>(btVector3(r, r, length / 2));
  s->setMargin(boxMargin(g->half));  // like a box, the outer size is kept
  g->shape = std::move(s);
  return g;
}

// A rock: Bullet's convex hull of the points; its faces (planes) for the
// rays. Throws when the points span no volume.
std::unique_ptr<Geometry> makeHull(const std::vector<Vec3>& points, const std::string& what) {
  std::vector<double> coords;
  coords.reserve(points.size() * 3);
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  btConvexHullComputer hc;
  hc.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  if (hc.vertices.size() < 4 || hc.faces.size() < 4)
    throw std::invalid_argument("CollisionWorld: " + what +
                                ": its points span no volume (a degenerate hull)");

  auto g = std::make_unique<Geometry>();
  g->kind = GeoKind::kHull;
  Eigen::Vector3d lo(kInf, kInf, kInf), hi(-kInf, -kInf, -kInf), mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < hc.vertices.size(); ++i) {
    const btVector3& v = hc.vertices[i];
    const Eigen::Vector3d p(v.x(), v.y(), v.z());
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    mean += p;
  }
  mean /= hc.vertices.size();
  g->centre = (lo + hi) / 2;
  g->half = (hi - lo) / 2;
  for (int f = 0; f < hc.faces.size(); ++f) {
    // Newell's normal over the face's loop: robust for polygons with
    // nearly collinear vertices.
    const btConvexHullComputer::Edge* first = &hc.edges[hc.faces[f]];
    const btConvexHullComputer::Edge* e = first;
    Eigen::Vector3d n = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
    int count = 0;
    do {
      const btVector3& a = hc.vertices[e->getSourceVertex()];
      const btVector3& b = hc.vertices[e->getTargetVertex()];
      n.x() += (a.y() - b.y()) * (a.z() + b.z());
      n.y() += (a.z() - b.z()) * (a.x() + b.x());
      n.z() += (a.x() - b.x()) * (a.y() + b.y());
      c += Eigen::Vector3d(a.x(), a.y(), a.z());
      ++count;
      e = e->getNextEdgeOfFace();
    } while (e != first && count < 1024);
    const double len = n.norm();
    if (!(len > 1e-15)) continue;  // a sliver face: its neighbours bound the hull
    n /= len;
    c /= count;
    if (n.dot(mean - c) > 0) n = -n;  // outward: the hull's interior is behind every face
    g->planes.push_back(Plane{n, -n.dot(c)});
  }
  if (g->planes.size() < 4 || g->half.minCoeff() <= 0)
    throw std::invalid_argument("CollisionWorld: " + what +
                                ": its points span no volume (a degenerate hull)");

  auto s = std::make_unique<btConvexHullShape>(&hc.vertices[0].x(), hc.vertices.size(),
                                               sizeof(btVector3));
  // A hull's margin is added outside its points: zero keeps it exact (EPA
  // handles the rare deep contact).
  s->setMargin(0);
  s->recalcLocalAabb();
  g->shape = std::move(s);
  return g;
}

// ---------------------------------------------------------------------------
// Rays, in a shape's own frame: the entry parameter t in [0, L] of o + t d
// (d of unit length), 0 when o is inside, +inf when the segment misses.

double raySlab(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& lo,
               const Eigen::Vector3d& hi, double L) {
  double t0 = 0, t1 = L;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return kInf;
      continue;
    }
    const double inv = 1.0 / d[i];
    double a = (lo[i] - o[i]) * inv, b = (hi[i] - o[i]) * inv;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return kInf;
  }
  return t0;
}

double raySphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double L) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r;
  if (c <= 0) return 0;  // inside
  const double disc = b * b - c;
  if (disc < 0 || b > 0) return kInf;  // misses, or the sphere is behind
  const double t = -b - std::sqrt(disc);
  return t <= L ? std::max(t, 0.0) : kInf;
}

double rayCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double h,
                   double L) {
  double t0 = 0, t1 = L;
  // The slab |z| <= h.
  if (d.z() == 0.0) {
    if (std::abs(o.z()) > h) return kInf;
  } else {
    double a = (-h - o.z()) / d.z(), b = (h - o.z()) / d.z();
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return kInf;
  }
  // The infinite cylinder x^2 + y^2 <= r^2.
  const double A = d.x() * d.x() + d.y() * d.y();
  const double B = o.x() * d.x() + o.y() * d.y();
  const double C = o.x() * o.x() + o.y() * o.y() - r * r;
  if (A < 1e-300) {
    if (C > 0) return kInf;
  } else {
    const double disc = B * B - A * C;
    if (disc < 0) return kInf;
    const double s = std::sqrt(disc);
    t0 = std::max(t0, (-B - s) / A);
    t1 = std::min(t1, (-B + s) / A);
    if (t0 > t1) return kInf;
  }
  return t0;
}

double rayHull(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const std::vector<Plane>& planes,
               double L) {
  double t0 = 0, t1 = L;
  for (const Plane& p : planes) {
    const double dist = p.n.dot(o) + p.d;  // > 0: outside this face
    const double den = p.n.dot(d);
    if (den == 0.0) {
      if (dist > 0) return kInf;
      continue;
    }
    const double t = -dist / den;
    if (den < 0) {
      t0 = std::max(t0, t);  // entering
    } else {
      t1 = std::min(t1, t);  // leaving
    }
    if (t0 > t1) return kInf;
  }
  return t0;
}

double rayLocal(const Geometry& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double L) {
  switch (g.kind) {
    case GeoKind::kBox:
      return raySlab(o, d, -g.half, g.half, L);
    case GeoKind::kSphere:
      return raySphere(o, d, g.half.x(), L);
    case GeoKind::kCylinder:
      return rayCylinder(o, d, g.half.x(), g.half.z(), L);
    case GeoKind::kHull:
      return rayHull(o, d, g.planes, L);
  }
  return kInf;
}

// ---------------------------------------------------------------------------
// Validation.

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void checkSize(double v, const std::string& what, const char* key, double max) {
  if (!std::isfinite(v) || v < CollisionWorld::kMinPartSize || v > max) {
    std::ostringstream s;
    s << "CollisionWorld: " << what << ": " << key << " must be a finite number in ["
      << CollisionWorld::kMinPartSize << ", " << max << "] m, found " << v;
    throw std::invalid_argument(s.str());
  }
}

void checkPartPose(const Eigen::Isometry3d& pose, const std::string& what) {
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  if (!R.allFinite() || !finite(t))
    throw std::invalid_argument("CollisionWorld: " + what + ": its pose is not finite");
  if (t.cwiseAbs().maxCoeff() > CollisionWorld::kMaxPartOffset)
    throw std::invalid_argument("CollisionWorld: " + what +
                                ": its pose is more than 100 m from the base frame");
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0)
    throw std::invalid_argument("CollisionWorld: " + what +
                                ": its pose's rotation is not a rotation matrix");
}

void checkPlanar(const PlanarPose& p, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
    throw std::invalid_argument(std::string("CollisionWorld: ") + what + " pose is not finite");
}

Eigen::Matrix3d rotZ(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

btTransform toBt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return btTransform(
      btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
      btVector3(t.x(), t.y(), t.z()));
}

btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

// A standard normal variate from the engine's raw output through a fixed
// mapping (Box-Muller), so that readings do not depend on the library's
// std::normal_distribution.
double unit(std::mt19937& g) { return (static_cast<double>(g()) + 0.5) / 4294967296.0; }
double unit(std::mt19937_64& g) {
  return (static_cast<double>(g() >> 11) + 0.5) / 9007199254740992.0;
}
template <class Engine>
double gaussian(Engine& g) {
  const double u1 = unit(g), u2 = unit(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

// Collects the broadphase proxies in a group mask.
struct Collector : btBroadphaseAabbCallback {
  int mask = 0;
  std::vector<const btCollisionObject*>* out = nullptr;
  bool process(const btBroadphaseProxy* proxy) override {
    if (proxy->m_collisionFilterGroup & mask)
      out->push_back(static_cast<const btCollisionObject*>(proxy->m_clientObject));
    return true;
  }
};

}  // namespace

// ---------------------------------------------------------------------------

struct CollisionWorld::Impl {
  struct Part {
    std::string name;
    std::unique_ptr<Geometry> geo;
    Eigen::Matrix3d R;  // in the base frame
    Eigen::Vector3d t;
    double rho = 0;  // the farthest any point of it is from the base's z axis
    bool bumper = false;
  };
  struct Robot {
    std::string name;
    std::vector<Part> parts;
    std::vector<int> bumpers;
    PlanarPose pose;
    std::vector<Body> world;  // the parts at `pose`
    Eigen::Vector3d lo, hi;   // AABB of `world`
    double rho = 0;           // the largest part rho
    double zlo = 0, zhi = 0;  // height range (a turn about z does not change it)
    std::unique_ptr<btCompoundShape> compound;
    std::unique_ptr<btCollisionObject> object;
  };

  // Bullet's machinery. No dynamics, and Bullet's own pair finding is never
  // run (a null pair cache, deferred collide): queries go to the
  // broadphase tree directly.
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btNullPairCache pairs;
  btDbvtBroadphase broadphase{&pairs};
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  btGjkEpaPenetrationDepthSolver epa;

  std::vector<std::unique_ptr<Geometry>> geos;
  std::vector<Body> objects;  // world objects, by their collision object's user index
  std::vector<std::unique_ptr<btCollisionObject>> object_proxies;
  int solid_count = 0, sonar_count = 0;
  std::vector<std::unique_ptr<Robot>> robots;

  // Scratch, reused by every query (capacity only grows: no allocation in
  // steady state).
  std::vector<const btCollisionObject*> hits;
  std::vector<Body> cands;
  std::vector<int> robot_hits;                // gather(..., robot_parts = false)
  std::vector<std::pair<double, int>> order;  // sonar: candidates nearest first
  std::vector<Eigen::Vector3d> swept_lo, swept_hi;
  std::vector<Eigen::Vector3d> ray_dir;
  std::vector<double> ray_len;
  std::vector<uint8_t> ray_hit;
  // The cone's ray directions in the sonar's own frame, for the last cone
  // shape asked for: a ring's sonars all have the same cone, so the
  // trigonometry is done once, not 25 sines and cosines a reading.
  std::vector<Eigen::Vector3d> cone_dirs;
  std::array<double, 6> cone_key{};  // h_samples, v_samples, h_min, h_max, v_min, v_max

  static btDefaultCollisionConstructionInfo smallPools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 16;  // unused: no contact manifolds are made
    info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
    return info;
  }

  Impl() : config(smallPools()) {
    broadphase.m_deferedcollide = true;
    // Room for the usual worst case up front, so that the first crowded
    // moment does not allocate mid-run.
    hits.reserve(256);
    cands.reserve(256);
    robot_hits.reserve(256);
    order.reserve(512);
    ray_dir.reserve(64);
    cone_dirs.reserve(64);
    ray_len.reserve(64);
    ray_hit.reserve(64);
  }
  ~Impl() {
    for (auto& o : object_proxies) world.removeCollisionObject(o.get());
    for (auto& r : robots) world.removeCollisionObject(r->object.get());
  }

  Robot& robot(int id) {
    if (id < 0 || id >= static_cast<int>(robots.size()))
      throw std::out_of_range("CollisionWorld: no robot " + std::to_string(id));
    return *robots[static_cast<size_t>(id)];
  }

  void setProxyAabb(btCollisionObject* o, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const Eigen::Vector3d pad =
        Eigen::Vector3d::Constant(kProxyPad) + 1e-6 * lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
    broadphase.setAabb(o->getBroadphaseHandle(), toBt(lo - pad), toBt(hi + pad), &dispatcher);
  }

  void addObject(const Object& o, int index) {
    const bool solid = o.interaction.collides && !o.interaction.traversable;
    const bool sonar = o.interaction.sonar;
    if (!solid && !sonar) return;  // nothing here can touch or see it
    const std::string what = describe(o, index);
    if (!std::isfinite(o.x) || !std::isfinite(o.y) || !std::isfinite(o.z) ||
        !std::isfinite(o.yaw) || std::abs(o.x) > 1e4 || std::abs(o.y) > 1e4 || std::abs(o.z) > 1e4)
      throw std::invalid_argument("CollisionWorld: " + what +
                                  ": its position is not finite or beyond 10000 m");
    const double kMax = 1e4;
    std::unique_ptr<Geometry> g;
    double centre_z = o.centreZ();
    switch (o.kind) {
      case ObjectKind::kSphere:
        checkSize(o.radius, what, "radius", kMax);
        g = makeSphere(o.radius);
        centre_z = o.z + o.radius;
        break;
      case ObjectKind::kCylinder:
        checkSize(o.radius, what, "radius", kMax);
        checkSize(o.size.z, what, "height", kMax);
        g = makeCylinder(o.radius, o.size.z);
        break;
      case ObjectKind::kCube:
      case ObjectKind::kWall:
        checkSize(o.size.x, what, "size x", kMax);
        checkSize(o.size.y, what, "size y", kMax);
        checkSize(o.size.z, what, "size z", kMax);
        g = makeBox(Eigen::Vector3d(o.size.x, o.size.y, o.size.z) / 2);
        break;
      case ObjectKind::kRock:
        checkSize(o.size.x, what, "size x", kMax);
        checkSize(o.size.y, what, "size y", kMax);
        checkSize(o.size.z, what, "size z", kMax);
        g = makeHull(rockVertices(o), what);
        break;
    }
    Body b;
    b.geo = g.get();
    b.R = rotZ(o.yaw);
    b.t = Eigen::Vector3d(o.x, o.y, centre_z);
    computeAabb(b);

    auto proxy = std::make_unique<btCollisionObject>();
    proxy->setCollisionShape(g->shape.get());
    proxy->setWorldTransform(toBt(b.R, b.t));
    proxy->setUserIndex(static_cast<int>(objects.size()));
    proxy->setUserIndex2(0);
    const int group = (solid ? kSolid : 0) | (sonar ? kSonar : 0);
    world.addCollisionObject(proxy.get(), group, kRobot);
    setProxyAabb(proxy.get(), b.lo, b.hi);
    solid_count += solid ? 1 : 0;
    sonar_count += sonar ? 1 : 0;
    objects.push_back(b);
    geos.push_back(std::move(g));
    object_proxies.push_back(std::move(proxy));
  }

  static std::string partName(const RobotPart& p, size_t i) {
    return "part " + std::to_string(i) + (p.name.empty() ? std::string() : " ('" + p.name + "')");
  }

  static std::unique_ptr<Geometry> makePart(const RobotPart& p, const std::string& what) {
    const double kMax = CollisionWorld::kMaxPartSize;
    switch (p.kind) {
      case RobotPart::Kind::kBox:
        checkSize(p.size.x(), what, "box size x", kMax);
        checkSize(p.size.y(), what, "box size y", kMax);
        checkSize(p.size.z(), what, "box size z", kMax);
        return makeBox(p.size / 2);
      case RobotPart::Kind::kCylinder:
        checkSize(p.radius, what, "cylinder radius", kMax);
        checkSize(p.length, what, "cylinder length", kMax);
        return makeCylinder(p.radius, p.length);
      case RobotPart::Kind::kSphere:
        checkSize(p.radius, what, "sphere radius", kMax);
        return makeSphere(p.radius);
    }
    throw std::invalid_argument("CollisionWorld: " + what + ": unknown shape kind");
  }

  static void placePart(Part& part, const Eigen::Isometry3d& pose) {
    part.R = pose.linear();
    part.t = pose.translation();
    // rho: the farthest corner (in x, y) of the part's AABB in the base frame.
    Body b;
    b.geo = part.geo.get();
    b.R = part.R;
    b.t = part.t;
    computeAabb(b);
    part.rho = 0;
    for (double x : {b.lo.x(), b.hi.x()})
      for (double y : {b.lo.y(), b.hi.y()}) part.rho = std::max(part.rho, std::hypot(x, y));
  }

  static void pose(const Part& p, double x, double y, const Eigen::Matrix3d& Rz, Body& out) {
    out.geo = p.geo.get();
    out.R = Rz * p.R;
    out.t = Eigen::Vector3d(x, y, 0) + Rz * p.t;
    computeAabb(out);
  }

  void place(Robot& r, const PlanarPose& p) {
    r.pose = p;
    r.lo = Eigen::Vector3d::Constant(kInf);
    r.hi = Eigen::Vector3d::Constant(-kInf);
    const Eigen::Matrix3d Rz = rotZ(p.yaw);
    for (size_t i = 0; i < r.parts.size(); ++i) {
      pose(r.parts[i], p.x, p.y, Rz, r.world[i]);
      r.lo = r.lo.cwiseMin(r.world[i].lo);
      r.hi = r.hi.cwiseMax(r.world[i].hi);
    }
    r.object->setWorldTransform(toBt(Rz, Eigen::Vector3d(p.x, p.y, 0)));
    setProxyAabb(r.object.get(), r.lo, r.hi);
    // The robot's reach and height, for the motion's coarse cull.
    r.rho = 0;
    r.zlo = r.lo.z();
    r.zhi = r.hi.z();
    for (const Part& part : r.parts) r.rho = std::max(r.rho, part.rho);
  }

  // The solid or sonar-visible bodies (`mask`) whose AABB overlaps [lo, hi],
  // the parts of other robots included and robot `self`'s left out.
  void gather(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int mask, int self,
              bool robot_parts = true) {
    hits.clear();
    cands.clear();
    robot_hits.clear();
    Collector cb;
    cb.mask = mask;
    cb.out = &hits;
    broadphase.aabbTest(toBt(lo), toBt(hi), cb);
    for (const btCollisionObject* o : hits) {
      const int idx = o->getUserIndex();
      if (o->getUserIndex2() == kRobotTag) {
        if (idx == self) continue;
        const Robot& r = *robots[static_cast<size_t>(idx)];
        if (!overlaps(r.lo, r.hi, lo, hi)) continue;
        if (!robot_parts) {
          robot_hits.push_back(idx);
          continue;
        }
        for (const Body& b : r.world)
          if (overlaps(b.lo, b.hi, lo, hi)) cands.push_back(b);
      } else {
        const Body& b = objects[static_cast<size_t>(idx)];
        if (overlaps(b.lo, b.hi, lo, hi)) cands.push_back(b);
      }
    }
  }

  // The signed distance between two convex shapes (negative: penetration
  // depth). When the distance is at least `cutoff`, GJK may stop early and
  // the value is then only known to be >= cutoff.
  //
  // With `conservative`, the distance is replaced by the separation of the
  // shapes along GJK's normal, a lower bound of the distance whatever the
  // quality of GJK's answer (the motion sweep relies on never
  // over-estimating a gap; GJK stops on a tolerance and can); when GJK has
  // converged the two agree.
  double distance(const btConvexShape* a, const btTransform& ta, const btConvexShape* b,
                  const btTransform& tb, double cutoff, btVector3* normal_on_b = nullptr,
                  btVector3* point_on_b = nullptr, bool conservative = false) {
    btVoronoiSimplexSolver simplex;
    // Bullet's default treats support points within 1 cm (squared 1e-4) as
    // the same and stops there, which over-estimates the gap between a
    // rover's plate and a long wall by up to that much: far too coarse for
    // millimetre contacts.
    simplex.setEqualVertexThreshold(1e-10);
    btGjkPairDetector gjk(a, b, &simplex, &epa);
    btGjkPairDetector::ClosestPointInput in;
    in.m_transformA = ta;
    in.m_transformB = tb;
    // Bullet compares this with the distance of the shapes' cores (inside
    // their margins): add the margins so that an early exit proves the
    // true distance is at least `cutoff`.
    const double m = std::max(0.0, cutoff) + a->getMargin() + b->getMargin();
    in.m_maximumDistanceSquared = m * m;
    btPointCollector out;
    gjk.getClosestPoints(in, out, nullptr);
    if (!out.m_hasResult) return std::max(cutoff, 0.0);
    if (normal_on_b) *normal_on_b = out.m_normalOnBInWorld;
    if (point_on_b) *point_on_b = out.m_pointInWorld;
    double d = out.m_distance;
    if (conservative) {
      const btVector3& n = out.m_normalOnBInWorld;  // from b towards a
      const btVector3 sa = ta(a->localGetSupportingVertex((-n) * ta.getBasis()));
      const btVector3 sb = tb(b->localGetSupportingVertex(n * tb.getBasis()));
      d = std::min(d, static_cast<double>(n.dot(sa) - n.dot(sb)));
    }
    return d;
  }

  // Everything in the narrow phase is expressed relative to `origin` (the
  // robot's position), so that its precision does not depend on where in
  // the world the robot is.
  static btTransform relative(const Body& b, const Eigen::Vector3d& origin) {
    return toBt(b.R, b.t - origin);
  }

  struct Step {
    PlanarPose from;
    double dx, dy, dyaw;
    Eigen::Vector3d origin;  // (from.x, from.y, 0)
    btTransform at(const Part& p, double t) const {
      const Eigen::Matrix3d Rz = rotZ(from.yaw + t * dyaw);
      return toBt(Rz * p.R, Eigen::Vector3d(t * dx, t * dy, 0) + Rz * p.t);
    }
  };

  // How far (in [0, limit]) part `p` can go along the step before it comes
  // within kSkin of `c`. `mu` bounds how far any point of the part moves
  // over the whole step.
  double pairFraction(const Part& p, const Body& c, const Step& s, double mu, double limit) {
    const btTransform tc = relative(c, s.origin);
    const btConvexShape* a = p.geo->shape.get();
    const btConvexShape* b = c.geo->shape.get();
    const double stop = kSkin + kStopBand;
    btVector3 n(0, 0, 0), pb(0, 0, 0);  // set by distance() whenever d0 is below its cutoff
    const double d0 = distance(a, s.at(p, 0), b, tc, stop + mu * limit, &n, &pb, true);
    if (d0 >= stop + mu * limit) return limit;  // too far to be reached in this step
    if (d0 >= stop) {
      // Conservative advancement: no point of the part moves more than
      // mu * dt in dt, so advancing by (gap - skin) / mu never passes
      // closer than the skin, whatever the obstacle's thickness.
      double t = 0, d = d0;
      for (int it = 0; it < kMaxAdvance; ++it) {
        t += (d - kSkin) / mu;
        if (t >= limit) return limit;
        const double cutoff = stop + mu * (limit - t);
        d = distance(a, s.at(p, t), b, tc, cutoff, nullptr, nullptr, true);
        if (d >= cutoff) return limit;
        if (d < stop) return t;
      }
      return t;
    }
    // Already in contact: allowed only if the motion does not close the gap.
    // The witness point's velocity along the contact normal (from the
    // obstacle towards the part) decides the start...
    const btVector3 pa = pb + n * d0;  // on the part, relative to the base origin at `from`
    const double vx = s.dx - s.dyaw * pa.y(), vy = s.dy + s.dyaw * pa.x();
    const double rate = n.x() * vx + n.y() * vy;
    if (rate < -(1e-9 + 1e-4 * std::hypot(vx, vy))) return 0;
    // ...and the gap must not fall below a floor along the way (a turn can
    // swing another corner of the same part in): sampled at the middle and
    // the end, bisected when it does.
    const double floor = std::min(d0, kSkin) - 1e-7;
    auto ok = [&](double t) {
      return distance(a, s.at(p, t), b, tc, floor + kSkin, nullptr, nullptr, true) >= floor;
    };
    double lo = 0, hi;
    if (!ok(0.5 * limit)) {
      hi = 0.5 * limit;
    } else if (!ok(limit)) {
      lo = 0.5 * limit;
      hi = limit;
    } else {
      return limit;
    }
    for (int it = 0; it < 12; ++it) {
      const double mid = 0.5 * (lo + hi);
      (ok(mid) ? lo : hi) = mid;
    }
    return lo;
  }

  double freeFraction(int id, const PlanarPose& from, const PlanarPose& to) {
    Robot& r = robot(id);
    checkPlanar(from, "freeFraction: the 'from'");
    checkPlanar(to, "freeFraction: the 'to'");
    Step s{from, to.x - from.x, to.y - from.y, wrapAngle(to.yaw - from.yaw),
           Eigen::Vector3d(from.x, from.y, 0)};
    const double lin = std::hypot(s.dx, s.dy);
    if (lin == 0 && s.dyaw == 0) return 1.0;

    // The region each part sweeps: the union of its AABBs at both ends,
    // widened by how far a turning point strays from the chord between its
    // ends (at most rho * dyaw^2 / 8; twice that to be safe), or for a large
    // turn the disc of radius rho swept along the base's path.
    const size_t n = r.parts.size();
    const double pad = kSkin + kStopBand;
    // First a coarse cull, the robot's reach swept along the base's path:
    // in the open it finds nothing and the step is free.
    {
      const Eigen::Vector3d clo(std::min(from.x, to.x) - r.rho - pad,
                                std::min(from.y, to.y) - r.rho - pad, r.zlo - pad);
      const Eigen::Vector3d chi(std::max(from.x, to.x) + r.rho + pad,
                                std::max(from.y, to.y) + r.rho + pad, r.zhi + pad);
      gather(clo, chi, kSolid | kRobot, id);
      if (cands.empty()) return 1.0;
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
    Body b0, b1;
    const Eigen::Matrix3d R0 = rotZ(from.yaw), R1 = rotZ(from.yaw + s.dyaw);
    for (size_t i = 0; i < n; ++i) {
      const Part& p = r.parts[i];
      pose(p, from.x, from.y, R0, b0);
      pose(p, to.x, to.y, R1, b1);
      Eigen::Vector3d plo = b0.lo.cwiseMin(b1.lo), phi = b0.hi.cwiseMax(b1.hi);
      const double turn = std::abs(s.dyaw);
      if (turn <= 0.5) {
        const double e = p.rho * turn * turn / 4;
        plo.x() -= e, plo.y() -= e, phi.x() += e, phi.y() += e;
      } else {
        plo.x() = std::min(from.x, to.x) - p.rho, phi.x() = std::max(from.x, to.x) + p.rho;
        plo.y() = std::min(from.y, to.y) - p.rho, phi.y() = std::max(from.y, to.y) + p.rho;
      }
      swept_lo[i] = plo - Eigen::Vector3d::Constant(pad);
      swept_hi[i] = phi + Eigen::Vector3d::Constant(pad);
      lo = lo.cwiseMin(swept_lo[i]);
      hi = hi.cwiseMax(swept_hi[i]);
    }
    // The candidates of the coarse cull that the parts' sweeps can reach.
    size_t kept = 0;
    for (size_t j = 0; j < cands.size(); ++j)
      if (overlaps(cands[j].lo, cands[j].hi, lo, hi)) cands[kept++] = cands[j];
    cands.resize(kept);
    if (cands.empty()) return 1.0;

    double best = 1.0;
    for (size_t i = 0; i < n; ++i) {
      const Part& p = r.parts[i];
      const double mu = lin + std::abs(s.dyaw) * p.rho;
      for (const Body& c : cands) {
        if (!overlaps(swept_lo[i], swept_hi[i], c.lo, c.hi)) continue;
        best = std::min(best, pairFraction(p, c, s, mu, best));
        if (best <= 0) return 0.0;
      }
    }
    return best;
  }

  uint64_t bumperContacts(int id) {
    Robot& r = robot(id);
    if (r.bumpers.empty()) return 0;
    const Eigen::Vector3d m = Eigen::Vector3d::Constant(kContactMargin);
    gather(r.lo - m, r.hi + m, kSolid | kRobot, id);
    uint64_t bits = 0;
    if (cands.empty()) return 0;
    const Eigen::Vector3d origin(r.pose.x, r.pose.y, 0);
    for (size_t k = 0; k < r.bumpers.size(); ++k) {
      const Body& b = r.world[static_cast<size_t>(r.bumpers[k])];
      const Eigen::Vector3d blo = b.lo - m, bhi = b.hi + m;
      for (const Body& c : cands) {
        if (!overlaps(blo, bhi, c.lo, c.hi)) continue;
        if (distance(b.geo->shape.get(), relative(b, origin), c.geo->shape.get(),
                     relative(c, origin), kContactMargin) < kContactMargin) {
          bits |= uint64_t{1} << k;
          break;
        }
      }
    }
    return bits;
  }

  double clearance(int id, double horizon) {
    Robot& r = robot(id);
    if (!std::isfinite(horizon) || horizon <= 0)
      throw std::invalid_argument(
          "CollisionWorld: clearance: the horizon must be a positive number");
    const Eigen::Vector3d m = Eigen::Vector3d::Constant(horizon);
    gather(r.lo - m, r.hi + m, kSolid | kRobot, id);
    const Eigen::Vector3d origin(r.pose.x, r.pose.y, 0);
    double best = horizon;
    for (const Body& b : r.world) {
      for (const Body& c : cands) {
        if (!overlaps(b.lo - m, b.hi + m, c.lo, c.hi)) continue;
        best = std::min(best, distance(b.geo->shape.get(), relative(b, origin), c.geo->shape.get(),
                                       relative(c, origin), best));
      }
    }
    return best;
  }

  static void checkSpec(const SonarSpec& s) {
    auto bad = [](const std::string& m) {
      throw std::invalid_argument("CollisionWorld: sonar: " + m);
    };
    if (s.h_samples < 1 || s.h_samples > 64 || s.v_samples < 1 || s.v_samples > 64)
      bad("samples must be in [1, 64]");
    if (!std::isfinite(s.h_min) || !std::isfinite(s.h_max) || !std::isfinite(s.v_min) ||
        !std::isfinite(s.v_max) || s.h_min > s.h_max || s.v_min > s.v_max ||
        std::abs(s.h_min) > kPi || std::abs(s.h_max) > kPi || std::abs(s.v_min) > kPi / 2 ||
        std::abs(s.v_max) > kPi / 2)
      bad("angles must be finite, min <= max, |h| <= pi, |v| <= pi/2");
    if (!std::isfinite(s.range_min) || !std::isfinite(s.range_max) || s.range_min < 0 ||
        s.range_max <= s.range_min || s.range_max > 1000)
      bad("ranges must satisfy 0 <= range_min < range_max <= 1000 m");
    if (!std::isfinite(s.resolution) || s.resolution < 0) bad("resolution must be >= 0");
    if (!std::isfinite(s.noise_stddev) || s.noise_stddev < 0) bad("noise_stddev must be >= 0");
    checkPartPose(s.pose, "sonar");
  }

  double sonarDistance(int id, const SonarSpec& spec) {
    Robot& r = robot(id);
    checkSpec(spec);
    const Eigen::Matrix3d Rz = rotZ(r.pose.yaw);
    const Eigen::Matrix3d Rs = Rz * spec.pose.linear();
    const Eigen::Vector3d o = Eigen::Vector3d(r.pose.x, r.pose.y, 0) + Rz * spec.pose.translation();
    const size_t count = static_cast<size_t>(spec.h_samples * spec.v_samples);
    ray_dir.resize(count);
    ray_len.resize(count);
    ray_hit.resize(count);
    const std::array<double, 6> key{double(spec.h_samples), double(spec.v_samples), spec.h_min,
                                    spec.h_max,           spec.v_min,           spec.v_max};
    if (key != cone_key || cone_dirs.size() != count) {
      auto angle = [](double lo, double hi, int n, int i) {
        return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1);
      };
      cone_dirs.resize(count);
      size_t k = 0;
      for (int j = 0; j < spec.v_samples; ++j) {
        const double el = angle(spec.v_min, spec.v_max, spec.v_samples, j);
        const double ce = std::cos(el), se = std::sin(el);
        for (int i = 0; i < spec.h_samples; ++i, ++k) {
          const double az = angle(spec.h_min, spec.h_max, spec.h_samples, i);
          cone_dirs[k] = Eigen::Vector3d(ce * std::cos(az), ce * std::sin(az), se);
        }
      }
      cone_key = key;
    }
    // The rays, clipped where they meet the ground: the ground gives no echo
    // (it would, for every downward ray, at a fixed range) but nothing
    // beyond it or under it is heard either.
    Eigen::Vector3d lo = o, hi = o;
    for (size_t k = 0; k < count; ++k) {
      const Eigen::Vector3d d = Rs * cone_dirs[k];
      double len = spec.range_max;
      if (d.z() < 0) len = std::min(len, std::max(0.0, o.z()) / -d.z());
      ray_dir[k] = d;
      ray_len[k] = len;
      const Eigen::Vector3d end = o + len * d;
      lo = lo.cwiseMin(end);
      hi = hi.cwiseMax(end);
    }
    // Broadphase cull with the cone's box: in the open nothing comes back
    // and no ray is cast.
    gather(lo, hi, kSonar | kRobot, id, false);
    // Nearest first (by the distance from the sonar to the candidate's box):
    // once something is heard, whatever lies farther is skipped unseen.
    order.clear();
    for (size_t j = 0; j < cands.size(); ++j)
      order.emplace_back(boxDistance(o, cands[j].lo, cands[j].hi), static_cast<int>(j));
    for (int rid : robot_hits) {
      const Robot& other = *robots[static_cast<size_t>(rid)];
      order.emplace_back(boxDistance(o, other.lo, other.hi), -1 - rid);
    }
    std::sort(order.begin(), order.end());
    double best = kInf;
    for (const auto& [key, j] : order) {
      if (key >= best) break;
      if (j >= 0) {
        castInto(cands[static_cast<size_t>(j)], o, count, best, nullptr);
      } else {
        // Another robot: a ray is tried on its parts only if it meets the
        // robot's box.
        const Robot& other = *robots[static_cast<size_t>(-1 - j)];
        for (size_t q = 0; q < count; ++q)
          ray_hit[q] =
              raySlab(o, ray_dir[q], other.lo, other.hi, std::min(ray_len[q], best)) < kInf;
        for (const Body& part : other.world) castInto(part, o, count, best, &ray_hit);
      }
    }
    return best;
  }

  // The rays (those flagged in `mask`, all when null) against one body;
  // lowers `best` to the nearest hit.
  void castInto(const Body& c, const Eigen::Vector3d& o, size_t count, double& best,
                const std::vector<uint8_t>* mask) {
    const Eigen::Matrix3d Rt = c.R.transpose();
    const Eigen::Vector3d ol = Rt * (o - c.t);
    for (size_t q = 0; q < count; ++q) {
      if (mask && !(*mask)[q]) continue;
      const double len = std::min(ray_len[q], best);
      if (len <= 0) continue;
      if (raySlab(o, ray_dir[q], c.lo, c.hi, len) == kInf) continue;
      const double t = rayLocal(*c.geo, ol, Rt * ray_dir[q], len);
      if (t < best) best = t;
    }
  }

  static double boxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                            const Eigen::Vector3d& hi) {
    return (p.cwiseMax(lo).cwiseMin(hi) - p).norm();
  }

  template <class Engine>
  double sonarRange(int id, const SonarSpec& spec, Engine& rng) {
    const double d = sonarDistance(id, spec);
    // Drawn whatever the reading, so that how many numbers a reading takes
    // does not depend on what it sees.
    const double noise = spec.noise_stddev > 0 ? spec.noise_stddev * gaussian(rng) : 0.0;
    if (d == kInf) return kInf;
    if (d < spec.range_min) return -kInf;
    double v = std::clamp(d + noise, spec.range_min, spec.range_max);
    if (spec.resolution > 0)
      v = std::clamp(std::round(v / spec.resolution) * spec.resolution, spec.range_min,
                     spec.range_max);
    return v;
  }
};

// ---------------------------------------------------------------------------

CollisionWorld::CollisionWorld(const World& world) : impl_(std::make_unique<Impl>()) {
  for (size_t i = 0; i < world.objects.size(); ++i)
    impl_->addObject(world.objects[i], static_cast<int>(i));
  // A balanced tree for the static objects (they were inserted one by one).
  impl_->broadphase.optimize();
}

CollisionWorld::~CollisionWorld() = default;

int CollisionWorld::solidCount() const { return impl_->solid_count; }
int CollisionWorld::sonarVisibleCount() const { return impl_->sonar_count; }

int CollisionWorld::addRobot(const std::vector<RobotPart>& parts, const std::string& name,
                             const PlanarPose& pose) {
  checkPlanar(pose, "addRobot: the");
  if (parts.empty())
    throw std::invalid_argument("CollisionWorld: addRobot: a robot needs at least one part");
  if (parts.size() > static_cast<size_t>(kMaxParts))
    throw std::invalid_argument("CollisionWorld: addRobot: more than 1024 parts");
  auto r = std::make_unique<Impl::Robot>();
  r->name = name;
  r->compound = std::make_unique<btCompoundShape>(false, static_cast<int>(parts.size()));
  for (size_t i = 0; i < parts.size(); ++i) {
    const RobotPart& p = parts[i];
    const std::string what = "robot '" + name + "' " + Impl::partName(p, i);
    Impl::Part part;
    part.name = p.name;
    part.geo = Impl::makePart(p, what);
    checkPartPose(p.pose, what);
    Impl::placePart(part, p.pose);
    part.bumper = p.bumper;
    if (p.bumper) {
      if (r->bumpers.size() >= static_cast<size_t>(kMaxBumpers))
        throw std::invalid_argument("CollisionWorld: addRobot: robot '" + name +
                                    "' has more than 64 bumpers");
      r->bumpers.push_back(static_cast<int>(i));
    }
    r->compound->addChildShape(toBt(part.R, part.t), part.geo->shape.get());
    r->parts.push_back(std::move(part));
  }
  r->world.resize(parts.size());
  if (impl_->swept_lo.size() < parts.size()) {
    impl_->swept_lo.resize(parts.size());
    impl_->swept_hi.resize(parts.size());
  }
  const int id = static_cast<int>(impl_->robots.size());
  r->object = std::make_unique<btCollisionObject>();
  r->object->setCollisionShape(r->compound.get());
  r->object->setWorldTransform(toBt(rotZ(pose.yaw), Eigen::Vector3d(pose.x, pose.y, 0)));
  r->object->setUserIndex(id);
  r->object->setUserIndex2(kRobotTag);
  impl_->world.addCollisionObject(r->object.get(), kRobot, kSolid | kSonar | kRobot);
  Impl::Robot& ref = *r;
  impl_->robots.push_back(std::move(r));
  impl_->place(ref, pose);
  return id;
}

int CollisionWorld::robotCount() const { return static_cast<int>(impl_->robots.size()); }
const std::string& CollisionWorld::robotName(int robot) const { return impl_->robot(robot).name; }

void CollisionWorld::setRobotPose(int robot, double x, double y, double yaw) {
  Impl::Robot& r = impl_->robot(robot);
  const PlanarPose p{x, y, yaw};
  checkPlanar(p, "setRobotPose: the");
  impl_->place(r, p);
}

PlanarPose CollisionWorld::robotPose(int robot) const { return impl_->robot(robot).pose; }

void CollisionWorld::setPartPose(int robot, int part, const Eigen::Isometry3d& pose) {
  Impl::Robot& r = impl_->robot(robot);
  if (part < 0 || part >= static_cast<int>(r.parts.size()))
    throw std::out_of_range("CollisionWorld: setPartPose: robot '" + r.name + "' has no part " +
                            std::to_string(part));
  Impl::Part& p = r.parts[static_cast<size_t>(part)];
  checkPartPose(pose, "robot '" + r.name + "' part " + std::to_string(part));
  Impl::placePart(p, pose);
  r.compound->updateChildTransform(part, toBt(p.R, p.t));
  impl_->place(r, r.pose);
}

double CollisionWorld::freeFraction(int robot, const PlanarPose& from, const PlanarPose& to) {
  return impl_->freeFraction(robot, from, to);
}

PlanarPose CollisionWorld::interpolate(const PlanarPose& from, const PlanarPose& to, double f) {
  return PlanarPose{from.x + f * (to.x - from.x), from.y + f * (to.y - from.y),
                    wrapAngle(from.yaw + f * wrapAngle(to.yaw - from.yaw))};
}

double CollisionWorld::moveRobot(int robot, const PlanarPose& to) {
  const PlanarPose from = impl_->robot(robot).pose;
  const double f = impl_->freeFraction(robot, from, to);
  const PlanarPose p = f >= 1.0 ? to : interpolate(from, to, f);
  impl_->place(impl_->robot(robot), p);
  return f;
}

uint64_t CollisionWorld::bumperContacts(int robot) { return impl_->bumperContacts(robot); }
int CollisionWorld::bumperCount(int robot) const {
  return static_cast<int>(impl_->robot(robot).bumpers.size());
}
int CollisionWorld::bumperPart(int robot, int k) const {
  const Impl::Robot& r = impl_->robot(robot);
  if (k < 0 || k >= static_cast<int>(r.bumpers.size()))
    throw std::out_of_range("CollisionWorld: robot '" + r.name + "' has no bumper " +
                            std::to_string(k));
  return r.bumpers[static_cast<size_t>(k)];
}

double CollisionWorld::clearance(int robot, double horizon) {
  return impl_->clearance(robot, horizon);
}

double CollisionWorld::sonarDistance(int robot, const SonarSpec& spec) {
  return impl_->sonarDistance(robot, spec);
}
double CollisionWorld::sonarRange(int robot, const SonarSpec& spec, std::mt19937_64& rng) {
  return impl_->sonarRange(robot, spec, rng);
}
double CollisionWorld::sonarRange(int robot, const SonarSpec& spec, std::mt19937& rng) {
  return impl_->sonarRange(robot, spec, rng);
}

}  // namespace sstar::sim
