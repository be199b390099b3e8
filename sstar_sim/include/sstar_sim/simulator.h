// The simulator: rovers in a world, stepped at a fixed step. Each step it
// moves every rover's drive and mast, checks the motion against the world
// and the other rovers (Bullet), senses the bumpers, and takes the sonar
// readings that are due; cameras are rendered (OSMesa) on request. Plain
// C++17, no ROS: the sim node (src/node/sim_node.cpp) publishes what it
// computes. Semantics in docs/simulator.md.
//
// Determinism: a run is a pure function of the world, the rover
// descriptions, the options (seed included) and the commands given between
// steps. Nothing reads a clock.
#ifndef SSTAR_SIM_SIMULATOR_H
#define SSTAR_SIM_SIMULATOR_H

#include <Eigen/Geometry>

#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sstar_sim/collision.h"
#include "sstar_sim/drive.h"
#include "sstar_sim/mast.h"
#include "sstar_sim/rover_model.h"
#include "sstar_sim/world.h"

namespace sstar::sim {

class Renderer;
struct Image;
struct VisualShape;

/// A rover that cannot be placed, or options that are not usable.
class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimOptions {
  double step = 0.01;           // s, the fixed step (100 Hz)
  uint64_t seed = 1;            // of every noise source
  double encoder_noise = 0.01;  // relative standard deviation of each wheel encoder increment
  double sonar_noise = 0.01;    // m, standard deviation of a sonar reading
  double cmd_timeout = 0.5;     // s, brake when velocity commands stop arriving
  double stall_timeout = 2.0;   // s, a blocked distance/turn command aborts after this long
};

/// A rate (Hz, > 0) as a whole number of steps of `step` s, at least one:
/// how the simulator schedules sensors, and the node its publications.
uint64_t periodSteps(double rate, double step);

/// A planar pose as a 3-D transform (z = 0, rotated about z).
Eigen::Isometry3d toIsometry(const Pose2& p);

/// The drive parameters a rover description implies (geometry and limits
/// from the URDF, timeouts and noise from the options).
DriveParams driveParams(const RoverModel& model, const SimOptions& options, uint64_t seed);
/// The mast parameters a rover description implies (limits from the URDF,
/// `step` the simulation step). Only meaningful when the model has a mast
/// (model.mast_lift >= 0).
MastParams mastParams(const RoverModel& model, double step);

class Rover {
 public:
  const std::string& name() const { return name_; }
  const RoverModel& model() const { return model_; }
  Drive& drive() { return drive_; }
  const Drive& drive() const { return drive_; }
  /// Null when the rover has no mast.
  Mast* mast() { return mast_.get(); }
  const Mast* mast() const { return mast_.get(); }

  /// Bit i: the bumper model().bumpers[i] touches something (as of the last step).
  uint32_t bumpers() const { return bumpers_; }
  /// The last reading of each sonar (model().sonars order), REP 117: +inf =
  /// no return within range, -inf = closer than the minimum range.
  const std::vector<double>& sonarRanges() const { return sonar_ranges_; }
  /// Whether sonar i took a new reading during the last step.
  bool sonarFresh(std::size_t i) const { return sonar_fresh_[i] != 0; }
  /// Whether the last step's motion was cut short by a collision.
  bool blocked() const { return blocked_; }

  /// Every joint's position and velocity (model().joints order; fixed
  /// joints 0), for joint_states and forward kinematics.
  const std::vector<double>& jointPositions() const { return q_; }
  const std::vector<double>& jointVelocities() const { return qd_; }
  /// base_footprint in the world (ground truth, z = 0).
  Eigen::Isometry3d basePose() const;
  /// Every link's pose in base_footprint, as of the last step.
  /// (Computed on demand: the step itself needs no forward kinematics.)
  const std::vector<Eigen::Isometry3d>& linkPoses() const;
  /// A link's pose in the world, as of the last step.
  Eigen::Isometry3d linkInWorld(int link) const { return basePose() * linkPoses()[link]; }

