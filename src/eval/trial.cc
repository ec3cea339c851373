#include "eval/trial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>

#include "control/formation.h"
#include "control/what_do_i_know.h"
#include "core/diagnostics.h"
#include "core/rng.h"
#include "eval/definition1.h"
#include "eval/perception_metrics.h"
#include "eval/radio.h"
#include "io/video_writer.h"
#include "model/marker_color.h"
#include "vision/blob_detector.h"
#include "vision/camera_model.h"
#include "vision/oracle.h"
#include "vision/overlay.h"

namespace formsim::eval {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Dead reckoning as a Pioneer with the gyro kit does it: distance from the wheel encoders
// (midpoint integration; slip shows up as odometry error), heading change from the gyro, so that
// a bump that slides the wheels sideways does not corrupt the heading. The gyro is ideal for now
// (the chassis' true yaw change).
void integrate_odometry(Pose2& odom, const sim::WheelOdometry& prev, const sim::WheelOdometry& now,
                        double gyro_dyaw_rad, double wheel_radius_m) {
  const double dl = (now.left_angle_rad - prev.left_angle_rad) * wheel_radius_m;
  const double dr = (now.right_angle_rad - prev.right_angle_rad) * wheel_radius_m;
  const double ds = 0.5 * (dl + dr);
  const double mid = odom.yaw_rad + 0.5 * gyro_dyaw_rad;
  odom.x_m += ds * std::cos(mid);
  odom.y_m += ds * std::sin(mid);
  odom.yaw_rad = wrap_angle_rad(odom.yaw_rad + gyro_dyaw_rad);
}

// True when the segment from -> to passes through the vertical cylinder m (its side or caps).
// The markers are visual only in the physics world, so the oracle tests them here.
bool segment_hits_marker(const Vec3& from, const Vec3& to, const vision::MarkerCylinder& m) {
  const Vec3 d = to - from;
  const double z_lo = m.center_W.z() - 0.5 * m.height_m, z_hi = m.center_W.z() + 0.5 * m.height_m;
  // Parameter interval where the segment is within the cylinder's height...
  double t0 = 0.0, t1 = 1.0;
  if (std::abs(d.z()) < 1e-12) {
    if (from.z() < z_lo || from.z() > z_hi) return false;
  } else {
    double a = (z_lo - from.z()) / d.z(), b = (z_hi - from.z()) / d.z();
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  // ... intersected with where it is inside the circle.
  const Vec2 o = from.head<2>() - m.center_W.head<2>(), v = d.head<2>();
  const double A = v.squaredNorm(), B = 2.0 * o.dot(v),
               C = o.squaredNorm() - m.radius_m * m.radius_m;
  if (A < 1e-18) return C <= 0.0;
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return false;
  const double r = std::sqrt(disc);
  const double c0 = (-B - r) / (2.0 * A), c1 = (-B + r) / (2.0 * A);
  return std::max(t0, c0) <= std::min(t1, c1);
}

}  // namespace

control::ControllerParams controller_params_for(const model::World& w) {
  control::ControllerParams p;
  p.def = w.controller;
  p.d_desired_m = w.formation.d_desired_m;
  p.speed_max_m_s = std::min(w.controller.follower_speed_max_m_s, w.robot.max_speed_m_s);
  p.rspeed_max_rad_s = std::min(w.controller.rspeed_max_rad_s, w.robot.max_rspeed_rad_s);
  p.pan_max_rad = w.camera.pan_max_rad;
  p.pan_speed_max_rad_s = w.camera.pan_speed_max_rad_s;
  p.pan_velocity_mode = w.camera.ptz.mode == model::PtzMode::velocity;
  p.k_pan_velocity_rad_s_per_rad = w.camera.ptz.k_velocity_rad_s_per_rad;
  p.body = model::body_geometry(w.robot);
  p.radio = w.radio;
  p.formations.custom = w.formation.custom;
  return p;
}

formation::FormationDef formation_for(const model::World& w, const std::string& name, int n) {
  formation::FormationLibrary lib{w.formation.custom};
  if (auto f = lib.lookup(name, n)) return *f;
  throw Error("unknown formation '" + name + "'");
}

struct Trial::Impl {
  const model::World& world;
  TrialConfig config;
  render::GlContext& gl;
  std::unique_ptr<sim::PhysicsWorld> physics;
  std::unique_ptr<render::Renderer> renderer;
  vision::BlobDetector detector;
  std::optional<vision::CameraModel> camera_model;  // absent: the ideal camera
  std::vector<vision::FrameDelayLine> delay_lines;  // per robot index
  std::vector<bool> frame_delivered;                // per view, this tick
  // Per robot index: the friend's ground truth of the last latency_frames + 1 camera ticks.
  std::vector<std::deque<std::optional<vision::MarkerTruth>>> capture_truths;
  Intrinsics intrinsics;
  control::ControllerParams params;
  RadioChannel radio;
  std::vector<RobotRuntime> robots;  // index = physics robot index
  std::vector<render::CameraView> views;
  std::vector<ImageRgba> images;
  std::vector<int> view_robot;  // robot index of each view
  std::unique_ptr<io::VideoWriter> video;
  ImageRgba overhead, frame;

