// The locomotion model (drive.h, docs/simulator.md "Locomotion").
//
// Every step follows the same path: the command's phase gives a target
// (wheel speeds, a set-point, or the next speed of a trapezoidal profile),
// the limits turn it into what the wheels can do this step (propose), and
// the core's collision check says how much of it happened (commit). The
// state kept between steps is what the wheels and the steering actually did,
// so a blocked rover re-accelerates from rest, as a real one would.
#include "sstar_sim/drive.h"

#include <algorithm>
#include <cmath>

namespace sstar::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
// A distance or angle left below this counts as reached. The last profile
// step lands on the target to rounding error (~1e-16 of the distance), so
// this only absorbs rounding; it is far below the 1 cm / 0.5 deg users see.
constexpr double kReached = 1e-9;

bool finite(double v) { return std::isfinite(v); }

double sign(double v) { return v < 0 ? -1.0 : 1.0; }

/// sin(x)/x, accurate near 0.
double sinc(double x) {
  if (std::fabs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

/// The time of a trapezoid from `v` over `d`, with 0 <= v <= vmax and
/// v^2 / (2a) <= d: accelerate (or not), cruise (or not), decelerate.
double trapezoid(double d, double v, double vmax, double a) {
  const double peak = std::sqrt(a * d + v * v / 2);  // speed where the ramps meet
  if (peak <= vmax) return (peak - v) / a + peak / a;
  const double ramps = (2 * vmax * vmax - v * v) / (2 * a);
  return (vmax - v) / a + vmax / a + (d - ramps) / vmax;
}

}  // namespace

// ---------------------------------------------------------------------------
// Planar kinematics.

double normalizeAngle(double a) {
  if (a > -kPi && a <= kPi) return a;  // the common case, without fmod
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, normalizeAngle(a.yaw + b.yaw)};
}

Pose2 arcDelta(double ds, double dyaw) {
  // The chord of an arc of length ds turning dyaw is ds * sinc(dyaw / 2)
  // long and points half-way through the turn; exact for a circle, and a
  // straight line in the limit dyaw -> 0 (no division by the yaw rate).
  const double chord = ds * sinc(dyaw / 2);
  return {chord * std::cos(dyaw / 2), chord * std::sin(dyaw / 2), dyaw};
}

Pose2 integrateTwist(const Pose2& p, double v, double w, double dt) {
  return compose(p, arcDelta(v * dt, w * dt));
}

// ---------------------------------------------------------------------------
// One axis.

double profileVelocity(double remaining, double velocity, double max_velocity,
                       double max_acceleration, double dt) {
  const double adt = max_acceleration * dt;
  const double d = std::fabs(remaining);
  // The last step: land on the target at a speed within the limits and low
  // enough to stop from in the following step.
  const double land = remaining / dt;
  if (d <= std::min(max_velocity, adt) * dt && std::fabs(land - velocity) <= adt) return land;
  // The brake curve: the fastest s such that after s * dt this step, the
  // rest can still be stopped in: s * dt + s^2 / (2a) <= d. Following it
  // never needs more than a * dt of deceleration per step (the discrete
  // stopping distance from s, s^2 / (2a) - s * dt / 2, is shorter than the
  // continuous one). Written without the cancellation of sqrt(..) - dt.
  double s = 2 * d / (std::sqrt(dt * dt + 2 * d / max_acceleration) + dt);
  if (s > max_velocity) s = max_velocity;
  const double want = remaining >= 0 ? s : -s;
  return std::clamp(want, velocity - adt, velocity + adt);
}

