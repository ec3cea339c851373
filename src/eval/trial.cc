#include "eval/trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "control/formation.h"
#include "core/diagnostics.h"
#include "core/rng.h"
#include "io/video_writer.h"
#include "model/marker_color.h"
#include "vision/blob_detector.h"
#include "vision/overlay.h"

namespace formsim::eval {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Dead reckoning from wheel encoder increments (midpoint integration), as the Pioneer's own
// odometry does; wheel slip in the physics shows up here as odometry error.
void integrate_odometry(Pose2& odom, const sim::WheelOdometry& prev, const sim::WheelOdometry& now,
                        double wheel_radius_m, double track_m) {
  const double dl = (now.left_angle_rad - prev.left_angle_rad) * wheel_radius_m;
  const double dr = (now.right_angle_rad - prev.right_angle_rad) * wheel_radius_m;
  const double ds = 0.5 * (dl + dr);
  const double dth = (dr - dl) / track_m;
  const double mid = odom.yaw_rad + 0.5 * dth;
  odom.x_m += ds * std::cos(mid);
  odom.y_m += ds * std::sin(mid);
  odom.yaw_rad = wrap_angle_rad(odom.yaw_rad + dth);
}

}  // namespace

control::ControllerParams controller_params_for(const model::World& w) {
  control::ControllerParams p;
  p.dt_s = 1.0 / w.controller.rate_hz;
  p.d_desired_m = w.formation.d_desired_m;
  p.conductor_speed_m_s = w.controller.conductor_speed_m_s;
  p.speed_max_m_s = std::min(w.controller.follower_speed_max_m_s, w.robot.max_speed_m_s);
  p.rspeed_max_rad_s = std::min(w.controller.rspeed_max_rad_s, w.robot.max_rspeed_rad_s);
  p.k_bearing = w.controller.k_bearing;
  p.k_distance = w.controller.k_distance;
  p.pan_max_rad = w.camera.pan_max_rad;
  p.search_pan_speed_rad_s = w.controller.search_pan_speed_rad_s;
  const auto& r = w.robot;
  p.body.camera_mount_B_m = r.camera_mount_B_m.head<2>();
  p.body.laser_mount_B_m = r.laser_mount_B_m.head<2>();
  p.body.marker_B_m = r.marker_center_B_m.head<2>();
  p.body.chassis_center_B_m = r.chassis_center_B_m.head<2>();
  p.body.chassis_half_size_m = 0.5 * r.chassis_size_m.head<2>();
  p.body.marker_radius_m = r.marker_radius_m;
  return p;
}

FormationDef formation_for(const model::World& w, int n) {
  for (const auto& f : w.formation.custom)
    if (f.name == w.formation.initial) return f;
  if (auto f = control::builtin_formation(w.formation.initial, n)) return *f;
  throw Error("unknown formation '" + w.formation.initial + "'");
}

struct Trial::Impl {
  const model::World& world;
  TrialConfig config;
  render::GlContext& gl;
  std::unique_ptr<sim::PhysicsWorld> physics;
  std::unique_ptr<render::Renderer> renderer;
  vision::BlobDetector detector;
  control::ControllerParams params;
  FormationDef formation;
  std::vector<RobotRuntime> robots;
  std::vector<render::CameraView> views;
  std::vector<ImageRgba> images;
  std::vector<int> view_robot;  // robot index of each view
  std::unique_ptr<io::VideoWriter> video;
  ImageRgba overhead, frame;

  int substeps = 1;
  int tick_index = 0;
  double conductor_travel_m = 0.0;
  int conductor_index = -1;
  Vec2 conductor_last_W = Vec2::Zero();
  bool failed = false;
  bool finished = false;
  std::string failure_reason;
  io::TrialRecord record;
  Clock::time_point wall_start = Clock::now();
  // In-formation bookkeeping.
  std::optional<double> ft2_m;
  int ticks_after_ft2 = 0;
  int in_formation_after_ft2 = 0;

