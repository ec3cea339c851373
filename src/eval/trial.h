#pragma once
// One trial: the closed loop of DESIGN.md section 1 over a fresh physics world. Drive it tick by
// tick (tests) or with run() (the app, benchmarks). The World is immutable; all mutable state
// lives here.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/image.h"
#include "io/trial_record.h"
#include "model/world.h"
#include "render/renderer.h"
#include "sim/physics_world.h"

namespace formsim::eval {

struct TrialConfig {
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> video_path;  // H.264 MP4 at simulation time
  int video_overhead_px = 480;                      // overhead view is square, this many pixels
  double video_overhead_width_m = 6.0;
  bool record_trajectory = true;
};

// Per-robot mutable state of the loop.
struct RobotRuntime {
  int id = 0;
  bool alive = true;  // false once removed by an event
  control::ControllerState controller;
  control::Command command;
  Pose2 odometry;
  sim::WheelOdometry last_wheels;
  double last_gyro_yaw_rad = 0.0;
  std::vector<Blob> blobs;         // what drives the controller (vision or oracle, per world)
  std::vector<Blob> vision_blobs;  // found in this tick's delivered pixels
  std::vector<Blob> oracle_blobs;  // the geometric oracle's, for the same targets
  bool camera_fresh = false;       // a frame was delivered this tick
  std::vector<double> laser_ranges_m;
  std::vector<double> sonar_ranges_m;
};

class Trial {
 public:
  // The GL context must be current on this thread for the trial's lifetime.
  Trial(const model::World& world, const TrialConfig& config, render::GlContext& gl);
  ~Trial();

  // One control tick: sense (render, detect, laser), control, actuate, physics substeps, record.
  void tick();
  bool done() const;
  // Ticks until done() and returns the record (also when the trial failed).
  io::TrialRecord run();
  // Finishes the record (summary figures, closes the video) without running further.
  io::TrialRecord finish();

  double time_s() const;
  double conductor_travel_m() const;
  const sim::PhysicsWorld& physics() const;
  const std::vector<RobotRuntime>& robots() const;
  const std::vector<ImageRgba>& camera_images() const;
  const control::ControllerParams& controller_params() const;
  bool failed() const;
  // The chain of friendships by ground truth (live robots, the conductor's formation): what the
  // robots should converge to, used for scoring.
  const std::vector<control::ChainSlot>& true_chain() const;
  const std::string& formation() const;  // the conductor's current formation
  int robot_index(int id) const;         // -1 if no such robot

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Controller parameters derived from the world (and its robot model).
control::ControllerParams controller_params_for(const model::World& world);

// The formation `name` for n robots (the world's custom formations first, then the built-ins).
formation::FormationDef formation_for(const model::World& world, const std::string& name, int n);

}  // namespace formsim::eval
