// The standard behaviours of the robot (docs/executive.md lists them with
// their manifests). Every driving behaviour contributes to the fusing
// Locomotor, so the runtime takes its contribution back when it ends or is
// inhibited (a reflex that inhibits it takes over the wheels, and the rover
// stops when nothing drives it).
#include <atomic>
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "behaviour_util.h"
#include "sstar_mission/robot.h"

namespace sstar::robot {
namespace {

using namespace behaviour_util;
SlotSpec locomotorOut() { return SlotSpec{"locomotor", "Locomotor", kLocomotor, false, ""}; }
SlotSpec mastOut() { return SlotSpec{"mast", "CameraMast", kCameraMast, false, ""}; }

/// A move closed-loop on odometry: the parameters `amount` (how far) and
/// `rate` (how fast) in that order, the pose as the trigger, the locomotor
/// as the output; it inhibits Wander.
BehaviourManifest odometryMove(const char* name, const char* what, ParamSpec amount,
                               ParamSpec rate) {
  BehaviourManifest m;
  m.name = name;
  m.description = what;
  m.inputs = {numberSlot(amount.slot.c_str()), numberSlot(rate.slot.c_str()),
              slot("pose", "Pose", kPose, true, "Odometry")};
  m.outputs = {locomotorOut()};
  m.params = {std::move(amount), std::move(rate)};
  m.incompatible = {"Wander"};
  m.period = seconds(0.1);
  m.duration_estimate = seconds(10);
  return m;
}

/// The rate towards a goal `left` away (in the goal's direction, `sign`):
/// at most `limit`, slowing down over the last stretch (`gain` per unit
/// left, so that the end is not overshot), never below `floor`.
double approach(double sign, double left, double limit, double gain, double floor) {
  const double r = std::max(floor, std::min(std::abs(limit), gain * left));
  return sign < 0 ? -r : r;
}

/// Drives straight for a distance (negative = backwards), closed-loop on the
/// odometry pose: ends when the rover is that far from where it started.
class MoveForward final : public PureBehaviour {
 public:
  enum In { kDistance, kSpeed, kPoseIn };
  enum Out { kLocomotorOut };
  static BehaviourManifest manifest() {
    return odometryMove("MoveForward",
                        "Drive straight for a distance (negative = backwards), on odometry",
                        numberParam("distance", "m", 1.0, "How far"),
                        numberParam("speed", "m/s", 0.3, "The cruise speed"));
  }
  explicit MoveForward(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);
    const double goal = ctx.number(kDistance);
    if (ctx.firstCycle()) {
      x0_ = pose.x;
      y0_ = pose.y;
    }
    const double travelled = std::hypot(pose.x - x0_, pose.y - y0_);
    const double left = std::abs(goal) - travelled;
    if (left <= 0.005) return CycleResult::Succeeded;  // the runtime retracts the drive
    ctx.contribute(kLocomotorOut,
                   Velocity{approach(goal, left, ctx.number(kSpeed), 1.5, 0.03), 0.0});
    return CycleResult::Continue;
  }

 private:
  double x0_ = 0, y0_ = 0;
};

/// Turns in place by an angle (positive = counter-clockwise), on odometry.
class Turn final : public PureBehaviour {
 public:
  enum In { kAngle, kRate, kPoseIn };
  enum Out { kLocomotorOut };
  static BehaviourManifest manifest() {
    return odometryMove("Turn",
                        "Turn in place by an angle (positive = counter-clockwise), on odometry",
                        numberParam("angle", "deg", 90.0, "How far to turn"),
                        numberParam("rate", "deg/s", 35.0, "The turn rate"));
  }
  explicit Turn(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);
    const double goal = ctx.number(kAngle);
    if (ctx.firstCycle()) {
      last_ = pose.theta;
      turned_ = 0;
    }
    // Unwrapped: the heading crosses +-pi on the way round.
    turned_ += std::remainder(pose.theta - last_, 2 * M_PI);
    last_ = pose.theta;
    const double left = std::abs(goal) - std::abs(turned_);
    if (left <= 0.5 * kDeg) return CycleResult::Succeeded;
    ctx.contribute(kLocomotorOut,
                   Velocity{0.0, approach(goal, left, ctx.number(kRate), 2.0, 2 * kDeg)});
    return CycleResult::Continue;
  }