  Impl(const model::World& w, const TrialConfig& c, render::GlContext& g)
      : world(w), config(c), gl(g) {}

  void build();
  void sense();
  void control_all();
  void step_physics();
  void record_tick();
  void write_video_frame();
  render::SceneState scene_state() const;
};

void Trial::Impl::build() {
  params = controller_params_for(world);
  const int n = static_cast<int>(world.robots.size());
  formation = formation_for(world, n);
  std::vector<int> ids;
  for (const auto& r : world.robots) ids.push_back(r.id);
  const auto slots = control::assign_chain(formation, ids);

  // Start poses: robots with a random heading draw it from their own seeded stream; the
  // conductor keeps its heading (the paper's set-up: the conductor's heading is correct).
  std::vector<sim::RobotInit> inits;
  for (std::size_t i = 0; i < world.robots.size(); ++i) {
    const auto& r = world.robots[i];
    Pose2 pose = r.pose_W;
    if (r.yaw_random_half_range_rad && !slots[i].conductor) {
      RngStream rng = RngStream::for_purpose(config.seed, 0, r.id, "start_heading");
      pose.yaw_rad = wrap_angle_rad(
          pose.yaw_rad + rng.uniform(-*r.yaw_random_half_range_rad, *r.yaw_random_half_range_rad));
    }
    inits.push_back({r.id, pose});
    RobotRuntime rt;
    rt.id = r.id;
    rt.controller.slot = slots[i];
    if (slots[i].conductor) conductor_index = static_cast<int>(i);
    robots.push_back(std::move(rt));
  }
  physics = std::make_unique<sim::PhysicsWorld>(world, inits);
  const double ratio = world.physics.step_hz / world.controller.rate_hz;
  substeps = std::max(1, static_cast<int>(std::lround(ratio)));
  for (std::size_t i = 0; i < robots.size(); ++i)
    robots[i].last_wheels = physics->wheel_odometry(static_cast<int>(i));
  if (conductor_index >= 0) conductor_last_W = physics->robot_pose_W(conductor_index).position();

  renderer = std::make_unique<render::Renderer>(gl, world);
  if (config.video_path) {
    const int tiles = static_cast<int>(robots.size());
    const int rows = 4, cols = (tiles + rows - 1) / rows;
    const int w = config.video_overhead_px + 160 * cols;
    video = std::make_unique<io::VideoWriter>(*config.video_path, w, config.video_overhead_px,
                                              world.controller.rate_hz);
    frame.resize(w, config.video_overhead_px);
  }
  record.summary.world = world.name;
  record.summary.seed = config.seed;
  record.summary.perception = "vision";
  record.summary.n_robots = n;
  record.summary.gl_renderer = gl.info().renderer;
  record.summary.gl_platform = gl.info().platform;
  record.summary.ft2_m = {std::nullopt};
}

render::SceneState Trial::Impl::scene_state() const {
  render::SceneState s;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int k = static_cast<int>(i);
    s.robots.push_back({robots[i].id, physics->X_W_B(k), physics->pan_rad(k), robots[i].alive});
  }
  return s;
}

