#pragma once
// One trial: the closed loop over a fresh physics world. Each control tick fires the due events,
// then walks the physics steps of one control period; at every step the sensors whose time has
// come update (camera pipeline, laser, sonar, odometry, each on its own schedule), and at the
// tick's first step the tick is scored and recorded and the controllers run (radio, observation,
// Command) before the physics steps on. Drive it tick by tick (tests, formsim::Trial, which acts
// between begin_tick() and end_tick()) or with run() (the app, benchmarks). The World is
// immutable; all mutable state lives here.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "core/image.h"
#include "eval/control_tap.h"
#include "eval/robot_runtime.h"
#include "eval/trial_params.h"
#include "eval/video_layout.h"
#include "formsim/controller.h"
#include "formsim/detector.h"
#include "formsim/ground_truth.h"
#include "io/trial_record.h"
#include "model/world.h"
#include "render/renderer.h"
#include "sim/physics_world.h"

namespace formsim::eval {

struct TrialConfig {
  std::uint64_t seed = 1;
  std::optional<std::filesystem::path> video_path;  // H.264 MP4 at simulation time
  VideoLayout video_layout;                         // panes and frame size
  bool record_trajectory = true;
  // A robot's controller and detector: what these return for its id, or the built-in ones when
  // they are empty or return nullptr. Asked once per robot, also for robots an event adds.
  std::function<std::unique_ptr<formsim::Controller>(int id)> make_controller;
  std::function<std::unique_ptr<formsim::Detector>(int id)> make_detector;
  // Sees the controllers' inputs and outputs (formsim run --record); empty parts are not called.
  ControlTap tap;
};

class Trial {
 public:
  // The GL context must be current on this thread for the trial's lifetime.
  Trial(const model::World& world, const TrialConfig& config, render::GlContext& gl);
  ~Trial();

  // One control tick (see the top of this file): begin_tick() then end_tick().
  void tick();
  // The tick up to its control point: the due events, the sensors of its first physics step,
  // scoring and recording, and every live robot's observation. Does nothing when already there.
  void begin_tick();
  // The observations of the control point (robot index order; a removed robot's is stale). Their
  // images hold their frames: drop them before end_tick() so that the camera can reuse them.
  std::vector<formsim::Observation>& observations();
  // The rest of the tick: the robots' Commands (external[i] for robot index i where set, else
  // its controller's), then the control period's physics steps.
  void end_tick(const std::vector<std::optional<formsim::Command>>& external = {});
  // Replace robot index i's controller or detector (null: the built-in one).
  void set_controller(int index, std::unique_ptr<formsim::Controller> controller);
  void set_detector(int index, std::unique_ptr<formsim::Detector> detector);
  formsim::GroundTruth ground_truth(int index) const;
  bool done() const;
  // Ticks until done() and returns the record (also when the trial failed).
  io::TrialRecord run();
  // Finishes the record (summary figures, closes the video) without running further.
  io::TrialRecord finish();

  double time_s() const;
  double conductor_travel_m() const;
  const sim::PhysicsWorld& physics() const;
  const std::vector<RobotRuntime>& robots() const;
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
