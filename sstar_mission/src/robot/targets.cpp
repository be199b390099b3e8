// Target tracking (thesis 4.5, 5.5): the representations and behaviours of
// targets.h. docs/executive.md ("Targets") describes what each behaviour
// does and the numbers it uses.
#include "sstar_mission/targets.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "behaviour_util.h"
#include "sstar_mission/robot.h"
#include "sstar_vision/pipeline.h"

namespace sstar {

using namespace robot;

FieldTable<TargetList> RepresentationTraits<TargetList>::fields() {
  return FieldTable<TargetList>()
      .add("count", [](const TargetList& l) { return Value(static_cast<int64_t>(l.targets.size())); })
      .add("analysed", [](const TargetList& l) { return Value(static_cast<int64_t>(l.analysed())); })
      .add("head", [](const TargetList& l) {
        const Target* h = l.head();
        return Value(h ? h->spec.name : std::string());
      });
}

FieldTable<CurrentTarget> RepresentationTraits<CurrentTarget>::fields() {
  return FieldTable<CurrentTarget>()
      .add("name", [](const CurrentTarget& c) { return Value(c.name); })
      .add("acquired", &CurrentTarget::acquired)
      .add("analysed", &CurrentTarget::analysed);
}

FieldTable<TargetSightings> RepresentationTraits<TargetSightings>::fields() {
  return FieldTable<TargetSightings>()
      .add("frame", &TargetSightings::frame)
      .add("stamp", &TargetSightings::stamp)
      .add("mast_yaw", &TargetSightings::mast_yaw)
      .add("seen", [](const TargetSightings& s) {
        std::string out;
        for (const auto& t : s.targets) {
          if (t.seen) out += (out.empty() ? "" : ",") + t.name;
        }
        return Value(out);
      });
}

namespace robot {

const Target* TargetList::head() const {
  for (const auto& t : targets) {
    if (t.state != Target::kAnalysed) return &t;
  }
  return nullptr;
}
const Target* TargetList::find(const std::string& name) const {
  for (const auto& t : targets) {
    if (t.spec.name == name) return &t;
  }
  return nullptr;
}
Target* TargetList::find(const std::string& name) {
  return const_cast<Target*>(static_cast<const TargetList*>(this)->find(name));
}
size_t TargetList::analysed() const {
  return static_cast<size_t>(std::count_if(targets.begin(), targets.end(), [](const Target& t) {
    return t.state == Target::kAnalysed;
  }));
}
const Sighting* TargetSightings::find(const std::string& name) const {
  for (const auto& t : targets) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

TargetListRepresentation::TargetListRepresentation(std::string name, TargetList initial)
    : TypedRepresentation<TargetList>(std::move(name), std::move(initial)) {}

std::vector<std::string> TargetListRepresentation::fieldNames() const {
  std::vector<std::string> names = TypedRepresentation<TargetList>::fieldNames();
  for (const auto& t : get().targets) names.push_back(t.spec.name);
  return names;
}

std::optional<Value> TargetListRepresentation::fieldLocked(std::string_view name) const {
  if (auto v = TypedRepresentation<TargetList>::fieldLocked(name)) return v;
  for (const auto& t : value_.targets) {
    if (t.spec.name == name) return Value(t.spec.name);
  }
  return std::nullopt;
}

void TargetListRepresentation::fieldsLocked(std::vector<std::pair<std::string, Value>>& out) const {
  TypedRepresentation<TargetList>::fieldsLocked(out);
  for (const auto& t : value_.targets) out.emplace_back(t.spec.name, Value(t.spec.name));
}

namespace {

using namespace behaviour_util;

std::string symbolOf(const std::string& name) {
  std::string s = name;
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s + "_TARGET";
}

/// The `target` parameter: a symbol naming a target (RED_TARGET), or by
/// default the current target.
ParamSpec targetParam() {
  ParamSpec p;
  p.name = "target";
  p.slot = "target";
  p.kinds = kSymbolArg | kRepresentationArg;
  p.description = "The target (a symbol such as RED_TARGET); default: the current target";
  return p;
}
SlotSpec targetSlot() {
  // Any type: the current target, or a field of the target list.
  return SlotSpec{"target", "", kCurrentTarget, false, "Which target"};
}

/// The name of the target a `target` slot names: the bound list field's
/// value, or the current target's name.
std::string targetName(const CycleContext& ctx, size_t target_slot) {
  if (!ctx.inputField(target_slot).empty()) {
    const Value v = ctx.value(target_slot);
    return v.asString() != nullptr ? *v.asString() : v.toString();
  }
  return ctx.get<CurrentTarget>(target_slot).name;
}

/// Makes `name` the current target (acquired as given, not analysed) if it
/// is not already.
void makeCurrent(const CycleContext& ctx, size_t current_out, const std::string& name,
                 bool acquired) {
  auto c = ctx.write<CurrentTarget>(current_out);
  if (c->name != name) {
    c->name = name;
    c->analysed = false;
  }
  c->acquired = acquired;
}

/// The start conditions of the behaviours below, for instances armed to
/// start on a trigger (a network file's, thesis 5.5.1, docs/network_file.md):
/// relevant() asks the condition only before the start; once started, every
/// trigger is worth a cycle, as in a mission (where they start at once and
/// relevant() is not asked before the first cycle).
class StartCondition {
 public:
  bool relevant(bool ready) const { return started_ || ready; }
  void started() { started_ = true; }
  void ended() { started_ = false; }

 private:
  bool started_ = false;
};

/// The current target, when the `target` slot is bound to it (a start
/// condition waits for its state); empty when it names a target (a symbol).
std::optional<CurrentTarget> currentOf(const CycleContext& ctx, size_t target_slot) {
  if (!ctx.inputField(target_slot).empty()) return std::nullopt;
  return ctx.get<CurrentTarget>(target_slot);
}

// --- the list ---------------------------------------------------------------------

/// 4.5: reads the first target of the list not yet analysed into the current
/// target; fails when none is left. Armed on a trigger, it starts when the
/// list changes with a target left and no current target (none yet, or
/// UpdateTargetList is done with it).
class SelectCurrentTarget final : public PureBehaviour {
 public:
  enum In { kListIn, kCurrentIn };
  enum Out { kCurrentOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "SelectCurrentTarget";
    m.description = "Make the first target of the list not yet analysed the current one";
    m.inputs = {slot("list", "TargetList", kTargetList, true, "The targets"),
                slot("current", "CurrentTarget", kCurrentTarget, false, "Whether one is current")};
    m.outputs = {slot("current", "CurrentTarget", kCurrentTarget, false)};
    m.duration_estimate = seconds(0);
    return m;
  }
  explicit SelectCurrentTarget(const InstanceConfig&) {}
  bool relevant(const CycleContext& ctx) override {
    return start_.relevant(ctx.get<TargetList>(kListIn).head() != nullptr &&
                           ctx.get<CurrentTarget>(kCurrentIn).name.empty());
  }
  void onEnd(CycleContext&, EndReason) override { start_.ended(); }
  CycleResult cycle(CycleContext& ctx) override {
    start_.started();
    const TargetList list = ctx.get<TargetList>(kListIn);
    const Target* head = list.head();
    if (head == nullptr) {
      ctx.raise(ExceptionKind::RuntimeError, "no target left to select: all " +
                                                 std::to_string(list.targets.size()) +
                                                 " are analysed");
      return CycleResult::Failed;
    }
    ctx.set(kCurrentOut, CurrentTarget{head->spec.name, false, false});
    return CycleResult::Succeeded;
  }

 private:
  StartCondition start_;
};

/// 4.5: refreshes the list once the current target is done: an analysed one
/// is ticked off (if GoToTarget has not already), one that is not goes to
/// the end of the list, to be tried again later. Then there is no current
/// target until SelectCurrentTarget picks the next one: it is cleared before
/// the list is written, and SelectCurrentTarget starts on the list's change
/// (5.5.1: "the change in the status of the target is detected by the
/// UpdateTargetList behaviour, which makes the next target descriptor
/// available"). Armed on a trigger, it starts when the current target is
/// analysed.
class UpdateTargetList final : public PureBehaviour {
 public:
  enum In { kCurrentIn };
  enum Out { kListOut, kCurrentOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "UpdateTargetList";
    m.description = "Tick the current target off the list, or move it to the end if not analysed";
    m.inputs = {slot("current", "CurrentTarget", kCurrentTarget, true)};
    m.outputs = {slot("list", "TargetList", kTargetList, false),
                 slot("current", "CurrentTarget", kCurrentTarget, false)};
    m.duration_estimate = seconds(0);
    return m;
  }
  explicit UpdateTargetList(const InstanceConfig&) {}
  bool relevant(const CycleContext& ctx) override {
    const CurrentTarget c = ctx.get<CurrentTarget>(kCurrentIn);
    return start_.relevant(!c.name.empty() && c.analysed);
  }
  void onEnd(CycleContext&, EndReason) override { start_.ended(); }
  CycleResult cycle(CycleContext& ctx) override {
    start_.started();
    const CurrentTarget current = ctx.get<CurrentTarget>(kCurrentIn);
    if (!current.name.empty()) ctx.set(kCurrentOut, CurrentTarget{});
    auto list = ctx.write<TargetList>(kListOut);  // written either way: the list is refreshed
    auto it = std::find_if(list->targets.begin(), list->targets.end(),
                           [&](const Target& t) { return t.spec.name == current.name; });
    if (it == list->targets.end()) return CycleResult::Succeeded;
    if (current.analysed) {
      it->state = Target::kAnalysed;
    } else if (it->state != Target::kAnalysed) {
      Target again = *it;
      again.state = Target::kPending;
      list->targets.erase(it);
      list->targets.push_back(again);
    }
    return CycleResult::Succeeded;
  }

 private:
  StartCondition start_;
};

// --- vision --------------------------------------------------------------------------

/// The supporting behaviour that looks: on every stereo frame, while some
/// target of the list is not analysed, runs the vision pipeline for every
/// target and writes what it saw (bearings from the rover's heading, stereo
/// ranges, positions in the odometry frame).
class LookForTargets final : public PureBehaviour {
 public:
  enum In { kStereoIn, kMastIn, kPoseIn, kListIn, kCurrentIn };
  enum Out { kSightingsOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "LookForTargets";
    m.description = "Find the list's targets in each stereo frame: bearing, range, position";
    m.inputs = {slot("stereo", "StereoCameraImage", kStereoCameraImage, true, "The camera"),
                slot("mast", "MastState", kMastState, false, "Where the camera looks"),
                slot("pose", "Pose", kPose, false, "Odometry"),
                slot("list", "TargetList", kTargetList, false, "What to look for"),
                slot("current", "CurrentTarget", kCurrentTarget, false, "Whether to look")};
    m.outputs = {slot("sightings", "TargetSightings", kTargetSightings, false)};
    m.termination = Termination::Continuous;
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    return m;
  }
  explicit LookForTargets(const InstanceConfig&) {}
  /// Vision costs a few milliseconds a frame: it runs only while a mission
  /// works on a target (one is current and not yet analysed), so a mission
  /// that has nothing to do with targets pays nothing.
  bool relevant(const CycleContext& ctx) override {
    const CurrentTarget c = ctx.get<CurrentTarget>(kCurrentIn);
    return !c.name.empty() && !c.analysed;
  }
  CycleResult cycle(CycleContext& ctx) override {
    const StereoFrame f = ctx.get<StereoFrame>(kStereoIn);
    if (!f.left || !f.right || f.frame == last_frame_) return CycleResult::Continue;
    last_frame_ = f.frame;
    const TargetList list = ctx.get<TargetList>(kListIn);
    if (!relevant(ctx) || list.targets.empty()) return CycleResult::Continue;
    try {
      see(ctx, f, list);
    } catch (const std::invalid_argument& e) {
      // A frame the pipeline cannot take (size, encoding): said once per
      // kind of problem, not every frame.
      if (e.what() != last_error_) {
        last_error_ = e.what();
        ctx.raise(ExceptionKind::RuntimeError, std::string("stereo frame ") +
                                                   std::to_string(f.frame) + ": " + e.what());
      }
    }
    return CycleResult::Continue;
  }

 private:
  static cv::Mat view(const Image& im, cv::Mat& converted) {
    const bool rgb = im.encoding == "rgb8", bgr = im.encoding == "bgr8";
    if (!rgb && !bgr) {
      throw std::invalid_argument("image encoding '" + im.encoding + "' (rgb8 or bgr8 wanted)");
    }
    if (im.width == 0 || im.height == 0 || im.step < im.width * 3 ||
        im.data.size() < static_cast<size_t>(im.step) * im.height) {
      throw std::invalid_argument("image of " + std::to_string(im.width) + " x " +
                                  std::to_string(im.height) + " has too few bytes");
    }
    cv::Mat m(static_cast<int>(im.height), static_cast<int>(im.width), CV_8UC3,
              const_cast<uint8_t*>(im.data.data()), im.step);
    if (rgb) return m;
    cv::cvtColor(m, converted, cv::COLOR_BGR2RGB);
    return converted;
  }

  void see(CycleContext& ctx, const StereoFrame& f, const TargetList& list) {
    vision::StereoRig rig;
    rig.camera.width = static_cast<int>(f.width);
    rig.camera.height = static_cast<int>(f.height);
    rig.camera.fx = f.fx;
    rig.camera.fy = f.fy;
    rig.camera.cx = f.cx;
    rig.camera.cy = f.cy;
    rig.baseline = f.baseline;
    if (!pipeline_ || pipeline_->rig().camera.width != rig.camera.width ||
        pipeline_->rig().camera.height != rig.camera.height || pipeline_->rig().camera.fx != f.fx ||
        pipeline_->rig().baseline != f.baseline) {
      pipeline_ = std::make_unique<vision::StereoPipeline>(rig);
    }
    if (descriptors_.size() != list.targets.size() || names_changed(list)) {
      descriptors_.clear();
      for (const auto& t : list.targets) {
        vision::TargetDescriptor d;
        d.name = t.spec.name;
        d.colour = vision::ColourRange::around(t.spec.r, t.spec.g, t.spec.b);
        d.size = vision::PhysicalSize{vision::Shape::kSphere, t.spec.diameter, t.spec.diameter};
        descriptors_.push_back(d);
      }
    }
    cv::Mat lc, rc;
    const cv::Mat left = view(*f.left, lc), right = view(*f.right, rc);
    const vision::FrameResult& r = pipeline_->process(left, right, descriptors_, {});
    const MastState mast = ctx.get<MastState>(kMastIn);
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);
    TargetSightings out;
    out.frame = f.frame;
    out.stamp = f.stamp;
    out.mast_yaw = mast.yaw;
    for (size_t k = 0; k < r.targets.size(); ++k) {
      const vision::Observation& o = r.targets[k];
      Sighting s;
      s.name = descriptors_[k].name;
      s.seen = o.detection.seen;
      if (s.seen) {
        s.camera_bearing = o.detection.bearing;
        s.bearing = std::remainder(mast.yaw + o.detection.bearing, 2 * M_PI);
        s.ranged = o.range.valid;
        if (s.ranged) {
          s.range = o.range.range;
          s.x = pose.x + s.range * std::cos(pose.theta + s.bearing);
          s.y = pose.y + s.range * std::sin(pose.theta + s.bearing);
        }
      }
      out.targets.push_back(std::move(s));
    }
    ctx.set(kSightingsOut, std::move(out));
  }
  bool names_changed(const TargetList& list) const {
    for (size_t k = 0; k < list.targets.size(); ++k) {
      if (descriptors_[k].name != list.targets[k].spec.name) return true;
    }
    return false;
  }

  int64_t last_frame_ = 0;
  std::string last_error_;
  std::unique_ptr<vision::StereoPipeline> pipeline_;
  std::vector<vision::TargetDescriptor> descriptors_;
};

/// The sighting of `name` from a frame newer than `after`, or null.
const Sighting* freshSighting(const TargetSightings& s, const std::string& name, int64_t after) {
  if (s.frame <= after) return nullptr;
  return s.find(name);
}

// --- scan, track, approach -----------------------------------------------------------

/// 4.5: turns the mast, up to 90 degrees either side, looking for the
/// target; once it is seen, centres it and marks it acquired. Fails if a
/// whole sweep does not find it. Named by a symbol, the target becomes the
/// current one.
class ScanForTarget final : public PureBehaviour {
 public:
  enum In { kTargetIn, kSightingsIn, kMastIn };
  enum Out { kMastOut, kCurrentOut };
  static constexpr double kCentred = 2.5 * kDeg;
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "ScanForTarget";
    m.description = "Turn the mast until the target is seen and centred; mark it acquired";
    m.inputs = {targetSlot(),
                slot("sightings", "TargetSightings", kTargetSightings, true, "What the camera sees"),
                slot("mast", "MastState", kMastState, false)};
    m.outputs = {slot("mast", "CameraMast", kCameraMast, false),
                 slot("current", "CurrentTarget", kCurrentTarget, false)};
    m.params = {targetParam()};
    m.period = seconds(0.2);
    m.duration_estimate = seconds(8);
    return m;
  }
  explicit ScanForTarget(const InstanceConfig&) {}
  /// Armed on a trigger: it starts on a frame while the current target is
  /// neither acquired nor analysed (after a failed sweep, on the next one).
  bool relevant(const CycleContext& ctx) override {
    const std::optional<CurrentTarget> c = currentOf(ctx, kTargetIn);
    return start_.relevant(!c || (!c->name.empty() && !c->acquired && !c->analysed));
  }
  void onEnd(CycleContext&, EndReason) override { start_.ended(); }
  CycleResult cycle(CycleContext& ctx) override {
    start_.started();
    const MastState mast = ctx.get<MastState>(kMastIn);
    if (ctx.firstCycle()) {
      name_ = targetName(ctx, kTargetIn);
      if (name_.empty()) {
        ctx.raise(ExceptionKind::RuntimeError, "no current target to scan for");
        return CycleResult::Failed;
      }
      makeCurrent(ctx, kCurrentOut, name_, false);
      // Where it is looking first, then across the half circle ahead.
      sweep_ = {mast.yaw, 0.0, 45 * kDeg, 90 * kDeg, -45 * kDeg, -90 * kDeg};
      next_ = 0;
      commanded_frame_ = ctx.get<TargetSightings>(kSightingsIn).frame;
      commanded_at_ = ctx.now();
      frames_here_ = 0;
      centrings_ = 0;
      return CycleResult::Continue;
    }
    const TargetSightings seen = ctx.get<TargetSightings>(kSightingsIn);
    const Sighting* s = freshSighting(seen, name_, commanded_frame_);
    if (s == nullptr) return CycleResult::Continue;  // no new frame since the last command
    // The picture was taken while turning (a mast that says it is busy for
    // more than 3 s is taken at its word no longer).
    if (mast.busy && toSeconds(ctx.now() - commanded_at_) < 3.0) return CycleResult::Continue;
    if (s->seen) {
      if (std::abs(s->camera_bearing) <= kCentred) {
        makeCurrent(ctx, kCurrentOut, name_, true);
        return CycleResult::Succeeded;
      }
      if (++centrings_ > kMaxCentrings) {
        ctx.raise(ExceptionKind::RuntimeError,
                  "target '" + name_ + "' seen but not centred after " +
                      std::to_string(kMaxCentrings) + " mast moves (out of the mast's reach?)");
        return CycleResult::Failed;
      }
      // Centre it (the frame's mast yaw plus where it is in the image).
      ctx.set(kMastOut, turnedTo(mast, seen.mast_yaw + s->camera_bearing));
      commanded_frame_ = seen.frame;
      commanded_at_ = ctx.now();
      return CycleResult::Continue;
    }
    // Two still frames without it here: on to the next direction.
    if (++frames_here_ < 2) return CycleResult::Continue;
    frames_here_ = 0;
    if (next_ >= sweep_.size()) {
      ctx.raise(ExceptionKind::RuntimeError,
                "target '" + name_ + "' not found turning the mast 90 degrees either side");
      return CycleResult::Failed;
    }
    ctx.set(kMastOut, turnedTo(mast, sweep_[next_++]));
    commanded_frame_ = seen.frame;
    commanded_at_ = ctx.now();
    return CycleResult::Continue;
  }

 private:
  static constexpr int kMaxCentrings = 12;
  StartCondition start_;
  Time commanded_at_{0};
  int centrings_ = 0;
  std::string name_;
  std::vector<double> sweep_;
  size_t next_ = 0;
  int64_t commanded_frame_ = 0;
  int frames_here_ = 0;
};

/// Whether `name` is analysed, by the list or the current target.
bool analysedTarget(const TargetList& list, const CurrentTarget& current, const std::string& name) {
  const Target* t = list.find(name);
  return (t != nullptr && t->state == Target::kAnalysed) ||
         (current.name == name && current.analysed);
}

/// 4.5: keeps the target centred with the mast while the rover moves; once
/// lost for a second, swings the mast around where it was last seen. Ends
/// when the target is analysed.
class TrackTarget final : public PureBehaviour {
 public:
  enum In { kTargetIn, kSightingsIn, kMastIn, kListIn, kCurrentIn, kPoseIn };
  enum Out { kMastOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "TrackTarget";
    m.description = "Keep the target centred with the mast until it is analysed";
    m.inputs = {targetSlot(),
                slot("sightings", "TargetSightings", kTargetSightings, true, "What the camera sees"),
                slot("mast", "MastState", kMastState, false),
                slot("list", "TargetList", kTargetList, true),
                slot("current", "CurrentTarget", kCurrentTarget, true),
                slot("pose", "Pose", kPose, false, "Odometry: where the target went when the rover turned")};
    m.outputs = {slot("mast", "CameraMast", kCameraMast, false)};
    m.params = {targetParam()};
    m.period = seconds(0.2);
    m.duration_estimate = seconds(60);
    return m;
  }
  explicit TrackTarget(const InstanceConfig&) {}
  /// Armed on a trigger: it starts once the current target is acquired and
  /// not yet analysed.
  bool relevant(const CycleContext& ctx) override {
    const std::optional<CurrentTarget> c = currentOf(ctx, kTargetIn);
    return start_.relevant(
        !c || (!c->name.empty() && c->acquired &&
               !analysedTarget(ctx.get<TargetList>(kListIn), *c, c->name)));
  }
  void onEnd(CycleContext&, EndReason) override { start_.ended(); }
  CycleResult cycle(CycleContext& ctx) override {
    start_.started();
    if (ctx.firstCycle()) {
      name_ = targetName(ctx, kTargetIn);
      last_seen_ = ctx.now();
      last_frame_ = 0;
      swing_ = 0;
    }
    if (analysedTarget(ctx.get<TargetList>(kListIn), ctx.get<CurrentTarget>(kCurrentIn), name_))
      return CycleResult::Succeeded;
    const TargetSightings seen = ctx.get<TargetSightings>(kSightingsIn);
    const Sighting* s = freshSighting(seen, name_, last_frame_);
    if (s == nullptr) return CycleResult::Continue;
    last_frame_ = seen.frame;
    const MastState mast = ctx.get<MastState>(kMastIn);
    const double heading = ctx.get<Pose2D>(kPoseIn).theta;
    if (s->seen) {
      last_seen_ = ctx.now();
      // Where it is in the odometry frame: when Collide turns the rover
      // away, the mast looks back there (a yaw relative to the rover would
      // turn with it and lose the target).
      last_direction_ = heading + seen.mast_yaw + s->camera_bearing;
      swing_ = 0;
      if (std::abs(s->camera_bearing) > 1.5 * kDeg && !mast.busy) {
        ctx.set(kMastOut, turnedTo(mast, seen.mast_yaw + 0.8 * s->camera_bearing));
      }
      return CycleResult::Continue;
    }
    if (toSeconds(ctx.now() - last_seen_) > 1.0 && !mast.busy) {
      // Lost: look where it was, then a little to either side, wider each time.
      static constexpr double kSwing[] = {0, 15, -15, 30, -30, 45, -45};
      const double back = std::remainder(last_direction_ - heading, 2 * M_PI);
      ctx.set(kMastOut, turnedTo(mast, back + kSwing[swing_ % 7] * kDeg));
      ++swing_;
    }
    return CycleResult::Continue;
  }

