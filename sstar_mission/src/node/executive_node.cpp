// The executive node (docs/executive.md): the mission compiler and one
// behaviour network in one roscpp node. A thin adapter around
// sstar::mission::Executive: it binds the robot's representations to topics,
// takes missions on a topic and as an action, mirrors representations and
// statuses as latched topics, publishes exceptions, the trace and rviz
// markers, and the occupancy map and the panorama as a nav_msgs/
// OccupancyGrid and a sensor_msgs/Image. Every name is relative to the
// node's namespace.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Range.h>
#include <sstar_msgs/BehaviourStatus.h>
#include <sstar_msgs/BehaviourStatusArray.h>
#include <sstar_msgs/BumperState.h>
#include <sstar_msgs/ExceptionRecord.h>
#include <sstar_msgs/ExecuteMissionAction.h>
#include <sstar_msgs/LocomotorCommand.h>
#include <sstar_msgs/LocomotorStatus.h>
#include <sstar_msgs/MastCommand.h>
#include <sstar_msgs/MastStatus.h>
#include <sstar_msgs/MissionStatus.h>
#include <sstar_msgs/RepresentationState.h>
#include <sstar_msgs/TraceEvent.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>
#include <xmlrpcpp/XmlRpcException.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "sstar_mission/executive.h"
#include "sstar_mission/watchdog.h"

namespace {

using sstar::mission::Executive;
using sstar::mission::MissionReport;
using sstar::mission::MissionState;
namespace robot = sstar::robot;

std::atomic<bool> g_shutdown_requested{false};
void onSignal(int) { g_shutdown_requested = true; }
/// The master's (or `rosnode kill`'s) shutdown request, taken like a signal:
/// roscpp's own would tear the node down before it could command a stop.
void onShutdownRequest(XmlRpc::XmlRpcValue& params, XmlRpc::XmlRpcValue& result) {
  (void)params;
  g_shutdown_requested = true;
  result = ros::xmlrpc::responseInt(1, "", 0);
}

ros::Time toRos(sstar::Time t) {
  if (t == sstar::kNever || t.count() <= 0) return ros::Time(0);
  ros::Time r;
  r.fromNSec(static_cast<uint64_t>(t.count()));
  return r;
}
sstar::Time fromRos(const ros::Time& t) { return sstar::Time(static_cast<int64_t>(t.toNSec())); }

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

/// A representation or instance name as a ROS graph name: '.' (a number's
/// parameter) becomes '/', anything else not allowed becomes '_'.
std::string rosName(const std::string& name) {
  std::string out;
  out.reserve(name.size());
  for (char c : name) {
    if (c == '.') {
      out += '/';
    } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/') {
      out += c;
    } else {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '/') out.pop_back();
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "_" + out;
  return out;
}

sstar_msgs::Field toField(const std::string& name, const sstar::Value& v) {
  sstar_msgs::Field f;
  f.name = name;
  switch (v.kind()) {
    case sstar::Value::Kind::Bool:
      f.kind = sstar_msgs::Field::BOOL;
      f.boolean = v.boolean();
      break;
    case sstar::Value::Kind::Int:
      f.kind = sstar_msgs::Field::INT;
      f.integer = v.integer();
      break;
    case sstar::Value::Kind::Double:
      f.kind = sstar_msgs::Field::DOUBLE;
      f.number = v.number();
      break;
    case sstar::Value::Kind::String:
      f.kind = sstar_msgs::Field::STRING;
      f.text = v.text();
      break;
  }
  return f;
}

sstar_msgs::ExceptionRecord toMsg(const sstar::ExceptionRecord& r) {
  sstar_msgs::ExceptionRecord m;
  m.seq = r.seq;
  m.stamp = toRos(r.stamp);
  m.kind = static_cast<uint8_t>(r.kind);
  m.source = r.source;
  m.what = r.what;
  for (const auto& [n, v] : r.values) m.values.push_back(toField(n, v));
  return m;
}

sstar_msgs::BehaviourStatus toMsg(const sstar::BehaviourInstance& inst, uint64_t version) {
  const sstar::BehaviourStatus s = inst.status();
  sstar_msgs::BehaviourStatus m;
  m.instance = inst.id();
  m.behaviour = inst.behaviour();
  m.state = static_cast<uint8_t>(s.state());
  m.lifecycle = static_cast<uint8_t>(s.lifecycle);
  m.inhibitions = s.inhibitions;
  m.stopped = s.stopped;
  m.start_time = toRos(s.start_time);
  m.end_time = toRos(s.end_time);
  m.cycles = s.cycles;
  m.version = version;
  return m;
}

/// `trace_seq`: the seq of the last trace event published so far.
sstar_msgs::MissionStatus toMsg(const MissionReport& r, const ros::Time& now, uint64_t trace_seq) {
  sstar_msgs::MissionStatus m;
  m.header.stamp = now;
  m.trace_seq = trace_seq;
  m.mission = r.name;
  m.mission_id = r.mission_id;
  m.state = static_cast<uint8_t>(r.state);
  for (const auto& d : r.diagnostics) {
    sstar_msgs::Diagnostic dm;
    dm.severity = static_cast<uint8_t>(d.severity);
    dm.file = d.file;
    dm.line = d.line;
    dm.column = d.column;
    dm.message = d.message;
    dm.source_line = d.source_line;
    m.diagnostics.push_back(dm);
  }
  m.progress = static_cast<float>(r.progress());
  m.instances_total = r.instances_total;
  m.instances_ended = r.instances_ended;
  m.running = r.running;
  m.phases = r.phases;
  m.whiles = r.whiles;
  m.exceptions = static_cast<uint32_t>(r.exceptions);
  // A rejected mission's message is the diagnostics as sstar_missionc prints them.
  m.message = r.state == MissionState::Rejected ? r.diagnostics_text : r.message;
  return m;
}

/// ROS time without use_sim_time (the system clock): an internal clock, so
/// the network's timers sleep until their deadlines.
class RosWallClock final : public sstar::Clock {
 public:
  sstar::Time now() const override { return fromRos(ros::Time::now()); }
  bool external() const override { return false; }
};

/// Sets a flag when its representation changes (the mirror publishes it later).
class DirtyWatcher final : public sstar::Watcher {
 public:
  explicit DirtyWatcher(std::shared_ptr<std::atomic<bool>> dirty) : dirty_(std::move(dirty)) {}
  void onChange(const sstar::ChangeEvent&) override { dirty_->store(true); }

 private:
  std::shared_ptr<std::atomic<bool>> dirty_;
};

/// Publishes a Velocity as soon as the locomotor changes (the reflex path).
class ActuatorWatcher final : public sstar::Watcher {
 public:
  explicit ActuatorWatcher(std::function<void()> f) : f_(std::move(f)) {}
  void onChange(const sstar::ChangeEvent&) override { f_(); }

