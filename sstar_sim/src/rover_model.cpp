#include "sstar_sim/rover_model.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <urdf_sensor/sensor.h>

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

namespace sstar::sim {
namespace {

// Bounds on a description read from outside (hostile until checked).
constexpr std::size_t kMaxFileBytes = 16u << 20;
constexpr std::size_t kMaxLinks = 1000;
constexpr std::size_t kMaxSensors = 256;
constexpr int kMaxCameraPixels = 4096 * 4096;
constexpr int kMaxRays = 10000;

// urdfdom reports why it rejects something through console_bridge, not
// through its return value. While it parses, collect those messages so that
// the caller's error says what is wrong (and nothing is printed).
// console_bridge's handler is global, hence the lock.
class ConsoleCapture : public console_bridge::OutputHandler {
 public:
  ConsoleCapture() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~ConsoleCapture() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last_ = text;
  }
  /// The last error urdfdom reported, or `otherwise`.
  std::string why(const std::string& otherwise) const { return last_.empty() ? otherwise : last_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::string last_;
};

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
  t.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized());
  return t;
}

bool finite(const Eigen::Isometry3d& t) { return t.matrix().allFinite(); }

class Reader {
 public:
  Reader(const std::string& name, RoverModel& out, std::vector<std::string>& errors)
      : name_(name), out_(out), errors_(errors) {}

  bool read(const std::string& xml) {
    const std::size_t errors_before = errors_.size();
    urdf::ModelInterfaceSharedPtr model;
    {
      ConsoleCapture console;
      model = urdf::parseURDF(xml);
      if (!model) {
        error("urdfdom rejected it: " + console.why("not a valid URDF robot description"));
        return false;
      }
    }
    if (model->links_.size() > kMaxLinks) {
      error("has " + std::to_string(model->links_.size()) + " links; at most " + std::to_string(kMaxLinks) +
            " are accepted");
      return false;
    }
    out_.name = model->getName();
    readTree(*model);
    if (errors_.size() != errors_before) return false;
    readDrive();
    readMast();
    for (std::size_t i = 0; i < out_.links.size(); ++i)
      if (out_.links[i].rfind("bumper_", 0) == 0) out_.bumpers.push_back(static_cast<int>(i));
    // The simulator reports bumpers as bits of a 32-bit word.
    if (out_.bumpers.size() > 32) error("has more than 32 bumper_* links");
    readExtensions(xml);
    return errors_.size() == errors_before;
  }

 private:
  void error(const std::string& what) { errors_.push_back(name_ + ": " + what); }

  // Links in breadth-first order from the root, so that every joint's
  // parent comes before its child.
  void readTree(const urdf::ModelInterface& model) {
    urdf::LinkConstSharedPtr root = model.getRoot();
    if (!root) {
      error("has no root link");
      return;
    }
    std::vector<urdf::LinkConstSharedPtr> order{root};
    for (std::size_t i = 0; i < order.size(); ++i)
      for (const auto& child : order[i]->child_links) order.push_back(child);
    std::map<std::string, int> index;
    for (const auto& link : order) {
      index[link->name] = static_cast<int>(out_.links.size());
      out_.links.push_back(link->name);
    }
    for (std::size_t i = 1; i < order.size(); ++i) {
      const urdf::Joint& j = *order[i]->parent_joint;
      JointModel jm;
      jm.name = j.name;
      jm.parent = index.at(j.parent_link_name);
      jm.child = index.at(j.child_link_name);
      jm.origin = toIsometry(j.parent_to_joint_origin_transform);
      switch (j.type) {
        case urdf::Joint::FIXED: jm.type = JointModel::Type::kFixed; break;
        case urdf::Joint::REVOLUTE: jm.type = JointModel::Type::kRevolute; break;
        case urdf::Joint::CONTINUOUS: jm.type = JointModel::Type::kContinuous; break;
        case urdf::Joint::PRISMATIC: jm.type = JointModel::Type::kPrismatic; break;
        default:
          error("joint '" + j.name + "': type is not fixed, revolute, continuous or prismatic");
          continue;
      }
      Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
      if (jm.moves()) {
        if (!axis.allFinite() || axis.norm() < 1e-9) {
          error("joint '" + j.name + "': its axis is zero or not a number");
          continue;
        }
        jm.axis = axis.normalized();
      }
      if (j.limits) {
        jm.lower = j.limits->lower;
        jm.upper = j.limits->upper;
        jm.velocity = j.limits->velocity;
      }
      if (!finite(jm.origin) || !std::isfinite(jm.lower) || !std::isfinite(jm.upper) ||
          !std::isfinite(jm.velocity)) {
        error("joint '" + j.name + "': origin or limits are not finite numbers");
        continue;
      }
      if ((jm.type == JointModel::Type::kRevolute || jm.type == JointModel::Type::kPrismatic) &&
          jm.lower > jm.upper) {
        error("joint '" + j.name + "': lower limit is above the upper limit");
        continue;
      }
      out_.joints.push_back(jm);
    }
    out_.base_link = out_.linkIndex("base_link");
    if (out_.base_link < 0) error("has no link named 'base_link' (REP 120)");
    for (std::size_t i = 0; i < order.size(); ++i) {
      const urdf::Link& link = *order[i];
      for (const auto& v : link.visual_array) {
        if (!v || !v->geometry) continue;
        LinkShape s;
        s.link = static_cast<int>(i);
        s.origin = toIsometry(v->origin);
        if (v->material) s.colour = {v->material->color.r, v->material->color.g, v->material->color.b};
        if (readShape(*v->geometry, link.name, s.shape)) out_.visuals.push_back(s);
      }
      for (const auto& c : link.collision_array) {
        if (!c || !c->geometry) continue;
        LinkShape s;
        s.link = static_cast<int>(i);
        s.origin = toIsometry(c->origin);
        if (readShape(*c->geometry, link.name, s.shape)) out_.collisions.push_back(s);
      }
    }
  }

