// The landmark tests' rig: a rover of the S* URDF in the simulator's
// target_field world (sstar_sim: drive, mast, OSMesa stereo cameras),
// bound to a behaviour network on a ManualClock the way the executive binds
// the simulator node's topics (docs/executive.md): odometry into Pose at 50
// Hz, the mast's state into MastState at 10 Hz and after every command,
// the stereo pair into StereoCameraImage at the cameras' URDF rate (10 Hz);
// Locomotor out as a velocity command every step, CameraMast out as an
// absolute mast command whenever it changes. One step is the simulator's
// 10 ms; the network runs up to each step's time in simulated time, so no
// test waits on the wall clock. Ground truth comes from the simulator.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sstar_mission/compile.h"
#include "sstar_mission/landmarks.h"
#include "sstar_mission/netplan.h"
#include "sstar_mission/robot.h"
#include "sstar_sim/render.h"
#include "sstar_sim/rover_model.h"
#include "sstar_sim/simulator.h"
#include "sstar_sim/world.h"
#include "sstar_vision/camera.h"

namespace sstar::robot::test {

/// The rover's URDF (sstar_description).
inline sim::RoverModel roverModel() {
  sim::RoverModel m;
  std::vector<std::string> errors;
  if (!sim::loadRoverModel(SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover.urdf", m, errors)) {
    throw std::runtime_error("cannot read the rover's URDF: " + (errors.empty() ? "" : errors[0]));
  }
  return m;
}

/// sstar_sim/worlds/target_field.world.yaml.
inline sim::World targetField() {
  sim::World w;
  std::vector<sim::WorldError> errors;
  if (!sim::loadWorld(SSTAR_SIM_DIR "/worlds/target_field.world.yaml", w, errors)) {
    throw std::runtime_error("cannot load the target field: " +
                             (errors.empty() ? "" : errors[0].str()));
  }
  return w;
}

class SimRig {
 public:
  static constexpr double kStep = 0.01;  // s, the simulator's

  explicit SimRig(const sim::Pose2& start, sim::SimOptions options = {}) : world_(targetField()) {
    sim::pinSoftwareDriver();
    sim_ = std::make_unique<sim::Simulator>(world_, options);
    rover_ = &sim_->addRover("rover", roverModel(), start);
    sim_->step();  // joints and link poses from the start pose
    const sim::RoverModel& m = rover_->model();
    if (m.left_camera < 0 || m.right_camera < 0 || !rover_->mast()) {
      throw std::runtime_error("the rover has no stereo pair or no mast");
    }
    const sim::CameraModel& c = m.cameras[m.left_camera];
    camera_ = vision::Intrinsics::fromHfov(c.hfov, c.width, c.height);
    baseline_ = m.stereoBaseline();

    registerRobotBehaviours(registry);
    registerLandmarkBehaviours(registry);
    NetworkOptions o;
    o.clock = clock;
    o.registry = &registry;
    o.workers = 2;
    net = std::make_unique<Network>(o);
    reps = addRobotRepresentations(*net);
    landmarks = addLandmarkRepresentations(*net, targetFieldLandmarks());
    // The executive's group 0: the supporting vision behaviour, armed.
    InstanceConfig look;
    look.id = "LookForLandmarks";
    net->addInstance("LookForLandmarks", std::move(look));
    net->start();
    publish(true);
  }

  /// One step: sensors in, the network up to the step's end, actuators out,
  /// the simulator on.
  void step() {
    publish(false);
    net->runUntil(seconds(static_cast<double>(steps_ + 1) * kStep));
    const Velocity v = reps.locomotor->get();
    sim::DriveCommand d;
    d.mode = sim::DriveMode::kVelocity;
    d.linear = v.speed;
    d.angular = v.turn_rate;
    rover_->drive().command(d);
    if (reps.mast->version() != mast_version_) {
      mast_version_ = reps.mast->version();
      const MastTarget t = reps.mast->get();
      sim::MastCommand c;
      c.joints = sim::kMastAll;
      c.height = t.height;
      c.roll = t.roll;
      c.pitch = t.pitch;
      c.yaw = t.yaw;
      rover_->mast()->command(c);
      mast_commanded_ = true;
    }
    sim_->step();
    ++steps_;
  }

  /// Steps until `done` or `limit` s of simulated time; whether it was done.
  bool runUntil(const std::function<bool()>& done, double limit) {
    const uint64_t end = steps_ + static_cast<uint64_t>(std::llround(limit / kStep));
    while (steps_ < end) {
      if (done()) return true;
      step();
    }
    return done();
  }
  bool runUntilEnded(BehaviourInstance& inst, double limit) {
    return runUntil([&] { return inst.status().ended(); }, limit);
  }
  void runFor(double t) {
    runUntil([] { return false; }, t);
  }

  BehaviourInstance& add(const std::string& type, InstanceConfig c = {}) {
    if (c.id.empty()) c.id = type + "#" + std::to_string(++added_);
    return net->addInstance(type, std::move(c));
  }
  /// A config whose first argument is the landmark `name`.
  InstanceConfig on(const std::string& name) const {
    InstanceConfig c;
    c.arguments = {Binding{landmarks.find(name), ""}};
    return c;
  }
  /// Adds, activates and runs an instance until it ends; its end state.
  BehaviourState run(const std::string& type, InstanceConfig c, double limit) {
    BehaviourInstance& inst = add(type, std::move(c));
    net->activate(inst);
    if (!runUntilEnded(inst, limit)) return BehaviourState::Running;
    return inst.status().lifecycle;
  }

  /// Compiles `text` against the robot's and the landmarks' catalog, plans
  /// it as the executive does (its supporting behaviours in a group of its
  /// own, no default behaviour) and starts it. Fails the test if it does not
  /// compile.
  mission::Instantiated startMission(const std::string& file, const std::string& text) {
    mission::Catalog catalog = mission::Catalog::fromRegistry(registry);
    addRobotToCatalog(catalog);
    addLandmarksToCatalog(catalog, targetFieldLandmarks());
    mission::SourceFile source(file, text);
    mission::Diagnostics diags(source);
    mission::CompileResult r = mission::compileMission(source, catalog, diags);
    EXPECT_TRUE(r.ok) << diags.rendered();
    if (!r.ok) return {};
    mission::PlanOptions po;
    po.default_behaviour = "-";
    po.present = {"LookForLandmarks"};
    mission::NetworkPlan plan = mission::planNetwork(r.graph, catalog, po);
    mission::Instantiated made = mission::instantiate(plan, *net, net->addGroup());
    net->start();
    if (made.start != nullptr) net->activate(*made.start);
    return made;
  }

  /// The exception records whose text contains `part`.
  std::vector<ExceptionRecord> exceptionsWith(const std::string& part) const {
    std::vector<ExceptionRecord> out;
    for (const auto& e : net->exceptions().since(0)) {
      if (e.what.find(part) != std::string::npos) out.push_back(e);
    }
    return out;
  }

  // --- ground truth --------------------------------------------------------------------
  sim::Pose2 truth() const { return rover_->drive().truth(); }
  /// The left camera's optical centre in the world.
  Eigen::Vector3d leftCamera() const {
    const sim::RoverModel& m = rover_->model();
    const sim::CameraModel& c = m.cameras[m.left_camera];
    return (rover_->linkInWorld(c.link) * c.origin).translation();
  }
  /// The REP 103 bearing of a world point from the rover's origin,
  /// relative to its heading.
  double bearingFromRover(double x, double y) const {
    const sim::Pose2 p = truth();
    return std::remainder(std::atan2(y - p.y, x - p.x) - p.yaw, 2 * M_PI);
  }
  double rangeFromRover(double x, double y) const {
    const sim::Pose2 p = truth();
    return std::hypot(x - p.x, y - p.y);
  }
  const sim::World& world() const { return world_; }
  sim::Rover& rover() { return *rover_; }
  const vision::Intrinsics& camera() const { return camera_; }
  double baseline() const { return baseline_; }
  int64_t frames() const { return frame_; }

  BehaviourRegistry registry;
  std::shared_ptr<ManualClock> clock = std::make_shared<ManualClock>();
  std::unique_ptr<Network> net;
  RobotRepresentations reps;
  LandmarkRepresentations landmarks;

 private:
  void publish(bool all) {
    const Time now = clock->now();
    if (all || steps_ % 2 == 0) {
      const sim::Odometry& o = rover_->drive().odometry();
      Pose2D p;
      p.x = o.pose.x;
      p.y = o.pose.y;
      p.theta = o.pose.yaw;
      p.speed = o.linear;
      p.turn_rate = o.angular;
      reps.pose->set(p, "odom", now);
    }
    if (all || steps_ % 10 == 0 || mast_commanded_) {
      mast_commanded_ = false;
      const sim::Mast& mast = *rover_->mast();
      MastState s;
      s.height = mast.position(sim::MastJoint::kHeight);
      s.roll = mast.position(sim::MastJoint::kRoll);
      s.pitch = mast.position(sim::MastJoint::kPitch);
      s.yaw = mast.position(sim::MastJoint::kYaw);
      s.busy = mast.status().busy;
      s.known = true;
      reps.mast_state->set(s, "mast", now);
    }
    const sim::RoverModel& m = rover_->model();
    if (!all && sim_->cameraDue(0, static_cast<size_t>(m.left_camera))) {
      auto left = std::make_shared<Image>(), right = std::make_shared<Image>();
      sim_->renderCamera(0, static_cast<size_t>(m.left_camera), scratch_);
      copy(scratch_, *left);
      sim_->renderCamera(0, static_cast<size_t>(m.right_camera), scratch_);
      copy(scratch_, *right);
      StereoFrame f;
      f.frame = ++frame_;
      f.stamp = toSeconds(now);
      f.width = static_cast<uint32_t>(camera_.width);
      f.height = static_cast<uint32_t>(camera_.height);
      f.fx = camera_.fx;
      f.fy = camera_.fy;
      f.cx = camera_.cx;
      f.cy = camera_.cy;
      f.baseline = baseline_;
      f.left = left;
      f.right = right;
      reps.stereo->set(f, "camera", now);
    }
  }
  static void copy(const sim::Image& from, Image& to) {
    to.width = static_cast<uint32_t>(from.width);
    to.height = static_cast<uint32_t>(from.height);
    to.encoding = "rgb8";
    to.step = to.width * 3;
    to.data = from.data;
  }

  sim::World world_;
  std::unique_ptr<sim::Simulator> sim_;
  sim::Rover* rover_ = nullptr;
  vision::Intrinsics camera_;
  double baseline_ = 0;
  sim::Image scratch_;
  uint64_t steps_ = 0;
  uint64_t mast_version_ = 0;
  bool mast_commanded_ = false;
  int64_t frame_ = 0;
  int added_ = 0;
};

}  // namespace sstar::robot::test