  int substeps = 1;
  int tick_index = 0;
  std::string formation;                  // the conductor's formation (ground truth, for scoring)
  std::vector<control::ChainSlot> chain;  // ground-truth chain over live robots
  double conductor_travel_m = 0.0;
  int conductor_index = -1;
  Vec2 conductor_last_W = Vec2::Zero();
  std::vector<bool> event_fired;
  bool obstacle_sighted = false;
  control::OperatorOrders pending_orders;  // heard by every robot at the next control tick
  bool failed = false;
  bool finished = false;
  std::string failure_reason;
  io::TrialRecord record;
  Clock::time_point wall_start = Clock::now();
  // Scoring: one phase per event; ft2 of each phase, % in formation after the first ft2.
  std::vector<std::optional<double>> phase_ft2;
  // An obstacle phase only counts the re-forming: its ft2 is taken once the formation has broken
  // (and is the sighting's travel if it never breaks).
  bool phase_waits_for_break = false;
  double phase_start_travel_m = 0.0;
  int ticks_after_ft2 = 0;
  int in_formation_after_ft2 = 0;
  // Quality metrics (see io::TrialSummary).
  bool was_in_formation = false;
  double out_since_s = 0.0;
  struct ErrorSums {
    int ticks = 0;
    double de2 = 0.0, be2 = 0.0;
  };
  std::map<int, ErrorSums> error_sums;  // by robot id

  Impl(const model::World& w, const TrialConfig& c, render::GlContext& g)
      : world(w), config(c), gl(g), detector(w.detector), radio(w.radio, c.seed) {}

  void build();
  void add_runtime(int id, double t_s);
  void update_true_chain();
  void fire_events();
  void apply_event(int index, const model::WorldEvent& e);
  void remove_robot(int index);
  void sense();
  void perceive_oracle_and_score();
  std::vector<vision::MarkerCylinder> markers_in_world() const;
  void control_all();
  void step_physics();
  void record_tick();
  void write_video_frame();
  render::SceneState scene_state() const;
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
  chain = control::assign_chain(formation_for(world, formation, static_cast<int>(ids.size())), ids);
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
  rt.last_wheels = physics->wheel_odometry(static_cast<int>(robots.size()));
  rt.last_gyro_yaw_rad = physics->robot_pose_W(static_cast<int>(robots.size())).yaw_rad;
  robots.push_back(std::move(rt));
  delay_lines.emplace_back(world.camera.effects.latency_frames,
                           world.camera.effects.frame_drop_prob);
  capture_truths.emplace_back();
}

void Trial::Impl::build() {
  vision::use_single_threaded_opencv();
  params = controller_params_for(world);
  formation = world.formation.initial;
  const int n = static_cast<int>(world.robots.size());
  std::vector<int> ids;
  for (const auto& r : world.robots) ids.push_back(r.id);
  const auto slots = control::assign_chain(formation_for(world, formation, n), ids);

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
  }
  physics = std::make_unique<sim::PhysicsWorld>(world, inits);
  for (const auto& r : world.robots) add_runtime(r.id, 0.0);
  update_true_chain();
  event_fired.assign(world.events.size(), false);
  phase_ft2 = {std::nullopt};
  const double ratio = world.physics.step_hz / world.controller.rate_hz;
  substeps = std::max(1, static_cast<int>(std::lround(ratio)));