  bool readShape(const urdf::Geometry& g, const std::string& link, Shape& s) {
    auto bad = [&](const std::string& what) {
      error("link '" + link + "': " + what);
      return false;
    };
    auto ok = [](double v) { return std::isfinite(v) && v > 0 && v < 1e3; };
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        s.kind = Shape::Kind::kBox;
        s.size = {b.dim.x, b.dim.y, b.dim.z};
        if (!ok(s.size.x()) || !ok(s.size.y()) || !ok(s.size.z()))
          return bad("box size must be positive and below 1000 m");
        return true;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        s.kind = Shape::Kind::kCylinder;
        s.radius = c.radius;
        s.length = c.length;
        if (!ok(s.radius) || !ok(s.length)) return bad("cylinder radius and length must be positive");
        s.size = {2 * s.radius, 2 * s.radius, s.length};
        return true;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sp = static_cast<const urdf::Sphere&>(g);
        s.kind = Shape::Kind::kSphere;
        s.radius = sp.radius;
        if (!ok(s.radius)) return bad("sphere radius must be positive");
        s.size = Eigen::Vector3d::Constant(2 * s.radius);
        return true;
      }
      default:
        // Meshes are not used by the S* rover; say so rather than
        // silently losing the part.
        return bad("mesh geometry is not supported by the simulator (use box, cylinder or sphere)");
    }
  }

  // The wheel's radius is its collision cylinder's.
  double wheelRadius(int joint) {
    const int link = out_.joints[joint].child;
    for (const auto& c : out_.collisions)
      if (c.link == link && c.shape.kind == Shape::Kind::kCylinder) return c.shape.radius;
    error("wheel link '" + out_.links[link] + "' has no collision cylinder (its radius is the wheel's)");
    return 0;
  }

  // A joint's origin expressed in base_link (through fixed joints only).
  Eigen::Vector3d inBase(int joint) {
    std::vector<double> q(out_.joints.size(), 0.0);
    std::vector<Eigen::Isometry3d> poses;
    out_.linkPoses(q, poses);
    const JointModel& j = out_.joints[joint];
    return (poses[out_.base_link].inverse() * poses[j.parent] * j.origin).translation();
  }

  void readDrive() {
    const bool ackermann = out_.jointIndex("front_left_steer_joint") >= 0 ||
                           out_.jointIndex("front_right_steer_joint") >= 0;
    out_.drive = ackermann ? DriveKind::kAckermann : DriveKind::kDifferential;
    const std::string prefix = ackermann ? "rear_" : "";
    out_.left_wheel = out_.jointIndex(prefix + "left_wheel_joint");
    out_.right_wheel = out_.jointIndex(prefix + "right_wheel_joint");
    if (out_.left_wheel < 0 || out_.right_wheel < 0) {
      error("needs driven wheel joints '" + prefix + "left_wheel_joint' and '" + prefix + "right_wheel_joint'");
      return;
    }
    const double rl = wheelRadius(out_.left_wheel), rr = wheelRadius(out_.right_wheel);
    if (rl <= 0 || rr <= 0) return;
    if (std::abs(rl - rr) > 1e-6) error("the driven wheels have different radii");
    out_.wheel_radius = rl;
    const Eigen::Vector3d pl = inBase(out_.left_wheel), pr = inBase(out_.right_wheel);
    out_.wheel_separation = std::abs(pl.y() - pr.y());
    if (out_.wheel_separation < 1e-3) error("the driven wheels are not apart along y");
    const JointModel& wl = out_.joints[out_.left_wheel];
    const JointModel& wr = out_.joints[out_.right_wheel];
    out_.wheel_max_speed = std::min(wl.velocity, wr.velocity);
    out_.wheel_max_acceleration = std::min(wl.acceleration, wr.acceleration);
    if (out_.wheel_max_speed <= 0) error("the driven wheel joints need a <limit velocity> above 0");
    if (!ackermann) return;
    out_.left_steer = out_.jointIndex("front_left_steer_joint");
    out_.right_steer = out_.jointIndex("front_right_steer_joint");
    if (out_.left_steer < 0 || out_.right_steer < 0) {
      error("an Ackermann rover needs both 'front_left_steer_joint' and 'front_right_steer_joint'");
      return;
    }
    for (const char* n : {"front_left_wheel_joint", "front_right_wheel_joint"})
      if (int j = out_.jointIndex(n); j >= 0) out_.front_wheels.push_back(j);
    const JointModel& sl = out_.joints[out_.left_steer];
    const JointModel& sr = out_.joints[out_.right_steer];
    out_.wheelbase = inBase(out_.left_steer).x() - pl.x();
    out_.max_steer = std::min({-sl.lower, sl.upper, -sr.lower, sr.upper});
    out_.steer_speed = std::min(sl.velocity, sr.velocity);
    if (out_.wheelbase <= 1e-3) error("the steering joints must be ahead of the rear axle");
    if (out_.max_steer <= 0) error("the steering joints need limits on both sides of 0");
    if (out_.steer_speed <= 0) error("the steering joints need a <limit velocity> above 0");
  }

  void readMast() {
    out_.mast_lift = out_.jointIndex("mast_lift_joint");
    out_.mast_yaw = out_.jointIndex("mast_yaw_joint");
    out_.mast_pitch = out_.jointIndex("mast_pitch_joint");
    out_.mast_roll = out_.jointIndex("mast_roll_joint");
    // A rover without a mast is allowed (no mast commands then); a partial
    // mast is a mistake.
    const int present = (out_.mast_lift >= 0) + (out_.mast_yaw >= 0) + (out_.mast_pitch >= 0) + (out_.mast_roll >= 0);
    if (present != 0 && present != 4)
      error("a mast needs all four joints mast_lift_joint, mast_yaw_joint, mast_pitch_joint, mast_roll_joint");
    for (int j : {out_.mast_lift, out_.mast_yaw, out_.mast_pitch, out_.mast_roll}) {
      if (j < 0) continue;
      const JointModel& jm = out_.joints[j];
      const auto want = j == out_.mast_lift ? JointModel::Type::kPrismatic : JointModel::Type::kRevolute;
      if (jm.type != want)
        error("joint '" + jm.name + "' must be " + (j == out_.mast_lift ? "prismatic" : "revolute"));
      if (jm.velocity <= 0) error("joint '" + jm.name + "' needs a <limit velocity> above 0");
    }
  }

  // What urdfdom does not read: <sensor> elements (cameras and rays, with
  // update_rate and the <range> extension) and <sstar_limits> in joints.
  void readExtensions(const std::string& xml) {
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    TiXmlElement* robot = doc.RootElement();
    if (!robot) return;  // urdfdom accepted it, so this does not happen
    for (TiXmlElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
      const char* jname = e->Attribute("name");
      const int j = jname ? out_.jointIndex(jname) : -1;
      if (j < 0) continue;
      if (TiXmlElement* l = e->FirstChildElement("sstar_limits")) {
        double a = 0;
        if (l->QueryDoubleAttribute("acceleration", &a) != TIXML_SUCCESS || !std::isfinite(a) || a <= 0)
          error(std::string("joint '") + jname + "': <sstar_limits acceleration> must be a number above 0");
        else
          out_.joints[j].acceleration = a;
      }
    }
    // Wheel limits were read before the accelerations were known.
    if (out_.left_wheel >= 0 && out_.right_wheel >= 0) {
      out_.wheel_max_acceleration =
          std::min(out_.joints[out_.left_wheel].acceleration, out_.joints[out_.right_wheel].acceleration);
      if (out_.wheel_max_acceleration <= 0)
        error("the driven wheel joints need <sstar_limits acceleration> above 0");
    }
    std::size_t count = 0;
    for (TiXmlElement* e = robot->FirstChildElement("sensor"); e; e = e->NextSiblingElement("sensor")) {
      if (++count > kMaxSensors) {
        error("has more than " + std::to_string(kMaxSensors) + " sensors");
        return;
      }
      readSensor(e);
    }
    for (std::size_t i = 0; i < out_.cameras.size(); ++i) {
      if (out_.cameras[i].name == "left_camera") out_.left_camera = static_cast<int>(i);
      if (out_.cameras[i].name == "right_camera") out_.right_camera = static_cast<int>(i);
    }
  }

  void readSensor(TiXmlElement* e) {
    const char* sname = e->Attribute("name");
    const std::string what = std::string("sensor '") + (sname ? sname : "?") + "'";
    if (!sname) {
      error("a <sensor> has no name");
      return;
    }
    const char* parent = e->Attribute("parent_link_name");
    const int link = parent ? out_.linkIndex(parent) : -1;
    if (link < 0) {
      error(what + ": parent_link_name " + (parent ? "'" + std::string(parent) + "' is not a link" : "is missing"));
      return;
    }
    double rate = 0;
    if (e->QueryDoubleAttribute("update_rate", &rate) != TIXML_SUCCESS || !std::isfinite(rate) || rate <= 0 ||
        rate > 1000) {
      error(what + ": update_rate must be a rate in Hz in (0, 1000]");
      return;
    }
    urdf::Pose origin;
    if (TiXmlElement* o = e->FirstChildElement("origin")) {
      ConsoleCapture console;
      if (!urdf::parsePose(origin, o)) {
        error(what + ": bad <origin>: " + console.why("not a pose"));
        return;
      }
    }
    if (TiXmlElement* c = e->FirstChildElement("camera")) {
      urdf::Camera cam;
      ConsoleCapture console;
      if (!urdf::parseCamera(cam, c)) {
        error(what + ": " + console.why("bad <camera>") + " (needs <image width height format hfov near far>)");
        return;
      }
      CameraModel m;
      m.name = sname;
      m.link = link;
      m.origin = toIsometry(origin);
      m.width = static_cast<int>(cam.width);
      m.height = static_cast<int>(cam.height);
      m.hfov = cam.hfov;
      m.near = cam.near;
      m.far = cam.far;
      m.rate = rate;
      if (m.width <= 0 || m.height <= 0 || static_cast<long>(m.width) * m.height > kMaxCameraPixels)
        error(what + ": image size must be positive and at most 4096 x 4096");
      else if (!(m.hfov > 0 && m.hfov < M_PI))
        error(what + ": hfov must be in (0, pi)");
      else if (!(m.near > 0 && m.far > m.near && std::isfinite(m.far)))
        error(what + ": needs 0 < near < far");
      else
        out_.cameras.push_back(m);
      return;
    }
    if (TiXmlElement* r = e->FirstChildElement("ray")) {
      urdf::Ray ray;
      // urdfdom 3.0's parseRay fills the Ray but always returns false, so
      // its result cannot be trusted either way; the values are checked below.
      {
        ConsoleCapture quiet;
        (void)urdf::parseRay(ray, r);
      }
      SonarModel m;
      m.name = sname;
      m.link = link;
      m.origin = toIsometry(origin);
      m.h_samples = static_cast<int>(ray.horizontal_samples);
      m.v_samples = static_cast<int>(ray.vertical_samples);
      m.h_min = ray.horizontal_min_angle;
      m.h_max = ray.horizontal_max_angle;
      m.v_min = ray.vertical_min_angle;
      m.v_max = ray.vertical_max_angle;
      m.rate = rate;
      TiXmlElement* range = r->FirstChildElement("range");
      if (!range || range->QueryDoubleAttribute("min", &m.range_min) != TIXML_SUCCESS ||
          range->QueryDoubleAttribute("max", &m.range_max) != TIXML_SUCCESS) {
        error(what + ": <ray> needs <range min max [resolution]>");
        return;
      }
      range->QueryDoubleAttribute("resolution", &m.resolution);
      if (m.h_samples < 1 || m.v_samples < 1 || static_cast<long>(m.h_samples) * m.v_samples > kMaxRays)
        error(what + ": samples must be at least 1 and at most 10000 rays in all");
      else if (!(std::isfinite(m.h_min) && std::isfinite(m.h_max) && std::isfinite(m.v_min) &&
                 std::isfinite(m.v_max) && m.h_min <= m.h_max && m.v_min <= m.v_max &&
                 m.h_max - m.h_min < M_PI && m.v_max - m.v_min < M_PI))
        error(what + ": angles must satisfy min <= max and span less than pi");
      else if (!(m.range_min >= 0 && m.range_max > m.range_min && std::isfinite(m.range_max)))
        error(what + ": needs 0 <= range min < max");
      else if (!(m.resolution >= 0 && std::isfinite(m.resolution)))
        error(what + ": range resolution must be 0 or more");
      else
        out_.sonars.push_back(m);
      return;
    }
    error(what + ": has neither <camera> nor <ray>");
  }

  std::string name_;
  RoverModel& out_;
  std::vector<std::string>& errors_;
};

}  // namespace