 private:
  StartCondition start_;
  std::string name_;
  Time last_seen_{0};
  int64_t last_frame_ = 0;
  double last_direction_ = 0;  ///< rad, odometry frame
  unsigned swing_ = 0;
};

/// 4.5: drives towards the target, steering by its bearing and slowing by
/// its stereo range; within `distance` of it, marks it analysed (in the list
/// with its position, and in the current target) and ends. Stands while the
/// target is out of sight. Contributes to the locomotor (5.5.5: it sums with
/// MaintainSafeDistance's offsets); Collide inhibits it, and once resumed it
/// drives straight on for kDetour seconds before homing again.
class GoToTarget final : public PureBehaviour {
 public:
  enum In { kTargetIn, kDistance, kSpeed, kSightingsIn };
  enum Out { kLocomotorOut, kListOut, kCurrentOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "GoToTarget";
    m.description = "Drive to the target by its bearing and stereo range; mark it analysed there";
    m.inputs = {targetSlot(), SlotSpec{"distance", "number", "", false, ""},
                SlotSpec{"speed", "number", "", false, ""},
                slot("sightings", "TargetSightings", kTargetSightings, true, "What the camera sees")};
    m.outputs = {slot("locomotor", "Locomotor", kLocomotor, false),
                 slot("list", "TargetList", kTargetList, false),
                 slot("current", "CurrentTarget", kCurrentTarget, false)};
    m.params = {targetParam(),
                numberParam("distance", "m", 1.0, "How close to get (from the camera)"),
                numberParam("speed", "m/s", 0.3, "The cruise speed")};
    m.incompatible = {"Wander"};
    m.period = seconds(0.1);
    m.duration_estimate = seconds(60);
    return m;
  }
  explicit GoToTarget(const InstanceConfig&) {}
  /// Armed on a trigger: as TrackTarget, once the current target is
  /// acquired and not yet analysed.
  bool relevant(const CycleContext& ctx) override {
    const std::optional<CurrentTarget> c = currentOf(ctx, kTargetIn);
    return start_.relevant(!c || (!c->name.empty() && c->acquired && !c->analysed));
  }
  void onEnd(CycleContext&, EndReason) override { start_.ended(); }
  CycleResult cycle(CycleContext& ctx) override {
    start_.started();
    if (ctx.firstCycle()) {
      name_ = targetName(ctx, kTargetIn);
      last_frame_ = 0;
      detour_until_ = Time{0};
      if (name_.empty()) {
        ctx.raise(ExceptionKind::RuntimeError, "no current target to go to");
        return CycleResult::Failed;
      }
    }
    // Resumed after an inhibition (Collide backed away and turned): drive on
    // as it now heads for a while before homing again, to get past what it
    // hit (homing at once would lead straight back into it: the thesis's
    // "infinite cycle of approach and evasion", 5.5.5).
    if ((ctx.wakeReasons() & kWakeResumed) != 0) detour_until_ = ctx.now() + seconds(kDetour);
    if (ctx.now() < detour_until_) {
      ctx.contribute(kLocomotorOut, Velocity{0.6 * ctx.number(kSpeed), 0.0});
      return CycleResult::Continue;
    }
    const TargetSightings seen = ctx.get<TargetSightings>(kSightingsIn);
    const Sighting* s = freshSighting(seen, name_, last_frame_);
    if (s == nullptr) return CycleResult::Continue;  // keeps its last contribution
    last_frame_ = seen.frame;
    if (!s->seen || !s->ranged) {
      ctx.contribute(kLocomotorOut, Velocity{0, 0});
      return CycleResult::Continue;
    }
    const double goal = ctx.number(kDistance);
    if (s->range <= goal) {
      // Stopped before the list says it is analysed (what comes next starts
      // on that), not a cycle later when the runtime retracts the drive.
      ctx.contribute(kLocomotorOut, Velocity{0, 0});
      {
        auto list = ctx.write<TargetList>(kListOut);
        if (Target* t = list->find(name_)) {
          t->state = Target::kAnalysed;
          t->x = s->x;
          t->y = s->y;
        }
      }
      {
        // One write: between an "acquired" and an "analysed" write, a
        // TrackTarget armed on a trigger would see it acquired, not yet
        // analysed, and start again.
        auto c = ctx.write<CurrentTarget>(kCurrentOut);
        c->name = name_;
        c->acquired = true;
        c->analysed = true;
      }
      return CycleResult::Succeeded;  // the runtime then retracts the (zero) contribution
    }
    const double err = s->bearing;
    const double turn = std::clamp(1.2 * err, -0.6, 0.6);
    // Turn first when it is well off to the side; slow down over the last
    // half metre.
    const double ahead = std::max(0.0, std::cos(err));
    const double slow = std::clamp((s->range - goal) / 0.5, 0.15, 1.0);
    const double speed = std::abs(err) > 35 * kDeg ? 0.0 : ctx.number(kSpeed) * ahead * slow;
    ctx.contribute(kLocomotorOut, Velocity{speed, turn});
    return CycleResult::Continue;
  }

