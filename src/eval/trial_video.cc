#include "eval/trial_video.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "control/look_ahead.h"
#include "eval/camera_pipeline.h"
#include "model/marker_color.h"
#include "render/projection.h"
#include "scoring/definition1.h"
#include "vision/overlay.h"

namespace formsim::eval {
namespace {

constexpr double kTrailS = 5.0;         // how much of the past a trail shows
constexpr double kEventCaptionS = 3.0;  // how long an event's caption stays up
const Vec3 kWhite{255, 255, 255};
const Vec3 kInPlace{60, 220, 60};
const Vec3 kOutOfPlace{235, 50, 50};
const Vec3 kLookAhead{250, 210, 40};
const Vec3 kTruth{255, 230, 0};

Vec3 marker_rgb(const model::World& world, int id) {
  return 255.0 *
         model::hsv_to_rgb(model::marker_target(world.appearance.marker, id).hue_deg, 1.0, 1.0);
}

// The failed criteria of a formation.csv row and by how much each misses (a criterion that
// cannot be judged fails without a number).
std::string definition1_status(const io::FormationRow& row) {
  if (row.in_formation) return "Definition 1: in formation";
  std::string s = "Definition 1 out:";
  char buf[64];
  const auto add = [&](const char* name, double margin, double unit, const char* unit_name) {
    if (scoring::margin_passes(margin)) return;
    if (std::isfinite(margin))
      std::snprintf(buf, sizeof buf, " %s %.2g %s over;", name, -margin * unit, unit_name);
    else
      std::snprintf(buf, sizeof buf, " %s not judged;", name);
    s += buf;
  };
  add("dispersion", row.dispersion_margin_m, 1.0, "m");
  add("shape", row.shape_distance_margin_m, 1.0, "m");
  add("shape angle", row.shape_angle_margin_rad, 180.0 / kPi, "deg");
  add("orientation", row.orientation_margin_rad, 180.0 / kPi, "deg");
  if (s.back() == ';') s.pop_back();
  return s;
}

}  // namespace

TrialVideo::TrialVideo(const std::filesystem::path& path, const model::World& world,
                       const control::ControllerParams& params, int n_robots,
                       const VideoLayout& layout)
    : world_(world),
      params_(params),
      // Room for robots that events may add.
      frame_layout_(frame_layout(layout, n_robots + (world.events.empty() ? 0 : 2))),
      framing_(layout.overhead_width_m, frame_layout_.overhead.height_px > 0
                                            ? static_cast<double>(frame_layout_.overhead.width_px) /
                                                  frame_layout_.overhead.height_px
                                            : 1.0),
      dt_s_(1.0 / world.controller.rate_hz) {
  writer_ = std::make_unique<video::VideoWriter>(path, frame_layout_.width_px,
                                                 frame_layout_.height_px, world.controller.rate_hz);
  frame_.resize(frame_layout_.width_px, frame_layout_.height_px);
}

void TrialVideo::write(render::Renderer& renderer, const sim::PhysicsWorld& physics,
                       const std::vector<RobotRuntime>& robots, const VideoTick& tick) {
  const double t = physics.time_s();
  std::vector<Vec2> live_W;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    auto& trail = trails_[robots[i].id];
    if (!robots[i].alive) {
      trail.clear();
      continue;
    }
    const Vec2 p = physics.robot_pose_W(static_cast<int>(i)).position();
    live_W.push_back(p);
    trail.push_back({t, p});
    while (trail.front().t_s < t - kTrailS - 1e-9) trail.pop_front();
  }
  framing_.update(live_W, dt_s_);
  std::fill(frame_.pixels.begin(), frame_.pixels.end(), std::uint8_t{24});
  const PixelRect& o = frame_layout_.overhead;
  if (o.width_px > 0) {
    renderer.render_overhead(scene_state(physics, robots), framing_.center_W(), framing_.width_m(),
                             o.width_px, o.height_px, overhead_);
    draw_overhead(physics, robots, tick);
    vision::blit_scaled(overhead_, frame_, o.x_px, o.y_px, o.width_px, o.height_px);
  }
  if (frame_layout_.tiles.width_px > 0) draw_tiles(robots);
  // Over the overhead view when there is one, else over the first tiles.
  draw_captions(t, tick, o.x_px + 4, o.y_px + 4);
  writer_->write(frame_);
}