 private:
  double last_ = 0, turned_ = 0;
};

/// A distance or an angle done by the robot's own locomotor controller
/// (LocomotorTask, sent blocking by the executive). Ends when the controller
/// reports this command done; fails when it aborts or refuses it or another
/// command replaces it (a reflex driving by velocity stops it). A command the
/// controller never acknowledges (lost before the robot listened) is sent
/// again, up to three times. Stopped, it commands a stop.
class LocomotorMove : public PureBehaviour {
 public:
  enum In { kAmount, kLimit, kStateIn };
  enum Out { kTaskOut };
  static BehaviourManifest base(const char* name, const char* what, ParamSpec amount,
                                ParamSpec limit) {
    BehaviourManifest m;
    m.name = name;
    m.description = what;
    m.inputs = {numberSlot(amount.slot.c_str()), numberSlot(limit.slot.c_str()),
                slot("state", "LocomotorState", kLocomotorState, true,
                      "The controller's report")};
    m.outputs = {SlotSpec{"task", "LocomotorTask", kLocomotorTask, false, ""}};
    m.params = {std::move(amount), std::move(limit)};
    m.incompatible = {"Wander", "MoveForward", "Turn"};
    m.period = seconds(0.1);
    m.duration_estimate = seconds(10);
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) {
      static std::atomic<uint32_t> next_id{1};
      id_ = next_id.fetch_add(1);
      send(ctx);
      return CycleResult::Continue;
    }
    const LocomotorState state = ctx.get<LocomotorState>(kStateIn);
    if (state.known && state.command_id == id_) {
      seen_ = true;
      if (state.state == LocomotorState::kSucceeded && !state.busy) return CycleResult::Succeeded;
      if (state.state == LocomotorState::kAborted || state.state == LocomotorState::kRefused)
        return fail(ctx, state.state == LocomotorState::kAborted ? "the locomotor aborted it"
                                                                  : "the locomotor refused it");
      return CycleResult::Continue;
    }
    if (seen_) return fail(ctx, "another locomotor command replaced it");
    if (ctx.now() - sent_ < seconds(1.0)) return CycleResult::Continue;
    if (++resent_ > 3) return fail(ctx, "the locomotor did not answer 4 commands");
    send(ctx);
    return CycleResult::Continue;
  }
  void onEnd(CycleContext& ctx, EndReason reason) override {
    if (reason != EndReason::Stopped) return;
    LocomotorTask stop;
    stop.mode = LocomotorTask::kStop;
    stop.id = id_;
    ctx.set(kTaskOut, stop);
  }

 protected:
  virtual void fill(LocomotorTask& task, double amount) const = 0;

 private:
  void send(CycleContext& ctx) {
    LocomotorTask t;
    fill(t, ctx.number(kAmount));
    t.speed = std::abs(ctx.number(kLimit));
    t.id = id_;
    ctx.set(kTaskOut, t);
    sent_ = ctx.now();
  }
  CycleResult fail(CycleContext& ctx, const std::string& why) {
    // Why, beside the runtime's own behaviour-failed record.
    ctx.raise(ExceptionKind::RuntimeError, ctx.instanceId() + ": " + why);
    return CycleResult::Failed;
  }
  uint32_t id_ = 0;
  Time sent_{0};
  int resent_ = 0;
  bool seen_ = false;
};

class DriveDistance final : public LocomotorMove {
 public:
  static BehaviourManifest manifest() {
    return base("DriveDistance",
                "Drive straight for a distance with the robot's own controller (negative = back)",
                numberParam("distance", "m", 1.0, "How far"),
                numberParam("speed", "m/s", 0.0, "The speed limit (0 = the robot's default)"));
  }
  explicit DriveDistance(const InstanceConfig&) {}
  void fill(LocomotorTask& t, double amount) const override {
    t.mode = LocomotorTask::kDistance;
    t.distance = amount;
  }
};

