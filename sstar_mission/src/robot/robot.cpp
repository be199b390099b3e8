#include "sstar_mission/robot.h"

#include <cmath>

namespace sstar {

using namespace robot;

FieldTable<Velocity> RepresentationTraits<Velocity>::fields() {
  return FieldTable<Velocity>().add("speed", &Velocity::speed).add("turn_rate", &Velocity::turn_rate);
}

FieldTable<Contact> RepresentationTraits<Contact>::fields() {
  return FieldTable<Contact>()
      .add("contact", &Contact::contact)
      .add("bumps", &Contact::bumps)
      .add("pressed", [](const Contact& c) {
        std::string s;
        for (const auto& p : c.pressed) s += (s.empty() ? "" : ",") + p;
        return Value(s);
      });
}

FieldTable<Proximity> RepresentationTraits<Proximity>::fields() {
  return FieldTable<Proximity>()
      .add("min_range", &Proximity::min_range)
      .add("min_bearing", &Proximity::min_bearing)
      .add("sensors", [](const Proximity& p) { return Value(static_cast<int64_t>(p.readings.size())); });
}

FieldTable<Pose2D> RepresentationTraits<Pose2D>::fields() {
  return FieldTable<Pose2D>()
      .add("x", &Pose2D::x)
      .add("y", &Pose2D::y)
      .add("theta", &Pose2D::theta)
      .add("speed", &Pose2D::speed)
      .add("turn_rate", &Pose2D::turn_rate);
}

FieldTable<MastTarget> RepresentationTraits<MastTarget>::fields() {
  return FieldTable<MastTarget>()
      .add("height", &MastTarget::height)
      .add("roll", &MastTarget::roll)
      .add("pitch", &MastTarget::pitch)
      .add("yaw", &MastTarget::yaw);
}

FieldTable<MastState> RepresentationTraits<MastState>::fields() {
  return FieldTable<MastState>()
      .add("height", &MastState::height)
      .add("roll", &MastState::roll)
      .add("pitch", &MastState::pitch)
      .add("yaw", &MastState::yaw)
      .add("busy", &MastState::busy);
}

FieldTable<StereoFrame> RepresentationTraits<StereoFrame>::fields() {
  // Metadata only: the pixels stay out of predicates and mirrors.
  return FieldTable<StereoFrame>()
      .add("frame", &StereoFrame::frame)
      .add("stamp", &StereoFrame::stamp)
      .add("width", &StereoFrame::width)
      .add("height", &StereoFrame::height)
      .add("fx", &StereoFrame::fx)
      .add("baseline", &StereoFrame::baseline);
}

FieldTable<LocomotorTask> RepresentationTraits<LocomotorTask>::fields() {
  return FieldTable<LocomotorTask>()
      .add("mode", [](const LocomotorTask& t) { return Value(static_cast<int64_t>(t.mode)); })
      .add("distance", &LocomotorTask::distance)
      .add("angle", &LocomotorTask::angle)
      .add("speed", &LocomotorTask::speed)
      .add("id", &LocomotorTask::id);
}

FieldTable<LocomotorState> RepresentationTraits<LocomotorState>::fields() {
  return FieldTable<LocomotorState>()
      .add("command_id", &LocomotorState::command_id)
      .add("busy", &LocomotorState::busy)
      .add("state", [](const LocomotorState& s) { return Value(static_cast<int64_t>(s.state)); })
      .add("time_left", &LocomotorState::time_left);
}

namespace robot {

double Proximity::nearestWithin(double bearing, double half_width) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : readings) {
    double d = std::remainder(r.bearing - bearing, 2 * M_PI);
    if (std::abs(d) <= half_width && r.range < best) best = r.range;
  }
  return best;
}

RobotRepresentations addRobotRepresentations(Network& net) {
  RobotRepresentations r;
  r.locomotor = net.addFusing<Velocity>(kLocomotor);
  r.collision = net.add<Contact>(kCollisionSensor);
  r.proximity = net.add<Proximity>(kProximitySensor);
  r.pose = net.add<Pose2D>(kPose);
  r.mast = net.add<MastTarget>(kCameraMast);
  r.mast_state = net.add<MastState>(kMastState);
  r.stereo = net.add<StereoFrame>(kStereoCameraImage);
  r.task = net.add<LocomotorTask>(kLocomotorTask);
  r.task_state = net.add<LocomotorState>(kLocomotorState);
  return r;
}

