#include "world_markers.h"

#include <LinearMath/btConvexHullComputer.h>

#include <cmath>

namespace sstar::sim {
namespace {

std_msgs::ColorRGBA rgba(const Colour& c, double alpha = 1.0) {
  std_msgs::ColorRGBA m;
  m.r = static_cast<float>(c.r);
  m.g = static_cast<float>(c.g);
  m.b = static_cast<float>(c.b);
  m.a = static_cast<float>(alpha);
  return m;
}

void place(visualization_msgs::Marker& m, double x, double y, double z, double yaw) {
  m.pose.position.x = x;
  m.pose.position.y = y;
  m.pose.position.z = z;
  m.pose.orientation.z = std::sin(yaw / 2);
  m.pose.orientation.w = std::cos(yaw / 2);
}

// The rock's hull as a triangle list, in the rock's frame.
void hullTriangles(const Object& rock, visualization_msgs::Marker& m) {
  const std::vector<Vec3> points = rockVertices(rock);
  std::vector<double> coords;
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  for (int f = 0; f < hull.faces.size(); ++f) {
    // Each face is a loop of edges; fan it into triangles.
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
    const int a = first->getSourceVertex();
    while (e->getTargetVertex() != a) {
      for (int v : {a, e->getSourceVertex(), e->getTargetVertex()}) {
        geometry_msgs::Point p;
        p.x = hull.vertices[v].x();
        p.y = hull.vertices[v].y();
        p.z = hull.vertices[v].z();
        m.points.push_back(p);
      }
      e = e->getNextEdgeOfFace();
    }
  }
}

}  // namespace

visualization_msgs::MarkerArray worldMarkers(const World& world, const std::string& frame) {
  visualization_msgs::MarkerArray out;
  auto base = [&](const std::string& ns, int id) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.ns = ns;
    m.id = id;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1;
    m.frame_locked = true;
    return m;
  };
  // Clear what an earlier simulator (another world) may have left in rviz.
  visualization_msgs::Marker clear = base("", 0);
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);

  visualization_msgs::Marker ground = base("ground", 0);
  ground.type = visualization_msgs::Marker::CUBE;
  place(ground, 0, 0, -0.005, 0);
  ground.scale.x = world.ground.size_x;
  ground.scale.y = world.ground.size_y;
  ground.scale.z = 0.01;
  ground.color = rgba(world.ground.colour);
  out.markers.push_back(ground);

  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const Object& o = world.objects[i];
    visualization_msgs::Marker m = base(kindName(o.kind), static_cast<int>(i));
    place(m, o.x, o.y, o.centreZ(), o.yaw);
    m.scale.x = o.size.x;
    m.scale.y = o.size.y;
    m.scale.z = o.size.z;
    switch (o.kind) {
      case ObjectKind::kCube:
      case ObjectKind::kWall: m.type = visualization_msgs::Marker::CUBE; break;
      case ObjectKind::kSphere: m.type = visualization_msgs::Marker::SPHERE; break;
      case ObjectKind::kCylinder: m.type = visualization_msgs::Marker::CYLINDER; break;
      case ObjectKind::kRock:
        m.type = visualization_msgs::Marker::TRIANGLE_LIST;
        m.scale.x = m.scale.y = m.scale.z = 1;
        hullTriangles(o, m);
        break;
    }
    // What the cameras do not see is drawn translucent, so that rviz still
    // shows where it is.
    m.color = rgba(o.colour, o.interaction.camera ? 1.0 : 0.3);
    out.markers.push_back(m);
    if (!o.name.empty()) {
      visualization_msgs::Marker t = base("names", static_cast<int>(i));
      t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      place(t, o.x, o.y, o.z + o.size.z + 0.3, 0);
      t.scale.z = 0.25;
      t.color = rgba({1, 1, 1});
      t.text = o.name;
      out.markers.push_back(t);
    }
  }
  return out;
}

}  // namespace sstar::sim
