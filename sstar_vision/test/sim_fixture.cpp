#include "sim_fixture.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace sstar::vision::test {

sim::RoverModel roverModel() {
  sim::RoverModel m;
  std::vector<std::string> errors;
  if (!sim::loadRoverModel(SSTAR_DESCRIPTION_DIR "/urdf/sstar_rover.urdf", m, errors)) {
    throw std::runtime_error("cannot read the rover's URDF: " + (errors.empty() ? "" : errors[0]));
  }
  return m;
}

StereoRig roverRig() {
  const sim::RoverModel m = roverModel();
  if (m.left_camera < 0) throw std::runtime_error("the rover has no stereo pair");
  const sim::CameraModel& c = m.cameras[m.left_camera];
  StereoRig rig;
  rig.camera = Intrinsics::fromHfov(c.hfov, c.width, c.height);
  rig.baseline = m.stereoBaseline();
  return rig;
}

sim::World packageWorld(const std::string& name) {
  sim::World w;
  std::vector<sim::WorldError> errors;
  if (!sim::loadWorld(SSTAR_SIM_DIR "/worlds/" + name + ".world.yaml", w, errors)) {
    throw std::runtime_error("cannot load world " + name + ": " +
                             (errors.empty() ? "" : errors[0].str()));
  }
  return w;
}

sim::World worldFromYaml(const std::string& yaml) {
  sim::World w;
  std::vector<sim::WorldError> errors;
  if (!sim::loadWorldFromString(yaml, "test.world.yaml", w, errors)) {
    std::string all;
    for (const auto& e : errors) all += e.str() + "\n";
    throw std::runtime_error("invalid test world:\n" + all);
  }
  return w;
}

sim::World plainWorld(const std::string& objects) {
  return worldFromYaml(
      "version: 1\n"
      "ground: {size: 40, colour: sand, texture: noise, texture_colour: [0.66, 0.56, 0.38],"
      " texture_scale: 0.5}\n"
      "sky: {colour: [0.35, 0.55, 0.85], horizon_colour: [0.8, 0.85, 0.92]}\n"
      "ambient: 0.3\n"
      "lights: [{direction: [-0.4, -0.3, -1.0], intensity: 0.8}]\n"
      "objects:\n" +
      objects);
}

namespace {
/// A directory of this process's, removed when the program ends.
struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("sstar_vision_test_" + std::to_string(getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};
}  // namespace

const std::string& randomTexture() {
  static const TempDir dir;
  static const std::string path = [] {
    cv::Mat cells(64, 64, CV_8UC1);
    cv::RNG rng(12345);
    rng.fill(cells, cv::RNG::UNIFORM, 0, 256);
    cv::Mat texels;
    cv::resize(cells, texels, cv::Size(256, 256), 0, 0, cv::INTER_NEAREST);
    const std::string file = (dir.path / "random.png").string();
    if (!cv::imwrite(file, texels)) throw std::runtime_error("cannot write " + file);
    return file;
  }();
  return path;
}

cv::Mat toMat(const sim::Image& image) {
  cv::Mat wrapped(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  return wrapped.clone();
}

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = eye;
  return t;
}

RoverScene::RoverScene(sim::World world, const sim::Pose2& start, const sim::SimOptions& options)
    : sim_(std::make_unique<sim::Simulator>(std::move(world), options)), rig_(roverRig()) {
  rover_ = &sim_->addRover("rover", roverModel(), start);
  sim_->step();
}

void RoverScene::moveMast(double height, double yaw, double pitch) {
  sim::MastCommand c;
  c.joints = sim::kMastHeight | sim::kMastYaw | sim::kMastPitch;
  c.height = height;
  c.yaw = yaw;
  c.pitch = pitch;
  if (!rover_->mast()->command(c).accepted()) throw std::runtime_error("mast command refused");
  for (int i = 0; i < 10000 && rover_->mast()->status().busy; ++i) sim_->step();
  sim_->step();
}

void RoverScene::stereo(cv::Mat& left, cv::Mat& right) {
  sim_->renderCamera(0, rover_->model().left_camera, left_);
  sim_->renderCamera(0, rover_->model().right_camera, right_);
  left = toMat(left_);
  right = toMat(right_);
}

Eigen::Isometry3d RoverScene::leftCamera() const {
  const sim::CameraModel& c = rover_->model().cameras[rover_->model().left_camera];
  return rover_->linkInWorld(c.link) * c.origin;
}

Eigen::Vector3d RoverScene::inLeftCamera(const Eigen::Vector3d& p_world) const {
  return leftCamera().inverse() * p_world;
}

double trueBearing(const Eigen::Vector3d& p) { return std::atan2(-p.x(), p.z()); }

Eigen::Vector3d centreOf(const sim::Object& o) { return {o.x, o.y, o.centreZ()}; }

TargetDescriptor targetFor(const sim::Object& o) {
  TargetDescriptor t;
  t.name = o.name;
  t.colour = ColourRange::around(o.colour.r, o.colour.g, o.colour.b);
  if (o.kind == sim::ObjectKind::kSphere) {
    t.size = {Shape::kSphere, 2 * o.radius, 2 * o.radius};
  } else if (o.kind == sim::ObjectKind::kCylinder) {
    t.size = {Shape::kUprightCylinder, 2 * o.radius, o.size.z};
  } else {
    t.size = {Shape::kFlat, o.size.y, o.size.z};
  }
  return t;
}

LandmarkDescriptor landmarkFor(const sim::Object& o, const sim::World& world) {
  double light = world.ambient;
  for (const auto& l : world.lights) {
    light += l.intensity * std::hypot(l.direction.x, l.direction.y);
  }
  ColourTolerance tol;
  tol.min_light = 0.5 * world.ambient;
  tol.max_light = light;
  const sim::Colour a = o.colour, b = o.texture.colour2;
  const ColourRange ra = ColourRange::around(a.r, a.g, a.b, tol);
  const ColourRange rb = ColourRange::around(b.r, b.g, b.b, tol);
  const bool a_key = rgbToHsv(a.r, a.g, a.b)[1] >= rgbToHsv(b.r, b.g, b.b)[1];
  LandmarkDescriptor d;
  d.name = o.name;
  d.colour = a_key ? ra : rb;
  d.pattern_colour = a_key ? rb : ra;
  d.size = {Shape::kUprightCylinder, 2 * o.radius, o.size.z};
  return d;
}

}  // namespace sstar::vision::test