void Trial::Impl::sense() {
  auto t0 = Clock::now();
  views.clear();
  view_robot.clear();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].alive) continue;
    render::CameraView v;
    v.X_W_C = physics->X_W_C(static_cast<int>(i));
    v.hfov_rad = world.camera.hfov_rad;
    v.width_px = world.camera.width_px;
    v.height_px = world.camera.height_px;
    v.near_m = world.camera.near_m;
    v.far_m = world.camera.far_m;
    views.push_back(v);
    view_robot.push_back(static_cast<int>(i));
  }
  renderer->render_cameras(scene_state(), views, images);
  record.summary.stage_times.render_s += seconds_since(t0);

  t0 = Clock::now();
  std::vector<vision::ColorTarget> targets;
  for (std::size_t v = 0; v < views.size(); ++v) {
    RobotRuntime& r = robots[static_cast<std::size_t>(view_robot[v])];
    targets.clear();
    for (int id : r.command.watch_ids) targets.push_back({id, model::marker_hue_deg(id)});
    if (r.command.watch_ids.empty() && !r.controller.slot.conductor)
      targets.push_back(
          {r.controller.slot.friend_id, model::marker_hue_deg(r.controller.slot.friend_id)});
    r.blobs.clear();
    detector.detect(images[v], targets, r.blobs);
  }
  record.summary.stage_times.vision_s += seconds_since(t0);

  t0 = Clock::now();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].alive) continue;
    const int k = static_cast<int>(i);
    physics->laser_scan(k, robots[i].laser_ranges_m);
    const auto wheels = physics->wheel_odometry(k);
    integrate_odometry(robots[i].odometry, robots[i].last_wheels, wheels,
                       world.robot.wheel_radius_m, world.robot.track_m);
    robots[i].last_wheels = wheels;
  }
  record.summary.stage_times.physics_s += seconds_since(t0);
}

void Trial::Impl::control_all() {
  const auto t0 = Clock::now();
  const auto k = render::Intrinsics::from_view(views.empty() ? render::CameraView{} : views[0]);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    RobotRuntime& r = robots[i];
    if (!r.alive) continue;
    control::Observation obs;
    obs.t_s = physics->time_s();
    obs.camera_fresh = true;
    obs.blobs = r.blobs;
    obs.camera = {k.fx_px, k.cx_px, world.camera.width_px};
    obs.pan_rad = physics->pan_rad(static_cast<int>(i));
    obs.laser_ranges_m = r.laser_ranges_m;
    obs.laser_fov_rad = world.laser.fov_rad;
    obs.laser_range_max_m = world.laser.range_m;
    obs.odometry = r.odometry;
    r.command = control::control_step(params, r.controller, obs);
    physics->set_drive(static_cast<int>(i), r.command.tspeed_m_s, r.command.rspeed_rad_s);
    physics->set_pan_target(static_cast<int>(i), r.command.pan_target_rad);
  }
  record.summary.stage_times.control_s += seconds_since(t0);
}

void Trial::Impl::step_physics() {
  const auto t0 = Clock::now();
  for (int s = 0; s < substeps; ++s) physics->step();
  if (!physics->state_finite()) {
    failed = true;
    failure_reason = "numerical blow-up in the physics at t=" + std::to_string(physics->time_s());
  }
  if (conductor_index >= 0) {
    const Vec2 p = physics->robot_pose_W(conductor_index).position();
    conductor_travel_m += (p - conductor_last_W).norm();
    conductor_last_W = p;
  }
  record.summary.stage_times.physics_s += seconds_since(t0);
}

void Trial::Impl::record_tick() {
  const auto t0 = Clock::now();
  const double t = physics->time_s();
  const double d = world.formation.d_desired_m;
  // Simple in-formation test for the walking skeleton: every follower within eps_d1 of the
  // desired distance to its friend and within eps_a of camangle, friend bearing measured from
  // the follower's true heading. (Definition 1 replaces this in the evaluation issue.)
  bool in_formation = true;
  double max_de = 0.0, max_be = 0.0;
  int n_alive = 0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotRuntime& r = robots[i];
    const Pose2 pose = physics->robot_pose_W(static_cast<int>(i));
    if (r.alive) ++n_alive;
    if (config.record_trajectory) {
      record.trajectory.push_back(
          {t, r.id, pose.x_m, pose.y_m, pose.yaw_rad, physics->pan_rad(static_cast<int>(i)),
           r.controller.slot.conductor, r.controller.slot.friend_id, r.alive});
    }
    if (!r.alive || r.controller.slot.conductor) continue;
    int f = -1;
    for (std::size_t j = 0; j < robots.size(); ++j)
      if (robots[j].id == r.controller.slot.friend_id) f = static_cast<int>(j);
    if (f < 0) continue;
    const Vec2 rel = pose.to_local(physics->robot_pose_W(f).position());
    const double de = std::abs(rel.norm() - d);
    const double be =
        std::abs(wrap_angle_rad(std::atan2(rel.y(), rel.x()) - r.controller.slot.camangle_rad));
    max_de = std::max(max_de, de);
    max_be = std::max(max_be, be);
    if (de >= world.evaluation.eps_d1_frac * d || be >= world.evaluation.eps_a_rad)
      in_formation = false;
  }
  record.formation.push_back(
      {t, conductor_travel_m, world.formation.initial, n_alive, in_formation, max_de, max_be});
  if (!ft2_m && in_formation) ft2_m = conductor_travel_m;
  if (ft2_m) {
    ++ticks_after_ft2;
    if (in_formation) ++in_formation_after_ft2;
  }
  record.summary.stage_times.record_s += seconds_since(t0);
}