class TurnAngle final : public LocomotorMove {
 public:
  static BehaviourManifest manifest() {
    return base("TurnAngle",
                "Turn in place by an angle with the robot's own controller (positive = left)",
                numberParam("angle", "deg", 90.0, "How far"),
                numberParam("rate", "deg/s", 0.0, "The turn-rate limit (0 = the robot's default)"));
  }
  explicit TurnAngle(const InstanceConfig&) {}
  void fill(LocomotorTask& t, double amount) const override {
    t.mode = LocomotorTask::kAngle;
    t.angle = amount;
  }
};

/// Does nothing for a while: ends once the time has passed.
class Wait final : public PureBehaviour {
 public:
  enum In { kDuration };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Wait";
    m.description = "Wait for a time";
    m.inputs = {numberSlot("duration")};
    m.params = {numberParam("duration", "s", 1.0, "How long")};
    m.period = seconds(0.05);
    return m;
  }
  explicit Wait(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) start_ = ctx.now();
    return ctx.now() - start_ >= seconds(ctx.number(kDuration)) ? CycleResult::Succeeded
                                                                : CycleResult::Continue;
  }

 private:
  Time start_{0};
};

/// Holds the rover still: drives the locomotor's base to zero and inhibits
/// whatever else drives, until stopped (a while block's `ensure (speed ==
/// 0)` companion, or the end of a `during`).
class StandStill final : public PureBehaviour {
 public:
  enum Out { kLocomotorOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "StandStill";
    m.description = "Keep the rover still, inhibiting the other driving behaviours";
    m.outputs = {locomotorOut()};
    m.incompatible = {"Wander", "MoveForward", "Turn", "DriveDistance", "TurnAngle"};
    m.termination = Termination::Continuous;
    return m;
  }
  explicit StandStill(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    ctx.contribute(kLocomotorOut, Velocity{});
    return CycleResult::Continue;
  }
};

/// The mast behaviours: command a target, end when the mast has reached it
/// (or has stopped short of it, when a joint limit clamped the command).
class MastMove : public PureBehaviour {
 public:
  enum In { kStateIn };
  enum Out { kMastOut };
  static BehaviourManifest base(const char* name, const char* what) {
    BehaviourManifest m;
    m.name = name;
    m.description = what;
    m.inputs = {slot("state", "MastState", kMastState, true, "The mast's measured pose")};
    m.outputs = {mastOut()};
    m.period = seconds(0.1);
    m.duration_estimate = seconds(5);
    return m;
  }
  CycleResult cycle(CycleContext& ctx) override {
    const MastState state = ctx.get<MastState>(kStateIn);
    if (ctx.firstCycle()) {
      // From the last commanded pose, so that turns add up exactly.
      auto mast = ctx.write<MastTarget>(kMastOut);
      target(ctx, *mast, state);
      goal_ = *mast;
      sent_ = ctx.now();
      start_ = state;
      return CycleResult::Continue;
    }
    if (state.known && !state.busy && distance(state, goal_) < kTolerance)
      return CycleResult::Succeeded;
    // Idle again after the command, short of the goal: a joint limit clamped
    // it if the mast moved; if it did not move, the command was lost (sent
    // before the robot listened) or refused: sent again, a few times.
    const bool fresh = ctx.input(kStateIn).meta().stamp > sent_ + seconds(0.5);
    if (!state.known || state.busy || !fresh) return CycleResult::Continue;
    if (distance(state, start_) >= kTolerance) return CycleResult::Succeeded;
    if (ctx.now() - sent_ < seconds(1.0)) return CycleResult::Continue;
    if (++resent_ > kResends) {
      // Why, beside the runtime's own behaviour-failed record.
      ctx.raise(ExceptionKind::RuntimeError,
                "the mast did not move after " + std::to_string(kResends + 1) + " commands");
      return CycleResult::Failed;
    }
    ctx.set(kMastOut, goal_);
    sent_ = ctx.now();
    return CycleResult::Continue;
  }

 protected:
  static constexpr double kTolerance = 0.01;  // m or rad
  static constexpr int kResends = 3;
  /// The largest difference of any joint (yaw across +-pi).
  template <class A, class B>
  static double distance(const A& a, const B& b) {
    return std::max({std::abs(a.height - b.height),
                     std::abs(std::remainder(a.yaw - b.yaw, 2 * M_PI)),
                     std::abs(a.pitch - b.pitch), std::abs(a.roll - b.roll)});
  }
  virtual void target(CycleContext& ctx, MastTarget& mast, const MastState& state) = 0;
  MastTarget goal_;
  MastState start_;
  Time sent_{0};
  int resent_ = 0;
};

