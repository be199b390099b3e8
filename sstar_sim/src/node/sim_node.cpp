// The simulator node (`rosrun sstar_sim sim`): a thin ROS adapter around
// sstar::sim::Simulator. It steps the simulation at a fixed step, publishes
// /clock and every rover's sensors under the rover's namespace, and turns the
// command topics into calls on the rover's drive and mast. Topics, frames and
// parameters are documented in docs/simulator.md ("The node").
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Range.h>
#include <sstar_msgs/BumperState.h>
#include <sstar_msgs/EstimateLocomotorCommand.h>
#include <sstar_msgs/EstimateMastCommand.h>
#include <sstar_msgs/LocomotorCommand.h>
#include <sstar_msgs/LocomotorStatus.h>
#include <sstar_msgs/MastCommand.h>
#include <sstar_msgs/MastStatus.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "sstar_sim/render.h"
#include "sstar_sim/simulator.h"
#include "world_markers.h"

namespace sstar::sim {
namespace {

// "package://pkg/path" -> the file in that package; anything else as is.
std::string resolveUrl(const std::string& url) {
  const std::string scheme = "package://";
  if (url.rfind(scheme, 0) != 0) return url;
  const std::string rest = url.substr(scheme.size());
  const std::size_t slash = rest.find('/');
  const std::string pkg = rest.substr(0, slash);
  const std::string path = ros::package::getPath(pkg);
  if (path.empty()) throw SimError("'" + url + "': package '" + pkg + "' is not found (is the workspace sourced?)");
  return slash == std::string::npos ? path : path + rest.substr(slash);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError(path + ": cannot be read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

uint8_t outcomeState(Outcome o) {
  switch (o) {
    case Outcome::kNone: return sstar_msgs::LocomotorStatus::IDLE;
    case Outcome::kRunning: return sstar_msgs::LocomotorStatus::RUNNING;
    case Outcome::kCompleted: return sstar_msgs::LocomotorStatus::SUCCEEDED;
    case Outcome::kReplaced:
    case Outcome::kStopped:
    case Outcome::kAbortedStalled:
    case Outcome::kTimedOut: return sstar_msgs::LocomotorStatus::ABORTED;
  }
  return sstar_msgs::LocomotorStatus::IDLE;
}

geometry_msgs::Quaternion yawQuaternion(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2);
  q.w = std::cos(yaw / 2);
  return q;
}

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& t) {
  geometry_msgs::Transform m;
  m.translation.x = t.translation().x();
  m.translation.y = t.translation().y();
  m.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.rotation());
  m.rotation.x = q.x();
  m.rotation.y = q.y();
  m.rotation.z = q.z();
  m.rotation.w = q.w();
  return m;
}

// A sim-time schedule: due every `period` steps; a rate of 0 or less turns
// it off (due only at step 0).
struct Every {
  uint64_t period = 1;
  bool due(uint64_t step) const { return step % period == 0; }
};

Every every(double rate, double step) { return Every{rate > 0 ? periodSteps(rate, step) : UINT64_MAX}; }

// The answer of an estimate service: `estimate` < 0 means the command is
// invalid; a running blocking command would refuse it.
template <class Response>
void answerEstimate(double estimate, bool refused_by_blocking, Response& res) {
  res.accepted = estimate >= 0 && !refused_by_blocking;
  res.message = estimate < 0 ? "invalid command" : refused_by_blocking ? "a blocking command is running" : "";
  res.estimate = std::max(0.0, estimate);
}

// Everything one rover publishes and subscribes to.
struct RoverIo {
  Rover* rover = nullptr;
  std::size_t index = 0;
  std::string prefix;  // frame prefix: "<name>/"
  ros::Subscriber cmd_vel, locomotor_cmd, mast_cmd;
  ros::Publisher locomotor_status, mast_status, bumpers, odom, ground_truth, joint_states;
  std::vector<ros::Publisher> sonars;
  ros::Publisher image[2], info[2];
  int camera[2] = {-1, -1};
  double baseline = 0;  // the stereo pair's, for the right camera_info
  ros::ServiceServer locomotor_estimate, mast_estimate;
  // The last refusal of each command topic, reported in the status until
  // a command is accepted.
  std::string locomotor_refusal, mast_refusal;
  uint32_t last_bumpers = UINT32_MAX;
  Image frame;
  sensor_msgs::Image image_msg;
};

class SimNode {
 public:
  SimNode() : nh_(), pnh_("~") {}