 private:
  static constexpr double kDetour = 3.0;  // s
  StartCondition start_;
  std::string name_;
  int64_t last_frame_ = 0;
  Time detour_until_{0};
};

// --- safe distance (5.5.5) -------------------------------------------------------------

/// The field of obstacles nearer than `distance` plus a margin, as offsets
/// to the locomotor; both 5.5.5 schemes below drive with it. Each sonar
/// reading within reach is a point (the sensor's position plus the range
/// along its axis, in the base frame) that pushes, linearly from 0 at the
/// edge of the margin to 1 at `distance` (1.5 at most, nearer still):
///   - a point in the corridor the rover sweeps going forward brakes
///     (kBrake m/s at push 1, enough to stop GoToTarget's 0.3 m/s cruise)
///     and turns to the side chosen to pass it on (a "swirl");
///   - a point beside, outside the corridor, turns away from it and, while
///     the corridor is clear, slides the rover forward, so that it follows
///     the obstacle's edge;
///   - a point behind pushes forward and turns so that the tail swings away
///     from it (turning in place swings the tail into what is beside it).
/// Pure repulsion summed with a goal's attraction has a standstill in front
/// of an obstacle (readings to either side of it cancel, and the goal pulls
/// straight back in): the thesis's "infinite cycle of approach and
/// evasion". The side to pass on is chosen when the corridor first holds a
/// point (away from the side of the corridor it is on) and kept until
/// nothing has been within reach for kForget seconds, so the rover does not
/// swing from side to side in front of it.
class ObstacleField {
 public:
  static constexpr double kBrake = 0.35;      // m/s
  static constexpr double kSlide = 0.25;      // m/s
  static constexpr double kAway = 0.8;        // rad/s
  static constexpr double kSwirl = 1.2;       // rad/s
  static constexpr double kTail = 0.8;        // rad/s
  static constexpr double kForget = 1.0;      // s
  static constexpr double kHalfWidth = 0.30;  // m: the rover's 0.22 m half width and some room
  static constexpr double kBehind = -0.10;    // m: points further back than this are behind