class RaiseMast final : public MastMove {
 public:
  enum In { kStateIn, kHeight };
  static BehaviourManifest manifest() {
    BehaviourManifest m = base("RaiseMast", "Extend the mast");
    m.inputs.push_back(numberSlot("height"));
    m.params = {numberParam("height", "m", 0.35, "The height to extend it to")};
    return m;
  }
  explicit RaiseMast(const InstanceConfig&) {}
  void target(CycleContext& ctx, MastTarget& mast, const MastState&) override {
    mast.height = ctx.number(kHeight);
  }
};

class LowerMast final : public MastMove {
 public:
  static BehaviourManifest manifest() { return base("LowerMast", "Retract the mast"); }
  explicit LowerMast(const InstanceConfig&) {}
  void target(CycleContext&, MastTarget& mast, const MastState&) override { mast.height = 0; }
};

class TurnCamera final : public MastMove {
 public:
  enum In { kStateIn, kAngle };
  static BehaviourManifest manifest() {
    BehaviourManifest m =
        base("TurnCamera", "Turn the camera about the mast by an angle (positive = left)");
    m.inputs.push_back(numberSlot("angle"));
    m.params = {numberParam("angle", "deg", 45.0, "How far")};
    m.duration_estimate = seconds(2);
    return m;
  }
  explicit TurnCamera(const InstanceConfig&) {}
  void target(CycleContext& ctx, MastTarget& mast, const MastState&) override {
    mast.yaw = std::remainder(mast.yaw + ctx.number(kAngle), 2 * M_PI);
  }
};

/// Figure 8's reflex: triggered by a bumper press, inhibits whatever drives
/// forward, and clears the obstacle by what the pressed bumpers say (5.5.2:
/// "based on the particular collision sensors that have been activated, a
/// series of evasive motions"): backs away (drives forward if only a rear
/// bumper is pressed), then turns away from a pressed side bumper (a random
/// side and angle otherwise). Still touching something then, it goes round
/// again, up to kRounds times; then it ends. A bumper that stays pressed
/// makes no new trigger, so ending while still touching would leave Wander
/// pushing into what it cannot see (a kerb under the sonar) for good.
class Collide final : public PureBehaviour {
 public:
  enum In { kCollision };
  enum Out { kLocomotorOut };
  static constexpr double kBackSpeed = 0.2;  // m/s
  static constexpr double kBackTime = 0.8;   // s
  static constexpr double kTurnRate = 0.8;   // rad/s
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Collide";
    m.description = "Back away from what the bumper touched and turn away from it";
    m.inputs = {slot("collision", "CollisionSensor", kCollisionSensor, true, "The bumpers")};
    m.outputs = {locomotorOut()};
    m.incompatible = {"Wander", "MoveForward", "Turn", "DriveDistance", "TurnAngle",
                      "GoToTarget", "GotoLandmark"};
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    m.period = seconds(0.05);
    m.duration_estimate = seconds(3);
    return m;
  }
  explicit Collide(const InstanceConfig& cfg) : rng_(std::hash<std::string>()(cfg.id)) {}
  bool relevant(const CycleContext& ctx) override {
    // Only a press matters; letting go does not start it.
    return !ctx.triggered(kCollision) || ctx.get<Contact>(kCollision).contact;
  }
  CycleResult cycle(CycleContext& ctx) override {
    const Contact c = ctx.get<Contact>(kCollision);
    if (ctx.firstCycle()) plan(ctx.now(), c);
    const double t = toSeconds(ctx.now() - start_);
    if (t < kBackTime) {
      ctx.contribute(kLocomotorOut, Velocity{back_, 0.0});
    } else if (t < kBackTime + turn_time_) {
      ctx.contribute(kLocomotorOut, Velocity{0.0, sign_ * kTurnRate});
    } else if (c.contact) {
      // Still touching: again, by what is pressed now, for as long as it
      // takes. A bumper that stays pressed makes no new trigger, so ending
      // now would hand the wheels back to a behaviour that pushes on into
      // what the sonar does not see (a low box, a kerb) for good.
      plan(ctx.now(), c);
      ctx.contribute(kLocomotorOut, Velocity{back_, 0.0});
    } else {
      return CycleResult::Succeeded;
    }
    return CycleResult::Continue;
  }

 private:
  static bool has(const Contact& c, const char* part) {
    return std::any_of(c.pressed.begin(), c.pressed.end(),
                       [&](const std::string& n) { return n.find(part) != std::string::npos; });
  }
  /// One round: which way to back off and to turn, by the pressed bumpers
  /// (by name: "front", "rear", "left", "right"; any other, as a front one).
  void plan(Time now, const Contact& c) {
    start_ = now;
    const bool rear = has(c, "rear");
    const bool ahead = has(c, "front") || !(rear || has(c, "left") || has(c, "right"));
    back_ = rear && !ahead ? kBackSpeed : -kBackSpeed;
    turn_time_ = std::uniform_real_distribution<double>(0.6, 2.0)(rng_);
    const bool random_side = std::bernoulli_distribution(0.5)(rng_);
    const bool left = has(c, "left"), right = has(c, "right");
    sign_ = left != right ? (left ? -1.0 : 1.0) : (random_side ? 1.0 : -1.0);
  }

  std::minstd_rand rng_;
  Time start_{0};
  double back_ = -kBackSpeed, turn_time_ = 1, sign_ = 1;
};