  int run() {
    try {
      setUp();
    } catch (const SimError& e) {
      ROS_FATAL("sim: %s", e.what());
      return 1;
    }
    loop();
    return 0;
  }

 private:
  void setUp() {
    const std::string world_url = pnh_.param<std::string>("world", "package://sstar_sim/worlds/empty.world.yaml");
    World world;
    std::vector<WorldError> errors;
    const std::string world_path = resolveUrl(world_url);
    if (!loadWorld(world_path, world, errors)) {
      std::string all;
      for (const auto& e : errors) all += "\n  " + e.str();
      throw SimError("the world file has errors:" + all);
    }
    SimOptions o;
    o.step = pnh_.param("step", 0.01);
    o.seed = static_cast<uint64_t>(pnh_.param("seed", 1));
    o.encoder_noise = pnh_.param("encoder_noise", o.encoder_noise);
    o.sonar_noise = pnh_.param("sonar_noise", o.sonar_noise);
    o.cmd_timeout = pnh_.param("cmd_timeout", o.cmd_timeout);
    o.stall_timeout = pnh_.param("stall_timeout", o.stall_timeout);
    rtf_ = pnh_.param("real_time_factor", 1.0);
    world_frame_ = pnh_.param<std::string>("world_frame", "map");
    publish_link_tf_ = pnh_.param("publish_link_tf", false);
    sim_ = std::make_unique<Simulator>(std::move(world), o);

    const int count = pnh_.param("rover_count", -1);
    const std::string default_urdf =
        pnh_.param<std::string>("urdf", "package://sstar_description/urdf/sstar_rover.urdf");
    const int camera_width = pnh_.param("camera_width", 0);
    const int camera_height = pnh_.param("camera_height", 0);
    const double camera_rate = pnh_.param("camera_rate", 0.0);
    addRovers(count, default_urdf, camera_width, camera_height, camera_rate);

    clock_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    tf_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", 100);
    markers_ = nh_.advertise<visualization_msgs::MarkerArray>("world_markers", 1, true);
    markers_.publish(worldMarkers(sim_->world(), world_frame_));
    birds_eye_ = nh_.advertise<sensor_msgs::Image>("birds_eye/image_raw", 1);
    birds_eye_every_ = every(pnh_.param("birds_eye_rate", 2.0), o.step);
    birds_eye_mpp_ = pnh_.param("birds_eye_resolution", 0.05);
    birds_eye_size_ = pnh_.param("birds_eye_size", 400);
    odom_every_ = every(pnh_.param("odom_rate", 50.0), o.step);
    bumper_every_ = every(pnh_.param("bumper_rate", 50.0), o.step);
    status_every_ = every(pnh_.param("status_rate", 10.0), o.step);
    for (auto& io : rovers_) advertise(*io);
    ROS_INFO("sim: world '%s' (%s), %zu rover(s), step %.4f s, real-time factor %s", sim_->world().name.c_str(),
             world_path.c_str(), sim_->roverCount(), o.step,
             rtf_ > 0 ? std::to_string(rtf_).c_str() : "as fast as possible");
  }

