#include "sstar_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sstar_sim/collision.h"
#include "sstar_sim/render.h"

namespace sstar::sim {
namespace {

// A stream of seeds from one seed (splitmix64), so that every rover and
// every noise source gets its own generator and adding a rover does not
// change the others' noise.
uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

RobotPart::Kind partKind(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::kBox: return RobotPart::Kind::kBox;
    case Shape::Kind::kCylinder: return RobotPart::Kind::kCylinder;
    case Shape::Kind::kSphere: return RobotPart::Kind::kSphere;
  }
  return RobotPart::Kind::kBox;
}

VisualShape::Kind visualKind(Shape::Kind k) {
  switch (k) {
    case Shape::Kind::kBox: return VisualShape::Kind::kBox;
    case Shape::Kind::kCylinder: return VisualShape::Kind::kCylinder;
    case Shape::Kind::kSphere: return VisualShape::Kind::kSphere;
  }
  return VisualShape::Kind::kBox;
}

PlanarPose planar(const Pose2& p) { return {p.x, p.y, p.yaw}; }

}  // namespace

uint64_t periodSteps(double rate, double step) {
  if (!(rate > 0)) return 1;
  return std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (rate * step))));
}

Eigen::Isometry3d toIsometry(const Pose2& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.x, p.y, 0));
  t.rotate(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()));
  return t;
}

DriveParams driveParams(const RoverModel& m, const SimOptions& o, uint64_t seed) {
  DriveParams p;
  p.type = m.drive == DriveKind::kAckermann ? DriveType::kAckermann : DriveType::kDifferential;
  p.wheel_radius = m.wheel_radius;
  p.wheel_separation = m.wheel_separation;
  p.max_wheel_speed = m.wheel_max_speed;
  p.max_wheel_accel = m.wheel_max_acceleration;
  if (m.drive == DriveKind::kAckermann) {
    const JointModel& l = m.joints[m.left_steer];
    const JointModel& r = m.joints[m.right_steer];
    p.wheelbase = m.wheelbase;
    p.steer_track = std::abs(l.origin.translation().y() - r.origin.translation().y());
    p.max_steer = m.max_steer;
    p.max_steer_rate = m.steer_speed;
    p.max_steer_accel = std::min(l.acceleration, r.acceleration);
  }
  p.cmd_timeout = o.cmd_timeout;
  p.stall_timeout = o.stall_timeout;
  p.encoder_noise = o.encoder_noise;
  p.seed = seed;
  p.step = o.step;  // for estimates made before the first step
  return p;
}

MastParams mastParams(const RoverModel& m, double step) {
  MastParams p;
  p.step = step;
  auto limits = [&](int joint) {
    const JointModel& j = m.joints[joint];
    return JointLimits{j.lower, j.upper, j.velocity, j.acceleration};
  };
  p.joints[static_cast<int>(MastJoint::kHeight)] = limits(m.mast_lift);
  p.joints[static_cast<int>(MastJoint::kRoll)] = limits(m.mast_roll);
  p.joints[static_cast<int>(MastJoint::kPitch)] = limits(m.mast_pitch);
  p.joints[static_cast<int>(MastJoint::kYaw)] = limits(m.mast_yaw);
  return p;
}