/// The default behaviour: drive forward, veering away from obstacles ahead.
class Wander final : public PureBehaviour {
 public:
  enum In { kProximityIn, kSpeed };
  enum Out { kLocomotorOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Wander";
    m.description = "Drive forward, veering away from obstacles ahead (the default behaviour)";
    m.inputs = {slot("proximity", "Proximity", kProximitySensor, true, "The sonar ring"),
                numberSlot("speed")};
    m.outputs = {locomotorOut()};
    m.params = {numberParam("speed", "m/s", 0.3, "The cruise speed")};
    m.termination = Termination::Continuous;
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    m.period = seconds(0.1);
    return m;
  }
  explicit Wander(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) turning_ = 0;
    const Proximity p = ctx.get<Proximity>(kProximityIn);
    const double speed = ctx.number(kSpeed);
    const double ahead = p.nearestWithin(0, 40 * kDeg);
    const double left = p.nearestWithin(60 * kDeg, 30 * kDeg);
    const double right = p.nearestWithin(-60 * kDeg, 30 * kDeg);
    constexpr double kAvoid = 0.8;   // m
    constexpr double kTooNear = 0.2;  // m
    Velocity v{speed, 0};
    if (ahead < kTooNear) {
      // Too near to turn: a corner of the body may already touch it (a
      // sphere's bulge meets the body above the bumpers), and turning in
      // place into it would hold the rover for good. Back off, slowly and
      // straight, keeping the side it will turn to.
      if (turning_ == 0) turning_ = left >= right ? 1 : -1;
      v.speed = -0.3 * speed;
    } else if (ahead < kAvoid) {
      // Slow down and turn towards the more open side, chosen once and kept
      // until the way ahead is clear: side readings that flicker would
      // otherwise swap the turn every cycle and, stopped in front of an
      // obstacle, the rover would never turn away.
      if (turning_ == 0) turning_ = left >= right ? 1 : -1;
      v.speed = speed * std::max(0.0, (ahead - 0.3) / (kAvoid - 0.3));
      v.turn_rate = 0.8 * turning_;
    } else {
      turning_ = 0;
      if (std::min(left, right) < 0.5 * kAvoid) v.turn_rate = left >= right ? 0.4 : -0.4;
    }
    ctx.contribute(kLocomotorOut, v);
    return CycleResult::Continue;
  }

 private:
  int turning_ = 0;  ///< the side it turns to while something is ahead (+1 left), 0 none
};

}  // namespace

void registerRobotBehaviours(BehaviourRegistry& registry) {
  behaviour_util::registerMissing<MoveForward, Turn, DriveDistance, TurnAngle, Wait, StandStill,
                                  RaiseMast, LowerMast, TurnCamera, Collide, Wander>(registry);
}

}  // namespace sstar::robot