  // The world's robots (the first `count` of them), then more rovers placed
  // on a grid 1.5 m apart beside the origin until there are `count`
  // (each start checked against the world and the other rovers).
  void addRovers(int count, const std::string& default_urdf, int cam_w, int cam_h, double cam_rate) {
    // The start poses: the world's robots, unless the launch file gives
    // its own list (~robots: [{name: .., x: .., y: .., yaw: .., urdf: ..}]).
    std::vector<RobotStart> starts = sim_->world().robots;
    XmlRpc::XmlRpcValue list;
    if (pnh_.getParam("robots", list)) starts = robotsParam(list);
    const std::size_t wanted = count < 0 ? std::max<std::size_t>(1, starts.size()) : static_cast<std::size_t>(count);
    auto modelFor = [&](const std::string& name, const std::string& url) -> RoverModel {
      // A robot_description already on the parameter server (from the
      // launch file) wins over the world's URDF, so that the simulator and
      // robot_state_publisher read the same description.
      std::string xml;
      std::string source = url;
      const bool given = nh_.getParam(name + "/robot_description", xml);
      if (given)
        source = "/" + name + "/robot_description";
      else
        xml = readFile(resolveUrl(url));
      RoverModel m;
      std::vector<std::string> errors;
      if (!loadRoverModelFromString(xml, source, m, errors)) {
        std::string all;
        for (const auto& e : errors) all += "\n  " + e;
        throw SimError("rover '" + name + "': its description has errors:" + all);
      }
      // Published for robot_state_publisher and rviz only once it is known
      // to be a usable description.
      if (!given) nh_.setParam(name + "/robot_description", xml);
      for (CameraModel& c : m.cameras) {
        if (cam_w > 0) c.width = cam_w;
        if (cam_h > 0) c.height = cam_h;
        if (cam_rate > 0) c.rate = cam_rate;
      }
      return m;
    };
    for (std::size_t i = 0; i < wanted; ++i) {
      if (i < starts.size()) {
        const RobotStart& s = starts[i];
        addRover(s.name, modelFor(s.name, s.urdf.empty() ? default_urdf : s.urdf), {s.x, s.y, s.yaw});
        continue;
      }
      const std::string name = "rover" + std::to_string(i + 1);
      const RoverModel m = modelFor(name, default_urdf);
      bool placed = false;
      for (int k = 0; k < 10000 && !placed; ++k) {
        const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(k + 1))));
        const double x = 1.5 * (k % side), y = -1.5 * (k / side) - 1.5;
        if (gridTaken(x, y)) continue;
        try {
          addRover(name, m, {x, y, 0});
          placed = true;
        } catch (const SimError&) {
          // That spot is occupied; try the next.
        }
      }
      if (!placed) throw SimError("no free start found for rover '" + name + "'");
    }
  }

  // ~robots, checked: a list of maps with a name and numbers.
  static std::vector<RobotStart> robotsParam(XmlRpc::XmlRpcValue& list) {
    if (list.getType() != XmlRpc::XmlRpcValue::TypeArray)
      throw SimError("~robots must be a list of {name, x, y, yaw[, urdf]}");
    std::vector<RobotStart> out;
    for (int i = 0; i < list.size(); ++i) {
      XmlRpc::XmlRpcValue& e = list[i];
      const std::string where = "~robots[" + std::to_string(i) + "]";
      if (e.getType() != XmlRpc::XmlRpcValue::TypeStruct || !e.hasMember("name") ||
          e["name"].getType() != XmlRpc::XmlRpcValue::TypeString)
        throw SimError(where + " must be a map with a 'name'");
      RobotStart r;
      r.name = static_cast<std::string>(e["name"]);
      auto number = [&](const char* key, double& v) {
        if (!e.hasMember(key)) return;
        XmlRpc::XmlRpcValue& x = e[key];
        if (x.getType() == XmlRpc::XmlRpcValue::TypeDouble) v = static_cast<double>(x);
        else if (x.getType() == XmlRpc::XmlRpcValue::TypeInt) v = static_cast<int>(x);
        else throw SimError(where + "." + key + " must be a number");
      };
      number("x", r.x);
      number("y", r.y);
      number("yaw", r.yaw);
      r.urdf.clear();
      if (e.hasMember("urdf")) {
        if (e["urdf"].getType() != XmlRpc::XmlRpcValue::TypeString) throw SimError(where + ".urdf must be a string");
        r.urdf = static_cast<std::string>(e["urdf"]);
      }
      out.push_back(r);
    }
    return out;
  }

  bool gridTaken(double x, double y) const {
    for (std::size_t i = 0; i < sim_->roverCount(); ++i) {
      const Pose2& p = sim_->rover(i).drive().truth();
      if (std::hypot(p.x - x, p.y - y) < 1.0) return true;
    }
    return false;
  }

  void addRover(const std::string& name, const RoverModel& model, const Pose2& start) {
    Rover& r = sim_->addRover(name, model, start);
    auto io = std::make_unique<RoverIo>();
    io->rover = &r;
    io->index = sim_->roverCount() - 1;
    io->prefix = name + "/";
    rovers_.push_back(std::move(io));
  }

  void advertise(RoverIo& io) {
    ros::NodeHandle n(nh_, io.rover->name());
    RoverIo* p = &io;
    io.cmd_vel = n.subscribe<geometry_msgs::Twist>("cmd_vel", 10, [this, p](const geometry_msgs::Twist::ConstPtr& m) {
      DriveCommand c;
      c.mode = DriveMode::kVelocity;
      c.linear = m->linear.x;
      c.angular = m->angular.z;
      locomotorCommand(*p, c, "cmd_vel");
    });
    io.locomotor_cmd = n.subscribe<sstar_msgs::LocomotorCommand>(
        "locomotor/command", 10, [this, p](const sstar_msgs::LocomotorCommand::ConstPtr& m) {
          DriveCommand c;
          if (!toDrive(*m, c)) {
            refuseLocomotor(*p, "unknown mode " + std::to_string(m->mode));
            return;
          }
          locomotorCommand(*p, c, "locomotor/command");
        });
    io.mast_cmd = n.subscribe<sstar_msgs::MastCommand>("mast/command", 10,
                                                       [this, p](const sstar_msgs::MastCommand::ConstPtr& m) {
                                                         mastCommand(*p, *m);
                                                       });
    io.locomotor_status = n.advertise<sstar_msgs::LocomotorStatus>("locomotor/status", 10);
    io.mast_status = n.advertise<sstar_msgs::MastStatus>("mast/status", 10);
    io.bumpers = n.advertise<sstar_msgs::BumperState>("bumpers", 10);
    io.odom = n.advertise<nav_msgs::Odometry>("odom", 10);
    io.ground_truth = n.advertise<nav_msgs::Odometry>("ground_truth", 10);
    io.joint_states = n.advertise<sensor_msgs::JointState>("joint_states", 10);
    for (const SonarModel& s : io.rover->model().sonars)
      io.sonars.push_back(n.advertise<sensor_msgs::Range>("sonar/" + s.name, 10));
    const RoverModel& m = io.rover->model();
    io.camera[0] = m.left_camera;
    io.camera[1] = m.right_camera;
    io.baseline = m.stereoBaseline();
    const char* side[2] = {"left", "right"};
    for (int i = 0; i < 2; ++i) {
      if (io.camera[i] < 0) continue;
      io.image[i] = n.advertise<sensor_msgs::Image>(std::string("stereo/") + side[i] + "/image_raw", 2);
      io.info[i] = n.advertise<sensor_msgs::CameraInfo>(std::string("stereo/") + side[i] + "/camera_info", 2);
    }
    io.locomotor_estimate = n.advertiseService<sstar_msgs::EstimateLocomotorCommand::Request,
                                               sstar_msgs::EstimateLocomotorCommand::Response>(
        "locomotor/estimate", [p](auto& req, auto& res) {
          DriveCommand c;
          if (!toDrive(req.command, c)) {
            res.accepted = false;
            res.message = "unknown mode " + std::to_string(req.command.mode);
            return true;
          }
          const Drive& d = p->rover->drive();
          const DriveStatus s = d.status();
          answerEstimate(d.estimate(c), s.busy && s.blocking && c.mode != DriveMode::kStop, res);
          return true;
        });
    if (io.rover->mast())
      io.mast_estimate =
          n.advertiseService<sstar_msgs::EstimateMastCommand::Request, sstar_msgs::EstimateMastCommand::Response>(
              "mast/estimate", [p](auto& req, auto& res) {
                const Mast& mast = *p->rover->mast();
                const MastStatus s = mast.status();
                answerEstimate(mast.estimate(toMast(req.command)), s.busy && s.blocking, res);
                return true;
              });
  }

  static bool toDrive(const sstar_msgs::LocomotorCommand& m, DriveCommand& c) {
    if (m.mode > sstar_msgs::LocomotorCommand::TURN_ANGLE) return false;
    c.mode = static_cast<DriveMode>(m.mode);
    c.left_wheel = m.left_wheel;
    c.right_wheel = m.right_wheel;
    c.linear = m.linear;
    c.angular = m.angular;
    c.distance = m.distance;
    c.angle = m.angle;
    c.blocking = m.blocking;
    c.id = m.id;
    return true;
  }

  static MastCommand toMast(const sstar_msgs::MastCommand& m) {
    MastCommand c;
    c.mode = m.mode == sstar_msgs::MastCommand::RELATIVE ? MastMode::kRelative : MastMode::kAbsolute;
    c.joints = m.joints;
    c.height = m.height;
    c.roll = m.roll;
    c.pitch = m.pitch;
    c.yaw = m.yaw;
    c.blocking = m.blocking;
    c.id = m.id;
    return c;
  }

  void locomotorCommand(RoverIo& io, const DriveCommand& c, const char* topic) {
    const Acceptance a = io.rover->drive().command(c);
    if (!a.accepted()) {
      ROS_WARN_THROTTLE(1.0, "sim: %s %s refused: %s", io.rover->name().c_str(), topic, a.reason);
      refuseLocomotor(io, a.reason);
      return;
    }
    if (a.result == CommandResult::kClamped)
      ROS_WARN_THROTTLE(1.0, "sim: %s %s: %s", io.rover->name().c_str(), topic, a.reason);
    io.locomotor_refusal.clear();
    publishLocomotorStatus(io, a.reason);
  }

  void refuseLocomotor(RoverIo& io, const std::string& why) {
    io.locomotor_refusal = why;
    publishLocomotorStatus(io, why);
  }

  void mastCommand(RoverIo& io, const sstar_msgs::MastCommand& m) {
    Mast* mast = io.rover->mast();
    const Acceptance a = mast ? mast->command(toMast(m)) : Acceptance{CommandResult::kInvalid, "this rover has no mast"};
    if (!a.accepted()) {
      ROS_WARN_THROTTLE(1.0, "sim: %s mast/command refused: %s", io.rover->name().c_str(), a.reason);
      io.mast_refusal = a.reason;
    } else {
      io.mast_refusal.clear();
    }
    publishMastStatus(io, a.reason);
  }

  ros::Time now() const { return ros::Time(sim_->time()); }

  void publishLocomotorStatus(RoverIo& io, const std::string& message = "") {
    const DriveStatus s = io.rover->drive().status();
    sstar_msgs::LocomotorStatus m;
    m.header.stamp = now();
    m.header.frame_id = io.prefix + "base_link";
    m.command_id = s.command_id;
    m.busy = s.busy;
    m.estimate = s.estimate;
    m.time_left = s.time_left;
    m.left_wheel = s.left_wheel;
    m.right_wheel = s.right_wheel;
    m.state = io.locomotor_refusal.empty() ? outcomeState(s.outcome) : uint8_t{sstar_msgs::LocomotorStatus::REFUSED};
    m.message = !io.locomotor_refusal.empty() ? io.locomotor_refusal
                : !message.empty()            ? message
                : s.outcome == Outcome::kRunning || s.outcome == Outcome::kNone ? ""
                                                                                : outcomeName(s.outcome);
    io.locomotor_status.publish(m);
  }

  void publishMastStatus(RoverIo& io, const std::string& message = "") {
    const Mast* mast = io.rover->mast();
    if (!mast) return;
    const MastStatus s = mast->status();
    sstar_msgs::MastStatus m;
    m.header.stamp = now();
    m.command_id = s.command_id;
    m.busy = s.busy;
    m.estimate = s.estimate;
    m.time_left = s.time_left;
    m.height = mast->position(MastJoint::kHeight);
    m.roll = mast->position(MastJoint::kRoll);
    m.pitch = mast->position(MastJoint::kPitch);
    m.yaw = mast->position(MastJoint::kYaw);
    m.state = io.mast_refusal.empty() ? outcomeState(s.outcome) : uint8_t{sstar_msgs::MastStatus::REFUSED};
    m.message = !io.mast_refusal.empty() ? io.mast_refusal : message;
    io.mast_status.publish(m);
  }

  void loop() {
    using clock = std::chrono::steady_clock;
    const auto wall_start = clock::now();
    publishAll();  // the state at time 0
    while (ros::ok()) {
      ros::spinOnce();
      sim_->step();
      rosgraph_msgs::Clock c;
      c.clock = now();
      clock_.publish(c);
      publishAll();
      if (rtf_ > 0) {
        const auto target = wall_start + std::chrono::duration_cast<clock::duration>(
                                             std::chrono::duration<double>(sim_->time() / rtf_));
        std::this_thread::sleep_until(target);
      }
    }
  }

  void publishAll() {
    const uint64_t k = sim_->steps();
    tf2_msgs::TFMessage tf;
    for (auto& iop : rovers_) {
      RoverIo& io = *iop;
      if (odom_every_.due(k)) publishOdometry(io, tf);
      if (status_every_.due(k)) {
        publishLocomotorStatus(io);
        publishMastStatus(io);
      }
      if (bumper_every_.due(k) || io.rover->bumpers() != io.last_bumpers) publishBumpers(io);
      publishSonars(io);
      publishCameras(io);
    }
    if (!tf.transforms.empty()) tf_.publish(tf);
    if (birds_eye_every_.due(k) && birds_eye_.getNumSubscribers() > 0) publishBirdsEye();
  }

  void publishOdometry(RoverIo& io, tf2_msgs::TFMessage& tf) {
    const Rover& r = *io.rover;
    const Drive& d = r.drive();
    const ros::Time t = now();
    nav_msgs::Odometry odom;
    odom.header.stamp = t;
    odom.header.frame_id = io.prefix + "odom";
    odom.child_frame_id = io.prefix + "base_footprint";
    const Odometry& o = d.odometry();
    odom.pose.pose.position.x = o.pose.x;
    odom.pose.pose.position.y = o.pose.y;
    odom.pose.pose.orientation = yawQuaternion(o.pose.yaw);
    odom.twist.twist.linear.x = o.linear;
    odom.twist.twist.angular.z = o.angular;
    // Nominal covariances (diagonal), as diff_drive_controller publishes.
    for (int i : {0, 7, 35}) odom.pose.covariance[i] = odom.twist.covariance[i] = 1e-3;
    for (int i : {14, 21, 28}) odom.pose.covariance[i] = odom.twist.covariance[i] = 1e6;
    io.odom.publish(odom);

    nav_msgs::Odometry truth;
    truth.header.stamp = t;
    truth.header.frame_id = world_frame_;
    truth.child_frame_id = io.prefix + "base_footprint";
    const Pose2& g = d.truth();
    truth.pose.pose.position.x = g.x;
    truth.pose.pose.position.y = g.y;
    truth.pose.pose.orientation = yawQuaternion(g.yaw);
    truth.twist.twist.linear.x = o.linear;
    truth.twist.twist.angular.z = o.angular;
    io.ground_truth.publish(truth);

    // REP 105: map -> odom is what a perfect localiser would publish (the
    // odometry's drift), odom -> base_footprint is the odometry.
    const Eigen::Isometry3d map_base = toIsometry(g);
    const Eigen::Isometry3d odom_base = toIsometry(o.pose);
    geometry_msgs::TransformStamped ts;
    ts.header.stamp = t;
    ts.header.frame_id = world_frame_;
    ts.child_frame_id = io.prefix + "odom";
    ts.transform = toTransform(map_base * odom_base.inverse());
    tf.transforms.push_back(ts);
    ts.header.frame_id = io.prefix + "odom";
    ts.child_frame_id = io.prefix + "base_footprint";
    ts.transform = toTransform(odom_base);
    tf.transforms.push_back(ts);

    const RoverModel& m = r.model();
    sensor_msgs::JointState js;
    js.header.stamp = t;
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
      if (!m.joints[j].moves()) continue;
      js.name.push_back(m.joints[j].name);
      js.position.push_back(r.jointPositions()[j]);
      js.velocity.push_back(r.jointVelocities()[j]);
    }
    io.joint_states.publish(js);

    // With several rovers robot_state_publisher is one node per rover;
    // publish_link_tf lets the simulator publish the links itself instead.
    if (publish_link_tf_) {
      const auto& poses = r.linkPoses();
      for (const JointModel& j : m.joints) {
        geometry_msgs::TransformStamped lt;
        lt.header.stamp = t;
        lt.header.frame_id = io.prefix + m.links[j.parent];
        lt.child_frame_id = io.prefix + m.links[j.child];
        lt.transform = toTransform(poses[j.parent].inverse() * poses[j.child]);
        tf.transforms.push_back(lt);
      }
    }
  }

  void publishBumpers(RoverIo& io) {
    const Rover& r = *io.rover;
    const RoverModel& m = r.model();
    sstar_msgs::BumperState b;
    b.header.stamp = now();
    b.header.frame_id = io.prefix + "base_link";
    for (std::size_t i = 0; i < m.bumpers.size(); ++i) {
      b.name.push_back(m.links[m.bumpers[i]]);
      b.pressed.push_back((r.bumpers() >> i) & 1u);
    }
    b.any = r.bumpers() != 0;
    io.bumpers.publish(b);
    io.last_bumpers = r.bumpers();
  }

  void publishSonars(RoverIo& io) {
    const Rover& r = *io.rover;
    const RoverModel& m = r.model();
    for (std::size_t i = 0; i < m.sonars.size(); ++i) {
      if (!r.sonarFresh(i) && sim_->steps() != 0) continue;
      const SonarModel& s = m.sonars[i];
      sensor_msgs::Range msg;
      msg.header.stamp = now();
      msg.header.frame_id = io.prefix + m.links[s.link];
      msg.radiation_type = sensor_msgs::Range::ULTRASOUND;
      msg.field_of_view = static_cast<float>(s.fieldOfView());
      msg.min_range = static_cast<float>(s.range_min);
      msg.max_range = static_cast<float>(s.range_max);
      msg.range = static_cast<float>(r.sonarRanges()[i]);
      io.sonars[i].publish(msg);
    }
  }

  void publishCameras(RoverIo& io) {
    const RoverModel& m = io.rover->model();
    if (io.camera[0] < 0 && io.camera[1] < 0) return;
    const int any = io.camera[0] >= 0 ? io.camera[0] : io.camera[1];
    if (!sim_->cameraDue(io.index, any)) return;
    const ros::Time t = now();
    // Both cameras of a stereo pair are stamped with the left optical frame
    // (image_geometry's StereoCameraModel requires one frame; the right
    // camera's offset is in its projection matrix, P[3] = -fx * baseline).
    const int frame_camera = io.camera[0] >= 0 ? io.camera[0] : io.camera[1];
    const std::string frame = io.prefix + m.links[m.cameras[frame_camera].link];
    for (int i = 0; i < 2; ++i) {
      if (io.camera[i] < 0) continue;
      const CameraModel& c = m.cameras[io.camera[i]];
      const CameraIntrinsics k = CameraIntrinsics::fromHfov(c.hfov, c.width, c.height, c.near, c.far);
      io.info[i].publish(cameraInfo(k, frame, t, i == 1 ? io.baseline : 0.0));
      // Rendering is the expensive part: only when someone looks.
      if (io.image[i].getNumSubscribers() == 0) continue;
      try {
        sim_->renderCamera(io.index, static_cast<std::size_t>(io.camera[i]), io.frame);
      } catch (const SimError& e) {
        ROS_ERROR_THROTTLE(5.0, "sim: %s", e.what());
        return;
      }
      publishImage(io.image[i], io.frame, frame, t, io.image_msg);
    }
  }

  // camera_info of an undistorted pinhole camera; the right camera of a
  // stereo pair has P[3] = -fx * baseline (stereo_image_proc's convention).
  static sensor_msgs::CameraInfo cameraInfo(const CameraIntrinsics& k, const std::string& frame, ros::Time t,
                                            double baseline) {
    sensor_msgs::CameraInfo info;
    info.header.stamp = t;
    info.header.frame_id = frame;
    info.width = static_cast<uint32_t>(k.width);
    info.height = static_cast<uint32_t>(k.height);
    info.distortion_model = "plumb_bob";
    info.D = {0, 0, 0, 0, 0};
    info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {k.fx, 0, k.cx, -k.fx * baseline, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
    return info;
  }

  static void publishImage(ros::Publisher& pub, const Image& img, const std::string& frame, ros::Time t,
                           sensor_msgs::Image& msg) {
    msg.header.stamp = t;
    msg.header.frame_id = frame;
    msg.width = static_cast<uint32_t>(img.width);
    msg.height = static_cast<uint32_t>(img.height);
    msg.encoding = "rgb8";
    msg.is_bigendian = 0;
    msg.step = static_cast<uint32_t>(img.width * 3);
    msg.data.assign(img.data.begin(), img.data.begin() + static_cast<long>(img.width) * img.height * 3);
    pub.publish(msg);
  }

  void publishBirdsEye() {
    double x = 0, y = 0;
    try {
      sim_->renderBirdsEye(x, y, birds_eye_mpp_, birds_eye_size_, birds_eye_size_, birds_eye_frame_);
    } catch (const SimError& e) {
      ROS_ERROR_THROTTLE(5.0, "sim: %s", e.what());
      return;
    }
    publishImage(birds_eye_, birds_eye_frame_, world_frame_, now(), birds_eye_msg_);
  }

  ros::NodeHandle nh_, pnh_;
  std::unique_ptr<Simulator> sim_;
  std::vector<std::unique_ptr<RoverIo>> rovers_;
  ros::Publisher clock_, tf_, markers_, birds_eye_;
  double rtf_ = 1.0;
  std::string world_frame_ = "map";
  bool publish_link_tf_ = false;
  Every odom_every_, bumper_every_, status_every_, birds_eye_every_;
  double birds_eye_mpp_ = 0.05;
  int birds_eye_size_ = 400;
  Image birds_eye_frame_;
  sensor_msgs::Image birds_eye_msg_;
};

}  // namespace
}  // namespace sstar::sim

int main(int argc, char** argv) {
  // Before any rendering context exists (docs/simulator.md, "Rendering").
  sstar::sim::pinSoftwareDriver();
  ros::init(argc, argv, "sim");
  return sstar::sim::SimNode().run();
}