  void reset() { side_ = 0; }

  Velocity operator()(const Proximity& p, double distance, double margin, Time now) {
    const double reach = distance + margin;
    struct Point {
      double x, y, push;
    };
    std::vector<Point> near;
    double lean = 0;  // > 0: what is ahead is more on the left
    bool blocked = false;  // a point in the corridor
    for (const auto& r : p.readings) {
      if (!(r.range < reach)) continue;
      const Point q{r.x + r.range * std::cos(r.bearing), r.y + r.range * std::sin(r.bearing),
                    std::clamp((reach - r.range) / margin, 0.0, 1.5)};
      if (q.x > kBehind) {
        lean += q.push * q.y;
        blocked = blocked || std::abs(q.y) < kHalfWidth;
      }
      near.push_back(q);
    }
    Velocity v{0, 0};
    for (const Point& q : near) {
      const double left = q.y >= 0 ? 1.0 : -1.0;  // which side of the rover it is on
      if (q.x <= kBehind) {
        v.speed += kBrake * q.push * (std::abs(q.y) < kHalfWidth ? 1.0 : 0.0);
        v.turn_rate += kTail * q.push * left;
      } else if (std::abs(q.y) < kHalfWidth) {
        // +1: turn left, keeping it on the right.
        if (side_ == 0) side_ = lean > 0 ? -1 : 1;
        v.speed -= kBrake * q.push;
        v.turn_rate += kSwirl * side_ * q.push;
      } else {
        if (!blocked) v.speed += kSlide * q.push;  // along its edge, while the way is clear
        v.turn_rate -= kAway * q.push * left;
      }
    }
    const bool any = !near.empty();
    if (any) {
      last_near_ = now;
    } else if (toSeconds(now - last_near_) > kForget) {
      side_ = 0;
    }
    v.turn_rate = std::clamp(v.turn_rate, -1.5, 1.5);
    v.speed = std::clamp(v.speed, -0.3, 0.3);
    return v;
  }

