// The panorama mission of thesis 3.1.5: the representations and behaviours
// of landmarks.h, whose comment block describes what each behaviour does and
// the numbers it uses.
#include "sstar_mission/landmarks.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "behaviour_util.h"
#include "sstar_vision/colour.h"
#include "sstar_vision/landmark.h"
#include "sstar_vision/panorama.h"
#include "sstar_vision/pipeline.h"

namespace sstar {

using namespace robot;

namespace {
std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}
}  // namespace

FieldTable<Landmark> RepresentationTraits<Landmark>::fields() {
  return FieldTable<Landmark>()
      .add("name", [](const Landmark& l) { return Value(l.spec.name); })
      .add("x", [](const Landmark& l) { return Value(l.spec.x); })
      .add("y", [](const Landmark& l) { return Value(l.spec.y); })
      .add("radius", [](const Landmark& l) { return Value(l.spec.radius); })
      .add("height", [](const Landmark& l) { return Value(l.spec.height); })
      .add("found", &Landmark::found)
      .add("bearing", &Landmark::bearing)
      .add("range", &Landmark::range)
      .add("odom_x", &Landmark::odom_x)
      .add("odom_y", &Landmark::odom_y)
      .add("stamp", &Landmark::stamp)
      .add("frame", &Landmark::frame)
      .add("measurements", &Landmark::measurements);
}

FieldTable<LandmarkSightings> RepresentationTraits<LandmarkSightings>::fields() {
  // Names only: the specs, the mount and the per-landmark details stay out
  // of predicates and mirrors.
  return FieldTable<LandmarkSightings>()
      .add("frame", &LandmarkSightings::frame)
      .add("stamp", &LandmarkSightings::stamp)
      .add("mast_yaw", &LandmarkSightings::mast_yaw)
      .add("mast_busy", &LandmarkSightings::mast_busy)
      .add("seen",
           [](const LandmarkSightings& s) {
             std::vector<std::string> names;
             for (const auto& l : s.landmarks) {
               if (l.seen) names.push_back(l.name);
             }
             return Value(joinNames(names));
           })
      .add("wanted", [](const LandmarkSightings& s) {
        std::vector<std::string> names;
        for (const auto& l : s.landmarks) {
          if (l.wanted > 0) names.push_back(l.name);
        }
        return Value(joinNames(names));
      });
}

FieldTable<Panorama> RepresentationTraits<Panorama>::fields() {
  // Metadata only: the pixels stay out of predicates and mirrors.
  return FieldTable<Panorama>()
      .add("snapshots",
           [](const Panorama& p) { return Value(static_cast<int64_t>(p.snapshots.size())); })
      .add("width", &Panorama::width)
      .add("height", &Panorama::height)
      .add("yaw_left", &Panorama::yaw_left)
      .add("yaw_right", &Panorama::yaw_right)
      .add("focal", &Panorama::focal)
      .add("x", &Panorama::x)
      .add("y", &Panorama::y)
      .add("sequence", &Panorama::sequence)
      .add("stamp", &Panorama::stamp);
}

FieldTable<Localization> RepresentationTraits<Localization>::fields() {
  return FieldTable<Localization>()
      .add("valid", &Localization::valid)
      .add("x", &Localization::x)
      .add("y", &Localization::y)
      .add("theta", &Localization::theta)
      .add("correction_x", &Localization::correction_x)
      .add("correction_y", &Localization::correction_y)
      .add("correction_theta", &Localization::correction_theta)
      .add("residual", &Localization::residual)
      .add("landmarks", &Localization::landmarks)
      .add("used", &Localization::used)
      .add("stamp", &Localization::stamp);
}