double profileTime(double remaining, double velocity, double max_velocity, double max_acceleration,
                   double dt) {
  const double a = max_acceleration;
  double d = remaining, v = velocity, t = 0;
  if (std::fabs(d) <= kReached && std::fabs(v) <= a * dt) return std::fabs(v) > 0 ? dt : 0.0;
  // Reduce to "from 0 <= v <= vmax, with room to stop, over d >= 0" by the
  // phases a moving axis goes through first. Each case is left for good, so
  // three rounds are enough.
  for (int i = 0; i < 3; ++i) {
    if (d < 0) {
      d = -d;
      v = -v;
    }
    if (v < 0) {  // moving away: stop, then the way back is longer
      t += -v / a;
      d += v * v / (2 * a);
      v = 0;
      continue;
    }
    const double stop = v * v / (2 * a);
    if (stop > d) {  // too fast to stop in time: stop beyond, then come back
      t += v / a;
      d -= stop;
      v = 0;
      continue;
    }
    if (v > max_velocity) {  // above a lowered limit: slow down to it first
      t += (v - max_velocity) / a;
      d -= (v * v - max_velocity * max_velocity) / (2 * a);
      v = max_velocity;
    }
    break;
  }
  return t + trapezoid(d, v, max_velocity, a) + dt;
}

double stopPoint(double position, double velocity, double max_acceleration, double dt) {
  // The profile brakes by a * dt per step after holding v for this one:
  // v^2 / (2a) - |v| dt / 2 in all, and nothing once |v| <= a dt.
  const double v = std::fabs(velocity);
  if (v <= max_acceleration * dt) return position;
  return position + sign(velocity) * (v * v / (2 * max_acceleration) - v * dt / 2);
}

// ---------------------------------------------------------------------------

const char* outcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kNone:
      return "none";
    case Outcome::kRunning:
      return "running";
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kReplaced:
      return "replaced";
    case Outcome::kStopped:
      return "stopped";
    case Outcome::kAbortedStalled:
      return "aborted: stalled";
    case Outcome::kTimedOut:
      return "timed out";
  }
  return "unknown";
}

const char* validate(const DriveParams& p) {
  auto positive = [](double v) { return finite(v) && v > 0; };
  if (p.type != DriveType::kDifferential && p.type != DriveType::kAckermann)
    return "unknown drive type";
  if (!positive(p.wheel_radius)) return "wheel_radius must be > 0";
  if (!positive(p.wheel_separation)) return "wheel_separation must be > 0";
  if (!positive(p.max_wheel_speed)) return "max_wheel_speed must be > 0";
  if (!positive(p.max_wheel_accel)) return "max_wheel_accel must be > 0";
  if (!positive(p.cmd_timeout)) return "cmd_timeout must be > 0";
  if (!positive(p.stall_timeout)) return "stall_timeout must be > 0";
  if (!positive(p.step)) return "step must be > 0";
  if (!finite(p.stall_fraction) || p.stall_fraction < 0 || p.stall_fraction > 1)
    return "stall_fraction must be in [0, 1]";
  if (!finite(p.encoder_noise) || p.encoder_noise < 0 || p.encoder_noise >= 0.5)
    return "encoder_noise must be in [0, 0.5)";
  if (p.type == DriveType::kAckermann) {
    if (!positive(p.wheelbase)) return "wheelbase must be > 0";
    if (!finite(p.steer_track) || p.steer_track < 0) return "steer_track must be >= 0";
    if (!positive(p.max_steer) || p.max_steer >= kPi / 2) return "max_steer must be in (0, pi/2)";
    if (!positive(p.max_steer_rate)) return "max_steer_rate must be > 0";
    if (!positive(p.max_steer_accel)) return "max_steer_accel must be > 0";
  }
  return nullptr;
}

// ---------------------------------------------------------------------------
// The drive.

