// The trial loop: per control tick, the world's events, then a control period of physics steps,
// with the sensors due at each step before it and, at the first, scoring, video and control
// (docs/architecture.md, "The loop"), split at the control point where the observations are
// taken (begin_tick) and the Commands given (end_tick). Building the trial and its summary:
// trial_setup.cc.
#include "eval/trial.h"

#include <span>
#include <stdexcept>

#include "eval/control_robots.h"
#include "eval/trial_impl.h"

namespace formsim::eval {

void Trial::Impl::sense() {
  const SensorContext c{step_index, *physics, robots, record};
  for (Sensor* s : sensors) s->update_if_due(c);
}

void Trial::Impl::observe_all() {
  const auto t0 = StageClock::now();
  observe_robots(world, intrinsics, geometry, pending_orders, *physics, radio, robots,
                 observations);
  pending_orders = {};
  record.summary.stage_times.control_s += seconds_since(t0);
}

void Trial::Impl::command_all(const std::vector<std::optional<control::Command>>& external) {
  const auto t0 = StageClock::now();
  const double t = physics->time_s();
  command_robots(observations, external, *physics, radio, robots);
  if (config.tap.tick) {
    std::vector<RobotControl> controls;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (!robots[i].alive) continue;
      controls.push_back({&observations[i], &robots[i].command, &robots[i].telemetry,
                          i < external.size() && external[i].has_value()});
    }
    config.tap.tick(t, controls);
  }
  // An obstacle is an event too (the paper's Table 5 reports ft2(2) after it): a new phase starts
  // when the conductor's look-ahead first sights one (or, in scoring, when one first cuts a link).
  if (!scoring.obstacle_phase_started() && conductor_index >= 0 &&
      robots[static_cast<std::size_t>(conductor_index)].telemetry.obstacle_ahead) {
    record.summary.events.push_back({-1, t, conductor_travel_m, "conductor sights an obstacle"});
    scoring.start_obstacle_phase(conductor_travel_m);
  }
  record.summary.stage_times.control_s += seconds_since(t0);
}

void Trial::Impl::fail(std::string reason) {
  failed = true;
  failure_reason = std::move(reason);
}

void Trial::Impl::step_physics() {
  const auto t0 = StageClock::now();
  physics->step();
  ++step_index;
  record.summary.stage_times.physics_s += seconds_since(t0);
}

void Trial::Impl::record_tick() {
  const auto t0 = StageClock::now();
  const double t = physics->time_s();
  if (config.record_trajectory) {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const RobotRuntime& r = robots[i];
      const Pose2 pose = physics->robot_pose_W(static_cast<int>(i));
      const auto& tel = r.telemetry;
      record.trajectory.push_back({t, r.id, pose.x_m, pose.y_m, pose.yaw_rad,
                                   physics->pan_rad(static_cast<int>(i)), r.alive && tel.conductor,
                                   r.alive ? tel.friend_id : -1, r.alive});
    }
  }
  const double heading = conductor_index >= 0 ? physics->robot_pose_W(conductor_index).yaw_rad : 0;
  scoring.score({t, conductor_travel_m, formation, chain, heading,
                 [&](int id) { return physics->robot_pose_W(index_of(id)); }},
                record);
  record.summary.stage_times.record_s += seconds_since(t0);
}

void Trial::Impl::write_video_frame() {
  if (!video) return;
  const auto t0 = StageClock::now();
  // record_tick() has just appended this tick's formation row and links.
  const auto& links = record.links;
  std::size_t first = links.size();
  while (first > 0 && links[first - 1].t_s == physics->time_s()) --first;
  const VideoTick tick{conductor_travel_m, formation,
                       record.formation.empty() ? nullptr : &record.formation.back(),
                       std::span(links).subspan(first), record.summary.events};
  video->write(*renderer, *physics, robots, tick);
  record.summary.stage_times.record_s += seconds_since(t0);
}

Trial::Trial(const model::World& world, const TrialConfig& config, render::GlContext& gl)
    : impl_(std::make_unique<Impl>(world, config, gl)) {
  impl_->build();
}

Trial::~Trial() = default;

void Trial::tick() {
  begin_tick();
  end_tick();
}