namespace robot {

namespace {

// kDeg and kMaxMastYaw (FindLandmark's sweep looks within 90 degrees;
// centring and tracking may turn as far as that) and the manifest helpers.
using namespace behaviour_util;

/// `a` wrapped into (-pi, pi].
double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

}  // namespace

void CameraMount::cameraAt(double yaw, double& x, double& y) const {
  x = mast_x + camera_forward * std::cos(yaw) - camera_left * std::sin(yaw);
  y = mast_y + camera_forward * std::sin(yaw) + camera_left * std::cos(yaw);
}

const LandmarkSighting* LandmarkSightings::find(const std::string& name) const {
  for (const auto& l : landmarks) {
    if (l.name == name) return &l;
  }
  return nullptr;
}
LandmarkSighting* LandmarkSightings::find(const std::string& name) {
  return const_cast<LandmarkSighting*>(static_cast<const LandmarkSightings*>(this)->find(name));
}
bool LandmarkSightings::anyWanted() const {
  return std::any_of(landmarks.begin(), landmarks.end(),
                     [](const LandmarkSighting& l) { return l.wanted > 0; });
}

double Panorama::columnOfYaw(double yaw) const {
  const double mid = yaw_left - width / (2 * focal);
  return (yaw_left - (mid + wrap(yaw - mid))) * focal - 0.5;
}

std::shared_ptr<TypedRepresentation<Landmark>> LandmarkRepresentations::find(
    const std::string& name) const {
  for (const auto& l : landmarks) {
    if (l->name() == name) return l;
  }
  return nullptr;
}

namespace {

// --- geometry ----------------------------------------------------------------------

struct Point {
  double x = 0, y = 0;
};

/// A point of the odometry frame in the rover's frame (base_footprint) at `pose`.
Point inBase(const Pose2D& pose, double ox, double oy) {
  const double dx = ox - pose.x, dy = oy - pose.y;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {c * dx + s * dy, -s * dx + c * dy};
}

/// A point of the rover's frame at `pose` in the odometry frame.
Point inOdom(const Pose2D& pose, const Point& p) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  return {pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
}

/// The landmark's axis in base_footprint, from the camera's bearing and
/// horizontal range at mast yaw `yaw` (landmarks.h).
Point axisInBase(const CameraMount& mount, double yaw, double camera_bearing, double range_h) {
  Point c;
  mount.cameraAt(yaw, c.x, c.y);
  return {c.x + range_h * std::cos(yaw + camera_bearing),
          c.y + range_h * std::sin(yaw + camera_bearing)};
}

/// The mast yaw that puts the point `p` (base_footprint) on the left
/// camera's optical axis: the camera sits camera_left to the side of the
/// yaw axis, so the axis looks asin(camera_left / d) to the right of the
/// point's direction from the yaw axis.
double yawToward(const CameraMount& mount, const Point& p) {
  const double dx = p.x - mount.mast_x, dy = p.y - mount.mast_y;
  const double d = std::hypot(dx, dy);
  const double a = std::atan2(dy, dx);
  if (d <= std::abs(mount.camera_left) + 1e-6) return a;
  return wrap(a - std::asin(mount.camera_left / d));
}

/// The horizontal distance from the left camera to `p` (base_footprint).
double fromCamera(const CameraMount& mount, double yaw, const Point& p) {
  Point c;
  mount.cameraAt(yaw, c.x, c.y);
  return std::hypot(p.x - c.x, p.y - c.y);
}

// --- images ---------------------------------------------------------------------------

/// An rgb8 or bgr8 image as an RGB cv::Mat: wrapped (rgb8, no copy; valid
/// while `im` is) or converted into `converted` (bgr8).
cv::Mat rgbView(const Image& im, cv::Mat& converted) {
  const bool rgb = im.encoding == "rgb8", bgr = im.encoding == "bgr8";
  if (!rgb && !bgr) {
    throw std::invalid_argument("image encoding '" + im.encoding + "' (rgb8 or bgr8 wanted)");
  }
  if (im.width == 0 || im.height == 0 || im.width > 16384 || im.height > 16384 ||
      im.step < im.width * 3 || im.data.size() < static_cast<size_t>(im.step) * im.height) {
    throw std::invalid_argument("image of " + std::to_string(im.width) + " x " +
                                std::to_string(im.height) + " has too few bytes");
  }
  cv::Mat m(static_cast<int>(im.height), static_cast<int>(im.width), CV_8UC3,
            const_cast<uint8_t*>(im.data.data()), im.step);
  if (rgb) return m;
  cv::cvtColor(m, converted, cv::COLOR_BGR2RGB);
  return converted;
}

std::shared_ptr<const Image> toImage(const cv::Mat& rgb) {
  auto im = std::make_shared<Image>();
  im->width = static_cast<uint32_t>(rgb.cols);
  im->height = static_cast<uint32_t>(rgb.rows);
  im->encoding = "rgb8";
  im->step = im->width * 3;
  im->data.resize(static_cast<size_t>(im->step) * im->height);
  for (int v = 0; v < rgb.rows; ++v) {
    std::copy(rgb.ptr<uint8_t>(v), rgb.ptr<uint8_t>(v) + im->step,
              im->data.begin() + static_cast<std::ptrdiff_t>(v) * im->step);
  }
  return im;
}

vision::Intrinsics intrinsicsOf(const StereoFrame& f) {
  vision::Intrinsics k;
  k.width = static_cast<int>(f.width);
  k.height = static_cast<int>(f.height);
  k.fx = f.fx;
  k.fy = f.fy;
  k.cx = f.cx;
  k.cy = f.cy;
  return k;
}

// --- specs -----------------------------------------------------------------------------

double saturation(const Paint& p) { return vision::rgbToHsv(p.r, p.g, p.b)[1]; }

/// The vision descriptor of a landmark (landmarks.h, LandmarkSpec).
vision::LandmarkDescriptor descriptorOf(const LandmarkSpec& spec) {
  vision::ColourTolerance tol;
  tol.min_light = spec.min_light;
  tol.max_light = spec.max_light;
  const vision::ColourRange body =
      vision::ColourRange::around(spec.colour.r, spec.colour.g, spec.colour.b, tol);
  const vision::ColourRange pattern =
      vision::ColourRange::around(spec.pattern.r, spec.pattern.g, spec.pattern.b, tol);
  const bool body_key = saturation(spec.colour) >= saturation(spec.pattern);
  vision::LandmarkDescriptor d;
  d.name = spec.name;
  d.colour = body_key ? body : pattern;
  d.pattern_colour = body_key ? pattern : body;
  d.size = {vision::Shape::kUprightCylinder, 2 * spec.radius, spec.height};
  return d;
}

// --- manifests ---------------------------------------------------------------------

ParamSpec landmarkParam(const char* name, const char* what) {
  ParamSpec p;
  p.name = name;
  p.slot = name;
  p.kinds = kRepresentationArg;
  p.description = what;
  return p;
}
SlotSpec landmarkSlot(const char* name, const char* default_rep = "") {
  return SlotSpec{name, "Landmark", default_rep, false, "The landmark (A, B)"};
}
SlotSpec sightingsIn() {
  return slot("sightings", "LandmarkSightings", kLandmarkSightings, true, "What the camera sees");
}
SlotSpec sightingsOut() {
  return slot("sightings", "LandmarkSightings", kLandmarkSightings, false,
              "Counts this behaviour among those that want landmarks seen");
}

// --- behaviour helpers ---------------------------------------------------------------

/// The landmark bound to an input slot, as its representation: the
/// landmark behaviours read it and record their measurements in it (the
/// thesis's "execute using the information contained in representation A").
TypedRepresentation<Landmark>& landmarkRep(const CycleContext& ctx, size_t slot) {
  auto* t = dynamic_cast<TypedRepresentation<Landmark>*>(&ctx.input(slot));
  if (t == nullptr)
    throw std::logic_error("representation '" + ctx.input(slot).name() + "' is not a Landmark");
  return *t;
}

/// The value of an output slot's representation (the behaviour's own
/// earlier write; CycleContext reads inputs only).
template <class T>
T outputValue(const CycleContext& ctx, size_t slot) {
  auto* t = dynamic_cast<TypedRepresentation<T>*>(&ctx.output(slot));
  if (t == nullptr)
    throw std::logic_error("representation '" + ctx.output(slot).name() +
                           "' is not of the requested type");
  return t->get();
}

CycleResult fail(const CycleContext& ctx, const std::string& why) {
  // Why, beside the runtime's own behaviour-failed record.
  ctx.raise(ExceptionKind::RuntimeError, ctx.instanceId() + ": " + why);
  return CycleResult::Failed;
}

/// What a behaviour needs of the sightings for one landmark, copied out
/// under one read lock.
struct FrameView {
  int64_t frame = 0;
  double stamp = 0;
  double mast_yaw = 0;
  bool mast_busy = false;
  double mast_stamp = 0;
  Pose2D pose;
  CameraMount mount;
  bool listed = false;  // the landmark is among the sightings'
  LandmarkSighting landmark;
  /// Seen well enough to measure: still mast, ranged, not cut by the side.
  bool usable() const {
    return listed && landmark.seen && landmark.ranged && !landmark.cut && !mast_busy;
  }
};

FrameView viewOf(const CycleContext& ctx, size_t sightings_in, const std::string& name) {
  auto s = ctx.read<LandmarkSightings>(sightings_in);
  FrameView v;
  v.frame = s->frame;
  v.stamp = s->stamp;
  v.mast_yaw = s->mast_yaw;
  v.mast_busy = s->mast_busy;
  v.mast_stamp = s->mast_stamp;
  v.pose = s->pose;
  v.mount = s->mount;
  if (const LandmarkSighting* l = s->find(name)) {
    v.listed = true;
    v.landmark = *l;
  }
  return v;
}

/// Records a usable sighting as the landmark's measurement (once per frame,
/// however many behaviours see it).
void record(const CycleContext& ctx, size_t landmark_in, const FrameView& v) {
  auto l = landmarkRep(ctx, landmark_in).write(ctx.instanceId(), ctx.now());
  if (l->found && l->frame >= v.frame) return;
  l->found = true;
  l->bearing = v.landmark.bearing;
  l->range = v.landmark.range;
  l->range_sigma = v.landmark.range_sigma;
  l->bearing_sigma = v.landmark.bearing_sigma;
  l->pose = v.pose;
  l->odom_x = v.landmark.x;
  l->odom_y = v.landmark.y;
  l->stamp = v.stamp;
  l->frame = v.frame;
  ++l->measurements;
}

/// Counts a behaviour among those that want a landmark seen, for as long as
/// it runs (LookForLandmarks looks only while some landmark is wanted).
class Want {
 public:
  /// False when `name` is not among the landmarks looked for; `known` then
  /// lists them.
  bool take(const CycleContext& ctx, size_t sightings_out, const std::string& name,
            std::string& known) {
    release(ctx, sightings_out);
    auto s = ctx.write<LandmarkSightings>(sightings_out);
    LandmarkSighting* l = s->find(name);
    if (l == nullptr) {
      std::vector<std::string> names;
      for (const auto& k : s->landmarks) names.push_back(k.name);
      known = names.empty() ? "none" : joinNames(names);
      return false;
    }
    ++l->wanted;
    name_ = name;
    held_ = true;
    return true;
  }
  void release(const CycleContext& ctx, size_t sightings_out) {
    if (!held_) return;
    held_ = false;
    auto s = ctx.write<LandmarkSightings>(sightings_out);
    if (LandmarkSighting* l = s->find(name_)) l->wanted = std::max(0, l->wanted - 1);
  }

