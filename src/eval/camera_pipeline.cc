#include "eval/camera_pipeline.h"

#include <algorithm>

#include "core/rng.h"
#include "eval/marker_geometry.h"
#include "eval/stage_clock.h"
#include "eval/trial_params.h"
#include "model/marker_color.h"

namespace formsim::eval {
render::SceneState scene_state(const sim::PhysicsWorld& physics,
                               const std::vector<RobotRuntime>& robots) {
  render::SceneState s;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const int k = static_cast<int>(i);
    s.robots.push_back(
        {robots[i].id, physics.X_W_B(k), physics.pan_rad(k), physics.robot_in_world(k)});
  }
  return s;
}

namespace {

// Pose `ago_s` before X at linear velocity v (world xy) and angular velocity w (world).
Isometry3 moved_back(const Isometry3& X, const Vec2& v_W, const Vec3& w_W, double ago_s) {
  Isometry3 out = X;
  out.translation().x() -= ago_s * v_W.x();
  out.translation().y() -= ago_s * v_W.y();
  const double angle = w_W.norm() * ago_s;
  if (angle > 0.0) out.linear() = Eigen::AngleAxisd(-angle, w_W.normalized()) * X.linear();
  return out;
}

}  // namespace

render::SceneState scene_state_ago(const render::SceneState& now, const sim::PhysicsWorld& physics,
                                   double ago_s) {
  render::SceneState s = now;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const int k = static_cast<int>(i);
    auto& r = s.robots[i];
    r.X_W_B = moved_back(r.X_W_B, physics.robot_velocity_W_m_s(k),
                         physics.robot_angular_velocity_W_rad_s(k), ago_s);
    r.pan_rad -= ago_s * physics.pan_rate_rad_s(k);
  }
  return s;
}

void render_rolling_shutter(render::Renderer& renderer, const model::World& world,
                            const sim::PhysicsWorld& physics, const render::SceneState& now,
                            const std::vector<int>& view_robot,
                            std::vector<render::CameraView>& band_views,
                            std::vector<ImageRgba>& band_images, std::vector<ImageRgba>& out) {
  const RollingShutter& rs = world.camera.effects.rolling_shutter;
  const int w = world.camera.width_px, h = world.camera.height_px;
  const int bands = std::clamp(rs.bands, 1, h);
  out.resize(view_robot.size());
  for (ImageRgba& im : out)
    if (im.width != w || im.height != h) im.resize(w, h);
  const std::size_t row_bytes = 4 * static_cast<std::size_t>(w);
  for (int b = 0; b < bands; ++b) {
    const int r0 = b * h / bands, r1 = (b + 1) * h / bands;
    const double mid_row = 0.5 * (r0 + r1 - 1);
    const double rows_to_last = rs.bottom_to_top ? mid_row : (h - 1) - mid_row;
    const double ago_s = h > 1 ? rs.readout_s * rows_to_last / (h - 1) : 0.0;
    const render::SceneState scene = scene_state_ago(now, physics, ago_s);
    band_views.clear();
    for (const int i : view_robot) {
      const auto& r = scene.robots[static_cast<std::size_t>(i)];
      band_views.push_back(
          render::camera_view(world.camera, model::X_W_C(world.robot, r.X_W_B, r.pan_rad)));
    }
    renderer.render_cameras(scene, band_views, band_images);
    for (std::size_t v = 0; v < view_robot.size(); ++v)
      for (int y = r0; y < r1; ++y) std::copy_n(band_images[v].row(y), row_bytes, out[v].row(y));
  }
}

CameraPipeline::CameraPipeline(const model::World& world, std::uint64_t seed, double step_hz,
                               render::Renderer& renderer)
    : Sensor(world.camera.rate_hz, step_hz),
      world_(world),
      seed_(seed),
      renderer_(renderer),
      detector_(world.detector),
      intrinsics_(world.camera.intrinsics()) {
  if (world.camera.effects.any_pixel_operator())
    camera_model_.emplace(world.camera.effects, intrinsics_, world.camera.width_px,
                          world.camera.height_px);
}

void CameraPipeline::add_robot(const sim::PhysicsWorld& physics, int index) {
  const auto& fx = world_.camera.effects;
  per_robot_.push_back({vision::FrameDelayLine(fx.latency_frames, fx.frame_drop_prob),
                        {},
                        physics.robot_pose_W(index).yaw_rad,
                        {},
                        {}});
}