 private:
  std::function<void()> f_;
};

class ExecutiveNode {
 public:
  ExecutiveNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), tf_listener_(tf_buffer_), action_(nh_, "execute_mission", false) {
    if (ros::Time::isSimTime()) {
      // Simulated time moves only with /clock: the network's clock is set
      // from every message (its timers wait for it).
      auto sim = std::make_shared<sstar::ManualClock>(fromRos(ros::Time::now()));
      sim_clock_ = sim;
      clock_ = sim;
      clock_sub_ = nh_.subscribe("/clock", 10, &ExecutiveNode::onClock, this,
                                 ros::TransportHints().tcpNoDelay());
    } else {
      clock_ = std::make_shared<RosWallClock>();
    }

    std::string trace_path;
    pnh_.param<std::string>("trace_file", trace_path, "");
    if (!trace_path.empty()) {
      trace_file_.open(trace_path, std::ios::out | std::ios::trunc);
      if (!trace_file_) {
        ROS_FATAL("cannot open ~trace_file '%s' for writing", trace_path.c_str());
        throw std::runtime_error("cannot open trace file");
      }
    }
    pnh_.param("wall_stale_after", wall_stale_after_, 3.0);
    pnh_.param<std::string>("base_frame", base_frame_, defaultFrame("base_footprint"));
    pnh_.param<std::string>("odom_frame", odom_frame_, defaultFrame("odom"));

    sstar::mission::ExecutiveOptions o;
    o.clock = clock_;
    int workers = 0;
    pnh_.param("workers", workers, 0);
    o.workers = static_cast<unsigned>(std::max(0, workers));
    pnh_.param<std::string>("default_behaviour", o.default_behaviour, "");
    o.targets = readTargets();
    o.landmarks = readLandmarks();
    o.map = readMap();
    o.trace = trace_file_.is_open() ? &trace_file_ : nullptr;
    o.on_transition = [this](const sstar::TraceRecord& r, uint64_t) {
      if (live_) onTransition(r);
    };
    o.on_exception = [this](const sstar::ExceptionRecord& r, uint64_t) {
      if (live_) onException(r);
    };
    o.on_mission = [this](const MissionReport& r) {
      if (live_) onMission(r);
    };
    exec_ = std::make_unique<Executive>(std::move(o));
    live_ = true;

    mission_status_pub_ = nh_.advertise<sstar_msgs::MissionStatus>("mission_status", 10, true);
    exceptions_pub_ = nh_.advertise<sstar_msgs::ExceptionRecord>("exceptions", 100);
    trace_pub_ = nh_.advertise<sstar_msgs::TraceEvent>("trace", 1000);
    network_state_pub_ = nh_.advertise<sstar_msgs::BehaviourStatusArray>("network_state", 1, true);
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("network_markers", 1, true);
    // The map and the panorama: published from flush() when their
    // representations changed (a watcher sets the flag in the writer's thread).
    if (exec_->map()) {
      map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
      map_metadata_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
      map_watcher_ = std::make_shared<DirtyWatcher>(map_dirty_);
      exec_->map()->addWatcher(map_watcher_);
    }
    panorama_pub_ = nh_.advertise<sensor_msgs::Image>("panorama", 1, true);
    panorama_watcher_ = std::make_shared<DirtyWatcher>(panorama_dirty_);
    exec_->landmarks().panorama->addWatcher(panorama_watcher_);

    bindRobot();
    refreshMirrors();
    for (auto* inst : exec_->supporting()) dirty_status_.insert(inst->id());

    mission_sub_ = nh_.subscribe("mission", 10, &ExecutiveNode::onMissionText, this);
    network_sub_ = nh_.subscribe("network", 10, &ExecutiveNode::onNetworkText, this);
    action_.registerGoalCallback([this] { onGoal(); });
    action_.registerPreemptCallback([this] { onPreempt(); });
    action_.start();

    double flush_rate = 50;
    pnh_.param("mirror_rate", flush_rate, 50.0);
    poll_timer_ = nh_.createWallTimer(ros::WallDuration(0.002), [this](const ros::WallTimerEvent&) {
      poll();
    });
    flush_timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / std::max(1.0, flush_rate)),
                                       [this](const ros::WallTimerEvent&) { flush(); });
    // On a wall timer: a simulator that dies takes /clock with it, and ROS
    // time stands still.
    watchdog_timer_ = nh_.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
      checkSensors();
    });
    publishStatus(true);

    // A mission file or a network file (docs/network_file.md) to run at start.
    std::string mission_file, network_file;
    pnh_.param<std::string>("mission_file", mission_file, "");
    pnh_.param<std::string>("network_file", network_file, "");
    const bool network = !network_file.empty();
    if (network && !mission_file.empty()) {
      ROS_ERROR("both ~mission_file and ~network_file are set; running neither");
      mission_file.clear();
    } else if (network) {
      mission_file = network_file;
    }
    if (!mission_file.empty()) {
      std::ifstream in(mission_file, std::ios::binary);
      if (!in) {
        ROS_ERROR("cannot read ~%s '%s'", network ? "network_file" : "mission_file",
                  mission_file.c_str());
      } else {
        std::stringstream text;
        text << in.rdbuf();
        const std::string name = mission_file.substr(mission_file.find_last_of('/') + 1);
        // Started once every actuator has a listener (a command published
        // before the robot subscribed would be lost), or after 10 s anyway.
        const ros::WallTime since = ros::WallTime::now();
        start_timer_ = nh_.createWallTimer(
            ros::WallDuration(0.05), [this, name, text = text.str(), mission_file, since,
                                      network](const ros::WallTimerEvent&) {
              const bool heard = actuatorsConnected();
              if (!heard && ros::WallTime::now() - since < ros::WallDuration(10.0)) return;
              if (!heard) ROS_WARN("starting %s although an actuator has no subscriber", name.c_str());
              start_timer_.stop();
              submit(network ? "" : name, text, mission_file, false, false, network);
            });
      }
    }
  }

  ~ExecutiveNode() {
    // The actuator watchers call into this node from the network's threads:
    // taken off, and the network gone, before the members they use.
    const auto& r = exec_->robot();
    if (locomotor_watcher_) r.locomotor->removeWatcher(locomotor_watcher_.get());
    if (mast_watcher_) r.mast->removeWatcher(mast_watcher_.get());
    if (task_watcher_) r.task->removeWatcher(task_watcher_.get());
    for (auto& [name, m] : mirrors_) m.rep->removeWatcher(m.watcher.get());
    if (map_watcher_) exec_->map()->removeWatcher(map_watcher_.get());
    if (panorama_watcher_) exec_->landmarks().panorama->removeWatcher(panorama_watcher_.get());
    live_ = false;  // what the executive says while it goes is not published
    exec_.reset();
  }

  /// Commands a stop (the node is going away): the mission ends, the
  /// wheels and the mast are told to stop, and the messages are flushed.
  void shutdownSafely() {
    exec_->cancel(MissionState::Aborted, "the executive shut down");
    exec_->poll();
    commandStop();
    flush();
    ros::WallDuration(0.3).sleep();  // let the stop commands leave
  }

 private:
  std::string defaultFrame(const std::string& frame) const {
    std::string ns = nh_.getNamespace();
    while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
    return ns.empty() ? frame : ns + "/" + frame;
  }

  // --- time ------------------------------------------------------------------
  void onClock(const rosgraph_msgs::Clock& c) { sim_clock_->set(fromRos(c.clock)); }

  // --- robot binding ---------------------------------------------------------------
  struct SensorBinding {
    std::string representation, type;
    std::vector<std::string> topics;
    double stale_after = 1.0;
    /// joint_states: the joints of the mast's height, roll, pitch and yaw.
    std::array<std::string, 4> joints{"mast_lift_joint", "mast_roll_joint", "mast_pitch_joint",
                                      "mast_yaw_joint"};
  };
  static constexpr const char* kJointKeys[4] = {"height_joint", "roll_joint", "pitch_joint",
                                                "yaw_joint"};
  struct ActuatorBinding {
    std::string representation, type, topic;
    double rate = 10;
    double wheel_radius = 0.1, wheel_separation = 0.5;
  };

  static std::vector<std::string> topicsOf(XmlRpc::XmlRpcValue& b) {
    std::vector<std::string> out;
    if (b.hasMember("topic")) out.push_back(static_cast<std::string>(b["topic"]));
    if (b.hasMember("topics")) {
      for (int i = 0; i < b["topics"].size(); ++i) out.push_back(static_cast<std::string>(b["topics"][i]));
    }
    return out;
  }
  static double number(XmlRpc::XmlRpcValue& v) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    return static_cast<double>(v);
  }

  /// ~targets: [{name, colour: [r, g, b], diameter}], in visiting order
  /// (docs/executive.md, "Targets"); none when the parameter is not set.
  std::vector<robot::TargetSpec> readTargets() {
    std::vector<robot::TargetSpec> out;
    XmlRpc::XmlRpcValue cfg;
    if (!pnh_.getParam("targets", cfg)) return out;
    try {
      if (cfg.getType() != XmlRpc::XmlRpcValue::TypeArray) {
        throw std::runtime_error("~targets: a list of {name, colour: [r, g, b], diameter} expected");
      }
      for (int i = 0; i < cfg.size(); ++i) {
        XmlRpc::XmlRpcValue& t = cfg[i];
        robot::TargetSpec spec;
        spec.name = static_cast<std::string>(t["name"]);
        XmlRpc::XmlRpcValue& c = t["colour"];
        if (c.getType() != XmlRpc::XmlRpcValue::TypeArray || c.size() != 3) {
          throw std::runtime_error("~targets[" + std::to_string(i) +
                                   "]: colour must be [r, g, b] in [0, 1]");
        }
        spec.r = number(c[0]);
        spec.g = number(c[1]);
        spec.b = number(c[2]);
        if (t.hasMember("diameter")) spec.diameter = number(t["diameter"]);
        out.push_back(spec);
      }
      robot::validateTargets(out);
    } catch (const XmlRpc::XmlRpcException& e) {
      throw std::runtime_error("~targets: " + e.getMessage() + " (docs/executive.md has the format)");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("~targets: ") + e.what());
    }
    return out;
  }

  /// ~landmarks: [{name, x, y, radius, height, colour: [r, g, b],
  /// texture_colour: [r, g, b], min_light, max_light}] in the map frame
  /// (docs/executive.md, "Landmarks"); none when the parameter is not set.
  std::vector<robot::LandmarkSpec> readLandmarks() {
    std::vector<robot::LandmarkSpec> out;
    XmlRpc::XmlRpcValue cfg;
    if (!pnh_.getParam("landmarks", cfg)) return out;
    auto paint = [&](XmlRpc::XmlRpcValue& c, const std::string& where) {
      if (c.getType() != XmlRpc::XmlRpcValue::TypeArray || c.size() != 3) {
        throw std::runtime_error(where + " must be [r, g, b] in [0, 1]");
      }
      return robot::Paint{number(c[0]), number(c[1]), number(c[2])};
    };
    try {
      if (cfg.getType() != XmlRpc::XmlRpcValue::TypeArray) {
        throw std::runtime_error("~landmarks: a list of landmarks expected");
      }
      for (int i = 0; i < cfg.size(); ++i) {
        XmlRpc::XmlRpcValue& l = cfg[i];
        const std::string where = "~landmarks[" + std::to_string(i) + "]";
        robot::LandmarkSpec spec;
        spec.name = static_cast<std::string>(l["name"]);
        spec.x = number(l["x"]);
        spec.y = number(l["y"]);
        if (l.hasMember("radius")) spec.radius = number(l["radius"]);
        if (l.hasMember("height")) spec.height = number(l["height"]);
        spec.colour = paint(l["colour"], where + ".colour");
        spec.pattern = paint(l["texture_colour"], where + ".texture_colour");
        if (l.hasMember("min_light")) spec.min_light = number(l["min_light"]);
        if (l.hasMember("max_light")) spec.max_light = number(l["max_light"]);
        out.push_back(spec);
      }
      robot::validateLandmarks(out);
    } catch (const XmlRpc::XmlRpcException& e) {
      throw std::runtime_error("~landmarks: " + e.getMessage() + " (docs/executive.md has the format)");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("~landmarks: ") + e.what());
    }
    return out;
  }

  /// ~map: {enabled, resolution, width, height, origin_x, origin_y,
  /// min_travel, min_turn, rate} (docs/executive.md, "The occupancy map"), or
  /// a bool for `enabled` alone. Map building is on unless told otherwise.
  robot::MapOptions readMap() {
    robot::MapOptions out;
    out.enabled = true;
    XmlRpc::XmlRpcValue cfg;
    if (!pnh_.getParam("map", cfg)) return out;
    try {
      if (cfg.getType() == XmlRpc::XmlRpcValue::TypeBoolean) {
        out.enabled = static_cast<bool>(cfg);
        return out;
      }
      if (cfg.getType() != XmlRpc::XmlRpcValue::TypeStruct)
        throw std::runtime_error("~map: a map {enabled, resolution, width, height, ...} or a bool expected");
      auto integer = [&](const char* key, int& v) {
        if (!cfg.hasMember(key)) return;
        const double d = number(cfg[key]);
        if (d != std::floor(d) || std::abs(d) > 1e9)
          throw std::runtime_error(std::string("~map/") + key + " must be a whole number of cells");
        v = static_cast<int>(d);
      };
      auto real = [&](const char* key, double& v) {
        if (cfg.hasMember(key)) v = number(cfg[key]);
      };
      if (cfg.hasMember("enabled")) out.enabled = static_cast<bool>(cfg["enabled"]);
      real("resolution", out.resolution);
      integer("width", out.width);
      integer("height", out.height);
      real("origin_x", out.origin_x);
      real("origin_y", out.origin_y);
      real("min_travel", out.min_travel);
      real("min_turn", out.min_turn);
      real("rate", map_rate_);
      if (!(map_rate_ > 0) || !std::isfinite(map_rate_))
        throw std::runtime_error("~map/rate must be a positive number of Hz");
      if (out.enabled) out.validate();
    } catch (const XmlRpc::XmlRpcException& e) {
      throw std::runtime_error("~map: " + e.getMessage() + " (docs/executive.md has the format)");
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("~map: ") + e.what());
    }
    return out;
  }

  void bindRobot() {
    std::vector<SensorBinding> sensors;
    std::vector<ActuatorBinding> actuators;
    XmlRpc::XmlRpcValue cfg;
    if (pnh_.getParam("bindings", cfg)) {
      // Checked here: a bad binding is a configuration error that stops the node.
      try {
        for (const char* list : {"sensors", "actuators"}) {
          if (!cfg.hasMember(list)) continue;
          XmlRpc::XmlRpcValue& l = cfg[list];
          for (int i = 0; i < l.size(); ++i) {
            XmlRpc::XmlRpcValue& b = l[i];
            if (std::string(list) == "sensors") {
              SensorBinding s;
              s.representation = static_cast<std::string>(b["representation"]);
              s.type = static_cast<std::string>(b["type"]);
              s.topics = topicsOf(b);
              if (b.hasMember("stale_after")) s.stale_after = number(b["stale_after"]);
              for (int j = 0; j < 4; ++j) {
                if (b.hasMember(kJointKeys[j])) s.joints[j] = static_cast<std::string>(b[kJointKeys[j]]);
              }
              sensors.push_back(s);
            } else {
              ActuatorBinding a;
              a.representation = static_cast<std::string>(b["representation"]);
              a.type = static_cast<std::string>(b["type"]);
              a.topic = static_cast<std::string>(b["topic"]);
              if (b.hasMember("rate")) a.rate = number(b["rate"]);
              if (b.hasMember("wheel_radius")) a.wheel_radius = number(b["wheel_radius"]);
              if (b.hasMember("wheel_separation")) a.wheel_separation = number(b["wheel_separation"]);
              actuators.push_back(a);
            }
          }
        }
      } catch (const XmlRpc::XmlRpcException& e) {
        throw std::runtime_error("~bindings: " + e.getMessage() +
                                 " (docs/executive.md has the format)");
      }
    } else {
      // The simulator's rover (sstar_sim): docs/executive.md.
      std::vector<std::string> sonars;
      for (int i = 0; i < 8; ++i) sonars.push_back("sonar/sonar_" + std::to_string(i));
      sensors = {{robot::kCollisionSensor, "bumpers", {"bumpers"}, 1.0},
                 {robot::kProximitySensor, "ranges", sonars, 1.0},
                 {robot::kPose, "odometry", {"odom"}, 1.0},
                 {robot::kMastState, "mast_status", {"mast/status"}, 2.0},
                 {robot::kStereoCameraImage, "stereo", {"stereo"}, 0.0}};
      actuators = {{robot::kLocomotor, "twist", "cmd_vel", 10, 0.1, 0.5},
                   {robot::kCameraMast, "mast_command", "mast/command", 0, 0.1, 0.5}};
    }
    const auto& r = exec_->robot();
    for (const auto& s : sensors) {
      if (s.topics.empty()) throw std::runtime_error("sensor binding of '" + s.representation + "' names no topic");
      const std::string name = s.representation;
      const size_t first_sub = subs_.size();
      auto wrong = [&](const char* want) {
        return std::runtime_error("sensor binding '" + s.type + "' needs representation '" + want +
                                  "', not '" + s.representation + "'");
      };
      if (s.type == "bumpers") {
        if (s.representation != robot::kCollisionSensor) throw wrong(robot::kCollisionSensor);
        subs_.push_back(nh_.subscribe<sstar_msgs::BumperState>(
            s.topics[0], 10,
            [this, name](const sstar_msgs::BumperState::ConstPtr& m) { onBumpers(name, *m); },
            ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
      } else if (s.type == "ranges") {
        if (s.representation != robot::kProximitySensor) throw wrong(robot::kProximitySensor);
        for (size_t k = 0; k < s.topics.size(); ++k) {
          subs_.push_back(nh_.subscribe<sensor_msgs::Range>(
              s.topics[k], 10,
              [this, name, k](const sensor_msgs::Range::ConstPtr& m) { onRange(name, k, *m); }));
        }
        ranges_.resize(s.topics.size());
      } else if (s.type == "odometry") {
        if (s.representation != robot::kPose) throw wrong(robot::kPose);
        subs_.push_back(nh_.subscribe<nav_msgs::Odometry>(
            s.topics[0], 10,
            [this, name](const nav_msgs::Odometry::ConstPtr& m) { onOdometry(name, *m); }));
      } else if (s.type == "joint_states") {
        if (s.representation != robot::kMastState) throw wrong(robot::kMastState);
        const std::array<std::string, 4> joints = s.joints;
        subs_.push_back(nh_.subscribe<sensor_msgs::JointState>(
            s.topics[0], 10, [this, name, joints](const sensor_msgs::JointState::ConstPtr& m) {
              onJointStates(name, joints, *m);
            }));
      } else if (s.type == "locomotor_status") {
        if (s.representation != robot::kLocomotorState) throw wrong(robot::kLocomotorState);
        subs_.push_back(nh_.subscribe<sstar_msgs::LocomotorStatus>(
            s.topics[0], 10, [this, name](const sstar_msgs::LocomotorStatus::ConstPtr& m) {
              onLocomotorStatus(name, *m);
            }));
      } else if (s.type == "mast_status") {
        if (s.representation != robot::kMastState) throw wrong(robot::kMastState);
        subs_.push_back(nh_.subscribe<sstar_msgs::MastStatus>(
            s.topics[0], 10,
            [this, name](const sstar_msgs::MastStatus::ConstPtr& m) { onMastStatus(name, *m); }));
      } else if (s.type == "stereo") {
        if (s.representation != robot::kStereoCameraImage) throw wrong(robot::kStereoCameraImage);
        const std::string p = s.topics[0];
        for (int side = 0; side < 2; ++side) {
          const std::string cam = p + (side == 0 ? "/left" : "/right");
          subs_.push_back(nh_.subscribe<sensor_msgs::Image>(
              cam + "/image_raw", 2,
              [this, name, side](const sensor_msgs::Image::ConstPtr& m) { onImage(name, side, m); }));
          subs_.push_back(nh_.subscribe<sensor_msgs::CameraInfo>(
              cam + "/camera_info", 2,
              [this, side](const sensor_msgs::CameraInfo::ConstPtr& m) { info_[side] = *m; }));
        }
      } else {
        throw std::runtime_error("unknown sensor binding type '" + s.type +
                                 "' (bumpers, ranges, odometry, locomotor_status, mast_status, joint_states, "
                                 "stereo)");
      }
      // In ROS time, a sensor's first message is due stale_after from when
      // its subscription has a publisher (checkSensors): the node may start
      // before the simulator's clock, or join one that has run for a while.
      // In wall time it is due from now, so one that never connects is
      // stale after ~wall_stale_after.
      watchdog_.watch(name, sstar::seconds(s.stale_after), std::nullopt);
      wall_watchdog_.watch(name, s.stale_after > 0 ? sstar::seconds(wall_stale_after_) : sstar::Duration(0),
                           wallNow());
      sensor_topics_[name] = s.topics;
      sensor_subs_[name].assign(subs_.begin() + static_cast<std::ptrdiff_t>(first_sub), subs_.end());
    }
    for (const auto& a : actuators) {
      if (a.type == "twist" || a.type == "locomotor_velocity" || a.type == "wheel_speeds") {
        if (a.representation != robot::kLocomotor)
          throw std::runtime_error("actuator binding '" + a.type + "' needs representation 'Locomotor'");
        LocomotorOut out;
        out.type = a.type;
        out.wheel_radius = a.wheel_radius;
        out.wheel_separation = a.wheel_separation;
        if (a.type == "twist") {
          out.pub = nh_.advertise<geometry_msgs::Twist>(a.topic, 10);
        } else {
          out.pub = commandPublisher(a.topic);
        }
        locomotor_out_.push_back(out);
        if (a.rate > 0) {
          // Re-sent at this rate (ROS time), so a drive with a command timeout keeps going.
          timers_.push_back(nh_.createTimer(ros::Duration(1.0 / a.rate),
                                            [this](const ros::TimerEvent&) { sendLocomotor(); }));
        }
      } else if (a.type == "mast_command") {
        if (a.representation != robot::kCameraMast)
          throw std::runtime_error("actuator binding 'mast_command' needs representation 'CameraMast'");
        mast_pubs_.push_back(nh_.advertise<sstar_msgs::MastCommand>(a.topic, 10));
      } else if (a.type == "locomotor_command") {
        if (a.representation != robot::kLocomotorTask)
          throw std::runtime_error("actuator binding 'locomotor_command' needs representation 'LocomotorTask'");
        task_pubs_.push_back(commandPublisher(a.topic));
      } else {
        throw std::runtime_error("unknown actuator binding type '" + a.type +
                                 "' (twist, locomotor_velocity, wheel_speeds, mast_command, "
                                 "locomotor_command)");
      }
    }
    if (!task_pubs_.empty()) {
      task_watcher_ = std::make_shared<ActuatorWatcher>([this] { sendTask(); });
      r.task->addWatcher(task_watcher_);
    }
    if (!locomotor_out_.empty()) {
      locomotor_watcher_ = std::make_shared<ActuatorWatcher>([this] { sendLocomotor(); });
      r.locomotor->addWatcher(locomotor_watcher_);
    }
    if (!mast_pubs_.empty()) {
      mast_watcher_ = std::make_shared<ActuatorWatcher>([this] { sendMast(); });
      r.mast->addWatcher(mast_watcher_);
    }
  }

  /// One publisher per LocomotorCommand topic: velocity set-points and
  /// tasks bound to the same topic then reach the robot in the order sent.
  ros::Publisher commandPublisher(const std::string& topic) {
    auto known = command_pubs_.find(topic);
    if (known == command_pubs_.end())
      known = command_pubs_.emplace(topic, nh_.advertise<sstar_msgs::LocomotorCommand>(topic, 10)).first;
    return known->second;
  }

  bool actuatorsConnected() const {
    for (const auto& out : locomotor_out_) {
      if (out.pub.getNumSubscribers() == 0) return false;
    }
    for (const auto* pubs : {&mast_pubs_, &task_pubs_}) {
      for (const auto& p : *pubs) {
        if (p.getNumSubscribers() == 0) return false;
      }
    }
    return true;
  }

  void fed(const std::string& name) {
    // Under /clock, ROS time is zero until the first tick: a message before
    // it starts no ROS-time count (checkSensors starts it at the first ROS
    // time), or the clock's first jump would make the sensor stale.
    const sstar::Time now = clock_->now();
    if (now != sstar::Time(0)) watchdog_.fed(name, now);
    wall_watchdog_.fed(name, wallNow());
  }
  static sstar::Time wallNow() {
    return sstar::Time(static_cast<int64_t>(ros::WallTime::now().toNSec()));
  }

  void onBumpers(const std::string& name, const sstar_msgs::BumperState& m) {
    fed(name);
    auto& rep = *exec_->robot().collision;
    robot::Contact c = rep.get();
    std::vector<std::string> pressed;
    for (size_t i = 0; i < m.name.size() && i < m.pressed.size(); ++i) {
      if (m.pressed[i]) pressed.push_back(m.name[i]);
    }
    const bool any = m.any || !pressed.empty();
    // Written on change only: a press is one event for the reflexes.
    if (any == c.contact && pressed == c.pressed) return;
    if (any && !c.contact) ++c.bumps;
    c.contact = any;
    c.pressed = std::move(pressed);
    rep.set(std::move(c), "executive", clock_->now());
  }

  void onRange(const std::string& name, size_t k, const sensor_msgs::Range& m) {
    fed(name);
    robot::RangeReading& r = ranges_[k];
    r.name = m.header.frame_id;
    r.min_range = m.min_range;
    r.max_range = m.max_range;
    // REP 117: +inf = nothing within range, -inf = too close to measure:
    // taken as 0 m, touching (the safe side: nearer than min_range is all
    // that is known, so `MIN_PROXIMITY >= 10.0` fails then, even on a sonar
    // that measures from 10 cm).
    r.range = std::isinf(m.range) && m.range < 0 ? 0.0 : static_cast<double>(m.range);
    if (std::isnan(r.range)) r.range = std::numeric_limits<double>::infinity();
    auto known = mounts_.find(m.header.frame_id);
    if (known == mounts_.end()) {
      try {
        auto t = tf_buffer_.lookupTransform(base_frame_, m.header.frame_id, ros::Time(0));
        known = mounts_.emplace(m.header.frame_id, Mount{yawOf(t.transform.rotation),
                                                         t.transform.translation.x,
                                                         t.transform.translation.y}).first;
        recordSonarMount(m, t);
      } catch (const tf2::TransformException& e) {
        ROS_WARN_THROTTLE(5, "no transform %s -> %s yet: bearing taken as 0 (%s)",
                          base_frame_.c_str(), m.header.frame_id.c_str(), e.what());
      }
    }
    const Mount mount = known == mounts_.end() ? Mount{} : known->second;
    r.bearing = mount.yaw;
    r.x = mount.x;
    r.y = mount.y;
    robot::Proximity p;
    p.readings = ranges_;
    for (const auto& x : p.readings) {
      if (x.range < p.min_range) {
        p.min_range = x.range;
        p.min_bearing = x.bearing;
      }
    }
    exec_->robot().proximity->set(std::move(p), "executive", clock_->now());
  }

  /// The map's mount of a sonar (mapping.h): where it sits in the base
  /// frame and half its field of view, from the transform its bearing came from.
  void recordSonarMount(const sensor_msgs::Range& m, const geometry_msgs::TransformStamped& t) {
    if (!exec_->map()) return;
    robot::SonarMount mount;
    mount.name = m.header.frame_id;
    mount.x = t.transform.translation.x;
    mount.y = t.transform.translation.y;
    const double half = 0.5 * static_cast<double>(m.field_of_view);
    mount.half_angle = std::isfinite(half) ? std::clamp(half, 0.0, M_PI / 2) : 0.0;
    try {
      exec_->map()->write("executive", clock_->now())->setMount(mount);
    } catch (const std::invalid_argument& e) {
      ROS_WARN("%s is not mapped: %s", m.header.frame_id.c_str(), e.what());
    }
  }

  void onOdometry(const std::string& name, const nav_msgs::Odometry& m) {
    fed(name);
    robot::Pose2D p;
    p.x = m.pose.pose.position.x;
    p.y = m.pose.pose.position.y;
    p.theta = yawOf(m.pose.pose.orientation);
    p.speed = m.twist.twist.linear.x;
    p.turn_rate = m.twist.twist.angular.z;
    exec_->robot().pose->set(p, "executive", clock_->now());
  }

  void onMastStatus(const std::string& name, const sstar_msgs::MastStatus& m) {
    fed(name);
    robot::MastState s;
    s.height = m.height;
    s.roll = m.roll;
    s.pitch = m.pitch;
    s.yaw = m.yaw;
    s.busy = m.busy;
    s.known = true;
    exec_->robot().mast_state->set(s, "executive", clock_->now());
  }

  /// The mast's pose from its joints (REP 103: pitch about y, positive =
  /// looking down, as MastStatus); busy while one of them moves. A message
  /// without a mast joint (another joint_states publisher) changes nothing.
  void onJointStates(const std::string& name, const std::array<std::string, 4>& joints,
                     const sensor_msgs::JointState& m) {
    robot::MastState s = exec_->robot().mast_state->get();
    double* fields[4] = {&s.height, &s.roll, &s.pitch, &s.yaw};
    bool found = false, moving = false;
    for (size_t i = 0; i < m.name.size() && i < m.position.size(); ++i) {
      for (int j = 0; j < 4; ++j) {
        if (m.name[i] != joints[j]) continue;
        *fields[j] = m.position[i];
        found = true;
        moving = moving || (i < m.velocity.size() && std::abs(m.velocity[i]) > 1e-3);
      }
    }
    if (!found) return;
    fed(name);
    s.busy = moving;
    s.known = true;
    exec_->robot().mast_state->set(s, "executive", clock_->now());
  }

  void onImage(const std::string& name, int side, const sensor_msgs::Image::ConstPtr& m) {
    auto img = std::make_shared<robot::Image>();
    img->width = m->width;
    img->height = m->height;
    img->encoding = m->encoding;
    img->step = m->step;
    img->data = m->data;
    pending_[side] = img;
    pending_stamp_[side] = m->header.stamp;
    if (!pending_[0] || !pending_[1] || pending_stamp_[0] != pending_stamp_[1]) return;
    fed(name);
    robot::StereoFrame f = exec_->robot().stereo->get();
    ++f.frame;
    f.stamp = pending_stamp_[0].toSec();
    f.width = m->width;
    f.height = m->height;
    f.fx = info_[0].P[0];
    f.fy = info_[0].P[5];
    f.cx = info_[0].P[2];
    f.cy = info_[0].P[6];
    f.baseline = info_[1].P[0] != 0 ? -info_[1].P[3] / info_[1].P[0] : 0.0;
    f.left = std::move(pending_[0]);
    f.right = std::move(pending_[1]);
    exec_->robot().stereo->set(std::move(f), "executive", clock_->now());
  }

  struct LocomotorOut {
    std::string type;
    ros::Publisher pub;
    double wheel_radius = 0.1, wheel_separation = 0.5;
  };

  // Called from the writer's thread (a network worker) and from timers.
  void sendLocomotor() {
    robot::Velocity v = exec_->robot().locomotor->get();
    if (stopped_for_safety_.load()) v = robot::Velocity{};
    std::lock_guard<std::mutex> lock(send_lock_);
    if (task_running_) {
      // A distance or angle task owns the wheels (it is blocking: the
      // controller would refuse set-points). A behaviour that drives by
      // velocity meanwhile (a reflex) takes them back: the task is stopped.
      if (v.speed == 0 && v.turn_rate == 0) return;
      publishTaskStop();
    }
    for (auto& out : locomotor_out_) {
      if (out.type == "twist") {
        geometry_msgs::Twist t;
        t.linear.x = v.speed;
        t.angular.z = v.turn_rate;
        out.pub.publish(t);
      } else {
        sstar_msgs::LocomotorCommand c;
        c.header.stamp = toRos(clock_->now());
        c.header.frame_id = base_frame_;
        if (out.type == "locomotor_velocity") {
          c.mode = sstar_msgs::LocomotorCommand::VELOCITY;
          c.linear = v.speed;
          c.angular = v.turn_rate;
        } else {
          c.mode = sstar_msgs::LocomotorCommand::WHEEL_SPEEDS;
          const double half = 0.5 * out.wheel_separation * v.turn_rate;
          c.left_wheel = (v.speed - half) / out.wheel_radius;
          c.right_wheel = (v.speed + half) / out.wheel_radius;
        }
        c.id = ++command_id_;
        out.pub.publish(c);
      }
    }
  }

  /// A LocomotorTask as a blocking LocomotorCommand (STOP is never refused).
  void sendTask() {
    const robot::LocomotorTask t = exec_->robot().task->get();
    if (t.mode == robot::LocomotorTask::kNone) return;
    sstar_msgs::LocomotorCommand c;
    c.header.frame_id = base_frame_;
    c.id = t.id;
    c.blocking = true;
    if (t.mode == robot::LocomotorTask::kDistance) {
      c.mode = sstar_msgs::LocomotorCommand::MOVE_DISTANCE;
      c.distance = t.distance;
      c.linear = t.speed;
    } else if (t.mode == robot::LocomotorTask::kAngle) {
      c.mode = sstar_msgs::LocomotorCommand::TURN_ANGLE;
      c.angle = t.angle;
      c.angular = t.speed;
    } else {
      c.mode = sstar_msgs::LocomotorCommand::STOP;
    }
    std::lock_guard<std::mutex> lock(send_lock_);
    // Stamped under the lock, as set-points are: on a shared topic the stamps
    // then never go back in the order the commands are sent.
    c.header.stamp = toRos(clock_->now());
    if (stopped_for_safety_.load()) c.mode = sstar_msgs::LocomotorCommand::STOP;
    task_running_ = c.mode != sstar_msgs::LocomotorCommand::STOP;
    running_task_id_ = c.id;
    for (auto& p : task_pubs_) p.publish(c);
  }
  /// Call with send_lock_ held.
  void publishTaskStop() {
    sstar_msgs::LocomotorCommand c;
    c.header.stamp = toRos(clock_->now());
    c.header.frame_id = base_frame_;
    c.mode = sstar_msgs::LocomotorCommand::STOP;
    c.id = ++command_id_;
    for (auto& p : task_pubs_) p.publish(c);
    task_running_ = false;
  }

  void onLocomotorStatus(const std::string& name, const sstar_msgs::LocomotorStatus& m) {
    fed(name);
    robot::LocomotorState s;
    s.command_id = m.command_id;
    s.busy = m.busy;
    s.state = m.state;
    s.time_left = m.time_left;
    s.known = true;
    {
      // The task has ended (or something else runs): velocities may go again.
      std::lock_guard<std::mutex> lock(send_lock_);
      if (task_running_ && m.command_id == running_task_id_ && !m.busy &&
          m.state != sstar_msgs::LocomotorStatus::RUNNING)
        task_running_ = false;
    }
    exec_->robot().task_state->set(s, "executive", clock_->now());
  }

  void sendMast() {
    const robot::MastTarget t = exec_->robot().mast->get();
    sstar_msgs::MastCommand c;
    c.header.stamp = toRos(clock_->now());
    c.mode = sstar_msgs::MastCommand::ABSOLUTE;
    c.joints = sstar_msgs::MastCommand::ALL;
    c.height = t.height;
    c.roll = t.roll;
    c.pitch = t.pitch;
    c.yaw = t.yaw;
    c.blocking = false;
    std::lock_guard<std::mutex> lock(send_lock_);
    c.id = ++command_id_;
    for (auto& p : mast_pubs_) p.publish(c);
  }

  void commandStop() {
    std::lock_guard<std::mutex> lock(send_lock_);
    if (!task_pubs_.empty()) publishTaskStop();
    for (auto& out : locomotor_out_) {
      if (out.type == "twist") {
        out.pub.publish(geometry_msgs::Twist());
      } else {
        sstar_msgs::LocomotorCommand c;
        c.header.stamp = toRos(clock_->now());
        c.mode = sstar_msgs::LocomotorCommand::STOP;
        c.id = ++command_id_;
        out.pub.publish(c);
      }
    }
  }

  void checkSensors() {
    const sstar::Time now = clock_->now();
    // A sensor's ROS-time count starts once its subscription has a publisher
    // (and, under /clock, once there is a ROS time: zero before the first tick).
    if (now != sstar::Time(0)) {
      for (const auto& [name, subs] : sensor_subs_) {
        if (watchdog_.waiting(name) &&
            std::any_of(subs.begin(), subs.end(), [](const ros::Subscriber& s) { return s.getNumPublishers() > 0; }))
          watchdog_.start(name, now);
      }
    }
    // Stale in ROS time, or in wall time (the clock stopped with the simulator).
    auto changes = watchdog_.check(now);
    for (auto& c : wall_watchdog_.check(wallNow())) {
      c.wall = true;
      changes.push_back(c);
    }
    for (const auto& c : changes) {
      const bool other_stale = c.wall ? isStale(watchdog_, c.name) : isStale(wall_watchdog_, c.name);
      if (other_stale) continue;  // already reported, or still stale the other way
      if (c.stale) {
        const auto& topics = sensor_topics_[c.name];
        std::string what = "sensor '" + c.name + "' is stale: no message on " +
                           nh_.resolveName(topics.empty() ? "" : topics[0]) + " for " +
                           std::to_string(sstar::toSeconds(c.silent)) + " s" +
                           (c.wall ? " of wall time" : "") + "; the rover is stopped";
        ROS_ERROR("%s", what.c_str());
        exec_->raise(sstar::ExceptionKind::RuntimeError, "executive/" + c.name, what,
                     {{"silent", sstar::toSeconds(c.silent)}});
      } else {
        ROS_WARN("sensor '%s' is fresh again", c.name.c_str());
      }
    }
    const bool stale = watchdog_.anyStale() || wall_watchdog_.anyStale();
    if (stale != stopped_for_safety_.exchange(stale)) {
      if (stale) {
        commandStop();
      } else {
        sendLocomotor();
      }
    } else if (stale) {
      commandStop();  // held: a drive with a command timeout needs no more, others do
    }
  }

  // --- missions ----------------------------------------------------------------------
  void onMissionText(const std_msgs::String& m) {
    ++topic_missions_;
    submit("mission " + std::to_string(topic_missions_), m.data, "mission", false, false);
  }

  void onNetworkText(const std_msgs::String& m) {
    ++topic_networks_;
    submit("", m.data, "network " + std::to_string(topic_networks_), false, false, true);
  }

  MissionReport submit(const std::string& name, const std::string& text, const std::string& file,
                       bool keep_pseudo, bool from_action, bool network = false) {
    // An action goal whose mission this replaces ends (onMission sees its
    // mission preempted).
    const MissionReport r =
        network ? exec_->submitNetwork(name, text, file) : exec_->submit(name, text, file, keep_pseudo);
    if (r.state == MissionState::Rejected) return r;
    if (from_action) action_mission_ = r.mission_id;
    refreshMirrors();
    return r;
  }

  void onGoal() {
    // Accepting a new goal preempts the current one (SimpleActionServer);
    // its mission is then replaced, or, if the new one does not compile,
    // goes on without a goal.
    action_mission_ = 0;
    auto goal = action_.acceptNewGoal();
    if (!goal) return;
    const std::string name = goal->name.empty() ? "goal" : goal->name;
    const MissionReport r = submit(name, goal->text, goal->file, goal->keep_pseudo_behaviours, true);
    if (r.state == MissionState::Rejected) {
      sstar_msgs::ExecuteMissionResult res;
      res.outcome = sstar_msgs::MissionStatus::REJECTED;
      res.status = statusMsg(r);
      action_.setAborted(res, "the mission does not compile");
    }
  }

  void onPreempt() {
    exec_->cancel(MissionState::Preempted, "cancelled by the action client");
    exec_->poll();
  }

  void onMission(const MissionReport& r) {
    mission_status_pub_.publish(statusMsg(r));
    last_status_ = r;
    if (r.mission_id == action_mission_ && action_.isActive() && sstar::mission::finished(r.state) &&
        r.state != MissionState::Rejected) {
      sstar_msgs::ExecuteMissionResult res;
      res.outcome = static_cast<uint8_t>(r.state);
      res.status = statusMsg(r);
      res.duration = sstar::toSeconds(r.ended - r.started);
      for (const auto& e : exec_->missionExceptions()) res.exceptions.push_back(toMsg(e));
      if (r.state == MissionState::Succeeded) {
        action_.setSucceeded(res);
      } else if (r.state == MissionState::Preempted && action_.isPreemptRequested()) {
        action_.setPreempted(res);
      } else {
        action_.setAborted(res, r.message);
      }
      action_mission_ = 0;
    }
    markers_dirty_ = true;
  }

  void poll() {
    if (g_shutdown_requested) {
      shutdownSafely();
      ros::shutdown();
      return;
    }
    exec_->poll();
  }

  void publishStatus(bool force) {
    const MissionReport r = exec_->report();
    const bool changed = force || r.mission_id != last_status_.mission_id ||
                         r.state != last_status_.state ||
                         r.instances_ended != last_status_.instances_ended ||
                         r.running != last_status_.running || r.exceptions != last_status_.exceptions;
    if (!changed) return;
    last_status_ = r;
    mission_status_pub_.publish(statusMsg(r));
    if (action_.isActive() && r.mission_id == action_mission_) {
      sstar_msgs::ExecuteMissionFeedback fb;
      fb.progress = static_cast<float>(r.progress());
      fb.running = r.running;
      fb.exceptions = static_cast<uint32_t>(r.exceptions);
      fb.status = statusMsg(r);
      action_.publishFeedback(fb);
    }
    markers_dirty_ = true;
  }

  /// The status message of `r` now, with the trace's last seq so far.
  sstar_msgs::MissionStatus statusMsg(const MissionReport& r) const {
    return toMsg(r, toRos(clock_->now()), trace_seq_);
  }

  // --- trace, exceptions, mirrors --------------------------------------------------
  void onTransition(const sstar::TraceRecord& r) {
    sstar_msgs::TraceEvent e;
    e.seq = ++trace_seq_;
    e.stamp = toRos(r.time);
    e.instance = r.instance;
    e.from_state = static_cast<uint8_t>(r.from);
    e.to_state = static_cast<uint8_t>(r.to);
    e.inhibitions = r.inhibitions;
    trace_pub_.publish(e);
    // Published now: a finished mission's instances leave the network
    // right after their last transitions are delivered.
    auto pub = status_pubs_.find(r.instance);
    if (pub != status_pubs_.end()) {
      if (const auto* inst = exec_->network().instance(r.instance))
        pub->second.publish(toMsg(*inst, inst->statusRepresentation().version()));
    }
    dirty_status_.insert(r.instance);
  }

  void onException(const sstar::ExceptionRecord& r) {
    exceptions_pub_.publish(toMsg(r));
    // Marked where the rover was.
    const robot::Pose2D p = exec_->robot().pose->get();
    exception_marks_.push_back({p.x, p.y, r.source + ": " + r.what});
    if (exception_marks_.size() > 50) exception_marks_.erase(exception_marks_.begin());
    markers_dirty_ = true;
  }

  struct Mirror {
    std::shared_ptr<sstar::Representation> rep;
    std::shared_ptr<std::atomic<bool>> dirty;
    std::shared_ptr<sstar::Watcher> watcher;
    ros::Publisher pub;
  };

  /// Publishers for every representation and instance of the network now
  /// (after a mission changed); those of a removed mission go.
  void refreshMirrors() {
    std::map<std::string, Mirror> next;
    for (auto& rep : exec_->network().representations()) {
      auto old = mirrors_.find(rep->name());
      if (old != mirrors_.end() && old->second.rep == rep) {
        next.emplace(rep->name(), std::move(old->second));
        mirrors_.erase(old);
        continue;
      }
      Mirror m;
      m.rep = rep;
      m.dirty = std::make_shared<std::atomic<bool>>(true);
      m.watcher = std::make_shared<DirtyWatcher>(m.dirty);
      rep->addWatcher(m.watcher);
      m.pub = nh_.advertise<sstar_msgs::RepresentationState>("representations/" + rosName(rep->name()), 1, true);
      next.emplace(rep->name(), std::move(m));
    }
    for (auto& [name, m] : mirrors_) m.rep->removeWatcher(m.watcher.get());
    mirrors_ = std::move(next);

    std::map<std::string, ros::Publisher> pubs;
    for (auto* inst : exec_->network().instances()) {
      auto old = status_pubs_.find(inst->id());
      if (old != status_pubs_.end()) {
        pubs.emplace(inst->id(), old->second);
      } else if (pubs.size() < kMaxStatusTopics) {
        pubs.emplace(inst->id(),
                     nh_.advertise<sstar_msgs::BehaviourStatus>("status/" + rosName(inst->id()), 1, true));
      }
      dirty_status_.insert(inst->id());
    }
    status_pubs_ = std::move(pubs);
  }

  void flush() {
    publishStatus(false);
    for (auto& [name, m] : mirrors_) {
      if (!m.dirty->exchange(false)) continue;
      sstar_msgs::RepresentationState s;
      sstar::RepresentationMeta meta;
      for (auto& [f, v] : m.rep->fields(&meta)) s.fields.push_back(toField(f, v));
      s.name = name;
      s.type = m.rep->type();
      s.version = meta.version;
      s.stamp = toRos(meta.stamp);
      s.writer = meta.writer;
      m.pub.publish(s);
    }
    if (!dirty_status_.empty()) {
      sstar_msgs::BehaviourStatusArray all;
      all.header.stamp = toRos(clock_->now());
      for (auto* inst : exec_->network().instances()) {
        all.statuses.push_back(toMsg(*inst, inst->statusRepresentation().version()));
      }
      network_state_pub_.publish(all);
      dirty_status_.clear();
      markers_dirty_ = true;
    }
    if (markers_dirty_) publishMarkers();
    publishMap();
    publishPanorama();
  }

  /// The occupancy grid, when it changed, at most ~map/rate times a second
  /// of ROS time; in the odometry frame (docs/executive.md).
  void publishMap() {
    if (!map_pub_ || !map_dirty_->load()) return;
    const sstar::Time now = clock_->now();
    const sstar::Duration period = sstar::seconds(1.0 / map_rate_);
    // (Time that went backwards, a bag looping, publishes at once.)
    if (map_published_ && now >= last_map_ && now - last_map_ < period) return;
    map_dirty_->store(false);  // before the read: a write after it marks it again
    nav_msgs::OccupancyGrid g;
    {
      // One read lock: the cells, the geometry and the stamp of one version.
      auto m = exec_->map()->read();
      if (!m->grid) return;
      const sstar::vision::OccupancyGrid& grid = *m->grid;
      g.info.resolution = static_cast<float>(grid.resolution());
      g.info.width = static_cast<uint32_t>(grid.width());
      g.info.height = static_cast<uint32_t>(grid.height());
      g.info.origin.position.x = grid.originX();
      g.info.origin.position.y = grid.originY();
      g.info.origin.orientation.w = 1;
      g.data = grid.data();
      g.header.stamp = m->stamp > 0 ? ros::Time(m->stamp) : toRos(now);
    }
    g.header.frame_id = odom_frame_;
    g.info.map_load_time = g.header.stamp;
    map_pub_.publish(g);
    map_metadata_pub_.publish(g.info);
    map_published_ = true;
    last_map_ = now;
  }

  /// The panorama's image, when a new one was assembled (rgb8; columns
  /// along the odometry frame's yaw, docs/executive.md).
  void publishPanorama() {
    if (!panorama_dirty_->exchange(false)) return;
    std::shared_ptr<const robot::Image> image;
    double stamp = 0;
    {
      auto p = exec_->landmarks().panorama->read();
      image = p->image;
      stamp = p->stamp;
    }
    if (!image || image->data.empty() || image == last_panorama_) return;
    last_panorama_ = image;  // images are immutable once shared: the same pointer, the same pixels
    sensor_msgs::Image msg;
    msg.header.stamp = stamp > 0 ? ros::Time(stamp) : toRos(clock_->now());
    msg.header.frame_id = odom_frame_;
    msg.width = image->width;
    msg.height = image->height;
    msg.encoding = image->encoding;
    msg.is_bigendian = 0;
    msg.step = image->step;
    msg.data = image->data;
    panorama_pub_.publish(msg);
  }

  void publishMarkers() {
    markers_dirty_ = false;
    visualization_msgs::MarkerArray a;
    visualization_msgs::Marker clear;
    // rviz passes every marker through its tf filter, DELETEALL included:
    // one without a frame would be dropped.
    clear.header.frame_id = base_frame_;
    clear.action = visualization_msgs::Marker::DELETEALL;
    a.markers.push_back(clear);
    const MissionReport r = exec_->report();
    std::string text = r.name.empty() ? "no mission" : r.name + ": " + sstar::mission::missionStateName(r.state);
    for (const auto& w : r.whiles) text += "\nwhile " + w;
    for (const auto& id : r.running) text += "\n" + id;
    for (auto* inst : exec_->supporting()) {
      if (inst->state() == sstar::BehaviourState::Running) text += "\n" + inst->id();
    }
    visualization_msgs::Marker m;
    m.header.frame_id = base_frame_;
    m.header.stamp = ros::Time(0);
    m.ns = "running";
    m.id = 0;
    m.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    m.pose.position.z = 1.2;
    m.pose.orientation.w = 1;
    m.scale.z = 0.15;
    m.color.r = m.color.g = m.color.b = m.color.a = 1.0;
    m.text = text;
    a.markers.push_back(m);
    int id = 0;
    for (const auto& e : exception_marks_) {
      visualization_msgs::Marker s;
      s.header.frame_id = odom_frame_;
      s.ns = "exceptions";
      s.id = id++;
      s.type = visualization_msgs::Marker::SPHERE;
      s.pose.position.x = e.x;
      s.pose.position.y = e.y;
      s.pose.position.z = 0.1;
      s.pose.orientation.w = 1;
      s.scale.x = s.scale.y = s.scale.z = 0.15;
      s.color.r = 1.0;
      s.color.a = 0.8;
      a.markers.push_back(s);
      visualization_msgs::Marker t = s;
      t.ns = "exception_text";
      t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      t.pose.position.z = 0.35;
      t.scale.x = t.scale.y = 0;
      t.scale.z = 0.1;
      t.color.g = 0.6;
      t.text = e.text;
      a.markers.push_back(t);
    }
    markers_pub_.publish(a);
  }

  static constexpr size_t kMaxStatusTopics = 1000;

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  actionlib::SimpleActionServer<sstar_msgs::ExecuteMissionAction> action_;
  std::shared_ptr<sstar::Clock> clock_;
  std::shared_ptr<sstar::ManualClock> sim_clock_;  ///< clock_, under use_sim_time
  std::ofstream trace_file_;
  std::string base_frame_, odom_frame_;
  std::unique_ptr<Executive> exec_;
  bool live_ = false;  ///< exec_ is built and not being destroyed

  ros::Subscriber clock_sub_, mission_sub_, network_sub_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer start_timer_, poll_timer_, flush_timer_, watchdog_timer_;
  std::vector<ros::Timer> timers_;
  ros::Publisher mission_status_pub_, exceptions_pub_, trace_pub_, network_state_pub_, markers_pub_;
  ros::Publisher map_pub_, map_metadata_pub_, panorama_pub_;
  std::shared_ptr<std::atomic<bool>> map_dirty_ = std::make_shared<std::atomic<bool>>(true);
  std::shared_ptr<std::atomic<bool>> panorama_dirty_ = std::make_shared<std::atomic<bool>>(true);
  std::shared_ptr<sstar::Watcher> map_watcher_, panorama_watcher_;
  double map_rate_ = 1.0;  ///< Hz of ROS time, at most
  bool map_published_ = false;
  sstar::Time last_map_{0};
  std::shared_ptr<const robot::Image> last_panorama_;

  static bool isStale(const sstar::mission::SensorWatchdog& w, const std::string& name) {
    for (const auto& n : w.staleSensors()) {
      if (n == name) return true;
    }
    return false;
  }

  sstar::mission::SensorWatchdog watchdog_, wall_watchdog_;
  double wall_stale_after_ = 3.0;
  std::map<std::string, std::vector<std::string>> sensor_topics_;
  std::map<std::string, std::vector<ros::Subscriber>> sensor_subs_;  ///< each sensor's subscriptions
  std::vector<robot::RangeReading> ranges_;
  /// A range finder's pose in the base frame (from tf, looked up once).
  struct Mount {
    double yaw = 0, x = 0, y = 0;
  };
  std::map<std::string, Mount> mounts_;
  sensor_msgs::CameraInfo info_[2];
  std::shared_ptr<robot::Image> pending_[2];
  ros::Time pending_stamp_[2];

  std::vector<LocomotorOut> locomotor_out_;
  std::vector<ros::Publisher> mast_pubs_;
  std::shared_ptr<sstar::Watcher> locomotor_watcher_, mast_watcher_;
  std::mutex send_lock_;
  uint32_t command_id_ = 0x80000000u;  ///< the node's own command ids (behaviours' tasks count from 1)
  std::vector<ros::Publisher> task_pubs_;
  std::map<std::string, ros::Publisher> command_pubs_;
  std::shared_ptr<sstar::Watcher> task_watcher_;
  bool task_running_ = false;  ///< guarded by send_lock_: a distance/angle task owns the wheels
  uint32_t running_task_id_ = 0;
  std::atomic<bool> stopped_for_safety_{false};

  std::map<std::string, Mirror> mirrors_;
  std::map<std::string, ros::Publisher> status_pubs_;
  std::set<std::string> dirty_status_;
  struct Mark {
    double x, y;
    std::string text;
  };
  std::vector<Mark> exception_marks_;
  bool markers_dirty_ = true;
  uint64_t trace_seq_ = 0;
  uint64_t topic_missions_ = 0;
  uint64_t topic_networks_ = 0;
  uint64_t action_mission_ = 0;
  MissionReport last_status_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "executive", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh, pnh("~");
  ros::XMLRPCManager::instance()->unbind("shutdown");
  ros::XMLRPCManager::instance()->bind("shutdown", onShutdownRequest);
  try {
    ExecutiveNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("executive: %s", e.what());
    return 1;
  }
  return 0;
}