  renderer = std::make_unique<render::Renderer>(gl, world);
  intrinsics = world.camera.intrinsics();
  if (world.camera.effects.any_pixel_operator())
    camera_model.emplace(world.camera.effects, intrinsics, world.camera.width_px,
                         world.camera.height_px);
  if (config.video_path) {
    const int tiles = static_cast<int>(robots.size() + (world.events.empty() ? 0 : 2));
    const int rows = 4, cols = std::max(1, (tiles + rows - 1) / rows);
    const int w = config.video_overhead_px + 160 * cols;
    video = std::make_unique<io::VideoWriter>(*config.video_path, w, config.video_overhead_px,
                                              world.controller.rate_hz);
    frame.resize(w, config.video_overhead_px);
  }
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
    // Resolve every target against the chain as it is now, then remove them together.
    std::vector<int> victims;
    for (const auto& target : e.remove) {
      switch (target.kind) {
        case model::RemoveTarget::Kind::id:
          victims.push_back(target.value);
          break;
        case model::RemoveTarget::Kind::conductor:
          for (const auto& s : chain)
            if (s.conductor) victims.push_back(s.id);
          break;
        case model::RemoveTarget::Kind::peripheral: {
          // k robots from the chain's ends, alternating, lowest id first.
          std::vector<int> ids = live_ids();
          std::size_t lo = 0, hi = ids.size();
          for (int k = 0; k < target.value && lo < hi; ++k)
            victims.push_back(k % 2 == 0 ? ids[lo++] : ids[--hi]);
          break;
        }
      }
    }
    action = "remove";
    for (int id : victims) {
      if (const int i = index_of(id); i >= 0) remove_robot(i);
      action += ' ';
      action += std::to_string(id);
    }
  }
  if (e.add) {
    Pose2 pose = e.add->pose_W;
    if (e.add->yaw_random_half_range_rad) {
      RngStream rng = RngStream::for_purpose(config.seed, 0, e.add->id, "start_heading");
      pose.yaw_rad = wrap_angle_rad(pose.yaw_rad + rng.uniform(-*e.add->yaw_random_half_range_rad,
                                                               *e.add->yaw_random_half_range_rad));
    }
    physics->add_robot({e.add->id, pose});
    add_runtime(e.add->id, t);
    action = "add " + std::to_string(e.add->id);
  }
  update_true_chain();
  record.summary.events.push_back({index, t, conductor_travel_m, action});
  if (e.switch_to || !e.remove.empty() || e.add) {
    phase_ft2.push_back(std::nullopt);
    phase_waits_for_break = false;
  }
}

void Trial::Impl::fire_events() {
  for (std::size_t i = 0; i < world.events.size(); ++i) {
    if (event_fired[i]) continue;
    const auto& e = world.events[i];
    const bool due = (e.at_time_s && physics->time_s() >= *e.at_time_s - 1e-9) ||
                     (e.at_conductor_travel_m && conductor_travel_m >= *e.at_conductor_travel_m);
    if (!due) continue;
    event_fired[i] = true;
    apply_event(static_cast<int>(i), e);
  }
}