 private:
  std::string name_;
  bool held_ = false;
};

// --- vision --------------------------------------------------------------------------

/// The supporting behaviour that looks (landmarks.h): on every stereo
/// frame, while some landmark is wanted, runs the vision pipeline for every
/// landmark of the list and writes what it saw.
class LookForLandmarks final : public PureBehaviour {
 public:
  enum In { kStereoIn, kMastIn, kPoseIn, kSightingsIn };
  enum Out { kSightingsOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "LookForLandmarks";
    m.description = "Find the landmarks in each stereo frame: bearing and range from the rover";
    m.inputs = {slot("stereo", "StereoCameraImage", kStereoCameraImage, true, "The camera"),
                slot("mast", "MastState", kMastState, false, "Where the camera looks"),
                slot("pose", "Pose", kPose, false, "Odometry"),
                slot("landmarks", "LandmarkSightings", kLandmarkSightings, false,
                     "What to look for, and whether anyone wants it")};
    m.outputs = {slot("sightings", "LandmarkSightings", kLandmarkSightings, false)};
    m.termination = Termination::Continuous;
    m.start_mode = StartMode::OnTrigger;
    m.reactive = true;
    return m;
  }
  explicit LookForLandmarks(const InstanceConfig&) {}
  /// Vision costs a few milliseconds a frame: it runs only while a landmark
  /// behaviour wants a landmark seen.
  bool relevant(const CycleContext& ctx) override {
    return ctx.read<LandmarkSightings>(kSightingsIn)->anyWanted();
  }
  CycleResult cycle(CycleContext& ctx) override {
    const StereoFrame f = ctx.get<StereoFrame>(kStereoIn);
    if (!f.left || !f.right || f.frame == last_frame_) return CycleResult::Continue;
    last_frame_ = f.frame;
    if (!relevant(ctx)) return CycleResult::Continue;
    try {
      see(ctx, f);
    } catch (const std::invalid_argument& e) {
      // A frame the pipeline cannot take (size, encoding): said once per
      // kind of problem, not every frame.
      if (e.what() != last_error_) {
        last_error_ = e.what();
        ctx.raise(ExceptionKind::RuntimeError,
                  std::string("stereo frame ") + std::to_string(f.frame) + ": " + e.what());
      }
    }
    return CycleResult::Continue;
  }

 private:
  void see(CycleContext& ctx, const StereoFrame& f) {
    if (descriptors_.empty()) {
      auto s = ctx.read<LandmarkSightings>(kSightingsIn);
      for (const auto& spec : s->specs) descriptors_.push_back(descriptorOf(spec));
      mount_ = s->mount;
    }
    if (descriptors_.empty()) return;
    vision::StereoRig rig;
    rig.camera = intrinsicsOf(f);
    rig.baseline = f.baseline;
    if (!pipeline_ || pipeline_->rig().camera.width != rig.camera.width ||
        pipeline_->rig().camera.height != rig.camera.height ||
        pipeline_->rig().camera.fx != rig.camera.fx || pipeline_->rig().camera.fy != f.fy ||
        pipeline_->rig().camera.cx != f.cx || pipeline_->rig().camera.cy != f.cy ||
        pipeline_->rig().baseline != f.baseline) {
      pipeline_ = std::make_unique<vision::StereoPipeline>(rig);
    }
    cv::Mat lc, rc;
    const cv::Mat left = rgbView(*f.left, lc), right = rgbView(*f.right, rc);
    const vision::FrameResult& r = pipeline_->process(left, right, {}, descriptors_);
    const MastState mast = ctx.get<MastState>(kMastIn);
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);

    std::vector<LandmarkSighting> seen(descriptors_.size());
    for (size_t k = 0; k < descriptors_.size(); ++k) {
      describe(r.landmarks[k], descriptors_[k], rig, mast.yaw, pose, seen[k]);
    }
    auto out = ctx.write<LandmarkSightings>(kSightingsOut);
    out->frame = f.frame;
    out->stamp = f.stamp;
    out->mast_yaw = mast.yaw;
    out->mast_busy = mast.busy || !mast.known;
    out->mast_stamp = toSeconds(ctx.input(kMastIn).meta().stamp);
    out->pose = pose;
    for (size_t k = 0; k < seen.size(); ++k) {
      LandmarkSighting* l = out->find(descriptors_[k].name);
      if (l == nullptr) continue;
      seen[k].wanted = l->wanted;  // the counts are the wanting behaviours'
      *l = std::move(seen[k]);
    }
  }

  void describe(const vision::Observation& o, const vision::LandmarkDescriptor& d,
                const vision::StereoRig& rig, double yaw, const Pose2D& pose,
                LandmarkSighting& s) const {
    s.name = d.name;
    s.seen = o.detection.seen;
    if (!s.seen) return;
    s.cut = o.detection.cut_horizontally;
    s.camera_bearing = o.detection.bearing;
    // 1.5 px (docs/vision.md's bearing tolerance) and 2 mrad for the mast's yaw.
    s.bearing_sigma = 1.5 / rig.camera.fx + 0.002;
    if (!o.range.valid) {
      s.bearing = wrap(yaw + o.detection.bearing);
      s.reason =
          std::string("stereo: ") + o.stereo.reason + "; apparent size: " + o.from_size.reason;
      return;
    }
    const double r = o.range.range;
    const double range_h = r * std::cos(o.detection.elevation);
    const Point p = axisInBase(mount_, yaw, o.detection.bearing, range_h);
    s.ranged = true;
    s.camera_range = r;
    s.bearing = std::atan2(p.y, p.x);
    s.range = std::hypot(p.x, p.y);
    const bool stereo = o.range.source == vision::RangeSource::kStereo;
    s.range_source = vision::rangeSourceName(o.range.source);
    // docs/vision.md's tolerances: a quarter pixel of disparity, or two
    // pixels of the apparent height (width when cut), and 5 cm.
    const double size = o.detection.cut_vertically ? d.size.width : d.size.height;
    s.range_sigma = (stereo ? 0.25 * r * r / rig.focalBaseline()
                            : 2.0 * r * r / (rig.camera.fy * std::max(size, 1e-3))) +
                    0.05;
    const Point q = inOdom(pose, p);
    s.x = q.x;
    s.y = q.y;
  }