Drive::Drive(const DriveParams& params, const Pose2& start)
    : p_(params),
      param_error_(validate(params)),
      truth_(start),
      dt_(params.step),
      rng_(params.seed) {
  if (param_error_) return;
  v_max_ = p_.max_wheel_speed * p_.wheel_radius;
  a_lin_ = p_.max_wheel_accel * p_.wheel_radius;
  half_track_ = p_.wheel_separation / 2;
  // Turning in place, each wheel moves at w * track / 2.
  w_max_ = v_max_ / half_track_;
  a_ang_ = a_lin_ / half_track_;
  if (p_.type == DriveType::kAckermann) {
    // A bicycle model about the rear axle's midpoint. The inner wheel is the
    // one at the joint limit (src/urdf/README.md, "Drive types"), which sets
    // the smallest radius and so the largest virtual steering angle.
    const double L = p_.wheelbase;
    const double hs = (p_.steer_track > 0 ? p_.steer_track : p_.wheel_separation) / 2;
    const double r_min = L / std::tan(p_.max_steer) + hs;
    kappa_max_ = 1 / r_min;
    steer_max_ = std::atan(L * kappa_max_);
    // The inner wheel turns faster than the virtual wheel, by
    // (R^2 + L^2) / ((R - hs)^2 + L^2), which grows as R shrinks. Scaling the
    // joints' rate and acceleration limits by its largest value keeps both
    // steer joints within their limits at every angle.
    const double ratio = (r_min * r_min + L * L) / ((r_min - hs) * (r_min - hs) + L * L);
    steer_rate_max_ = p_.max_steer_rate / ratio;
    steer_acc_max_ = p_.max_steer_accel / ratio;
  }
}

double Drive::minTurnRadius() const { return kappa_max_ > 0 ? 1 / kappa_max_ : 0.0; }

double Drive::steerHold() const {
  // Where the steering comes to rest if told to stop now.
  if (steer_acc_max_ <= 0) return 0;
  const double s = stopPoint(steer_, steer_rate_, steer_acc_max_, dt_);
  return std::clamp(s, -steer_max_, steer_max_);
}