 private:
  double side_ = 0;
  Time last_near_{0};
};

/// 5.5.5, the summation scheme: an ensure behaviour that, for as long as its
/// while block runs, adds offsets to the locomotor away from obstacles
/// nearer than `distance` (plus 0.5 m of influence). No inhibition: the
/// goal's drive and the offsets sum. The thesis writes the distance as a
/// bare 10.0: in centimetres, like MIN_PROXIMITY.
class MaintainSafeDistance final : public PureBehaviour {
 public:
  enum In { kDistance, kProximityIn };
  enum Out { kLocomotorOut };
  static constexpr double kMargin = 0.5;  // m of influence beyond the distance
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "MaintainSafeDistance";
    m.description = "Add offsets to the locomotor away from obstacles nearer than the distance";
    m.inputs = {SlotSpec{"distance", "number", "", false, ""},
                slot("proximity", "Proximity", kProximitySensor, true, "The sonar ring")};
    m.outputs = {slot("locomotor", "Locomotor", kLocomotor, false)};
    m.params = {numberParam("distance", "cm", 10.0, "The least distance to keep")};
    m.termination = Termination::Continuous;
    m.period = seconds(0.1);
    return m;
  }
  explicit MaintainSafeDistance(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) field_.reset();
    ctx.contribute(kLocomotorOut, field_(ctx.get<Proximity>(kProximityIn), ctx.number(kDistance),
                                         kMargin, ctx.now()));
    return CycleResult::Continue;
  }