void addRobotToCatalog(mission::Catalog& catalog) {
  using mission::FieldInfo;
  using mission::RepresentationInfo;
  using mission::RepresentationRole;
  using mission::SymbolInfo;
  auto rep = [&](const char* name, const char* type, RepresentationRole role, const char* what,
                 std::vector<FieldInfo> fields) {
    RepresentationInfo info;
    info.name = name;
    info.type = type;
    info.role = role;
    info.description = what;
    info.fields = std::move(fields);
    catalog.addRepresentation(std::move(info));
  };
  rep(kLocomotor, "Locomotor", RepresentationRole::Actuator,
      "The wheels: forward speed and turn rate, the sum of every driving behaviour's contribution",
      {{"speed", "double", "m/s", "Commanded forward speed"},
       {"turn_rate", "double", "rad/s", "Commanded turn rate, counter-clockwise"}});
  rep(kCameraMast, "CameraMast", RepresentationRole::Actuator,
      "The mast's commanded pose",
      {{"height", "double", "m", "Mast extension (0 = lowered)"},
       {"roll", "double", "rad", ""},
       {"pitch", "double", "rad", "Positive = looking down"},
       {"yaw", "double", "rad", "Positive = counter-clockwise"}});
  rep(kCollisionSensor, "CollisionSensor", RepresentationRole::Sensor, "The bumpers",
      {{"contact", "bool", "", "True while a bumper is pressed"},
       {"bumps", "int", "", "Presses so far"},
       {"pressed", "string", "", "The pressed bumpers, comma-separated"}});
  rep(kProximitySensor, "Proximity", RepresentationRole::Sensor, "The sonar ring",
      {{"min_range", "double", "m", "Distance to the nearest obstacle (+inf: none in range)"},
       {"min_bearing", "double", "rad", "Direction of the nearest obstacle"},
       {"sensors", "int", "", "Range finders reporting"}});
  rep(kPose, "Pose", RepresentationRole::Sensor, "The rover's pose from odometry",
      {{"x", "double", "m", ""},
       {"y", "double", "m", ""},
       {"theta", "double", "rad", ""},
       {"speed", "double", "m/s", "Measured forward speed"},
       {"turn_rate", "double", "rad/s", "Measured turn rate"}});
  rep(kMastState, "MastState", RepresentationRole::Sensor, "The mast's measured pose",
      {{"height", "double", "m", ""},
       {"roll", "double", "rad", ""},
       {"pitch", "double", "rad", ""},
       {"yaw", "double", "rad", ""},
       {"busy", "bool", "", "Moving to a commanded target"}});
  rep(kStereoCameraImage, "StereoCameraImage", RepresentationRole::Sensor,
      "The latest stereo pair of the mast camera (metadata; the pixels are not mirrored)",
      {{"frame", "int", "", "Pairs received so far"},
       {"stamp", "double", "s", "Capture time"},
       {"width", "int", "", ""},
       {"height", "int", "", ""},
       {"fx", "double", "", "Focal length, pixels"},
       {"baseline", "double", "m", "Stereo baseline"}});

  rep(kLocomotorTask, "LocomotorTask", RepresentationRole::Actuator,
      "A distance or angle for the robot's own locomotor controller",
      {{"mode", "int", "", "0 none, 1 stop, 2 distance, 3 angle"},
       {"distance", "double", "m", ""},
       {"angle", "double", "rad", ""},
       {"speed", "double", "", "Speed or turn-rate limit (0 = the robot's default)"},
       {"id", "int", "", "Command id"}});
  rep(kLocomotorState, "LocomotorState", RepresentationRole::Sensor,
      "The locomotor controller's report on its current or last command",
      {{"command_id", "int", "", ""},
       {"busy", "bool", "", ""},
       {"state", "int", "", "0 idle, 1 running, 2 succeeded, 3 aborted, 4 refused"},
       {"time_left", "double", "s", ""}});

  SymbolInfo min_proximity;
  min_proximity.name = "MIN_PROXIMITY";
  min_proximity.kind = SymbolInfo::Kind::Field;
  min_proximity.representation = kProximitySensor;
  min_proximity.field = "min_range";
  min_proximity.unit = "cm";
  min_proximity.description =
      "Distance to the nearest obstacle; bare numbers compared with it are in cm (5.5.5)";
  catalog.addSymbol(min_proximity);
  SymbolInfo speed;
  speed.name = "speed";
  speed.kind = SymbolInfo::Kind::Field;
  speed.representation = kLocomotor;
  speed.field = "speed";
  speed.unit = "m/s";
  speed.description = "The commanded forward speed (3.1.5's `ensure (speed == 0)`)";
  catalog.addSymbol(speed);
}

}  // namespace robot
}  // namespace sstar