double SonarModel::fieldOfView() const { return std::max(h_max - h_min, v_max - v_min); }

int RoverModel::linkIndex(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i] == link_name) return static_cast<int>(i);
  return -1;
}

int RoverModel::jointIndex(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

void RoverModel::linkPoses(const std::vector<double>& q, std::vector<Eigen::Isometry3d>& out) const {
  out.resize(links.size());
  if (!links.empty()) out[0] = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const JointModel& j = joints[i];
    const double v = i < q.size() ? q[i] : 0.0;
    Eigen::Isometry3d t = out[j.parent] * j.origin;
    switch (j.type) {
      case JointModel::Type::kFixed: break;
      case JointModel::Type::kPrismatic: t.translate(j.axis * v); break;
      case JointModel::Type::kRevolute:
      case JointModel::Type::kContinuous: t.rotate(Eigen::AngleAxisd(v, j.axis)); break;
    }
    out[j.child] = t;
  }
}

bool RoverModel::rigidWithBase(int link) const {
  // Walk up from the link to base_link through the joints.
  while (link != base_link) {
    const JointModel* parent_joint = nullptr;
    for (const JointModel& j : joints)
      if (j.child == link) parent_joint = &j;
    if (!parent_joint) return false;  // above base_link (base_footprint)
    const bool wheel = parent_joint->type == JointModel::Type::kContinuous;
    if (parent_joint->moves() && !wheel) return false;
    link = parent_joint->parent;
  }
  return true;
}