  int64_t last_frame_ = 0;
  std::string last_error_;
  std::unique_ptr<vision::StereoPipeline> pipeline_;
  std::vector<vision::LandmarkDescriptor> descriptors_;
  CameraMount mount_;
};

// --- the panorama ------------------------------------------------------------------

/// 3.1.5's "take snapshot()": the left image of a fresh frame, taken with
/// the mast still, into the panorama (landmarks.h).
class TakeSnapshot final : public PureBehaviour {
 public:
  enum In { kStereoIn, kMastIn, kPoseIn };
  enum Out { kPanoramaOut };
  static constexpr double kTimeout = 5.0;       // s without a usable frame: fail
  static constexpr double kSameYaw = 2 * kDeg;  // a snapshot this close replaces the older
  static constexpr double kSamePlace = 0.25;    // m: further, a new panorama
  static constexpr size_t kMaxSnapshots = 64;   // buildPanorama's limit
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "TakeSnapshot";
    m.description = "Add the left camera's view to the panorama and rebuild it";
    m.inputs = {slot("stereo", "StereoCameraImage", kStereoCameraImage, true, "The camera"),
                slot("mast", "MastState", kMastState, true, "The mast's measured yaw"),
                slot("pose", "Pose", kPose, false, "Odometry: the heading")};
    m.outputs = {slot("panorama", "Panorama", kPanorama, false)};
    m.period = seconds(0.2);
    m.duration_estimate = seconds(1);
    return m;
  }
  explicit TakeSnapshot(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) {
      started_ = ctx.now();
      after_ = ctx.now();
    }
    const MastState mast = ctx.get<MastState>(kMastIn);
    if (!mast.known || mast.busy) {
      after_ = std::max(after_, ctx.now());  // only frames taken after it stopped
    } else {
      const StereoFrame f = ctx.get<StereoFrame>(kStereoIn);
      if (f.left && seconds(f.stamp) > after_) {
        try {
          take(ctx, f, mast);
        } catch (const std::invalid_argument& e) {
          return fail(ctx, std::string("the panorama cannot be built: ") + e.what());
        }
        return CycleResult::Succeeded;
      }
    }
    if (ctx.now() - started_ > seconds(kTimeout)) {
      return fail(ctx, !mast.known ? "no mast state: the camera's yaw is unknown"
                       : mast.busy ? "the mast did not stop moving within 5 s"
                                   : "no stereo frame within 5 s");
    }
    return CycleResult::Continue;
  }

 private:
  void take(CycleContext& ctx, const StereoFrame& f, const MastState& mast) {
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);
    // Built on a copy, outside the representation's lock (it takes tens of
    // milliseconds); only this behaviour writes the panorama.
    Panorama pano = outputValue<Panorama>(ctx, kPanoramaOut);
    PanoramaSnapshot shot;
    shot.image = f.left;
    shot.mast_yaw = mast.yaw;
    shot.heading = pose.theta;
    shot.yaw = wrap(pose.theta + mast.yaw);
    shot.x = pose.x;
    shot.y = pose.y;
    shot.stamp = f.stamp;
    shot.frame = f.frame;
    const bool elsewhere = pano.snapshots.empty() ||
                           std::hypot(pose.x - pano.x, pose.y - pano.y) > kSamePlace ||
                           pano.snapshots.front().image->width != f.left->width ||
                           pano.snapshots.front().image->height != f.left->height;
    if (elsewhere) {
      pano.snapshots.clear();
      ++pano.sequence;
      pano.x = pose.x;
      pano.y = pose.y;
    }
    auto same = std::find_if(
        pano.snapshots.begin(), pano.snapshots.end(),
        [&](const PanoramaSnapshot& s) { return std::abs(wrap(s.yaw - shot.yaw)) < kSameYaw; });
    if (same != pano.snapshots.end()) pano.snapshots.erase(same);
    pano.snapshots.push_back(shot);
    if (pano.snapshots.size() > kMaxSnapshots) pano.snapshots.erase(pano.snapshots.begin());

    std::vector<cv::Mat> keep(pano.snapshots.size());  // converted bgr8 images
    std::vector<vision::Snapshot> snaps;
    for (size_t k = 0; k < pano.snapshots.size(); ++k) {
      snaps.push_back({rgbView(*pano.snapshots[k].image, keep[k]), pano.snapshots[k].yaw});
    }
    const vision::Panorama built = vision::buildPanorama(snaps, intrinsicsOf(f));
    pano.image = toImage(built.image);
    pano.width = static_cast<uint32_t>(built.image.cols);
    pano.height = static_cast<uint32_t>(built.image.rows);
    pano.yaw_left = built.yaw_left;
    pano.yaw_right = built.yawRight();
    pano.focal = built.focal;
    pano.cy = built.cy;
    pano.stamp = f.stamp;
    ctx.set(kPanoramaOut, std::move(pano));
  }

  Time started_{0}, after_{0};
};

// --- find, track, approach ---------------------------------------------------------