render::SceneState Trial::Impl::scene_state() const {
  render::SceneState s;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int k = static_cast<int>(i);
    s.robots.push_back(
        {robots[i].id, physics->X_W_B(k), physics->pan_rad(k), physics->robot_in_world(k)});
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
    v.intrinsics = intrinsics;
    views.push_back(v);
    view_robot.push_back(static_cast<int>(i));
  }
  renderer->render_cameras(scene_state(), views, images);
  record.summary.stage_times.render_s += seconds_since(t0);

  t0 = Clock::now();
  // The camera model: pixel corruption, then drops and latency. Each robot's camera draws from
  // its own stream per tick, so a robot's noise does not depend on the others.
  frame_delivered.assign(views.size(), true);
  const double dt_tick_s = 1.0 / world.controller.rate_hz;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const int i = view_robot[v];
    RobotRuntime& r = robots[static_cast<std::size_t>(i)];
    RngStream rng = RngStream::for_purpose(config.seed, static_cast<std::uint64_t>(tick_index),
                                           r.id, "camera_effects");
    if (camera_model) {
      // The camera's angular velocity: the body's mean yaw rate over the last tick plus the head's.
      const double body_rate =
          wrap_angle_rad(physics->robot_pose_W(i).yaw_rad - r.last_gyro_yaw_rad) / dt_tick_s;
      camera_model->apply(images[v], body_rate + physics->pan_rate_rad_s(i), rng);
    }
    auto& line = delay_lines[static_cast<std::size_t>(i)];
    if (line.latency_frames() > 0 || line.drop_prob() > 0.0) {
      const ImageRgba* delivered = line.push(images[v], rng);
      if (!delivered) {
        frame_delivered[v] = false;
        ++record.summary.camera_frames_dropped;
      } else if (delivered != &images[v]) {
        images[v] = *delivered;
      }
    }
  }
  std::vector<vision::ColorTarget> targets;
  for (std::size_t v = 0; v < views.size(); ++v) {
    RobotRuntime& r = robots[static_cast<std::size_t>(view_robot[v])];
    targets.clear();
    for (int id : r.command.watch_ids)
      targets.push_back({id, model::marker_hue_deg(world.appearance.marker, id)});
    const auto& slot = r.controller.know.slot;
    if (r.command.watch_ids.empty() && !slot.conductor && slot.friend_id >= 0)
      targets.push_back(
          {slot.friend_id, model::marker_hue_deg(world.appearance.marker, slot.friend_id)});
    r.vision_blobs.clear();
    if (frame_delivered[v]) detector.detect(images[v], targets, r.vision_blobs);
  }
  perceive_oracle_and_score();
  record.summary.stage_times.vision_s += seconds_since(t0);

  t0 = Clock::now();
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].alive) continue;
    const int k = static_cast<int>(i);
    physics->laser_scan(k, robots[i].laser_ranges_m);
    physics->sonar_scan(k, robots[i].sonar_ranges_m);
    const auto wheels = physics->wheel_odometry(k);
    const double yaw = physics->robot_pose_W(k).yaw_rad;
    integrate_odometry(robots[i].odometry, robots[i].last_wheels, wheels,
                       wrap_angle_rad(yaw - robots[i].last_gyro_yaw_rad),
                       world.robot.wheel_radius_m);
    robots[i].last_wheels = wheels;
    robots[i].last_gyro_yaw_rad = yaw;
  }
  record.summary.stage_times.physics_s += seconds_since(t0);
}

std::vector<vision::MarkerCylinder> Trial::Impl::markers_in_world() const {
  std::vector<vision::MarkerCylinder> markers;
  const auto& rm = world.robot;
  const double scale = world.appearance.marker.scale;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int k = static_cast<int>(i);
    if (!physics->robot_in_world(k)) continue;
    markers.push_back({robots[i].id, physics->X_W_B(k) * rm.marker_center_B_m,
                       rm.marker_radius_m * scale, rm.marker_height_m * scale});
  }
  return markers;
}