void TrialVideo::draw_overhead(const sim::PhysicsWorld& physics,
                               const std::vector<RobotRuntime>& robots, const VideoTick& tick) {
  const PixelRect& o = frame_layout_.overhead;
  const double s = frame_layout_.text_scale;
  const int thick = std::max(1, static_cast<int>(std::lround(2 * s)));
  const auto to_px = [&](const Vec2& p_W) {
    return render::project_overhead(framing_.center_W(), framing_.width_m(), o.width_px,
                                    o.height_px, Vec3(p_W.x(), p_W.y(), 0.0));
  };
  std::vector<Vec2> pts;
  for (const RobotRuntime& r : robots) {
    pts.clear();
    for (const TrailPoint& tp : trails_[r.id]) pts.push_back(to_px(tp.p_W));
    vision::draw_trail(overhead_, pts, marker_rgb(world_, r.id), thick);
  }
  // The conductor's look-ahead: the box its command sweeps (before any widening by the
  // formation), drawn while it drives forward, as the look-ahead only guards forward motion.
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotRuntime& r = robots[i];
    if (!r.alive || !r.telemetry.conductor || r.command.tspeed_m_s <= 0.0) continue;
    const control::LookAheadBox box =
        control::look_ahead_box(params_.body, params_.def, r.command.tspeed_m_s,
                                r.command.rspeed_rad_s, r.telemetry.aheadbuffer_m);
    const Pose2 X_W_B = physics.robot_pose_W(static_cast<int>(i));
    pts.clear();
    for (const Vec2& c_B : {Vec2(box.x0_m, box.y0_m), Vec2(box.x1_m, box.y0_m),
                            Vec2(box.x1_m, box.y1_m), Vec2(box.x0_m, box.y1_m)}) {
      const Pose2 c_W = X_W_B.compose({c_B.x(), c_B.y(), 0.0});
      pts.push_back(to_px({c_W.x_m, c_W.y_m}));
    }
    const bool sees = r.telemetry.obstacle_ahead;
    vision::draw_polygon(overhead_, pts, sees ? kOutOfPlace : kLookAhead, sees ? 0.35 : 0.12);
  }
  // Friend links of the true chain, judged like formation.csv's links_in_place.
  const double eps_d_m = world_.evaluation.eps_d1_frac * world_.formation.d_desired_m;
  const auto position_of = [&](int id) -> std::optional<Vec2> {
    for (std::size_t i = 0; i < robots.size(); ++i)
      if (robots[i].id == id && robots[i].alive)
        return physics.robot_pose_W(static_cast<int>(i)).position();
    return std::nullopt;
  };
  for (const io::LinkRow& link : tick.links) {
    const auto me = position_of(link.id), fr = position_of(link.friend_id);
    if (!me || !fr) continue;
    const bool in_place = std::abs(link.distance_error_m) < eps_d_m &&
                          std::abs(link.bearing_error_rad) < world_.evaluation.eps_a_rad;
    vision::draw_arrow(overhead_, to_px(*me), to_px(*fr), in_place ? kInPlace : kOutOfPlace, thick);
  }
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].alive) continue;
    const Vec2 p = to_px(physics.robot_pose_W(static_cast<int>(i)).position());
    vision::draw_label(overhead_, static_cast<int>(p.x() + 8 * s), static_cast<int>(p.y() - 8 * s),
                       std::to_string(robots[i].id), kWhite, s);
  }
  // A scale bar of a round length near a quarter of the view.
  const double px_per_m = o.width_px / framing_.width_m();
  const double bar_m = scale_bar_length_m(0.25 * framing_.width_m());
  char label[32];
  std::snprintf(label, sizeof label, "%g m", bar_m);
  vision::draw_scale_bar(overhead_, static_cast<int>(12 * s),
                         o.height_px - static_cast<int>(12 * s),
                         static_cast<int>(std::lround(bar_m * px_per_m)), label, s);
}

void TrialVideo::draw_tiles(const std::vector<RobotRuntime>& robots) {
  const double s = frame_layout_.text_scale;
  int v = 0;
  char label[96];
  for (const RobotRuntime& r : robots) {
    if (!r.alive || !r.camera_frame) continue;
    const PixelRect at = frame_layout_.tile(v++);
    if (at.x_px + at.width_px > frame_.width || at.y_px + at.height_px > frame_.height) continue;
    tile_ = *r.camera_frame;
    for (const Blob& b : r.blobs) vision::draw_blob(tile_, b, kWhite);
    if (r.friend_marker_truth_px)
      vision::draw_x(tile_, *r.friend_marker_truth_px, 4.0 * tile_.width / 320.0 + 2.0, kTruth);
    vision::blit_scaled(tile_, frame_, at.x_px, at.y_px, at.width_px, at.height_px);
    const auto& tel = r.telemetry;
    if (tel.conductor) {
      std::snprintf(label, sizeof label, "R%d conductor%s", r.id,
                    tel.obstacle_ahead ? ": obstacle ahead" : "");
    } else {
      std::snprintf(label, sizeof label, "R%d -> %d", r.id, tel.friend_id);
    }
    vision::draw_label(frame_, at.x_px + 4, at.y_px + static_cast<int>(12 * s), label, kWhite, s);
    if (tel.conductor && tel.obstacle_ahead)
      vision::draw_frame(frame_, at.x_px, at.y_px, at.width_px, at.height_px, kOutOfPlace,
                         std::max(2, static_cast<int>(std::lround(3 * s))));
  }
}

void TrialVideo::draw_captions(double t_s, const VideoTick& tick, int x_px, int y_px) {
  const double s = frame_layout_.text_scale;
  char line[128];
  std::snprintf(line, sizeof line, "t=%.1fs  travel=%.2fm  %s", t_s, tick.conductor_travel_m,
                tick.formation.c_str());
  y_px += vision::draw_caption(frame_, x_px, y_px, line, kWhite, s);
  if (tick.formation_row) {
    const bool in = tick.formation_row->in_formation;
    y_px += vision::draw_caption(frame_, x_px, y_px, definition1_status(*tick.formation_row),
                                 in ? kInPlace : kOutOfPlace, s);
  }
  for (const io::EventRecord& e : tick.events) {
    if (e.t_s > t_s + 1e-9 || e.t_s < t_s - kEventCaptionS) continue;
    std::snprintf(line, sizeof line, "t=%.1fs: %s", e.t_s, e.action.c_str());
    y_px += vision::draw_caption(frame_, x_px, y_px, line, kLookAhead, s);
  }
}

void TrialVideo::close() { writer_->close(); }

}  // namespace formsim::eval