/// 3.1.5's "find landmark (A)": turns the mast until the landmark is seen,
/// centres it, records its bearing and range (landmarks.h).
class FindLandmark final : public PureBehaviour {
 public:
  enum In { kLandmarkIn, kSightingsIn, kMastIn, kPoseIn };
  enum Out { kMastOut, kSightingsOut };
  static constexpr double kCentred = 2.5 * kDeg;
  static constexpr int kCentring = 3;      // attempts at centring it
  static constexpr int kUnranged = 5;      // frames seen without a range: fail
  static constexpr int kFramesHere = 2;    // still frames without it: the next direction
  static constexpr double kNoFrames = 10;  // s without a still frame: fail
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "FindLandmark";
    m.description = "Turn the mast until the landmark is seen; record its bearing and range";
    m.inputs = {landmarkSlot("landmark"), sightingsIn(),
                slot("mast", "MastState", kMastState, false),
                slot("pose", "Pose", kPose, false, "Odometry")};
    m.outputs = {slot("mast", "CameraMast", kCameraMast, false), sightingsOut()};
    m.params = {landmarkParam("landmark", "The landmark to find (A, B)")};
    m.period = seconds(0.2);
    m.duration_estimate = seconds(10);
    return m;
  }
  explicit FindLandmark(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) return start(ctx);
    const FrameView v = viewOf(ctx, kSightingsIn, name_);
    const MastState mast = ctx.get<MastState>(kMastIn);
    // A frame taken after the last command and processed with a mast state
    // from after it, the mast still.
    if (v.frame <= last_frame_ || v.stamp <= commanded_at_ || v.mast_stamp <= commanded_at_ ||
        mast.busy || v.mast_busy) {
      if (ctx.now() - progress_ > seconds(kNoFrames)) {
        return fail(ctx, "no stereo frame with the mast still for 10 s");
      }
      return CycleResult::Continue;
    }
    last_frame_ = v.frame;
    progress_ = ctx.now();
    const LandmarkSighting& l = v.landmark;
    if (l.seen && !l.cut && l.ranged) {
      const Point p{l.range * std::cos(l.bearing), l.range * std::sin(l.bearing)};
      const double yaw = std::clamp(yawToward(v.mount, p), -kMaxMastYaw, kMaxMastYaw);
      // Centred, or as centred as the mast goes.
      if (std::abs(l.camera_bearing) <= kCentred || centring_ >= kCentring ||
          std::abs(wrap(yaw - v.mast_yaw)) < 0.5 * kDeg) {
        record(ctx, kLandmarkIn, v);
        return CycleResult::Succeeded;
      }
      ++centring_;
      command(ctx, mast, yaw, v.stamp);
      return CycleResult::Continue;
    }
    if (l.seen && !l.ranged) {
      if (++unranged_ >= kUnranged) {
        return fail(ctx, "landmark '" + name_ + "' is seen but not ranged (" + l.reason + ")");
      }
      return CycleResult::Continue;
    }
    if (l.seen && centring_ < kCentring) {  // cut by the image's side: turn towards it
      ++centring_;
      command(ctx, mast, v.mast_yaw + l.camera_bearing, v.stamp);
      return CycleResult::Continue;
    }
    if (++frames_here_ < kFramesHere) return CycleResult::Continue;
    if (next_ >= sweep_.size()) {
      return fail(ctx,
                  "landmark '" + name_ + "' not found turning the mast 90 degrees either side");
    }
    command(ctx, mast, sweep_[next_++], v.stamp);
    return CycleResult::Continue;
  }
  void onEnd(CycleContext& ctx, EndReason) override { want_.release(ctx, kSightingsOut); }

 private:
  CycleResult start(CycleContext& ctx) {
    const Landmark l = ctx.get<Landmark>(kLandmarkIn);
    name_ = l.spec.name;
    std::string known;
    if (!want_.take(ctx, kSightingsOut, name_, known)) {
      return fail(ctx, "landmark '" + name_ + "' is not one the camera looks for (" + known + ")");
    }
    const MastState mast = ctx.get<MastState>(kMastIn);
    const FrameView v = viewOf(ctx, kSightingsIn, name_);
    // Where the last measurement puts it, where the mast looks now, then
    // across the half circle ahead.
    std::vector<double> yaws;
    if (l.found) {
      const Point p = inBase(ctx.get<Pose2D>(kPoseIn), l.odom_x, l.odom_y);
      const double yaw = yawToward(v.mount, p);
      if (std::abs(yaw) <= kMaxMastYaw) yaws.push_back(yaw);
    }
    yaws.push_back(std::clamp(wrap(mast.yaw), -kMaxMastYaw, kMaxMastYaw));
    for (double d : {0.0, 45.0, 90.0, -45.0, -90.0}) yaws.push_back(d * kDeg);
    sweep_.clear();
    for (double y : yaws) {
      const bool dup = std::any_of(sweep_.begin(), sweep_.end(),
                                   [&](double s) { return std::abs(s - y) < 10 * kDeg; });
      if (!dup) sweep_.push_back(y);
    }
    next_ = 0;
    last_frame_ = v.frame;
    centring_ = unranged_ = 0;
    progress_ = ctx.now();
    command(ctx, mast, sweep_[next_++], toSeconds(ctx.now()));
    return CycleResult::Continue;
  }
  void command(CycleContext& ctx, const MastState& mast, double yaw, double now_stamp) {
    ctx.set(kMastOut, turnedTo(mast, yaw));
    commanded_at_ = std::max(now_stamp, toSeconds(ctx.now()));
    frames_here_ = 0;
  }

  std::string name_;
  Want want_;
  std::vector<double> sweep_;
  size_t next_ = 0;
  int64_t last_frame_ = 0;
  double commanded_at_ = 0;  // s: frames captured before it are not looked at
  Time progress_{0};         // when the last still frame was looked at
  int frames_here_ = 0, centring_ = 0, unranged_ = 0;
};

/// 3.1.5's "track landmark (A)": keeps the landmark centred (landmarks.h).
class TrackLandmark final : public PureBehaviour {
 public:
  enum In { kLandmarkIn, kSightingsIn, kMastIn, kPoseIn };
  enum Out { kMastOut, kSightingsOut };
  static constexpr double kDeadband = 1.5 * kDeg;
  static constexpr double kLostAfter = 1.0;  // s
  static constexpr double kLead = 0.25;      // s of the rover's turn rate
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "TrackLandmark";
    m.description = "Keep the landmark centred with the mast while the rover moves";
    m.inputs = {landmarkSlot("landmark"), sightingsIn(),
                slot("mast", "MastState", kMastState, false),
                slot("pose", "Pose", kPose, false, "Odometry")};
    m.outputs = {slot("mast", "CameraMast", kCameraMast, false), sightingsOut()};
    m.params = {landmarkParam("landmark", "The landmark to track (A, B)")};
    m.termination = Termination::Continuous;
    m.period = seconds(0.2);
    return m;
  }
  explicit TrackLandmark(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) {
      const Landmark l = ctx.get<Landmark>(kLandmarkIn);
      name_ = l.spec.name;
      std::string known;
      if (!want_.take(ctx, kSightingsOut, name_, known)) {
        return fail(ctx,
                    "landmark '" + name_ + "' is not one the camera looks for (" + known + ")");
      }
      estimate_.reset();
      if (l.found) estimate_ = Point{l.odom_x, l.odom_y};
      last_seen_ = ctx.now();
      last_frame_ = 0;
      commanded_ = NAN;
      swing_ = 0;
    }
    const FrameView v = viewOf(ctx, kSightingsIn, name_);
    const MastState mast = ctx.get<MastState>(kMastIn);
    double image_yaw = NAN;  // where the image says it is, without an estimate
    if (v.frame > last_frame_) {
      last_frame_ = v.frame;
      if (v.landmark.seen && !v.landmark.cut) {
        last_seen_ = ctx.now();
        swing_ = 0;
        if (v.usable()) {
          estimate_ = Point{v.landmark.x, v.landmark.y};
          record(ctx, kLandmarkIn, v);
        } else if (!v.mast_busy) {
          image_yaw = v.mast_yaw + v.landmark.camera_bearing;
        }
      }
    }
    const bool lost = ctx.now() - last_seen_ > seconds(kLostAfter);
    double want = NAN;
    if (estimate_) {
      // Led by the rover's turn: the mast takes a few tenths of a second to
      // get going, and the rover keeps turning meanwhile.
      const Pose2D pose = ctx.get<Pose2D>(kPoseIn);
      want = yawToward(v.mount, inBase(pose, estimate_->x, estimate_->y)) - kLead * pose.turn_rate;
    } else if (!std::isnan(image_yaw)) {
      want = image_yaw;
    } else if (lost) {
      want = mast.yaw;
    }
    if (std::isnan(want)) return CycleResult::Continue;
    if (lost) {
      if (mast.busy) return CycleResult::Continue;
      // Look a little to either side of where it should be, wider each time.
      static constexpr double kSwing[] = {15, -15, 30, -30, 45, -45};
      if (!estimate_ && swing_ == 0) swing_centre_ = want;
      want = (estimate_ ? want : swing_centre_) + kSwing[swing_ % 6] * kDeg;
      ++swing_;
    }
    want = std::clamp(wrap(want), -kMaxMastYaw, kMaxMastYaw);
    if (!lost && !std::isnan(commanded_) && std::abs(wrap(want - commanded_)) <= kDeadband) {
      return CycleResult::Continue;
    }
    ctx.set(kMastOut, turnedTo(mast, want));
    commanded_ = want;
    return CycleResult::Continue;
  }
  void onEnd(CycleContext& ctx, EndReason) override { want_.release(ctx, kSightingsOut); }

 private:
  std::string name_;
  Want want_;
  std::optional<Point> estimate_;  // its axis in the odometry frame
  Time last_seen_{0};
  int64_t last_frame_ = 0;
  double commanded_ = NAN;
  double swing_centre_ = 0;
  unsigned swing_ = 0;
};

