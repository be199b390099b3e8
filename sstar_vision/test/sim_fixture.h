// What the vision tests and the benchmark share: the rover's stereo rig read
// from its URDF with the simulator's rover model, worlds (the package's and
// purpose-built ones), a rover in the simulator whose cameras are rendered
// with the simulator's renderer, ground truth in the cameras' frames, and
// descriptors derived from a world's objects (their colours and sizes as
// the world file gives them).
#ifndef SSTAR_VISION_TEST_SIM_FIXTURE_H
#define SSTAR_VISION_TEST_SIM_FIXTURE_H

#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sstar_sim/render.h"
#include "sstar_sim/rover_model.h"
#include "sstar_sim/simulator.h"
#include "sstar_sim/world.h"
#include "sstar_vision/camera.h"
#include "sstar_vision/landmark.h"
#include "sstar_vision/target.h"

namespace sstar::vision::test {

/// The rover's URDF (sstar_description).
sim::RoverModel roverModel();
/// The rover's stereo rig: the left camera's <image> (width, height, hfov)
/// through Intrinsics::fromHfov, the baseline between the optical frames.
StereoRig roverRig();
/// A world file of sstar_sim/worlds ("target_field").
sim::World packageWorld(const std::string& name);
/// A world from YAML text (a test's own); fails the test if it is invalid.
sim::World worldFromYaml(const std::string& yaml);
/// A plain world: a 40 m sand ground with a noise texture (so that stereo
/// has something to match), the target field's sky and light, and
/// `objects` (YAML list items, each line indented by two spaces).
sim::World plainWorld(const std::string& objects);

/// A PNG of random grey-level squares (64 x 64 of them, 4 texels each,
/// fixed seed) written once to a temporary directory: a texture without
/// repeats for stereo (the built-in noise repeats every 8 cells, which
/// a block matcher can take for a match).
const std::string& randomTexture();

/// An RGB8 simulator image as a CV_8UC3 cv::Mat (a copy).
cv::Mat toMat(const sim::Image& image);
/// The optical frame (z forward, x right, y down) at `eye` looking at
/// `target`, with world z up.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

/// One rover of the rover's URDF in a simulator, with its cameras rendered.
class RoverScene {
 public:
  RoverScene(sim::World world, const sim::Pose2& start, const sim::SimOptions& options = {});

  sim::Simulator& sim() { return *sim_; }
  sim::Rover& rover() { return *rover_; }
  const StereoRig& rig() const { return rig_; }

  /// Moves the mast (height m, yaw and pitch rad) and steps until it is there.
  void moveMast(double height, double yaw, double pitch = 0);
  /// Renders the stereo pair as it is now.
  void stereo(cv::Mat& left, cv::Mat& right);
  /// The left camera's optical frame in the world (ground truth).
  Eigen::Isometry3d leftCamera() const;
  /// A world point in the left optical frame.
  Eigen::Vector3d inLeftCamera(const Eigen::Vector3d& p_world) const;

 private:
  std::unique_ptr<sim::Simulator> sim_;
  sim::Rover* rover_ = nullptr;
  StereoRig rig_;
  sim::Image left_, right_;
};

/// The REP 103 bearing of a point of the optical frame: atan2(-X, Z).
double trueBearing(const Eigen::Vector3d& p_optical);
/// The centre of an object (x, y, centreZ()).
Eigen::Vector3d centreOf(const sim::Object& object);

/// A target descriptor for a world's sphere or cylinder: its colour's
/// range under the default tolerance, its shape and size.
TargetDescriptor targetFor(const sim::Object& object);
/// A landmark descriptor for a world's textured cylinder: the key colour
/// is the more saturated of its colour and texture colour. The lighting
/// factor of a vertical surface under the world's lights, ambient to
/// ambient + the sum of intensity times the light's horizontal part, bounds
/// the values.
LandmarkDescriptor landmarkFor(const sim::Object& object, const sim::World& world);

/// The message of the std::invalid_argument that `f` throws, "" when it
/// throws nothing (any other exception fails the test that asks).
template <typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace sstar::vision::test

#endif  // SSTAR_VISION_TEST_SIM_FIXTURE_H
