// Trial set-up and wind-down around the loop of trial.cc: building the physics, renderer and
// sensors, the world's scripted events, the blow-up check and the final summary.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "control/fredslund_mataric.h"
#include "core/diagnostics.h"
#include "core/sha256.h"
#include "eval/blow_up.h"
#include "eval/control_robots.h"
#include "eval/trial_impl.h"
#include "eval/trial_params.h"
#include "formation/chain.h"
#include "scoring/perception_metrics.h"
#include "vision/blob_detector.h"

namespace formsim::eval {
namespace {

std::string state_sha256(const sim::PhysicsWorld& physics) {
  Sha256 h;
  for (const double v : physics.state_values()) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    std::uint8_t le[8];
    for (int i = 0; i < 8; ++i) le[i] = static_cast<std::uint8_t>(bits >> (8 * i));
    h.update(le, sizeof le);
  }
  return h.hex_digest();
}

}  // namespace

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

void Trial::Impl::use_builtin_controller(RobotRuntime& r, double t_s) {
  r.controller =
      std::make_unique<control::FredslundMataric>(params, r.id, world.formation.initial, t_s);
  r.telemetry = r.controller->initial_telemetry();
}

void Trial::Impl::add_runtime(int id, double t_s) {
  RobotRuntime rt;
  rt.id = id;
  // A plugin that cannot start fails the trial (with the built-in controller in its place, so
  // that the trial stays whole until its summary).
  try {
    if (config.make_controller) rt.controller = config.make_controller(id);
    if (config.make_detector) rt.detector = config.make_detector(id);
    if (rt.controller) rt.telemetry = rt.controller->initial_telemetry();
  } catch (const std::exception& e) {
    fail(e.what());
    rt.controller.reset();
  }
  if (!rt.controller) use_builtin_controller(rt, t_s);
  if (config.tap.robot_added) config.tap.robot_added(id, t_s, geometry);
  robots.push_back(std::move(rt));
  for (Sensor* s : sensors) s->add_robot(*physics, static_cast<int>(robots.size()) - 1);
}

void Trial::Impl::build() {
  vision::use_single_threaded_opencv();
  params = controller_params_for(world);
  intrinsics = world.camera.intrinsics();
  geometry = robot_geometry(params.body);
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
  camera->set_faults(&faults);
  laser->set_faults(&faults, model::FaultKind::laser_failure, world.laser.range_m);
  radio.set_faults(&faults);
  for (const auto& r : world.robots) add_runtime(r.id, 0.0);
  update_true_chain();
  const double ratio = step_hz / world.controller.rate_hz;
  substeps = std::max(1, static_cast<int>(std::lround(ratio)));

  if (config.video_path)
    video.emplace(*config.video_path, world, params, static_cast<int>(robots.size()),
                  config.video_layout);
  record.summary.world = world.name;
  record.summary.seed = config.seed;
  record.summary.perception = world.perception == model::Perception::oracle ? "oracle" : "vision";
  record.summary.n_robots = n;
  record.summary.robot_model = world.robot.name;
  record.summary.robot_size_m = params.body.robot_size_m;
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

namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string fault_text(const model::FaultSpec& f) {
  std::string s(model::fault_kind_name(f.kind));
  if (f.kind == model::FaultKind::motor_failure)
    s += f.wheel == model::Wheel::left ? " left" : " right";
  auto ids = [](const std::vector<int>& v) {
    std::string t;
    for (int id : v) {
      if (!t.empty()) t += ',';
      t += std::to_string(id);
    }
    return t;
  };
  if (f.kind == model::FaultKind::radio_partition) {
    s += " groups";
    for (const auto& g : f.groups) {
      s += " [";
      s += ids(g);
      s += ']';
    }
  } else {
    s += " robots ";
    s += f.robots.empty() ? std::string("all") : ids(f.robots);
  }
  return s;
}

}  // namespace

void Trial::Impl::apply_fault_actuators() {
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotRuntime& r = robots[i];
    const int k = static_cast<int>(i);
    if (!r.alive || !physics->robot_in_world(k)) continue;
    physics->set_pan_stuck(k, faults.affects(model::FaultKind::pan_stuck, r.id));
    for (const model::Wheel w : {model::Wheel::left, model::Wheel::right})
      physics->set_motor_failed(k, w, faults.motor_failed(r.id, w));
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
  if (e.fault) {
    faults.start(index, *e.fault, t);
    apply_fault_actuators();
    action = "fault " + fault_text(*e.fault);
    action += e.fault->duration_s ? " for " + number_text(*e.fault->duration_s) + " s"
                                  : std::string(" for good");
  }
  update_true_chain();
  record.summary.events.push_back({index, t, conductor_travel_m, action});
  // A fault starts no phase: the formation's goal is unchanged, so its cost shows in the running
  // phase's % in formation after ft2 (and in its ft2 when it strikes before the formation forms).
  if (e.switch_to || !e.remove.empty() || e.add) scoring.start_event_phase();
}

void Trial::Impl::fire_events() {
  const double t = physics->time_s();
  // Faults whose time is up end before this tick's events start new ones.
  if (!faults.empty()) {
    const auto ended = faults.take_ended(t);
    if (!ended.empty()) apply_fault_actuators();
    for (const ActiveFault& a : ended)
      record.summary.events.push_back(
          {a.event_index, t, conductor_travel_m, "fault ends " + fault_text(a.spec)});
  }
  for (int i : events.take_due(t, conductor_travel_m))
    apply_event(i, world.events[static_cast<std::size_t>(i)]);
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
  s.radio_blocked = m.radio.stats().blocked;
  s.vision_detection =
      scoring::detection_stats(m.record.perception, scoring::PerceptionPath::vision);
  s.oracle_detection =
      scoring::detection_stats(m.record.perception, scoring::PerceptionPath::oracle);
  s.state_sha256 = state_sha256(*m.physics);
  s.success = !m.failed && all_phases_formed;
  s.failure_reason =
      m.failed ? m.failure_reason : (all_phases_formed ? "" : "a formation phase never formed");
  return m.record;
}

}  // namespace formsim::eval