/// 3.1.5's "goto landmark (A)": drives to within `distance` of it
/// (landmarks.h).
class GotoLandmark final : public PureBehaviour {
 public:
  enum In { kLandmarkIn, kDistance, kSpeed, kSightingsIn, kPoseIn, kMastIn };
  enum Out { kLocomotorOut, kSightingsOut };
  static constexpr double kWaitForIt = 10.0;  // s without knowing where it is: fail
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "GotoLandmark";
    m.description = "Drive to the landmark by its bearing and range; end within the distance";
    m.inputs = {landmarkSlot("landmark"),
                SlotSpec{"distance", "number", "", false, ""},
                SlotSpec{"speed", "number", "", false, ""},
                sightingsIn(),
                slot("pose", "Pose", kPose, false, "Odometry"),
                slot("mast", "MastState", kMastState, false, "Where the camera is")};
    m.outputs = {slot("locomotor", "Locomotor", kLocomotor, false), sightingsOut()};
    m.params = {landmarkParam("landmark", "The landmark to go to (A, B)"),
                numberParam("distance", "m", 1.5,
                            "How close to get: from the camera to the landmark's axis"),
                numberParam("speed", "m/s", 0.3, "The cruise speed")};
    m.incompatible = {"Wander"};
    m.period = seconds(0.1);
    m.duration_estimate = seconds(60);
    return m;
  }
  explicit GotoLandmark(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    if (ctx.firstCycle()) {
      const Landmark l = ctx.get<Landmark>(kLandmarkIn);
      name_ = l.spec.name;
      std::string known;
      if (!want_.take(ctx, kSightingsOut, name_, known)) {
        return fail(ctx,
                    "landmark '" + name_ + "' is not one the camera looks for (" + known + ")");
      }
      estimate_.reset();
      if (l.found) estimate_ = Point{l.odom_x, l.odom_y};
      started_ = ctx.now();
      last_frame_ = 0;
    }
    const FrameView v = viewOf(ctx, kSightingsIn, name_);
    if (v.frame > last_frame_) {
      last_frame_ = v.frame;
      if (v.usable()) {
        estimate_ = Point{v.landmark.x, v.landmark.y};
        record(ctx, kLandmarkIn, v);
      }
    }
    if (!estimate_) {
      ctx.contribute(kLocomotorOut, Velocity{0, 0});
      if (ctx.now() - started_ > seconds(kWaitForIt)) {
        return fail(ctx, "landmark '" + name_ +
                             "' has not been found or seen for 10 s: find it first, or track it");
      }
      return CycleResult::Continue;
    }
    const Pose2D pose = ctx.get<Pose2D>(kPoseIn);
    const MastState mast = ctx.get<MastState>(kMastIn);
    const Point p = inBase(pose, estimate_->x, estimate_->y);
    const double goal = ctx.number(kDistance);
    const double left = fromCamera(v.mount, mast.yaw, p);
    if (left <= goal) {
      // Stopped before it ends: the runtime retracts the contribution only
      // after the end has been published, so what starts on the end (a
      // while block ensuring speed == 0) would see the last drive for an
      // instant.
      ctx.contribute(kLocomotorOut, Velocity{0, 0});
      return CycleResult::Succeeded;
    }
    const double err = std::atan2(p.y, p.x);
    const double turn = std::clamp(1.2 * err, -0.6, 0.6);
    // Turn first when it is well off to the side; slow down over the last
    // half metre.
    const double ahead = std::max(0.0, std::cos(err));
    const double slow = std::clamp((left - goal) / 0.5, 0.15, 1.0);
    const double speed = std::abs(err) > 35 * kDeg ? 0.0 : ctx.number(kSpeed) * ahead * slow;
    ctx.contribute(kLocomotorOut, Velocity{speed, turn});
    return CycleResult::Continue;
  }
  void onEnd(CycleContext& ctx, EndReason) override { want_.release(ctx, kSightingsOut); }

 private:
  std::string name_;
  Want want_;
  std::optional<Point> estimate_;  // its axis in the odometry frame
  Time started_{0};
  int64_t last_frame_ = 0;
};

// --- localisation ------------------------------------------------------------------

/// 3.1.5's "localize()": the rover's pose in the map from two landmarks
/// (landmarks.h; the computation is localizeFromLandmarks).
class Localize final : public PureBehaviour {
 public:
  enum In { kFirstIn, kSecondIn, kPoseIn };
  enum Out { kLocalizationOut };
  static BehaviourManifest manifest() {
    BehaviourManifest m;
    m.name = "Localize";
    m.description = "The rover's pose in the map from the bearings and ranges of two landmarks";
    m.inputs = {landmarkSlot("first", "A"), landmarkSlot("second", "B"),
                slot("pose", "Pose", kPose, false, "Odometry")};
    m.outputs = {slot("localization", "Localization", kLocalization, false)};
    m.params = {landmarkParam("first", "A landmark found (default A)"),
                landmarkParam("second", "Another landmark found (default B)")};
    m.duration_estimate = seconds(0.1);
    return m;
  }
  explicit Localize(const InstanceConfig&) {}
  CycleResult cycle(CycleContext& ctx) override {
    const std::vector<Landmark> landmarks{ctx.get<Landmark>(kFirstIn),
                                          ctx.get<Landmark>(kSecondIn)};
    std::vector<std::string> missing;
    for (const auto& l : landmarks) {
      if (!l.found) missing.push_back("'" + l.spec.name + "'");
    }
    if (!missing.empty()) {
      return fail(ctx, "needs two landmarks found; not found: " +
                           (missing.size() == 2 ? missing[0] + " and " + missing[1] : missing[0]));
    }
    if (landmarks[0].spec.name == landmarks[1].spec.name) {
      return fail(ctx, "needs two different landmarks, not '" + landmarks[0].spec.name + "' twice");
    }
    Localization out;
    std::string why;
    if (!localizeFromLandmarks(landmarks, ctx.get<Pose2D>(kPoseIn), out, why)) {
      return fail(ctx, why);
    }
    out.stamp = toSeconds(ctx.now());
    ctx.set(kLocalizationOut, std::move(out));
    return CycleResult::Succeeded;
  }
};

/// Solves the 3 x 3 system a x = b (Gaussian elimination with partial
/// pivoting); false when it is singular.
bool solve3(std::array<std::array<double, 3>, 3> a, std::array<double, 3> b,
            std::array<double, 3>& x) {
  for (int c = 0; c < 3; ++c) {
    int p = c;
    for (int r = c + 1; r < 3; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[p][c])) p = r;
    }
    if (std::abs(a[p][c]) < 1e-12) return false;
    std::swap(a[p], a[c]);
    std::swap(b[p], b[c]);
    for (int r = c + 1; r < 3; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < 3; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int c = 2; c >= 0; --c) {
    double s = b[c];
    for (int k = c + 1; k < 3; ++k) s -= a[c][k] * x[k];
    x[c] = s / a[c][c];
  }
  return true;
}

}  // namespace