 private:
  ObstacleField field_;
};

/// 5.5.5, the inhibition scheme: triggered when an obstacle comes nearer
/// than `distance`, inhibits GoToTarget (and the other drives) and steers
/// away until nothing is nearer than the distance plus 0.3 m.
class AvoidObstacles final : public PureBehaviour {
 public:
  enum In { kDistance, kProximityIn };
  enum Out { kLocomotorOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "AvoidObstacles";
    m.description = "When an obstacle is nearer than the distance, take over the wheels and steer away";
    m.inputs = {SlotSpec{"distance", "number", "", false, ""},
                slot("proximity", "Proximity", kProximitySensor, true, "The sonar ring")};
    m.outputs = {slot("locomotor", "Locomotor", kLocomotor, false)};
    m.params = {numberParam("distance", "cm", 10.0, "The least distance to keep")};
    m.incompatible = {"GoToTarget", "Wander", "MoveForward", "GotoLandmark"};
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    m.enumerated = false;  // only as a mission's ensure clause asks for it
    m.period = seconds(0.1);
    m.duration_estimate = seconds(3);
    return m;
  }
  explicit AvoidObstacles(const InstanceConfig&) {}
  bool relevant(const CycleContext& ctx) override {
    // A sonar change starts it only with an obstacle too near; its timer
    // cycles (running) always run, to see that it is clear.
    return !ctx.triggered(kProximityIn) ||
           ctx.get<Proximity>(kProximityIn).min_range < ctx.number(kDistance);
  }
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) field_.reset();
    const Proximity p = ctx.get<Proximity>(kProximityIn);
    const double d = ctx.number(kDistance);
    if (p.min_range > d + 0.3) return CycleResult::Succeeded;
    Velocity v = field_(p, d, 0.3, ctx.now());
    if (std::abs(v.turn_rate) < 0.3) v.turn_rate = v.turn_rate < 0 ? -0.3 : 0.3;
    ctx.contribute(kLocomotorOut, v);
    return CycleResult::Continue;
  }

 private:
  ObstacleField field_;
};

}  // namespace

