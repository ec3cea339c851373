#include "eval/trial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/diagnostics.h"
#include "eval/blow_up.h"
#include "eval/camera_pipeline.h"
#include "eval/control_robots.h"
#include "eval/formation_scoring.h"
#include "eval/odometry_sensor.h"
#include "eval/range_sensor.h"
#include "eval/stage_clock.h"
#include "eval/trial_events.h"
#include "eval/trial_video.h"
#include "formation/chain.h"
#include "scoring/perception_metrics.h"
#include "vision/blob_detector.h"

namespace formsim::eval {
struct Trial::Impl {
  const model::World& world;
  TrialConfig config;
  render::GlContext& gl;
  std::unique_ptr<sim::PhysicsWorld> physics;
  std::unique_ptr<render::Renderer> renderer;
  control::ControllerParams params;
  Intrinsics intrinsics;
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
  bool obstacle_sighted = false;
  control::OperatorOrders pending_orders;  // heard by every robot at the next control tick
  bool failed = false;
  bool finished = false;
  std::string failure_reason;
  io::TrialRecord record;
  StageClock::time_point wall_start = StageClock::now();

  Impl(const model::World& w, const TrialConfig& c, render::GlContext& g)
      : world(w), config(c), gl(g), radio(w.radio, c.seed), scoring(w), events(w.events) {}

  void build();
  void add_runtime(int id, double t_s);
  void update_true_chain();
  void fire_events();
  void apply_event(int index, const model::WorldEvent& e);
  void remove_robot(int index);
  void sense();  // the sensors due at this physics step
  void control_all();
  void step_physics();
  void record_tick();
  void write_video_frame();
  std::optional<std::string> blow_up() const;  // the first live robot past a limit
  std::vector<int> live_ids() const;
  int index_of(int id) const;  // -1 if no such robot
};

int Trial::Impl::index_of(int id) const {
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].id == id) return static_cast<int>(i);
  return -1;
}