bool localizeFromLandmarks(const std::vector<Landmark>& landmarks, const Pose2D& odom,
                           Localization& out, std::string& why) {
  struct M {
    Point map, odom;  // the landmark in the map; where the measurement puts it in odom
    Pose2D from;      // the odometry pose it was measured from
    double range, bearing, sr, sb;
  };
  std::vector<M> ms;
  std::vector<std::string> used;
  for (const auto& l : landmarks) {
    if (!l.found) continue;
    if (!std::isfinite(l.range) || !std::isfinite(l.bearing) || !(l.range > 0)) {
      why = "landmark '" + l.spec.name + "' has no usable range and bearing";
      return false;
    }
    M m;
    m.map = {l.spec.x, l.spec.y};
    m.from = l.pose;
    m.range = l.range;
    m.bearing = l.bearing;
    m.odom = inOdom(l.pose, {l.range * std::cos(l.bearing), l.range * std::sin(l.bearing)});
    // Without the look behaviour's errors: its models for a stereo range.
    m.sr = std::isfinite(l.range_sigma) && l.range_sigma > 0 ? l.range_sigma
                                                             : 0.05 + 0.004 * l.range * l.range;
    m.sb = std::isfinite(l.bearing_sigma) && l.bearing_sigma > 0 ? l.bearing_sigma : 0.005;
    ms.push_back(m);
    used.push_back(l.spec.name);
  }
  if (ms.size() < 2) {
    why = "needs two landmarks found, has " + std::to_string(ms.size());
    return false;
  }
  for (size_t i = 0; i < ms.size(); ++i) {
    for (size_t j = i + 1; j < ms.size(); ++j) {
      const double on_map = std::hypot(ms[i].map.x - ms[j].map.x, ms[i].map.y - ms[j].map.y);
      const double measured = std::hypot(ms[i].odom.x - ms[j].odom.x, ms[i].odom.y - ms[j].odom.y);
      if (on_map < 0.5) {
        why = "landmarks '" + used[i] + "' and '" + used[j] +
              "' are too close together on the map to give a heading";
        return false;
      }
      if (std::abs(measured - on_map) > std::max(0.5, 0.15 * on_map)) {
        char text[160];
        std::snprintf(text, sizeof text, "%.2f m apart as measured but %.2f m on the map", measured,
                      on_map);
        why = "landmarks '" + used[i] + "' and '" + used[j] + "' are " + text +
              ": one of them is not what it was taken for";
        return false;
      }
    }
  }
  // 1. Procrustes: the rigid alignment of the measured points onto the map.
  Point mo, mm;
  for (const auto& m : ms) {
    mo.x += m.odom.x / ms.size();
    mo.y += m.odom.y / ms.size();
    mm.x += m.map.x / ms.size();
    mm.y += m.map.y / ms.size();
  }
  double sdot = 0, scross = 0;
  for (const auto& m : ms) {
    const double ox = m.odom.x - mo.x, oy = m.odom.y - mo.y;
    const double px = m.map.x - mm.x, py = m.map.y - mm.y;
    sdot += ox * px + oy * py;
    scross += ox * py - oy * px;
  }
  std::array<double, 3> t{std::atan2(scross, sdot), 0, 0};  // phi, tx, ty
  t[1] = mm.x - (std::cos(t[0]) * mo.x - std::sin(t[0]) * mo.y);
  t[2] = mm.y - (std::sin(t[0]) * mo.x + std::cos(t[0]) * mo.y);

  // 2. Gauss-Newton on the weighted range and bearing residuals.
  auto residuals = [&](const std::array<double, 3>& x) {
    std::vector<double> e;
    const double c = std::cos(x[0]), s = std::sin(x[0]);
    for (const auto& m : ms) {
      const double px = c * m.from.x - s * m.from.y + x[1];
      const double py = s * m.from.x + c * m.from.y + x[2];
      const double dx = m.map.x - px, dy = m.map.y - py;
      e.push_back((m.range - std::hypot(dx, dy)) / m.sr);
      e.push_back(wrap(m.bearing - (std::atan2(dy, dx) - (m.from.theta + x[0]))) / m.sb);
    }
    return e;
  };
  for (int it = 0; it < 10; ++it) {
    const std::vector<double> e = residuals(t);
    std::vector<std::array<double, 3>> jac(e.size());
    for (int k = 0; k < 3; ++k) {
      std::array<double, 3> hi = t, lo = t;
      const double h = 1e-6;
      hi[k] += h;
      lo[k] -= h;
      const std::vector<double> eh = residuals(hi), el = residuals(lo);
      for (size_t i = 0; i < e.size(); ++i) jac[i][k] = (eh[i] - el[i]) / (2 * h);
    }
    std::array<std::array<double, 3>, 3> a{};
    std::array<double, 3> b{};
    for (size_t i = 0; i < e.size(); ++i) {
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) a[r][k] += jac[i][r] * jac[i][k];
        b[r] -= jac[i][r] * e[i];
      }
    }
    std::array<double, 3> d{};
    if (!solve3(a, b, d)) break;
    for (int k = 0; k < 3; ++k) t[k] += d[k];
    if (std::abs(d[0]) < 1e-9 && std::abs(d[1]) < 1e-7 && std::abs(d[2]) < 1e-7) break;
  }
  if (!std::isfinite(t[0]) || !std::isfinite(t[1]) || !std::isfinite(t[2])) {
    why = "the least-squares fit did not converge";
    return false;
  }
  const double c = std::cos(t[0]), s = std::sin(t[0]);
  double sq = 0;
  for (const auto& m : ms) {
    const double px = c * m.odom.x - s * m.odom.y + t[1], py = s * m.odom.x + c * m.odom.y + t[2];
    sq += (px - m.map.x) * (px - m.map.x) + (py - m.map.y) * (py - m.map.y);
  }
  out = Localization{};
  out.valid = true;
  out.correction_theta = wrap(t[0]);
  out.correction_x = t[1];
  out.correction_y = t[2];
  out.odom_x = odom.x;
  out.odom_y = odom.y;
  out.odom_theta = odom.theta;
  out.x = c * odom.x - s * odom.y + t[1];
  out.y = s * odom.x + c * odom.y + t[2];
  out.theta = wrap(odom.theta + t[0]);
  out.residual = std::sqrt(sq / ms.size());
  out.landmarks = static_cast<int64_t>(ms.size());
  out.used = joinNames(used);
  return true;
}