std::vector<TargetSpec> targetFieldTargets() {
  // sstar_sim's palette (world.cpp): red, green, blue.
  return {{"red", 0.9, 0.1, 0.1, 0.5}, {"green", 0.1, 0.75, 0.1, 0.5}, {"blue", 0.1, 0.2, 0.9, 0.5}};
}

void validateTargets(const std::vector<TargetSpec>& targets) {
  for (size_t k = 0; k < targets.size(); ++k) {
    const TargetSpec& t = targets[k];
    const std::string which = "target " + std::to_string(k + 1) + " ('" + t.name + "')";
    if (!validName(t.name)) {
      throw std::invalid_argument(which + ": the name must be letters, digits and '_', "
                                          "not starting with a digit");
    }
    for (size_t j = 0; j < k; ++j) {
      if (targets[j].name == t.name) throw std::invalid_argument(which + ": the name is taken");
    }
    for (double c : {t.r, t.g, t.b}) {
      if (!(c >= 0 && c <= 1)) throw std::invalid_argument(which + ": colour components are in [0, 1]");
    }
    if (!(t.diameter > 0 && t.diameter <= 10)) {
      throw std::invalid_argument(which + ": the diameter must be in (0, 10] m");
    }
  }
}

TargetRepresentations addTargetRepresentations(Network& net,
                                               const std::vector<TargetSpec>& targets) {
  validateTargets(targets);
  TargetList list;
  for (const auto& t : targets) list.targets.push_back(Target{t});
  TargetRepresentations r;
  r.list = std::make_shared<TargetListRepresentation>(kTargetList, std::move(list));
  net.addRepresentation(r.list);
  r.current = net.add<CurrentTarget>(kCurrentTarget);
  r.sightings = net.add<TargetSightings>(kTargetSightings);
  return r;
}