// The oracle blobfinder and the ground truth, every camera tick beside the pixel pipeline: the
// oracle's blobs for the same targets, one perception row per follower, and the blobs that drive
// the controller (the world's perception).
void Trial::Impl::perceive_oracle_and_score() {
  const auto markers = markers_in_world();
  const vision::OracleParams& op = world.oracle;
  const double t = physics->time_s();
  std::vector<vision::MarkerTruth> truths;
  std::vector<vision::MarkerCylinder> one(1);
  for (std::size_t v = 0; v < views.size(); ++v) {
    const int i = view_robot[v];
    RobotRuntime& r = robots[static_cast<std::size_t>(i)];
    vision::OracleCamera cam;
    cam.X_W_C = views[v].X_W_C;
    cam.k = intrinsics;
    cam.width_px = world.camera.width_px;
    cam.height_px = world.camera.height_px;
    cam.distortion = world.camera.effects.distortion;
    // The oracle looks for what the pixel pipeline looked for (the detector's target order).
    std::vector<int> wanted = r.command.watch_ids;
    const auto& slot = r.controller.know.slot;
    if (wanted.empty() && !slot.conductor && slot.friend_id >= 0) wanted.push_back(slot.friend_id);
    r.oracle_blobs.clear();
    truths.clear();
    for (int id : wanted) {
      const auto m = std::find_if(markers.begin(), markers.end(),
                                  [&](const vision::MarkerCylinder& c) { return c.id == id; });
      if (m == markers.end()) continue;
      const int target = index_of(id);
      const vision::SegmentBlocked blocked = [&](const Vec3& from, const Vec3& to) {
        for (const auto& other : markers)
          if (other.id != id && other.id != r.id && segment_hits_marker(from, to, other))
            return true;
        return physics->segment_blocked(from, to, {i, target});
      };
      one[0] = *m;
      vision::oracle_detect(cam, one, {id}, blocked, op, r.oracle_blobs, &truths);
    }

    // Score the follower's view of its friend.
    if (slot.conductor || slot.friend_id < 0) continue;
    io::PerceptionRow row{};
    row.t_s = t;
    row.id = r.id;
    row.friend_id = slot.friend_id;
    row.frame_delivered = frame_delivered[v];
    const auto truth = std::find_if(truths.begin(), truths.end(),
                                    [&](const auto& tr) { return tr.id == slot.friend_id; });
    const auto find_blob = [&](const std::vector<Blob>& blobs) -> const Blob* {
      for (const Blob& b : blobs)
        if (b.color_id == slot.friend_id) return &b;
      return nullptr;
    };
    const Blob* vb = find_blob(r.vision_blobs);
    const Blob* ob = find_blob(r.oracle_blobs);
    row.seen_vision = vb != nullptr;
    row.seen_oracle = ob != nullptr;
    const double pan_true = physics->pan_rad(i), pan_encoder = physics->pan_encoder_rad(i);
    auto bearing_of = [&](const Blob& b, double pan) {
      return pan + bearing_of_column_rad(intrinsics, b.cx_px);
    };
    // With camera latency the delivered frame was taken latency_frames ticks ago: vision's
    // detection is judged against the truth of then, its bearing against the truth of now (the
    // error the controller suffers).
    auto& history = capture_truths[static_cast<std::size_t>(i)];
    history.push_back(truth != truths.end() ? std::optional(*truth) : std::nullopt);
    while (history.size() > static_cast<std::size_t>(world.camera.effects.latency_frames) + 1)
      history.pop_front();
    const auto visible = [&](const vision::MarkerTruth& tr) {
      return tr.in_front && tr.range_m <= op.range_max_m &&
             tr.visible_fraction >= op.min_visible_fraction && tr.box.area_px > 0.0;
    };
    const auto inside_box = [](const Blob& b, const Blob& box) {
      return b.cx_px >= box.left_px - 2.0 && b.cx_px <= box.right_px + 2.0 &&
             b.cy_px >= box.top_px - 2.0 && b.cy_px <= box.bottom_px + 2.0;
    };
    if (truth != truths.end()) {
      row.visible_fraction = truth->visible_fraction;
      row.true_bearing_rad = pan_true + truth->bearing_rad;
      row.true_range_m = truth->range_m;
      row.truly_visible = visible(*truth);
      if (vb)
        row.bearing_error_rad = wrap_angle_rad(bearing_of(*vb, pan_encoder) - row.true_bearing_rad);
      if (ob) {
        row.oracle_bearing_error_rad =
            wrap_angle_rad(bearing_of(*ob, pan_encoder) - row.true_bearing_rad);
        row.oracle_correct = row.truly_visible && inside_box(*ob, truth->box);
      }
    }
    if (const auto& captured = history.front(); vb && captured) {
      // Against the centroid of the marker's visible part (clipped by the image edges and
      // occluders), which is what pixels can show.
      const Blob& seen = captured->box;
      const Vec2 truth_px =
          seen.area_px > 0.0 ? Vec2(seen.cx_px, seen.cy_px) : captured->centroid_px;
      row.centroid_error_px = (Vec2(vb->cx_px, vb->cy_px) - truth_px).norm();
      row.vision_correct = visible(*captured) && inside_box(*vb, captured->box);
    }
    record.perception.push_back(row);
  }
  // What drives the controllers.
  const bool oracle = world.perception == model::Perception::oracle;
  for (std::size_t v = 0; v < views.size(); ++v) {
    RobotRuntime& r = robots[static_cast<std::size_t>(view_robot[v])];
    r.blobs = oracle ? r.oracle_blobs : r.vision_blobs;
    r.camera_fresh = oracle || frame_delivered[v];
  }
}