Rover::Rover(std::string name, RoverModel model, const SimOptions& options, uint64_t seed, const Pose2& start)
    : name_(std::move(name)),
      model_(std::move(model)),
      drive_(driveParams(model_, options, splitmix(seed)), start),
      rng_(splitmix(seed + 1)) {
  if (model_.mast_lift >= 0) {
    mast_ = std::make_unique<Mast>(mastParams(model_, options.step));
    if (const char* why = validate(mast_->params())) throw SimError("rover '" + name_ + "': mast: " + why);
  }
  if (const char* why = validate(drive_.params())) throw SimError("rover '" + name_ + "': drive: " + why);
  q_.assign(model_.joints.size(), 0.0);
  qd_.assign(model_.joints.size(), 0.0);
  const std::size_t n = model_.sonars.size();
  sonar_ranges_.assign(n, std::numeric_limits<double>::infinity());
  sonar_fresh_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const uint64_t period = periodSteps(model_.sonars[i].rate, options.step);
    sonar_period_.push_back(period);
    // A sonar ring fires its sensors one after another (so that they do not
    // hear each other's echoes): sonar i fires i/n of a period after sonar 0.
    sonar_phase_.push_back(period * i / n);
  }
  updateJoints();
  // Sonars are fixed to the body (their chain to base_link is rigid).
  for (const SonarModel& s : model_.sonars) {
    if (!model_.rigidWithBase(s.link))
      throw SimError("rover '" + name_ + "': sonar '" + s.name + "' must be fixed to base_link");
    SonarSpec spec;
    spec.pose = linkPoses()[s.link] * s.origin;
    spec.h_samples = s.h_samples;
    spec.v_samples = s.v_samples;
    spec.h_min = s.h_min;
    spec.h_max = s.h_max;
    spec.v_min = s.v_min;
    spec.v_max = s.v_max;
    spec.range_min = s.range_min;
    spec.range_max = s.range_max;
    spec.resolution = s.resolution;
    spec.noise_stddev = options.sonar_noise;
    sonar_spec_.push_back(spec);
  }
}

uint32_t Rover::bumperBits(uint64_t contacts) const {
  uint32_t bits = 0;
  for (std::size_t k = 0; k < bumper_bit_.size(); ++k)
    if ((contacts >> k) & 1u) bits |= bumper_bit_[k];
  return bits;
}

Eigen::Isometry3d Rover::basePose() const { return toIsometry(drive_.truth()); }

void Rover::updateJoints() {
  const DriveJoints j = drive_.joints();
  auto set = [&](int joint, double position, double velocity) {
    if (joint < 0) return;
    q_[joint] = position;
    qd_[joint] = velocity;
  };
  set(model_.left_wheel, j.left_wheel, j.left_wheel_velocity);
  set(model_.right_wheel, j.right_wheel, j.right_wheel_velocity);
  if (model_.drive == DriveKind::kAckermann) {
    set(model_.left_steer, j.front_left_steer, j.front_left_steer_velocity);
    set(model_.right_steer, j.front_right_steer, j.front_right_steer_velocity);
    for (int w : model_.front_wheels) {
      const bool left = model_.joints[w].name.find("left") != std::string::npos;
      set(w, left ? j.front_left_wheel : j.front_right_wheel,
          left ? j.front_left_wheel_velocity : j.front_right_wheel_velocity);
    }
  }
  if (mast_) {
    set(model_.mast_lift, mast_->position(MastJoint::kHeight), mast_->velocity(MastJoint::kHeight));
    set(model_.mast_roll, mast_->position(MastJoint::kRoll), mast_->velocity(MastJoint::kRoll));
    set(model_.mast_pitch, mast_->position(MastJoint::kPitch), mast_->velocity(MastJoint::kPitch));
    set(model_.mast_yaw, mast_->position(MastJoint::kYaw), mast_->velocity(MastJoint::kYaw));
  }
  links_stale_ = true;
}

const std::vector<Eigen::Isometry3d>& Rover::linkPoses() const {
  if (links_stale_) {
    model_.linkPoses(q_, link_base_);
    links_stale_ = false;
  }
  return link_base_;
}

Simulator::Simulator(World world, const SimOptions& options) : world_(std::move(world)), options_(options) {
  if (!(options_.step > 0 && options_.step <= 1))
    throw SimError("the simulation step must be in (0, 1] s");
  if (!(options_.encoder_noise >= 0 && options_.sonar_noise >= 0 && std::isfinite(options_.encoder_noise) &&
        std::isfinite(options_.sonar_noise)))
    throw SimError("noise levels must be finite and not negative");
  if (!(options_.cmd_timeout > 0 && options_.stall_timeout > 0))
    throw SimError("the command and stall timeouts must be above 0");
  try {
    collision_ = std::make_unique<CollisionWorld>(world_);
  } catch (const std::invalid_argument& e) {
    throw SimError(std::string("world: ") + e.what());
  }
}