void addTargetsToCatalog(mission::Catalog& catalog, const std::vector<TargetSpec>& targets) {
  validateTargets(targets);
  using mission::FieldInfo;
  using mission::RepresentationInfo;
  using mission::RepresentationRole;
  RepresentationInfo list;
  list.name = kTargetList;
  list.type = "TargetList";
  list.role = RepresentationRole::Internal;
  list.description = "The mission's targets in visiting order";
  list.fields = {{"count", "int", "", "Targets in the list"},
                 {"analysed", "int", "", "Targets analysed so far"},
                 {"head", "string", "", "The first target not analysed"}};
  for (const auto& t : targets) list.fields.push_back({t.name, "string", "", "Names this target"});
  catalog.addRepresentation(list);
  RepresentationInfo current;
  current.name = kCurrentTarget;
  current.type = "CurrentTarget";
  current.role = RepresentationRole::Internal;
  current.description = "The target the mission works on";
  current.fields = {{"name", "string", "", ""},
                    {"acquired", "bool", "", "Found and centred by ScanForTarget"},
                    {"analysed", "bool", "", "Reached by GoToTarget"}};
  catalog.addRepresentation(current);
  RepresentationInfo sightings;
  sightings.name = kTargetSightings;
  sightings.type = "TargetSightings";
  sightings.role = RepresentationRole::Internal;
  sightings.description = "What the last stereo frame showed of each target";
  sightings.fields = {{"frame", "int", "", ""},
                      {"stamp", "double", "s", ""},
                      {"mast_yaw", "double", "rad", ""},
                      {"seen", "string", "", "The targets in view, comma-separated"}};
  catalog.addRepresentation(sightings);
  for (const auto& t : targets) {
    mission::SymbolInfo s;
    s.name = symbolOf(t.name);
    s.kind = mission::SymbolInfo::Kind::Field;
    s.representation = kTargetList;
    s.field = t.name;
    s.description = "The target '" + t.name + "' of the list";
    catalog.addSymbol(s);
  }
}

void registerTargetBehaviours(BehaviourRegistry& registry) {
  behaviour_util::registerMissing<SelectCurrentTarget, ScanForTarget, TrackTarget, GoToTarget,
                                  UpdateTargetList, LookForTargets, MaintainSafeDistance,
                                  AvoidObstacles>(registry);
}

}  // namespace robot
}  // namespace sstar
