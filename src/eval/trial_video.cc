#include "eval/trial_video.h"

#include <algorithm>
#include <cstdio>

#include "eval/camera_pipeline.h"
#include "vision/overlay.h"

namespace formsim::eval {

TrialVideo::TrialVideo(const std::filesystem::path& path, const model::World& world, int n_robots,
                       const VideoLayout& layout)
    : layout_(layout) {
  const int tiles = n_robots + (world.events.empty() ? 0 : 2);
  const int rows = 4, cols = std::max(1, (tiles + rows - 1) / rows);
  const int w = layout_.overhead_px + 160 * cols;
  writer_ =
      std::make_unique<video::VideoWriter>(path, w, layout_.overhead_px, world.controller.rate_hz);
  frame_.resize(w, layout_.overhead_px);
}

void TrialVideo::write(render::Renderer& renderer, const sim::PhysicsWorld& physics,
                       const std::vector<RobotRuntime>& robots, double conductor_travel_m,
                       const std::string& formation) {
  const auto scene = scene_state(physics, robots);
  Vec2 center = Vec2::Zero();
  int n = 0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].alive) continue;
    center += physics.robot_pose_W(static_cast<int>(i)).position();
    ++n;
  }
  if (n > 0) center /= n;
  renderer.render_overhead(scene, center, layout_.overhead_width_m, layout_.overhead_px,
                           layout_.overhead_px, overhead_);
  std::fill(frame_.pixels.begin(), frame_.pixels.end(), std::uint8_t{24});
  vision::blit_scaled(overhead_, frame_, 0, 0, overhead_.width, overhead_.height);
  char label[96];
  std::snprintf(label, sizeof label, "t=%.1fs  travel=%.2fm  %s", physics.time_s(),
                conductor_travel_m, formation.c_str());
  vision::draw_label(frame_, 8, 16, label, {255, 255, 255});
  std::size_t v = 0;  // the tile
  for (const RobotRuntime& r : robots) {
    if (!r.alive || !r.camera_frame) continue;
    const int tile_w = 160, tile_h = 120;
    const int x = layout_.overhead_px + tile_w * static_cast<int>(v / 4);
    const int y = tile_h * static_cast<int>(v % 4);
    ++v;
    ImageRgba tile = *r.camera_frame;
    for (const Blob& b : r.blobs) vision::draw_blob(tile, b, {255, 255, 255});
    vision::blit_scaled(tile, frame_, x, y, tile_w, tile_h);
    const auto& tel = r.telemetry;
    std::snprintf(label, sizeof label, "R%d %s", r.id,
                  tel.conductor ? "conductor" : ("-> " + std::to_string(tel.friend_id)).c_str());
    vision::draw_label(frame_, x + 4, y + 12, label, {255, 255, 255});
  }
  writer_->write(frame_);
}

void TrialVideo::close() { writer_->close(); }

}  // namespace formsim::eval