Simulator::~Simulator() = default;

Rover* Simulator::findRover(const std::string& name) {
  for (auto& r : rovers_)
    if (r->name() == name) return r.get();
  return nullptr;
}

Rover& Simulator::addRover(const std::string& name, const RoverModel& model, const Pose2& start) {
  if (name.empty()) throw SimError("a rover needs a name");
  if (findRover(name)) throw SimError("there is already a rover named '" + name + "'");
  if (!(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.yaw)))
    throw SimError("rover '" + name + "': its start pose is not finite");
  const uint64_t seed = splitmix(options_.seed ^ splitmix(rovers_.size() + 1));
  auto rover = std::unique_ptr<Rover>(new Rover(name, model, options_, seed, start));
  const RoverModel& m = rover->model();

  std::vector<RobotPart> parts;
  for (const LinkShape& c : m.collisions) {
    RobotPart part;
    part.name = m.links[c.link];
    part.kind = partKind(c.shape.kind);
    part.size = c.shape.size;
    part.radius = c.shape.radius;
    part.length = c.shape.length;
    part.pose = rover->linkPoses()[c.link] * c.origin;
    part.bumper = std::find(m.bumpers.begin(), m.bumpers.end(), c.link) != m.bumpers.end();
    if (!m.rigidWithBase(c.link)) rover->moving_parts_.emplace_back(static_cast<int>(parts.size()), &c);
    parts.push_back(part);
  }
  if (parts.empty()) throw SimError("rover '" + name + "': its description has no collision elements");
  int id = -1;
  try {
    id = collision_->addRobot(parts, name, planar(start));
  } catch (const std::invalid_argument& e) {
    throw SimError("rover '" + name + "': " + e.what());
  }
  if (collision_->clearance(id, 0.05) < 0) {
    // CollisionWorld cannot remove a robot: move the rejected one far out
    // of everyone's way (beyond any sonar's range and any world) and say why.
    collision_->setRobotPose(id, 1e6 + 1e3 * id, 1e6, 0);
    throw SimError("rover '" + name + "' would start inside an obstacle or another rover at (" +
                   std::to_string(start.x) + ", " + std::to_string(start.y) + ")");
  }
  rover->collision_id_ = id;
  // The collision world numbers bumper parts; the rover reports bumper
  // links (a link may have several collision elements).
  for (int k = 0; k < collision_->bumperCount(id); ++k) {
    const int link = m.collisions[collision_->bumperPart(id, k)].link;
    const auto at = std::find(m.bumpers.begin(), m.bumpers.end(), link);
    rover->bumper_bit_.push_back(1u << (at - m.bumpers.begin()));
  }
  rover->bumpers_ = rover->bumperBits(collision_->bumperContacts(id));
  senseSonars(*rover, true);
  std::fill(rover->sonar_fresh_.begin(), rover->sonar_fresh_.end(), 0);
  rovers_.push_back(std::move(rover));
  return *rovers_.back();
}

void Simulator::senseSonars(Rover& r, bool all) {
  const RoverModel& m = r.model();
  for (std::size_t i = 0; i < m.sonars.size(); ++i) {
    const bool due = all || steps_ % r.sonar_period_[i] == r.sonar_phase_[i];
    r.sonar_fresh_[i] = due;
    if (!due) continue;
    r.sonar_ranges_[i] = collision_->sonarRange(r.collision_id_, r.sonar_spec_[i], r.rng_);
  }
}

