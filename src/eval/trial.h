#pragma once
// One trial: the closed loop over a fresh physics world. Each control tick fires the due events,
// then walks the physics steps of one control period; at every step the sensors whose time has
// come update (camera pipeline, laser, sonar, odometry, each on its own schedule), and at the
// tick's first step the tick is scored and recorded and the controllers run (radio, observation,
// Command) before the physics steps on. Drive it tick by tick (tests) or with run() (the app,
// benchmarks). The World is immutable; all mutable state lives here.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "formsim/controller.h"
#include "formsim/detector.h"
#include "core/image.h"
#include "eval/robot_runtime.h"
#include "eval/trial_params.h"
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
  // A robot's controller and detector: what these return for its id, or the built-in ones when
  // they are empty or return nullptr. Asked once per robot, also for robots an event adds.
  std::function<std::unique_ptr<formsim::Controller>(int id)> make_controller;
  std::function<std::unique_ptr<formsim::Detector>(int id)> make_detector;
};

class Trial {
 public:
  // The GL context must be current on this thread for the trial's lifetime.
  Trial(const model::World& world, const TrialConfig& config, render::GlContext& gl);
  ~Trial();

  // One control tick (see the top of this file).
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
  // The latest delivered frame of each live robot's camera (robot index order).
  const std::vector<ImageRgba>& camera_images() const;
  // Camera frames taken so far (by the camera's own schedule).
  std::int64_t camera_frames() const;
  // Updates of the other sensors so far (each on its own schedule).
  std::int64_t laser_scans() const;
  std::int64_t sonar_scans() const;
  std::int64_t odometry_updates() const;
  const control::ControllerParams& controller_params() const;
  bool failed() const;
  // The chain of friendships by ground truth (live robots, the conductor's formation): what the
  // robots should converge to, used for scoring.
  const std::vector<formation::ChainSlot>& true_chain() const;
  const std::string& formation() const;  // the conductor's current formation
  int robot_index(int id) const;         // -1 if no such robot

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim::eval