void Trial::Impl::write_video_frame() {
  if (!video) return;
  const auto t0 = Clock::now();
  const auto scene = scene_state();
  Vec2 center = Vec2::Zero();
  int n = 0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].alive) continue;
    center += physics->robot_pose_W(static_cast<int>(i)).position();
    ++n;
  }
  if (n > 0) center /= n;
  renderer->render_overhead(scene, center, config.video_overhead_width_m, config.video_overhead_px,
                            config.video_overhead_px, overhead);
  std::fill(frame.pixels.begin(), frame.pixels.end(), std::uint8_t{24});
  vision::blit_scaled(overhead, frame, 0, 0, overhead.width, overhead.height);
  char label[64];
  std::snprintf(label, sizeof label, "t=%.1fs  travel=%.2fm", physics->time_s(),
                conductor_travel_m);
  vision::draw_label(frame, 8, 16, label, {255, 255, 255});
  for (std::size_t v = 0; v < views.size(); ++v) {
    const int i = view_robot[v];
    const RobotRuntime& r = robots[static_cast<std::size_t>(i)];
    const int tile_w = 160, tile_h = 120;
    const int x = config.video_overhead_px + tile_w * static_cast<int>(v / 4);
    const int y = tile_h * static_cast<int>(v % 4);
    ImageRgba tile = images[v];
    for (const Blob& b : r.blobs) vision::draw_blob(tile, b, {255, 255, 255});
    vision::blit_scaled(tile, frame, x, y, tile_w, tile_h);
    std::snprintf(label, sizeof label, "R%d%s", r.id,
                  r.controller.slot.conductor
                      ? " conductor"
                      : (" -> " + std::to_string(r.controller.slot.friend_id)).c_str());
    vision::draw_label(frame, x + 4, y + 12, label, {255, 255, 255});
  }
  video->write(frame);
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
    m.sense();
    m.record_tick();
    m.write_video_frame();
    m.control_all();
    m.step_physics();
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
  s.ft2_m = {m.ft2_m};
  if (m.ft2_m && m.ticks_after_ft2 > 0)
    s.pct_in_formation_after_ft2 = 100.0 * m.in_formation_after_ft2 / m.ticks_after_ft2;
  s.success = !m.failed && m.ft2_m.has_value();
  s.failure_reason = m.failed ? m.failure_reason : (m.ft2_m ? "" : "never in formation");
  return m.record;
}

double Trial::time_s() const { return impl_->physics->time_s(); }
double Trial::conductor_travel_m() const { return impl_->conductor_travel_m; }
const sim::PhysicsWorld& Trial::physics() const { return *impl_->physics; }
const std::vector<RobotRuntime>& Trial::robots() const { return impl_->robots; }
const std::vector<ImageRgba>& Trial::camera_images() const { return impl_->images; }
const control::ControllerParams& Trial::controller_params() const { return impl_->params; }
bool Trial::failed() const { return impl_->failed; }

}  // namespace formsim::eval