Acceptance Drive::prepare(const DriveCommand& cmd, Plan& plan) const {
  if (param_error_) return {CommandResult::kInvalid, param_error_};
  const bool ack = p_.type == DriveType::kAckermann;
  const double r = p_.wheel_radius;
  Acceptance ok;
  plan = Plan{};
  switch (cmd.mode) {
    case DriveMode::kStop:
      plan.phase = Phase::kIdle;
      plan.sp_steer = steerHold();
      return ok;

    case DriveMode::kWheelSpeeds: {
      if (!finite(cmd.left_wheel) || !finite(cmd.right_wheel))
        return {CommandResult::kInvalid, "rejected: NaN or Inf in the wheel speeds"};
      plan.phase = Phase::kSetPoint;
      if (ack) {
        // The rear wheels of a car-like rover cannot turn it: their mean
        // sets the axle's speed and the steering stays where it is.
        plan.sp_steer = steerHold();
        const double c = 1 + std::fabs(std::tan(plan.sp_steer) / p_.wheelbase) * half_track_;
        plan.sp_v = r * (cmd.left_wheel + cmd.right_wheel) / 2;
        if (cmd.left_wheel != cmd.right_wheel)
          ok = {CommandResult::kClamped,
                "reinterpreted: Ackermann wheel speeds set the rear axle speed (their mean); "
                "the steering is held"};
        if (std::fabs(plan.sp_v) > v_max_ / c) {
          plan.sp_v = sign(plan.sp_v) * v_max_ / c;
          ok = {CommandResult::kClamped, "clamped: wheel speed limit"};
        }
        return ok;
      }
      plan.sp_left = cmd.left_wheel;
      plan.sp_right = cmd.right_wheel;
      const double m = std::max(std::fabs(plan.sp_left), std::fabs(plan.sp_right));
      if (m > p_.max_wheel_speed) {
        // Both wheels scaled by the same factor: the path's curvature stays.
        plan.sp_left *= p_.max_wheel_speed / m;
        plan.sp_right *= p_.max_wheel_speed / m;
        ok = {CommandResult::kClamped, "clamped: wheel speed limit (both wheels scaled)"};
      }
      return ok;
    }

    case DriveMode::kVelocity: {
      if (!finite(cmd.linear) || !finite(cmd.angular))
        return {CommandResult::kInvalid, "rejected: NaN or Inf in linear/angular"};
      plan.phase = Phase::kSetPoint;
      if (ack) {
        if (cmd.linear == 0) {
          // No speed, no curvature to steer for: the steering stays.
          plan.sp_steer = steerHold();
          if (cmd.angular != 0)
            ok = {CommandResult::kClamped,
                  "clamped: an Ackermann drive cannot turn in place; the steering is held"};
          return ok;
        }
        // w = v tan(delta) / L, so delta = atan(w L / v); reversing with
        // w > 0 steers right, as it should.
        double steer = std::atan(cmd.angular * p_.wheelbase / cmd.linear);
        if (std::fabs(steer) > steer_max_) {
          steer = sign(steer) * steer_max_;
          ok = {CommandResult::kClamped, "clamped: turning radius below the minimum"};
        }
        const double c = 1 + std::fabs(std::tan(steer) / p_.wheelbase) * half_track_;
        plan.sp_steer = steer;
        plan.sp_v = cmd.linear;
        if (std::fabs(plan.sp_v) > v_max_ / c) {
          plan.sp_v = sign(plan.sp_v) * v_max_ / c;
          ok = {CommandResult::kClamped, "clamped: wheel speed limit"};
        }
        return ok;
      }
      plan.sp_left = (cmd.linear - cmd.angular * half_track_) / r;
      plan.sp_right = (cmd.linear + cmd.angular * half_track_) / r;
      const double m = std::max(std::fabs(plan.sp_left), std::fabs(plan.sp_right));
      if (m > p_.max_wheel_speed) {
        plan.sp_left *= p_.max_wheel_speed / m;
        plan.sp_right *= p_.max_wheel_speed / m;
        ok = {CommandResult::kClamped,
              "clamped: wheel speed limit (linear and angular scaled together)"};
      }
      return ok;
    }

    case DriveMode::kMoveDistance: {
      if (!finite(cmd.distance) || !finite(cmd.linear))
        return {CommandResult::kInvalid, "rejected: NaN or Inf in distance/linear"};
      plan.phase = Phase::kDistance;
      plan.target = cmd.distance;
      plan.limit = cmd.linear == 0 ? v_max_ : std::fabs(cmd.linear);
      if (plan.limit > v_max_) {
        plan.limit = v_max_;
        ok = {CommandResult::kClamped, "clamped: speed above the wheel speed limit"};
      }
      return ok;
    }

    case DriveMode::kTurnAngle: {
      if (!finite(cmd.angle) || !finite(cmd.angular))
        return {CommandResult::kInvalid, "rejected: NaN or Inf in angle/angular"};
      plan.phase = Phase::kTurn;
      plan.target = cmd.angle;
      if (ack) {
        // An arc forward at the tightest radius; the limit is a speed along it.
        const double v_arc = v_max_ / (1 + kappa_max_ * half_track_);
        plan.limit = cmd.angular == 0 ? v_arc : std::fabs(cmd.angular) / kappa_max_;
        if (plan.limit > v_arc) {
          plan.limit = v_arc;
          ok = {CommandResult::kClamped, "clamped: turn rate above the wheel speed limit"};
        }
        return ok;
      }
      plan.limit = cmd.angular == 0 ? w_max_ : std::fabs(cmd.angular);
      if (plan.limit > w_max_) {
        plan.limit = w_max_;
        ok = {CommandResult::kClamped, "clamped: turn rate above the wheel speed limit"};
      }
      return ok;
    }
  }
  return {CommandResult::kInvalid, "rejected: unknown mode"};
}