void Simulator::step() {
  const double dt = options_.step;
  ++steps_;
  // Drive: each rover in turn, against the others where they are now.
  for (auto& rp : rovers_) {
    Rover& r = *rp;
    const Pose2 from = r.drive_.truth();
    const DriveMotion& motion = r.drive_.propose(dt);
    const Pose2 to = compose(from, motion.delta);
    const bool moves = motion.delta.x != 0 || motion.delta.y != 0 || motion.delta.yaw != 0;
    const double fraction = moves ? collision_->freeFraction(r.collision_id_, planar(from), planar(to)) : 1.0;
    r.drive_.commit(fraction);
    r.blocked_ = fraction < 1.0;
    const Pose2& now = r.drive_.truth();
    if (moves) collision_->setRobotPose(r.collision_id_, now.x, now.y, now.yaw);
  }
  // Masts, joints, moving collision parts.
  for (auto& rp : rovers_) {
    Rover& r = *rp;
    bool mast_moved = false;
    if (r.mast_) {
      const bool was_moving = r.mast_->status().busy || r.qd_[r.model_.mast_yaw] != 0 ||
                              r.qd_[r.model_.mast_lift] != 0 || r.qd_[r.model_.mast_pitch] != 0 ||
                              r.qd_[r.model_.mast_roll] != 0;
      r.mast_->step(dt);
      mast_moved = was_moving;
    }
    r.updateJoints();
    if (mast_moved)
      for (const auto& [part, shape] : r.moving_parts_)
        collision_->setPartPose(r.collision_id_, part, r.linkPoses()[shape->link] * shape->origin);
  }
  // Sensors, once everyone has moved.
  for (auto& rp : rovers_) {
    Rover& r = *rp;
    r.bumpers_ = r.bumperBits(collision_->bumperContacts(r.collision_id_));
    senseSonars(r, false);
  }
}

bool Simulator::cameraDue(std::size_t r, std::size_t c) const {
  const CameraModel& cam = rovers_.at(r)->model().cameras.at(c);
  return steps_ % periodSteps(cam.rate, options_.step) == 0;
}

Renderer& Simulator::renderer() {
  if (!renderer_) {
    try {
      renderer_ = std::make_unique<Renderer>(world_);
    } catch (const std::exception& e) {
      throw SimError(std::string("rendering is not available: ") + e.what());
    }
    renderer_step_ = UINT64_MAX;
  }
  if (renderer_step_ != steps_) {
    renderer_->setBodies(bodies());
    renderer_step_ = steps_;
  }
  return *renderer_;
}

const std::vector<VisualShape>& Simulator::bodies() {
  if (bodies_step_ == steps_) return bodies_;
  bodies_.clear();
  for (const auto& rp : rovers_) {
    const Eigen::Isometry3d base = rp->basePose();
    for (const LinkShape& v : rp->model().visuals) {
      VisualShape s;
      s.kind = visualKind(v.shape.kind);
      s.size = v.shape.size;
      s.radius = v.shape.radius;
      s.length = v.shape.length;
      s.pose = base * rp->linkPoses()[v.link] * v.origin;
      s.colour = v.colour;
      bodies_.push_back(s);
    }
  }
  bodies_step_ = steps_;
  return bodies_;
}

void Simulator::renderCamera(std::size_t r, std::size_t c, Image& out) {
  Renderer& gl = renderer();
  const Rover& rover = *rovers_.at(r);
  const CameraModel& cam = rover.model().cameras.at(c);
  const CameraIntrinsics k = CameraIntrinsics::fromHfov(cam.hfov, cam.width, cam.height, cam.near, cam.far);
  // A rover's camera sees its own body too (the mast and the front of the
  // rover can be in view when the camera looks down).
  gl.render(rover.linkInWorld(cam.link) * cam.origin, k, out);
}

void Simulator::renderBirdsEye(double x, double y, double metres_per_pixel, int width, int height, Image& out) {
  BirdsEyeView view;
  view.centre_x = x;
  view.centre_y = y;
  view.metres_per_pixel = metres_per_pixel;
  view.width = width;
  view.height = height;
  renderer().renderBirdsEye(view, out);
}

}  // namespace sstar::sim