std::vector<int> Trial::Impl::live_ids() const {
  std::vector<int> ids;
  for (const auto& r : robots)
    if (r.alive) ids.push_back(r.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

void Trial::Impl::update_true_chain() {
  const auto ids = live_ids();
  chain =
      formation::assign_chain(formation_for(world, formation, static_cast<int>(ids.size())), ids);
  int c = -1;
  for (const auto& s : chain)
    if (s.conductor) c = index_of(s.id);
  if (c != conductor_index && c >= 0) conductor_last_W = physics->robot_pose_W(c).position();
  conductor_index = c;
}

void Trial::Impl::add_runtime(int id, double t_s) {
  RobotRuntime rt;
  rt.id = id;
  rt.controller = control::initial_controller_state(params, id, world.formation.initial, t_s);
  rt.telemetry = control::telemetry_of(rt.controller, rt.command);
  robots.push_back(std::move(rt));
  for (Sensor* s : sensors) s->add_robot(*physics, static_cast<int>(robots.size()) - 1);
}

void Trial::Impl::build() {
  vision::use_single_threaded_opencv();
  params = controller_params_for(world);
  intrinsics = world.camera.intrinsics();
  formation = world.formation.initial;
  const int n = static_cast<int>(world.robots.size());
  std::vector<int> ids;
  for (const auto& r : world.robots) ids.push_back(r.id);
  const auto slots = formation::assign_chain(formation_for(world, formation, n), ids);

  // The conductor keeps its start heading (the paper's set-up: the conductor's heading is
  // correct); the others may draw theirs.
  std::vector<sim::RobotInit> inits;
  for (std::size_t i = 0; i < world.robots.size(); ++i) {
    const auto& r = world.robots[i];
    inits.push_back({r.id, slots[i].conductor ? r.pose_W
                                              : start_pose(config.seed, r.id, r.pose_W,
                                                           r.yaw_random_half_range_rad)});
  }
  physics = std::make_unique<sim::PhysicsWorld>(world, inits);
  renderer = std::make_unique<render::Renderer>(gl, world);
  const double step_hz = world.physics.step_hz;
  camera = std::make_unique<CameraPipeline>(world, config.seed, step_hz, *renderer);
  laser = std::make_unique<RangeSensor>(
      world.laser.rate_hz, step_hz, &sim::PhysicsWorld::laser_scan, &RobotRuntime::laser_ranges_m);
  sonar = std::make_unique<RangeSensor>(
      world.sonar.rate_hz, step_hz, &sim::PhysicsWorld::sonar_scan, &RobotRuntime::sonar_ranges_m);
  odometry = std::make_unique<OdometrySensor>(world, world.odometry.rate_hz, step_hz);
  sensors = {camera.get(), laser.get(), sonar.get(), odometry.get()};
  for (const auto& r : world.robots) add_runtime(r.id, 0.0);
  update_true_chain();
  const double ratio = step_hz / world.controller.rate_hz;
  substeps = std::max(1, static_cast<int>(std::lround(ratio)));

  if (config.video_path)
    video.emplace(*config.video_path, world, static_cast<int>(robots.size()),
                  VideoLayout{config.video_overhead_px, config.video_overhead_width_m});
  record.summary.world = world.name;
  record.summary.seed = config.seed;
  record.summary.perception = world.perception == model::Perception::oracle ? "oracle" : "vision";
  record.summary.n_robots = n;
  record.summary.gl_renderer = gl.info().renderer;
  record.summary.gl_platform = gl.info().platform;
}

void Trial::Impl::remove_robot(int index) {
  RobotRuntime& r = robots[static_cast<std::size_t>(index)];
  if (!r.alive) return;
  r.alive = false;
  if (world.removal == model::RemovalMode::remove) {
    physics->remove_robot(index);
  } else {
    physics->make_inert(index);
  }
}

void Trial::Impl::apply_event(int index, const model::WorldEvent& e) {
  const double t = physics->time_s();
  std::string action;
  if (e.switch_to) {
    pending_orders.switch_to = *e.switch_to;
    formation = *e.switch_to;
    action = "switch_to " + *e.switch_to;
  }
  if (e.conductor_speed_m_s) {
    pending_orders.conductor_speed_m_s = *e.conductor_speed_m_s;
    action = "conductor_speed " + std::to_string(*e.conductor_speed_m_s);
  }
  if (!e.remove.empty()) {
    // Every target is resolved before any is removed.
    action = "remove";
    for (int id : removal_victims(e.remove, chain, live_ids())) {
      if (const int i = index_of(id); i >= 0) remove_robot(i);
      action += ' ';
      action += std::to_string(id);
    }
  }
  if (e.add) {
    physics->add_robot({e.add->id, start_pose(config.seed, e.add->id, e.add->pose_W,
                                              e.add->yaw_random_half_range_rad)});
    add_runtime(e.add->id, t);
    action = "add " + std::to_string(e.add->id);
  }
  update_true_chain();
  record.summary.events.push_back({index, t, conductor_travel_m, action});
  if (e.switch_to || !e.remove.empty() || e.add) scoring.start_event_phase();
}

void Trial::Impl::fire_events() {
  for (int i : events.take_due(physics->time_s(), conductor_travel_m))
    apply_event(i, world.events[static_cast<std::size_t>(i)]);
}

void Trial::Impl::sense() {
  const SensorContext c{step_index, *physics, robots, record};
  for (Sensor* s : sensors) s->update_if_due(c);
}

void Trial::Impl::control_all() {
  const auto t0 = StageClock::now();
  const double t = physics->time_s();
  control_robots(world, params, intrinsics, pending_orders, *physics, radio, robots);
  pending_orders = {};
  // An obstacle is an event too (the paper's Table 5 reports ft2(2) after it): a new phase starts
  // when the conductor's look-ahead first sights one.
  if (!obstacle_sighted && conductor_index >= 0 &&
      robots[static_cast<std::size_t>(conductor_index)].telemetry.obstacle_ahead) {
    obstacle_sighted = true;
    record.summary.events.push_back({-1, t, conductor_travel_m, "conductor sights an obstacle"});
    scoring.start_obstacle_phase(conductor_travel_m);
  }
  record.summary.stage_times.control_s += seconds_since(t0);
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

std::optional<std::string> Trial::Impl::blow_up() const {
  const BlowUpLimits limits = blow_up_limits(world);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int k = static_cast<int>(i);
    if (!robots[i].alive || !physics->robot_in_world(k)) continue;
    const Isometry3 X = physics->X_W_B(k);
    BodyState b;
    b.id = robots[i].id;
    b.position_W_m = X.translation().head<2>();
    b.tilt_rad = std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0));
    b.speed_m_s = physics->robot_velocity_W_m_s(k).norm();
    b.yaw_rate_rad_s = physics->robot_angular_velocity_W_rad_s(k).z();
    if (auto reason = blow_up_reason(b, limits, physics->time_s())) return reason;
  }
  return std::nullopt;
}