void CameraPipeline::update(const SensorContext& c) {
  auto t0 = StageClock::now();
  views_.clear();
  view_robot_.clear();
  for (std::size_t i = 0; i < c.robots.size(); ++i) {
    if (!c.robots[i].alive) continue;
    views_.push_back(render::camera_view(world_.camera, c.physics.X_W_C(static_cast<int>(i))));
    view_robot_.push_back(static_cast<int>(i));
  }
  const render::SceneState scene = scene_state(c.physics, c.robots);
  if (world_.camera.effects.rolling_shutter.on())
    render_rolling_shutter(renderer_, world_, c.physics, scene, view_robot_, band_views_,
                           band_images_, images_);
  else
    renderer_.render_cameras(scene, views_, images_);
  c.record.summary.stage_times.render_s += seconds_since(t0);

  t0 = StageClock::now();
  apply_camera_model(c);
  apply_faults(c);
  // A delivered frame was taken latency_frames frames ago.
  const double capture_t_s =
      c.physics.time_s() - world_.camera.effects.latency_frames * schedule().period_s();
  std::vector<ColorTarget> targets;
  for (std::size_t v = 0; v < views_.size(); ++v) {
    RobotRuntime& r = c.robots[static_cast<std::size_t>(view_robot_[v])];
    r.vision_blobs.clear();
    if (!frame_delivered_[v]) continue;  // the robot keeps its last delivered frame
    publish(images_[v], r);
    r.camera_frame_t_s = capture_t_s;
    targets.clear();
    for (int id : r.telemetry.watch_ids)
      targets.push_back(model::marker_target(world_.appearance.marker, id));
    formsim::Detector& detector = r.detector ? *r.detector : detector_;
    detector.detect(view_of(*r.camera_frame), targets, r.vision_blobs);
  }
  oracle_and_score(c);
  // What drives the controllers: the latest frame's (a dropped frame shows nothing).
  const bool oracle = world_.perception == model::Perception::oracle;
  for (std::size_t v = 0; v < views_.size(); ++v) {
    RobotRuntime& r = c.robots[static_cast<std::size_t>(view_robot_[v])];
    r.blobs = oracle ? r.oracle_blobs : r.vision_blobs;
    r.camera_fresh = oracle || frame_delivered_[v];
  }
  c.record.summary.stage_times.vision_s += seconds_since(t0);
}

// The frame becomes the robot's: the buffers swap, so nothing is copied, unless an observation
// still holds the robot's previous frame, which then stays as it is.
void CameraPipeline::publish(ImageRgba& frame, RobotRuntime& r) {
  if (!r.camera_frame || r.camera_frame.use_count() > 1)
    r.camera_frame = std::make_shared<ImageRgba>();
  std::swap(*r.camera_frame, frame);
}

// Pixel corruption, then drops and latency. Each robot's camera draws from its own stream per
// frame (keyed by the camera's frame count), so a robot's noise does not depend on the others.
void CameraPipeline::apply_camera_model(const SensorContext& c) {
  frame_delivered_.assign(views_.size(), true);
  const double dt_frame_s = schedule().period_s();
  for (std::size_t v = 0; v < views_.size(); ++v) {
    const int i = view_robot_[v];
    PerRobot& pr = per_robot_[static_cast<std::size_t>(i)];
    RngStream rng =
        RngStream::for_purpose(seed_, static_cast<std::uint64_t>(schedule().updates()),
                               c.robots[static_cast<std::size_t>(i)].id, "camera_effects");
    const double yaw_rad = c.physics.robot_pose_W(i).yaw_rad;
    if (camera_model_) {
      // The camera's angular velocity: the body's mean yaw rate over the last frame period plus
      // the head's.
      const double body_rate = wrap_angle_rad(yaw_rad - pr.last_yaw_rad) / dt_frame_s;
      camera_model_->apply(images_[v], body_rate + c.physics.pan_rate_rad_s(i), rng,
                           pr.camera_state, dt_frame_s);
    }
    pr.last_yaw_rad = yaw_rad;
    auto& line = pr.delay_line;
    if (line.latency_frames() > 0 || line.drop_prob() > 0.0) {
      const ImageRgba* delivered = line.push(images_[v], rng);
      if (!delivered) {
        frame_delivered_[v] = false;
        ++c.record.summary.camera_frames_dropped;
      } else if (delivered != &images_[v]) {
        images_[v] = *delivered;
      }
    }
  }
}

// Faults act on what the camera delivers, after its model: a blacked-out camera delivers a black
// frame; a frozen one delivers its last delivered frame again (a dropped frame stays dropped).
void CameraPipeline::apply_faults(const SensorContext& c) {
  if (!faults_ || faults_->empty()) return;
  for (std::size_t v = 0; v < views_.size(); ++v) {
    if (!frame_delivered_[v]) continue;
    const RobotRuntime& r = c.robots[static_cast<std::size_t>(view_robot_[v])];
    if (faults_->affects(model::FaultKind::camera_blackout, r.id)) {
      ImageRgba& img = images_[v];
      for (std::size_t p = 0; p < img.pixels.size(); p += 4) {
        img.pixels[p] = img.pixels[p + 1] = img.pixels[p + 2] = 0;
        img.pixels[p + 3] = 255;
      }
    } else if (faults_->affects(model::FaultKind::frozen_frame, r.id) && r.camera_frame) {
      images_[v] = *r.camera_frame;
    }
  }
}