std::vector<LandmarkSpec> targetFieldLandmarks() {
  // sstar_sim/worlds/target_field.world.yaml and the palette of
  // sstar_sim/src/world.cpp: yellow (0.95, 0.85, 0.1) with a black (0.02,
  // 0.02, 0.02) checker, white with magenta (0.85, 0.1, 0.8) stripes.
  // Lighting: ambient 0.3, one light of 0.8 along (-0.4, -0.3, -1) (its
  // horizontal part 0.5 / 1.118 = 0.447): 0.15 to 0.3 + 0.358 = 0.658.
  LandmarkSpec a;
  a.name = "A";
  a.x = 1.0;
  a.y = 6.0;
  a.radius = 0.3;
  a.height = 1.5;
  a.colour = {0.95, 0.85, 0.1};
  a.pattern = {0.02, 0.02, 0.02};
  a.min_light = 0.15;
  a.max_light = 0.3 + 0.8 * 0.5 / std::sqrt(0.16 + 0.09 + 1.0);
  LandmarkSpec b = a;
  b.name = "B";
  b.y = -6.0;
  b.colour = {1, 1, 1};
  b.pattern = {0.85, 0.1, 0.8};
  return {a, b};
}

void validateLandmarks(const std::vector<LandmarkSpec>& landmarks) {
  for (size_t k = 0; k < landmarks.size(); ++k) {
    const LandmarkSpec& l = landmarks[k];
    const std::string which = "landmark " + std::to_string(k + 1) + " ('" + l.name + "')";
    auto bad = [&](const std::string& what) { throw std::invalid_argument(which + ": " + what); };
    if (!validName(l.name))
      bad("the name must be letters, digits and '_', not starting with a digit");
    for (size_t j = 0; j < k; ++j) {
      if (landmarks[j].name == l.name) bad("the name is taken");
    }
    if (!(std::abs(l.x) <= 1e4) || !(std::abs(l.y) <= 1e4))
      bad("x and y must be finite, within 10 km");
    if (!(l.radius > 0 && l.radius <= 10)) bad("the radius must be in (0, 10] m");
    if (!(l.height > 0 && l.height <= 100)) bad("the height must be in (0, 100] m");
    for (const Paint* p : {&l.colour, &l.pattern}) {
      for (double c : {p->r, p->g, p->b}) {
        if (!(c >= 0 && c <= 1)) bad("colour components are in [0, 1]");
      }
    }
    if (saturation(l.colour) < 0.2 && saturation(l.pattern) < 0.2) {
      bad("one of its two colours must be a colour (saturation 0.2 at least): white, grey and "
          "black are shared with walls, rocks, the sky and shadows");
    }
    if (!(l.min_light > 0 && l.min_light <= l.max_light && l.max_light <= 4)) {
      bad("the lighting must satisfy 0 < min_light <= max_light <= 4");
    }
    try {
      descriptorOf(l).validate();
    } catch (const std::invalid_argument& e) {
      bad(e.what());
    }
  }
}

LandmarkRepresentations addLandmarkRepresentations(Network& net,
                                                   const std::vector<LandmarkSpec>& landmarks,
                                                   const CameraMount& mount) {
  validateLandmarks(landmarks);
  for (double v : {mount.mast_x, mount.mast_y, mount.camera_forward, mount.camera_left}) {
    if (!(std::abs(v) <= 10))
      throw std::invalid_argument("camera mount offsets must be within 10 m");
  }
  LandmarkRepresentations r;
  LandmarkSightings sightings;
  sightings.specs = landmarks;
  sightings.mount = mount;
  for (const auto& spec : landmarks) {
    Landmark l;
    l.spec = spec;
    r.landmarks.push_back(net.add<Landmark>(spec.name, l));
    LandmarkSighting s;
    s.name = spec.name;
    sightings.landmarks.push_back(s);
  }
  r.sightings = net.add<LandmarkSightings>(kLandmarkSightings, std::move(sightings));
  r.panorama = net.add<Panorama>(kPanorama);
  r.localization = net.add<Localization>(kLocalization);
  return r;
}

void addLandmarksToCatalog(mission::Catalog& catalog, const std::vector<LandmarkSpec>& landmarks) {
  validateLandmarks(landmarks);
  using mission::RepresentationInfo;
  using mission::RepresentationRole;
  auto rep = [&](const std::string& name, const char* type, const std::string& what,
                 std::vector<mission::FieldInfo> fields) {
    RepresentationInfo info;
    info.name = name;
    info.type = type;
    info.role = RepresentationRole::Internal;
    info.description = what;
    info.fields = std::move(fields);
    catalog.addRepresentation(std::move(info));
  };
  for (const auto& l : landmarks) {
    rep(l.name, "Landmark",
        "Landmark " + l.name + ": where it is on the map and its last measurement",
        {{"name", "string", "", ""},
         {"x", "double", "m", "Its axis in the map frame"},
         {"y", "double", "m", "Its axis in the map frame"},
         {"radius", "double", "m", ""},
         {"height", "double", "m", ""},
         {"found", "bool", "", "Measured (bearing and range) at least once"},
         {"bearing", "double", "rad", "From the rover's heading at the measurement"},
         {"range", "double", "m", "Horizontal, from the rover's origin"},
         {"odom_x", "double", "m", "Where the measurement puts it in the odometry frame"},
         {"odom_y", "double", "m", ""},
         {"stamp", "double", "s", "The measurement's frame's capture time"},
         {"frame", "int", "", "The measurement's stereo frame"},
         {"measurements", "int", "", "Recorded so far"}});
  }
  rep(kLandmarkSightings, "LandmarkSightings", "What the last stereo frame showed of the landmarks",
      {{"frame", "int", "", ""},
       {"stamp", "double", "s", ""},
       {"mast_yaw", "double", "rad", ""},
       {"mast_busy", "bool", "", "The mast was moving: no measurement taken"},
       {"seen", "string", "", "The landmarks in view, comma-separated"},
       {"wanted", "string", "", "The landmarks some behaviour wants seen, comma-separated"}});
  rep(kPanorama, "Panorama",
      "The snapshots taken so far, stitched (metadata; the pixels are not "
      "mirrored)",
      {{"snapshots", "int", "", "Snapshots in the panorama"},
       {"width", "int", "", ""},
       {"height", "int", "", ""},
       {"yaw_left", "double", "rad", "Column 0's left edge, odometry frame"},
       {"yaw_right", "double", "rad", "The last column's right edge"},
       {"focal", "double", "", "Pixels per radian"},
       {"x", "double", "m", "Where it was taken (odometry)"},
       {"y", "double", "m", ""},
       {"sequence", "int", "", "Panoramas started so far"},
       {"stamp", "double", "s", "The newest snapshot's capture time"}});
  rep(kLocalization, "Localization", "The rover's pose in the map, from the landmarks",
      {{"valid", "bool", "", ""},
       {"x", "double", "m", ""},
       {"y", "double", "m", ""},
       {"theta", "double", "rad", ""},
       {"correction_x", "double", "m", "map <- odom translation"},
       {"correction_y", "double", "m", ""},
       {"correction_theta", "double", "rad", "map <- odom rotation"},
       {"residual", "double", "m", "RMS misfit of the landmarks"},
       {"landmarks", "int", "", "Landmarks used"},
       {"used", "string", "", "Their names, comma-separated"},
       {"stamp", "double", "s", ""}});
}

void registerLandmarkBehaviours(BehaviourRegistry& registry) {
  behaviour_util::registerMissing<TakeSnapshot, FindLandmark, Localize, GotoLandmark, TrackLandmark,
                                  LookForLandmarks>(registry);
}

}  // namespace robot
}  // namespace sstar