double Drive::timeFor(const Plan& plan, double remaining) const {
  const double dt = dt_;
  const double r = p_.wheel_radius;
  if (p_.type == DriveType::kDifferential) {
    const double v = r * (wl_ + wr_) / 2;
    const double w = r * (wr_ - wl_) / (2 * half_track_);
    switch (plan.phase) {
      case Phase::kIdle:
      case Phase::kSetPoint: {
        // A ramp of every wheel at the acceleration limit, the same number
        // of steps for both (their changes are scaled together).
        const double m = std::max(std::fabs(plan.sp_left - wl_), std::fabs(plan.sp_right - wr_));
        if (m == 0) return 0;
        const double t = m / p_.max_wheel_accel;
        return dt > 0 ? std::ceil(t / dt - 1e-9) * dt : t;
      }
      case Phase::kDistance:
        return profileTime(remaining, v, plan.limit, a_lin_, dt);
      case Phase::kTurn:
        return profileTime(remaining, w, plan.limit, a_ang_, dt);
    }
    return 0;
  }
  // Ackermann.
  const double v = r * (wl_ + wr_) / 2;
  if (plan.phase == Phase::kIdle || plan.phase == Phase::kSetPoint) {
    const double ts =
        profileTime(plan.sp_steer - steer_, steer_rate_, steer_rate_max_, steer_acc_max_, dt);
    const double c = 1 + std::fabs(std::tan(plan.sp_steer) / p_.wheelbase) * half_track_;
    const double dv = std::fabs(plan.sp_v - v);
    const double tv = dv == 0 ? 0.0 : dv / (a_lin_ / c) + dt;
    return std::max(ts, tv);
  }
  const double kt = plan.phase == Phase::kTurn ? sign(plan.target) * kappa_max_ : 0.0;
  const double st = std::atan(kt * p_.wheelbase);
  const double c = 1 + std::fabs(kt) * half_track_;
  const double s = kt != 0 ? remaining / kt : remaining;  // along the path
  if (std::fabs(st - steer_) <= kReached && std::fabs(steer_rate_) <= steer_acc_max_ * dt)
    return profileTime(s, v, plan.limit, a_lin_ / c, dt);
  // The steering moves first while the rover brakes to a stop (or stands).
  const double ts = profileTime(st - steer_, steer_rate_, steer_rate_max_, steer_acc_max_, dt);
  const double stop = v * std::fabs(v) / (2 * a_lin_);
  const double tb = std::fabs(v) / a_lin_;
  return std::max(ts, tb) + profileTime(s - stop, 0, plan.limit, a_lin_ / c, dt);
}

double Drive::estimate(const DriveCommand& cmd) const {
  Plan plan;
  if (!prepare(cmd, plan).accepted()) return -1;
  return timeFor(plan, plan.target);
}

Acceptance Drive::command(const DriveCommand& cmd) {
  Plan plan;
  const Acceptance acc = prepare(cmd, plan);
  // The brake timeout watches for a silent sender, so any well-formed
  // set-point command counts, even one a blocking command refuses below.
  if (acc.accepted() && (cmd.mode == DriveMode::kVelocity || cmd.mode == DriveMode::kWheelSpeeds))
    cmd_age_ = 0;
  if (!acc.accepted()) return acc;
  if (busy_ && cmd_.blocking && cmd.mode != DriveMode::kStop)
    return {CommandResult::kBusy, "rejected: busy with a blocking command"};
  previous_id_ = cmd_.id;
  previous_outcome_ =
      busy_ ? (cmd.mode == DriveMode::kStop ? Outcome::kStopped : Outcome::kReplaced) : outcome_;
  cmd_ = cmd;
  plan_ = plan;
  busy_ = true;
  outcome_ = Outcome::kRunning;
  elapsed_ = 0;
  progress_ = 0;
  stall_time_ = 0;
  timed_out_ = false;
  estimate_ = timeFor(plan_, plan_.target);
  return acc;
}

void Drive::brake() {
  // To rest within the acceleration limit; the steering stays where it is.
  plan_.phase = Phase::kIdle;
  plan_.sp_left = plan_.sp_right = plan_.sp_v = 0;
  plan_.sp_steer = steerHold();
}

void Drive::end(Outcome outcome) {
  busy_ = false;
  outcome_ = outcome;
  // A reached set-point is held (until its timeout); everything else ends
  // at rest or brakes to it.
  if (outcome != Outcome::kCompleted || plan_.phase != Phase::kSetPoint) brake();
}