// The oracle blobfinder and the ground truth beside the pixel pipeline: the oracle's blobs for
// the same targets, and one perception row per follower.
void CameraPipeline::oracle_and_score(const SensorContext& c) {
  std::vector<int> ids;
  for (const RobotRuntime& r : c.robots) ids.push_back(r.id);
  const auto index_of = [&](int id) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    return it == ids.end() ? -1 : static_cast<int>(it - ids.begin());
  };
  const auto markers = markers_in_world(world_, c.physics, ids);
  const vision::OracleParams& op = world_.oracle;
  const double t = c.physics.time_s();
  std::vector<vision::MarkerTruth> truths;
  std::vector<vision::MarkerCylinder> one(1);
  for (std::size_t v = 0; v < views_.size(); ++v) {
    const int i = view_robot_[v];
    RobotRuntime& r = c.robots[static_cast<std::size_t>(i)];
    vision::OracleCamera cam;
    cam.X_W_C = views_[v].X_W_C;
    cam.k = intrinsics_;
    cam.width_px = world_.camera.width_px;
    cam.height_px = world_.camera.height_px;
    cam.distortion = world_.camera.effects.distortion;
    // The oracle looks for what the pixel pipeline looked for (the detector's target order).
    const std::vector<int>& wanted = r.telemetry.watch_ids;
    r.oracle_blobs.clear();
    truths.clear();
    for (int id : wanted) {
      const auto m = std::find_if(markers.begin(), markers.end(),
                                  [&](const vision::MarkerCylinder& mc) { return mc.id == id; });
      if (m == markers.end()) continue;
      const int target = index_of(id);
      const vision::SegmentBlocked blocked = [&](const Vec3& from, const Vec3& to) {
        for (const auto& other : markers)
          if (other.id != id && other.id != r.id && segment_hits_marker(from, to, other))
            return true;
        return c.physics.segment_blocked(from, to, {i, target});
      };
      one[0] = *m;
      vision::oracle_detect(cam, one, {id}, blocked, op, r.oracle_blobs, &truths);
    }
    // The oracle stands in for a blobfinder on this camera: a dark one sees nothing, a frozen
    // one keeps reporting what it saw last.
    auto& last_oracle = per_robot_[static_cast<std::size_t>(i)].last_oracle_blobs;
    if (faults_ && frame_delivered_[v]) {
      if (faults_->affects(model::FaultKind::camera_blackout, r.id))
        r.oracle_blobs.clear();
      else if (faults_->affects(model::FaultKind::frozen_frame, r.id))
        r.oracle_blobs = last_oracle;
    }
    if (frame_delivered_[v]) last_oracle = r.oracle_blobs;

    // Score the follower's view of its friend (as the controller names it).
    const control::ControllerTelemetry& tel = r.telemetry;
    if (frame_delivered_[v]) r.friend_marker_truth_px.reset();  // a kept frame keeps its truth
    if (tel.conductor || tel.friend_id < 0) continue;
    io::PerceptionRow row{};
    row.t_s = t;
    row.id = r.id;
    row.friend_id = tel.friend_id;
    row.frame_delivered = frame_delivered_[v];
    const auto truth = std::find_if(truths.begin(), truths.end(),
                                    [&](const auto& tr) { return tr.id == tel.friend_id; });
    const auto find_blob = [&](const std::vector<Blob>& blobs) -> const Blob* {
      for (const Blob& b : blobs)
        if (b.color_id == tel.friend_id) return &b;
      return nullptr;
    };
    const Blob* vb = find_blob(r.vision_blobs);
    const Blob* ob = find_blob(r.oracle_blobs);
    row.seen_vision = vb != nullptr;
    row.seen_oracle = ob != nullptr;
    const double pan_true = c.physics.pan_rad(i), pan_encoder = c.physics.pan_encoder_rad(i);
    auto bearing_of = [&](const Blob& b, double pan) {
      return pan + bearing_of_column_rad(intrinsics_, b.cx_px);
    };
    // With camera latency the delivered frame was taken latency_frames frames ago: vision's
    // detection is judged against the truth of then, its bearing against the truth of now (the
    // error the controller suffers).
    auto& history = per_robot_[static_cast<std::size_t>(i)].capture_truths;
    history.push_back(truth != truths.end() ? std::optional(*truth) : std::nullopt);
    while (history.size() > static_cast<std::size_t>(world_.camera.effects.latency_frames) + 1)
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
    // Against the centroid of the marker's visible part (clipped by the image edges and
    // occluders), which is what pixels can show.
    const auto truth_px_of = [](const vision::MarkerTruth& tr) {
      return tr.box.area_px > 0.0 ? Vec2(tr.box.cx_px, tr.box.cy_px) : tr.centroid_px;
    };
    const auto& captured = history.front();
    if (frame_delivered_[v] && captured && captured->in_front)
      r.friend_marker_truth_px = truth_px_of(*captured);
    if (vb && captured) {
      const Vec2 truth_px = truth_px_of(*captured);
      row.centroid_error_px = (Vec2(vb->cx_px, vb->cy_px) - truth_px).norm();
      row.vision_correct = visible(*captured) && inside_box(*vb, captured->box);
    }
    c.record.perception.push_back(row);
  }
}

}  // namespace formsim::eval