void Trial::Impl::control_all() {
  const auto t0 = Clock::now();
  const double t = physics->time_s();
  std::vector<RadioChannel::Receiver> receivers;
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots[i].alive)
      receivers.push_back({robots[i].id, physics->robot_pose_W(static_cast<int>(i)).position()});
  std::map<int, control::Inbox> inboxes;
  radio.deliver(t, receivers, inboxes);

  const Intrinsics& k = intrinsics;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    RobotRuntime& r = robots[i];
    if (!r.alive) continue;
    const int idx = static_cast<int>(i);
    control::Observation obs;
    obs.t_s = t;
    obs.camera_fresh = r.camera_fresh;
    obs.blobs = r.blobs;
    obs.camera = {k.fx_px, k.cx_px, world.camera.width_px};
    obs.pan_rad = physics->pan_encoder_rad(idx);  // the controller reads the encoder
    obs.laser_ranges_m = r.laser_ranges_m;
    obs.laser_fov_rad = world.laser.fov_rad;
    obs.laser_range_max_m = world.laser.range_m;
    obs.sonar_ranges_m = r.sonar_ranges_m;
    obs.odometry = r.odometry;
    obs.inbox = std::move(inboxes[r.id]);
    obs.orders = pending_orders;
    r.command = control::control_step(params, r.controller, obs);
    physics->set_drive(idx, r.command.tspeed_m_s, r.command.rspeed_rad_s);
    if (r.command.pan_rate_rad_s)
      physics->set_pan_command(idx, {model::PtzMode::velocity, *r.command.pan_rate_rad_s});
    else
      physics->set_pan_target(idx, r.command.pan_target_rad);
    radio.send(r.id, physics->robot_pose_W(idx).position(), r.command.outbox, t);
  }
  pending_orders = {};
  // An obstacle is an event too (the paper's Table 5 reports ft2(2) after it): a new phase starts
  // when the conductor's look-ahead first sights one.
  if (!obstacle_sighted && conductor_index >= 0 &&
      robots[static_cast<std::size_t>(conductor_index)].controller.obstacle_ahead) {
    obstacle_sighted = true;
    record.summary.events.push_back({-1, t, conductor_travel_m, "conductor sights an obstacle"});
    phase_ft2.push_back(std::nullopt);
    phase_waits_for_break = true;
    phase_start_travel_m = conductor_travel_m;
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
  if (config.record_trajectory) {
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const RobotRuntime& r = robots[i];
      const Pose2 pose = physics->robot_pose_W(static_cast<int>(i));
      const auto& slot = r.controller.know.slot;
      record.trajectory.push_back({t, r.id, pose.x_m, pose.y_m, pose.yaw_rad,
                                   physics->pan_rad(static_cast<int>(i)), r.alive && slot.conductor,
                                   r.alive ? slot.friend_id : -1, r.alive});
    }
  }
  // Simple in-formation test (Definition 1 replaces it in the evaluation issue): every follower
  // of the true chain within eps_d1 of the desired distance to its friend, and the friend's
  // bearing within eps_a of camangle. Like Definition 1 it judges positions against the
  // formation's heading (the conductor's), not each robot's own heading.
  bool in_formation = true;
  double max_de = 0.0, max_be = 0.0;
  const double heading = conductor_index >= 0 ? physics->robot_pose_W(conductor_index).yaw_rad : 0;
  for (const auto& slot : chain) {
    if (slot.conductor) continue;
    const int me = index_of(slot.id), fr = index_of(slot.friend_id);
    const Pose2 shape_frame{physics->robot_pose_W(me).x_m, physics->robot_pose_W(me).y_m, heading};
    const Vec2 rel = shape_frame.to_local(physics->robot_pose_W(fr).position());
    const double de = std::abs(rel.norm() - d);
    const double be = std::abs(wrap_angle_rad(std::atan2(rel.y(), rel.x()) - slot.camangle_rad));
    max_de = std::max(max_de, de);
    max_be = std::max(max_be, be);
    if (record.summary.time_to_form_s) {  // holding the formation, not forming it
      ErrorSums& e = error_sums[slot.id];
      ++e.ticks;
      e.de2 += de * de;
      e.be2 += be * be;
    }
    if (de >= world.evaluation.eps_d1_frac * d || be >= world.evaluation.eps_a_rad)
      in_formation = false;
  }
  // Definition 1 decides (the per-link test above is kept as a diagnostic column).
  std::vector<RobotPosition> positions;
  std::vector<int> ids;
  for (const auto& slot : chain) {
    const Pose2 p = physics->robot_pose_W(index_of(slot.id));
    positions.push_back({slot.id, p.x_m, p.y_m});
    ids.push_back(slot.id);
  }
  Definition1Tolerances tol;
  tol.eps_d1_m = world.evaluation.eps_d1_frac * d;
  tol.eps_d2_m = world.evaluation.eps_d2_frac * d;
  tol.eps_a_rad = world.evaluation.eps_a_rad;
  const Definition1Result def1 =
      evaluate_definition1(positions, formation_for(world, formation, static_cast<int>(ids.size())),
                           ids, d, heading, tol);
  const bool links_in_place = in_formation;
  in_formation = def1.in_formation;
  record.formation.push_back({t, conductor_travel_m, formation, static_cast<int>(chain.size()),
                              in_formation, links_in_place, max_de, max_be,
                              def1.dispersion.margin_m, def1.shape.distance_margin_m,
                              def1.shape.angle_margin_rad, def1.orientation.margin_rad});
  if (phase_waits_for_break && !in_formation) phase_waits_for_break = false;
  if (!phase_ft2.back() && in_formation && !phase_waits_for_break)
    phase_ft2.back() = conductor_travel_m;
  if (phase_ft2.front()) {
    ++ticks_after_ft2;
    if (in_formation) ++in_formation_after_ft2;
  }
  auto& sum = record.summary;
  if (in_formation && !sum.time_to_form_s) sum.time_to_form_s = t;
  if (sum.time_to_form_s) {
    if (was_in_formation && !in_formation) {
      ++sum.times_lost;
      out_since_s = t;
    }
    if (!in_formation) sum.longest_out_spell_s = std::max(sum.longest_out_spell_s, t - out_since_s);
  }
  was_in_formation = in_formation;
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
  char label[96];
  std::snprintf(label, sizeof label, "t=%.1fs  travel=%.2fm  %s", physics->time_s(),
                conductor_travel_m, formation.c_str());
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
    const auto& slot = r.controller.know.slot;
    std::snprintf(label, sizeof label, "R%d %s", r.id,
                  slot.conductor ? "conductor" : ("-> " + std::to_string(slot.friend_id)).c_str());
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
    m.fire_events();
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
  if (m.phase_waits_for_break) m.phase_ft2.back() = m.phase_start_travel_m;  // never broke
  s.ft2_m = m.phase_ft2;
  if (m.phase_ft2.front() && m.ticks_after_ft2 > 0)
    s.pct_in_formation_after_ft2 = 100.0 * m.in_formation_after_ft2 / m.ticks_after_ft2;
  for (const auto& [id, e] : m.error_sums)
    s.robot_errors.push_back({id, e.ticks, std::sqrt(e.de2 / e.ticks), std::sqrt(e.be2 / e.ticks)});
  s.robot_robot_contacts = m.physics->robot_robot_contact_count();
  s.robot_obstacle_contacts = m.physics->robot_obstacle_contact_count();
  s.radio_sent = m.radio.stats().sent;
  s.radio_delivered = m.radio.stats().delivered;
  s.radio_lost = m.radio.stats().lost;
  s.vision_detection = detection_stats(m.record.perception, PerceptionPath::vision);
  s.oracle_detection = detection_stats(m.record.perception, PerceptionPath::oracle);
  const bool all_phases_formed = std::all_of(m.phase_ft2.begin(), m.phase_ft2.end(),
                                             [](const auto& f) { return f.has_value(); });
  s.success = !m.failed && all_phases_formed;
  s.failure_reason =
      m.failed ? m.failure_reason : (all_phases_formed ? "" : "a formation phase never formed");
  return m.record;
}

double Trial::time_s() const { return impl_->physics->time_s(); }
double Trial::conductor_travel_m() const { return impl_->conductor_travel_m; }
const sim::PhysicsWorld& Trial::physics() const { return *impl_->physics; }
const std::vector<RobotRuntime>& Trial::robots() const { return impl_->robots; }
const std::vector<ImageRgba>& Trial::camera_images() const { return impl_->images; }
const control::ControllerParams& Trial::controller_params() const { return impl_->params; }
bool Trial::failed() const { return impl_->failed; }
const std::vector<control::ChainSlot>& Trial::true_chain() const { return impl_->chain; }
const std::string& Trial::formation() const { return impl_->formation; }
int Trial::robot_index(int id) const { return impl_->index_of(id); }

}  // namespace formsim::eval
