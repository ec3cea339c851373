#include "eval/video_layout.h"

#include <algorithm>
#include <cmath>

namespace formsim::eval {
namespace {

constexpr int kTileWidthPx = 160, kTileHeightPx = 120, kTileRows = 4;  // the default size's

// The largest 4:3 tiles (even sizes) that fit max_tiles of them into w x h, and their rows.
void fit_tiles(int w, int h, int max_tiles, FrameLayout& f) {
  const int n = std::max(1, max_tiles);
  int best_w = 0, best_rows = 1;
  for (int rows = 1; rows <= n; ++rows) {
    const int cols = (n + rows - 1) / rows;
    // Width-limited or height-limited, whichever binds; multiples of 4 keep both sides even.
    const int tw = std::min(w / cols, h / rows * 4 / 3) / 4 * 4;
    if (tw > best_w) {
      best_w = tw;
      best_rows = rows;
    }
  }
  f.tile_width_px = best_w;
  f.tile_height_px = best_w * 3 / 4;
  f.tile_rows = best_rows;
}

}  // namespace

std::optional<VideoPanes> parse_video_panes(const std::string& name) {
  if (name == "both") return VideoPanes::both;
  if (name == "overhead") return VideoPanes::overhead;
  if (name == "tiles") return VideoPanes::tiles;
  return std::nullopt;
}

PixelRect FrameLayout::tile(int index) const {
  const int rows = std::max(1, tile_rows);
  return {tiles.x_px + tile_width_px * (index / rows), tiles.y_px + tile_height_px * (index % rows),
          tile_width_px, tile_height_px};
}

FrameLayout frame_layout(const VideoLayout& layout, int max_tiles) {
  FrameLayout f;
  const int cols = std::max(1, (max_tiles + kTileRows - 1) / kTileRows);
  const bool overhead = layout.panes != VideoPanes::tiles;
  const bool tiles = layout.panes != VideoPanes::overhead;
  if (layout.frame_width_px <= 0 || layout.frame_height_px <= 0) {
    // The default size: the layout videos have always had.
    const int s = layout.overhead_px;
    f.height_px = overhead ? s : kTileHeightPx * kTileRows;
    f.width_px = (overhead ? s : 0) + (tiles ? kTileWidthPx * cols : 0);
    if (overhead) f.overhead = {0, 0, s, s};
    if (tiles) {
      f.tiles = {overhead ? s : 0, 0, kTileWidthPx * cols, f.height_px};
      f.tile_width_px = kTileWidthPx;
      f.tile_height_px = kTileHeightPx;
      f.tile_rows = kTileRows;
    }
    return f;
  }
  f.width_px = layout.frame_width_px / 2 * 2;
  f.height_px = layout.frame_height_px / 2 * 2;
  f.text_scale = f.height_px / 480.0;
  if (!tiles) {
    f.overhead = {0, 0, f.width_px, f.height_px};
  } else if (!overhead) {
    f.tiles = {0, 0, f.width_px, f.height_px};
  } else {
    // A square overhead view as tall as the frame, the tiles in what is left.
    const int s = std::min(f.height_px, f.width_px * 2 / 3) / 2 * 2;
    f.overhead = {0, 0, s, f.height_px};
    f.tiles = {s, 0, f.width_px - s, f.height_px};
  }
  if (tiles) fit_tiles(f.tiles.width_px, f.tiles.height_px, max_tiles, f);
  return f;
}

OverheadFraming::OverheadFraming(double min_width_m, double view_aspect, double margin_m,
                                 double time_constant_s)
    : min_width_m_(min_width_m),
      aspect_(view_aspect),
      margin_m_(margin_m),
      tau_s_(time_constant_s),
      width_m_(min_width_m) {}

void OverheadFraming::update(const std::vector<Vec2>& positions_W, double dt_s) {
  if (positions_W.empty()) return;
  Vec2 lo = positions_W.front(), hi = lo;
  for (const Vec2& p : positions_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec2 center = 0.5 * (lo + hi);
  const Vec2 extent = hi - lo;
  const double width =
      std::max({min_width_m_, extent.x() + 2 * margin_m_, (extent.y() + 2 * margin_m_) * aspect_});
  if (!started_) {
    started_ = true;
    center_W_ = center;
    width_m_ = width;
    return;
  }
  const double k = 1.0 - std::exp(-std::max(0.0, dt_s) / tau_s_);
  center_W_ += k * (center - center_W_);
  width_m_ += k * (width - width_m_);
}

double scale_bar_length_m(double max_m) {
  double best = 0.1;
  for (double decade = 0.1; decade <= 1e4; decade *= 10)
    for (double f : {1.0, 2.0, 5.0})
      if (f * decade <= max_m * (1 + 1e-9)) best = f * decade;
  return best;
}

}  // namespace formsim::eval
