#pragma once
// The trial's state (private to eval): what Trial owns, shared by the loop (trial.cc) and what
// surrounds it (trial_setup.cc: building, the world's events, the blow-up check, the summary).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/camera_pipeline.h"
#include "eval/faults.h"
#include "eval/formation_scoring.h"
#include "eval/odometry_sensor.h"
#include "eval/radio.h"
#include "eval/range_sensor.h"
#include "eval/stage_clock.h"
#include "eval/trial.h"
#include "eval/trial_events.h"
#include "eval/trial_video.h"

namespace formsim::eval {

struct Trial::Impl {
  const model::World& world;
  TrialConfig config;
  render::GlContext& gl;
  std::unique_ptr<sim::PhysicsWorld> physics;
  std::unique_ptr<render::Renderer> renderer;
  control::ControllerParams params;
  Intrinsics intrinsics;
  formsim::RobotGeometry geometry;   // what every robot observes of its model
  std::vector<RobotRuntime> robots;  // index = physics robot index
  // The sensors, in the order they update when several are due at one physics step.
  std::unique_ptr<CameraPipeline> camera;
  std::unique_ptr<RangeSensor> laser;
  std::unique_ptr<RangeSensor> sonar;
  std::unique_ptr<OdometrySensor> odometry;
  std::vector<Sensor*> sensors;
  RadioChannel radio;  // messages leave and arrive on control ticks
  FormationScoring scoring;
  std::optional<TrialVideo> video;

  int substeps = 1;                         // physics steps per control tick
  int tick_index = 0;                       // control ticks so far
  std::int64_t step_index = 0;              // physics steps so far
  std::string formation;                    // the conductor's formation (ground truth, for scoring)
  std::vector<formation::ChainSlot> chain;  // ground-truth chain over live robots
  double conductor_travel_m = 0.0;
  int conductor_index = -1;
  Vec2 conductor_last_W = Vec2::Zero();
  EventSchedule events;
  Faults faults;  // the faults that hold now (started by events, ended by their time)
  control::OperatorOrders pending_orders;          // heard by every robot at the next control tick
  bool at_control_point = false;                   // begin_tick() ran, end_tick() not yet
  std::vector<control::Observation> observations;  // robot index order
  bool failed = false;
  bool finished = false;
  std::string failure_reason;
  io::TrialRecord record;
  StageClock::time_point wall_start = StageClock::now();

  Impl(const model::World& w, const TrialConfig& c, render::GlContext& g)
      : world(w), config(c), gl(g), radio(w.radio, c.seed), scoring(w), events(w.events) {}

  void build();
  void add_runtime(int id, double t_s);
  void use_builtin_controller(RobotRuntime& r, double t_s);
  void update_true_chain();
  void fire_events();
  void apply_event(int index, const model::WorldEvent& e);
  void remove_robot(int index);
  void apply_fault_actuators();  // the pan units and motors, as the faults now say
  void sense();                  // the sensors due at this physics step
  void observe_all();
  void command_all(const std::vector<std::optional<control::Command>>& external);
  void fail(std::string reason);
  void step_physics();
  void record_tick();
  void write_video_frame();
  std::optional<std::string> blow_up() const;  // the first live robot past a limit
  std::vector<int> live_ids() const;
  int index_of(int id) const;  // -1 if no such robot
};

}  // namespace formsim::eval