void Trial::begin_tick() {
  Impl& m = *impl_;
  if (done() || m.at_control_point) return;
  try {
    m.fire_events();
    m.sense();  // the sensors due at the tick's first physics step
    m.record_tick();
    m.write_video_frame();
    m.observe_all();
    m.at_control_point = true;
  } catch (const std::exception& e) {
    m.fail(e.what());
  }
}

std::vector<formsim::Observation>& Trial::observations() { return impl_->observations; }

void Trial::end_tick(const std::vector<std::optional<formsim::Command>>& external) {
  Impl& m = *impl_;
  begin_tick();
  if (done()) return;
  m.at_control_point = false;
  try {
    m.command_all(external);
    for (auto& o : m.observations) o.image.owner.reset();  // the camera may reuse the frames
    // The rest of the control period: the sensors due at a step update before it.
    m.step_physics();
    for (int s = 1; s < m.substeps; ++s) {
      m.sense();
      m.step_physics();
    }
    if (!m.physics->state_finite()) {
      m.fail("numerical blow-up in the physics at t=" + std::to_string(m.physics->time_s()));
    } else if (auto reason = m.blow_up()) {
      m.fail(std::move(*reason));
    }
    if (m.conductor_index >= 0) {
      const Vec2 p = m.physics->robot_pose_W(m.conductor_index).position();
      m.conductor_travel_m += (p - m.conductor_last_W).norm();
      m.conductor_last_W = p;
    }
    ++m.tick_index;
  } catch (const std::exception& e) {
    m.fail(e.what());
  }
}

void Trial::set_controller(int index, std::unique_ptr<formsim::Controller> controller) {
  Impl& m = *impl_;
  RobotRuntime& r = m.robots.at(static_cast<std::size_t>(index));
  if (controller) {
    r.controller = std::move(controller);
    r.telemetry = r.controller->initial_telemetry();
  } else {
    m.use_builtin_controller(r, m.physics->time_s());
  }
}

void Trial::set_detector(int index, std::unique_ptr<formsim::Detector> detector) {
  impl_->robots.at(static_cast<std::size_t>(index)).detector = std::move(detector);
}

formsim::GroundTruth Trial::ground_truth(int index) const {
  const Impl& m = *impl_;
  const RobotRuntime& r = m.robots.at(static_cast<std::size_t>(index));
  formsim::GroundTruth g;
  g.id = r.id;
  g.alive = r.alive;
  g.pose_W = m.physics->robot_pose_W(index);
  g.pan_rad = m.physics->pan_rad(index);
  g.speed_m_s = m.physics->robot_velocity_W_m_s(index).norm();
  for (const auto& slot : m.chain) {
    if (slot.id != r.id) continue;
    g.conductor = slot.conductor;
    g.friend_id = slot.conductor ? -1 : slot.friend_id;
  }
  return g;
}

bool Trial::done() const {
  const Impl& m = *impl_;
  return m.failed || m.finished || m.conductor_travel_m >= m.world.duration.conductor_travel_m ||
         m.physics->time_s() >= m.world.duration.max_sim_s - 1e-9;
}

io::TrialRecord Trial::run() {
  while (!done()) tick();
  return finish();
}

double Trial::time_s() const { return impl_->physics->time_s(); }
double Trial::conductor_travel_m() const { return impl_->conductor_travel_m; }
const sim::PhysicsWorld& Trial::physics() const { return *impl_->physics; }
const std::vector<RobotRuntime>& Trial::robots() const { return impl_->robots; }
std::int64_t Trial::camera_frames() const { return impl_->camera->schedule().updates(); }
std::int64_t Trial::laser_scans() const { return impl_->laser->schedule().updates(); }
std::int64_t Trial::sonar_scans() const { return impl_->sonar->schedule().updates(); }
std::int64_t Trial::odometry_updates() const { return impl_->odometry->schedule().updates(); }
const control::ControllerParams& Trial::controller_params() const { return impl_->params; }
bool Trial::failed() const { return impl_->failed; }
const std::vector<formation::ChainSlot>& Trial::true_chain() const { return impl_->chain; }
const std::string& Trial::formation() const { return impl_->formation; }
int Trial::robot_index(int id) const { return impl_->index_of(id); }

}  // namespace formsim::eval