const DriveMotion& Drive::propose(double dt) {
  if (!(dt > 0) || !finite(dt)) dt = 0;
  motion_ = DriveMotion{};
  motion_.dt = dt;
  prop_steer_ = steer_;
  prop_steer_rate_ = 0;
  proposed_ = dt > 0 && !param_error_;
  if (!proposed_) return motion_;
  dt_ = dt;
  if (p_.type == DriveType::kDifferential)
    proposeDifferential(dt);
  else
    proposeAckermann(dt);
  motion_.delta = arcDelta(motion_.linear * dt, motion_.angular * dt);
  return motion_;
}

void Drive::proposeDifferential(double dt) {
  const double r = p_.wheel_radius;
  double tl = 0, tr = 0;  // target wheel speeds for this step
  switch (plan_.phase) {
    case Phase::kIdle:
      break;
    case Phase::kSetPoint:
      tl = plan_.sp_left;
      tr = plan_.sp_right;
      break;
    case Phase::kDistance: {
      const double v = r * (wl_ + wr_) / 2;
      tl = tr = profileVelocity(plan_.target - progress_, v, plan_.limit, a_lin_, dt) / r;
      break;
    }
    case Phase::kTurn: {
      const double w = r * (wr_ - wl_) / (2 * half_track_);
      tr = profileVelocity(plan_.target - progress_, w, plan_.limit, a_ang_, dt) * half_track_ / r;
      tl = -tr;
      break;
    }
  }
  // Speed limit, then acceleration limit, each scaling both wheels by one
  // factor so that the path's curvature (straight lines in particular) is
  // kept while a wheel is at its limit.
  const double m = std::max(std::fabs(tl), std::fabs(tr));
  if (m > p_.max_wheel_speed) {
    tl *= p_.max_wheel_speed / m;
    tr *= p_.max_wheel_speed / m;
  }
  double dl = tl - wl_, dr = tr - wr_;
  const double lim = p_.max_wheel_accel * dt;
  const double dm = std::max(std::fabs(dl), std::fabs(dr));
  if (dm > lim) {
    dl *= lim / dm;
    dr *= lim / dm;
  }
  motion_.left_wheel = wl_ + dl;
  motion_.right_wheel = wr_ + dr;
  motion_.linear = r * (motion_.left_wheel + motion_.right_wheel) / 2;
  motion_.angular = r * (motion_.right_wheel - motion_.left_wheel) / (2 * half_track_);
}

void Drive::proposeAckermann(double dt) {
  const double r = p_.wheel_radius;
  const double L = p_.wheelbase;
  const double h = half_track_;
  const double v = r * (wl_ + wr_) / 2;
  const bool travel = plan_.phase == Phase::kDistance || plan_.phase == Phase::kTurn;
  double steer_target = plan_.sp_steer;
  double kt = 0;  // the curvature a distance/turn command drives at
  if (plan_.phase == Phase::kTurn) {
    kt = sign(plan_.target) * kappa_max_;
    steer_target = std::atan(kt * L);
  } else if (plan_.phase == Phase::kDistance) {
    steer_target = 0;
  }
  const double sr =
      profileVelocity(steer_target - steer_, steer_rate_, steer_rate_max_, steer_acc_max_, dt);
  const double steer = std::clamp(steer_ + sr * dt, -steer_max_, steer_max_);
  const double kappa = std::tan(steer) / L;

  double want = 0;
  if (plan_.phase == Phase::kSetPoint) {
    want = plan_.sp_v;
  } else if (travel && std::fabs(steer_target - steer) <= kReached) {
    // Drive once the wheels point the right way: the path is then a
    // straight line or an arc at the tightest radius, as commanded.
    const double c = 1 + std::fabs(kt) * h;
    const double left = plan_.target - progress_;
    const double s = kt != 0 ? left / kt : left;
    want = profileVelocity(s, v, plan_.limit, a_lin_ / c, dt);
  }
  // Each rear wheel's rim speed is v (1 -+ kappa h); keep both within the
  // speed limit and within one step's acceleration of what they did.
  const double cl = 1 - kappa * h, cr = 1 + kappa * h;  // > 0: |kappa h| < 1
  const double adt = a_lin_ * dt;
  const double vlim = v_max_ / std::max(cl, cr);
  const double lo = std::max({(wl_ * r - adt) / cl, (wr_ * r - adt) / cr, -vlim});
  const double hi = std::min({(wl_ * r + adt) / cl, (wr_ * r + adt) / cr, vlim});
  // lo > hi only if the steering moved faster than the wheels can follow at
  // this speed (not with the S* rover's limits); split the difference.
  const double vn = lo <= hi ? std::clamp(want, lo, hi) : (lo + hi) / 2;
  motion_.linear = vn;
  motion_.angular = vn * kappa;
  motion_.left_wheel = vn * cl / r;
  motion_.right_wheel = vn * cr / r;
  prop_steer_ = steer;
  prop_steer_rate_ = sr;
}