 private:
  friend class Simulator;
  Rover(std::string name, RoverModel model, const SimOptions& options, uint64_t seed, const Pose2& start);
  /// Joint positions and link poses from the drive and the mast.
  void updateJoints();
  /// The collision world's bumper-part contact bits as bumpers() bits.
  uint32_t bumperBits(uint64_t contacts) const;

  std::string name_;
  RoverModel model_;
  Drive drive_;
  std::unique_ptr<Mast> mast_;
  int collision_id_ = -1;
  std::vector<uint32_t> bumper_bit_;  // bumper part k of the collision world -> bumpers() bit
  std::mt19937_64 rng_;
  uint32_t bumpers_ = 0;
  bool blocked_ = false;
  std::vector<double> sonar_ranges_;
  std::vector<uint8_t> sonar_fresh_;
  std::vector<uint64_t> sonar_phase_;  // the step (mod period) at which sonar i fires
  std::vector<uint64_t> sonar_period_;
  std::vector<double> q_, qd_;
  mutable std::vector<Eigen::Isometry3d> link_base_;  // in base_footprint, when not stale
  mutable bool links_stale_ = true;
  std::vector<SonarSpec> sonar_spec_;  // each sonar's cone, placed in base_footprint (rigid)
  // Collision parts on moving joints (the mast): part index and its shape.
  std::vector<std::pair<int, const LinkShape*>> moving_parts_;
};

class Simulator {
 public:
  /// Throws SimError for unusable options (step not in (0, 1] s, noise < 0).
  Simulator(World world, const SimOptions& options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const World& world() const { return world_; }
  const SimOptions& options() const { return options_; }

  /// Adds a rover at `start` (base_footprint in the world). Throws SimError
  /// when the name is empty or taken, or the rover would start inside an
  /// obstacle or another rover.
  Rover& addRover(const std::string& name, const RoverModel& model, const Pose2& start);
  std::size_t roverCount() const { return rovers_.size(); }
  Rover& rover(std::size_t i) { return *rovers_[i]; }
  const Rover& rover(std::size_t i) const { return *rovers_[i]; }
  /// The rover with this name, or null.
  Rover* findRover(const std::string& name);

  /// Advances the simulation by one step: every rover's drive proposes its
  /// motion, which the collision world cuts short where it would hit
  /// something (rovers in the order they were added), then masts move,
  /// bumpers are sensed and the sonars that are due fire.
  void step();
  /// Simulated time (s): steps() * step.
  double time() const { return static_cast<double>(steps_) * options_.step; }
  uint64_t steps() const { return steps_; }

  /// Whether camera c of rover r is due a frame at the present step (its
  /// rate from the URDF, in whole steps; both cameras of a stereo pair are
  /// due together).
  bool cameraDue(std::size_t r, std::size_t c) const;
  /// Renders camera c of rover r as of now (RGB8). The first call creates
  /// the OSMesa context. Throws SimError when rendering is not available.
  void renderCamera(std::size_t r, std::size_t c, Image& out);
  /// A top-down orthographic view centred at (x, y), `metres_per_pixel`.
  void renderBirdsEye(double x, double y, double metres_per_pixel, int width, int height, Image& out);
  /// Every rover's visual shapes in the world as of now (what the cameras
  /// draw besides the world itself); rebuilt at most once a step.
  const std::vector<VisualShape>& bodies();

 private:
  Renderer& renderer();
  void senseSonars(Rover& rover, bool all);

  World world_;
  SimOptions options_;
  std::unique_ptr<CollisionWorld> collision_;
  std::unique_ptr<Renderer> renderer_;
  std::vector<std::unique_ptr<Rover>> rovers_;
  uint64_t steps_ = 0;
  std::vector<VisualShape> bodies_;  // every rover's visuals in the world, for the renderer
  uint64_t bodies_step_ = UINT64_MAX;  // the step bodies_ was built at
  uint64_t renderer_step_ = UINT64_MAX;  // the step the renderer's bodies are from
};

}  // namespace sstar::sim

#endif  // SSTAR_SIM_SIMULATOR_H