void Trial::Impl::write_video_frame() {
  if (!video) return;
  const auto t0 = StageClock::now();
  video->write(*renderer, *physics, robots, camera->images(), camera->view_robot(),
               conductor_travel_m, formation);
  record.summary.stage_times.record_s += seconds_since(t0);
}

Trial::Trial(const model::World& world, const TrialConfig& config, render::GlContext& gl)
    : impl_(std::make_unique<Impl>(world, config, gl)) {
  impl_->build();
}

Trial::~Trial() = default;

void Trial::tick() {
  Impl& m = *impl_;
  if (done()) return;
  try {
    m.fire_events();
    // One control period of physics steps; the sensors due at a step update before it, and the
    // control tick runs at the first, after its sensors.
    for (int s = 0; s < m.substeps; ++s) {
      m.sense();
      if (s == 0) {
        m.record_tick();
        m.write_video_frame();
        m.control_all();
      }
      m.step_physics();
    }
    if (!m.physics->state_finite()) {
      m.failed = true;
      m.failure_reason =
          "numerical blow-up in the physics at t=" + std::to_string(m.physics->time_s());
    } else if (auto reason = m.blow_up()) {
      m.failed = true;
      m.failure_reason = std::move(*reason);
    }
    if (m.conductor_index >= 0) {
      const Vec2 p = m.physics->robot_pose_W(m.conductor_index).position();
      m.conductor_travel_m += (p - m.conductor_last_W).norm();
      m.conductor_last_W = p;
    }
    ++m.tick_index;
  } catch (const std::exception& e) {
    m.failed = true;
    m.failure_reason = e.what();
  }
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

io::TrialRecord Trial::finish() {
  Impl& m = *impl_;
  m.finished = true;
  if (m.video) {
    try {
      m.video->close();
    } catch (const std::exception& e) {
      m.record.video_error = e.what();
      if (!m.failed) {
        m.failed = true;
        m.failure_reason = e.what();
      }
    }
  }
  auto& s = m.record.summary;
  s.sim_seconds = m.physics->time_s();
  s.wall_seconds = seconds_since(m.wall_start);
  s.conductor_travel_m = m.conductor_travel_m;
  s.control_ticks = m.tick_index;
  const bool all_phases_formed = m.scoring.finish(s);
  s.robot_robot_contacts = m.physics->robot_robot_contact_count();
  s.robot_obstacle_contacts = m.physics->robot_obstacle_contact_count();
  s.radio_sent = m.radio.stats().sent;
  s.radio_delivered = m.radio.stats().delivered;
  s.radio_lost = m.radio.stats().lost;
  s.vision_detection =
      scoring::detection_stats(m.record.perception, scoring::PerceptionPath::vision);
  s.oracle_detection =
      scoring::detection_stats(m.record.perception, scoring::PerceptionPath::oracle);
  s.success = !m.failed && all_phases_formed;
  s.failure_reason =
      m.failed ? m.failure_reason : (all_phases_formed ? "" : "a formation phase never formed");
  return m.record;
}

double Trial::time_s() const { return impl_->physics->time_s(); }
double Trial::conductor_travel_m() const { return impl_->conductor_travel_m; }
const sim::PhysicsWorld& Trial::physics() const { return *impl_->physics; }
const std::vector<RobotRuntime>& Trial::robots() const { return impl_->robots; }
const std::vector<ImageRgba>& Trial::camera_images() const { return impl_->camera->images(); }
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