double RoverModel::stereoBaseline() const {
  if (left_camera < 0 || right_camera < 0) return 0;
  std::vector<double> q(joints.size(), 0.0);
  std::vector<Eigen::Isometry3d> poses;
  linkPoses(q, poses);
  const CameraModel& l = cameras[left_camera];
  const CameraModel& r = cameras[right_camera];
  return ((poses[l.link] * l.origin).translation() - (poses[r.link] * r.origin).translation()).norm();
}

bool loadRoverModelFromString(const std::string& xml, const std::string& name, RoverModel& out,
                              std::vector<std::string>& errors) {
  RoverModel model;
  model.source = name;
  if (xml.size() > kMaxFileBytes) {
    errors.push_back(name + ": is larger than 16 MiB");
    return false;
  }
  Reader reader(name, model, errors);
  if (!reader.read(xml)) return false;
  out = std::move(model);
  return true;
}

bool loadRoverModel(const std::string& path, RoverModel& out, std::vector<std::string>& errors) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    errors.push_back(path + ": cannot be read");
    return false;
  }
  std::string xml;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    xml.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (xml.size() > kMaxFileBytes) {
      errors.push_back(path + ": is larger than 16 MiB");
      return false;
    }
  }
  return loadRoverModelFromString(xml, path, out, errors);
}

}  // namespace sstar::sim