void Drive::bodyIncrement(double el, double er, double& ds, double& dyaw) const {
  const double r = p_.wheel_radius;
  ds = r * (el + er) / 2;
  if (p_.type == DriveType::kDifferential)
    dyaw = r * (er - el) / (2 * half_track_);
  else
    dyaw = ds * std::tan(steer_) / p_.wheelbase;  // the steering angle is read exactly
}

double Drive::normal() {
  // splitmix64 and Box-Muller: the same numbers on every platform and
  // standard library, unlike std::normal_distribution.
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  auto next = [this]() {
    uint64_t z = (rng_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  const double u1 = (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(next() >> 11) * 0x1.0p-53;          // [0, 1)
  const double rad = std::sqrt(-2 * std::log(u1));
  spare_normal_ = rad * std::sin(2 * kPi * u2);
  has_spare_ = true;
  return rad * std::cos(2 * kPi * u2);
}

void Drive::commit(double fraction) {
  if (!proposed_) return;
  proposed_ = false;
  const double f = fraction >= 1 ? 1.0 : (fraction > 0 ? fraction : 0.0);  // NaN -> 0
  const double dt = motion_.dt;
  const bool pushing = motion_.left_wheel != 0 || motion_.right_wheel != 0;

  // The wheels turned through the fraction of the step that happened: a
  // blocked rover's wheels stall (its motors are current-limited), so it
  // re-accelerates from what it really did.
  wl_ = f * motion_.left_wheel;
  wr_ = f * motion_.right_wheel;
  steer_ = prop_steer_;  // steering turns on the spot; an obstacle does not stop it
  steer_rate_ = prop_steer_rate_;
  const double el = wl_ * dt, er = wr_ * dt;

  // Ground truth and odometry from the same wheel increments by the same
  // formula, so that with no noise the two are identical.
  double ds, dyaw;
  bodyIncrement(el, er, ds, dyaw);
  truth_ = compose(truth_, arcDelta(ds, dyaw));
  double ml = el, mr = er;
  if (p_.encoder_noise > 0) {
    ml *= 1 + p_.encoder_noise * normal();
    mr *= 1 + p_.encoder_noise * normal();
  }
  double ods, odyaw;
  bodyIncrement(ml, mr, ods, odyaw);
  odom_.pose = compose(odom_.pose, arcDelta(ods, odyaw));
  odom_.linear = ods / dt;
  odom_.angular = odyaw / dt;

  // Joints.
  joints_.left_wheel += el;
  joints_.right_wheel += er;
  joints_.left_wheel_velocity = wl_;
  joints_.right_wheel_velocity = wr_;
  if (p_.type == DriveType::kAckermann) {
    const double L = p_.wheelbase;
    const double hs = (p_.steer_track > 0 ? p_.steer_track : p_.wheel_separation) / 2;
    const double kappa = std::tan(steer_) / L;
    // Each front wheel points at the turning centre: tan(delta) = L / (R -+ hs).
    const double fl = std::atan2(L * kappa, 1 - kappa * hs);
    const double fr = std::atan2(L * kappa, 1 + kappa * hs);
    joints_.front_left_steer_velocity = (fl - joints_.front_left_steer) / dt;
    joints_.front_right_steer_velocity = (fr - joints_.front_right_steer) / dt;
    joints_.front_left_steer = fl;
    joints_.front_right_steer = fr;
    // The free front wheels roll along their own paths: the velocity of the
    // point (L, +-hs) of a body moving at (v, w).
    const double v = ds / dt, w = dyaw / dt, r = p_.wheel_radius;
    const double sv = v < 0 ? -1.0 : 1.0;
    const double ul = sv * std::hypot(v - w * hs, w * L) / r;
    const double ur = sv * std::hypot(v + w * hs, w * L) / r;
    joints_.front_left_wheel += ul * dt;
    joints_.front_right_wheel += ur * dt;
    joints_.front_left_wheel_velocity = ul;
    joints_.front_right_wheel_velocity = ur;
  }

  // The command's progress follows what happened.
  elapsed_ += dt;
  cmd_age_ += dt;
  if (plan_.phase == Phase::kDistance) progress_ += ds;
  if (plan_.phase == Phase::kTurn) progress_ += dyaw;

  if (!busy_) {
    // A set-point reached earlier is held until it goes stale; the command
    // stays "completed", the status says the drive is braking on a timeout.
    if (plan_.phase == Phase::kSetPoint && cmd_age_ > p_.cmd_timeout) {
      timed_out_ = true;
      brake();
    }
    return;
  }
  const double r = p_.wheel_radius;
  switch (plan_.phase) {
    case Phase::kIdle:  // STOP: done once the rover stands
      if (wl_ == 0 && wr_ == 0) end(Outcome::kCompleted);
      break;
    case Phase::kSetPoint:
      if (cmd_age_ > p_.cmd_timeout) {
        timed_out_ = true;
        end(Outcome::kTimedOut);
      } else if (p_.type == DriveType::kDifferential) {
        if (std::fabs(wl_ - plan_.sp_left) <= 1e-9 && std::fabs(wr_ - plan_.sp_right) <= 1e-9)
          end(Outcome::kCompleted);
      } else if (std::fabs(r * (wl_ + wr_) / 2 - plan_.sp_v) <= 1e-9 &&
                 std::fabs(steer_ - plan_.sp_steer) <= kReached) {
        end(Outcome::kCompleted);
      }
      break;
    case Phase::kDistance:
    case Phase::kTurn: {
      // Stalled: the rover pushes but (almost) nothing happens.
      if (pushing && f < p_.stall_fraction)
        stall_time_ += dt;
      else
        stall_time_ = 0;
      if (stall_time_ >= p_.stall_timeout) {
        end(Outcome::kAbortedStalled);
        break;
      }
      // Reached, and slow enough to stand still after one more step.
      const double slack = p_.max_wheel_accel * dt * (1 + 1e-9);
      if (std::fabs(plan_.target - progress_) <= kReached && std::fabs(wl_) <= slack &&
          std::fabs(wr_) <= slack)
        end(Outcome::kCompleted);
      break;
    }
  }
}

DriveStatus Drive::status() const {
  DriveStatus s;
  s.command_id = cmd_.id;
  s.mode = cmd_.mode;
  s.busy = busy_;
  s.blocking = busy_ && cmd_.blocking;
  s.outcome = outcome_;
  s.estimate = estimate_;
  s.time_left = busy_ ? timeFor(plan_, plan_.target - progress_) : 0.0;
  s.elapsed = elapsed_;
  s.timed_out = timed_out_;
  s.previous_id = previous_id_;
  s.previous_outcome = previous_outcome_;
  s.left_wheel = wl_;
  s.right_wheel = wr_;
  return s;
}

DriveJoints Drive::joints() const { return joints_; }

}  // namespace sstar::sim
