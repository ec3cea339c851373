#pragma once
// Where the parts of a trial video's frame go: the overhead view and the camera tiles, for each
// choice of panes (--video-layout) and frame size (--video-size), and how the overhead view
// frames the formation (zoom to fit, smoothed). Pure arithmetic: no rendering.
#include <optional>
#include <string>
#include <vector>

#include "core/math.h"

namespace formsim::eval {

enum class VideoPanes { both, overhead, tiles };

// "both", "overhead", "tiles"; nullopt for anything else.
std::optional<VideoPanes> parse_video_panes(const std::string& name);

struct VideoLayout {
  VideoPanes panes = VideoPanes::both;
  // The whole frame; 0 x 0: the default size (a 480 px square overhead view, 160 x 120 tiles in
  // columns of four beside it).
  int frame_width_px = 0, frame_height_px = 0;
  int overhead_px = 480;  // the default size's overhead view is square, this many pixels
  // The overhead view's narrowest width; it widens to fit the live robots.
  double overhead_width_m = 6.0;
};

// The 1920 x 1080 frame of --video-size 1080p.
inline constexpr int kVideo1080pWidthPx = 1920, kVideo1080pHeightPx = 1080;

struct PixelRect {
  int x_px = 0, y_px = 0, width_px = 0, height_px = 0;  // empty when width or height is 0
};

struct FrameLayout {
  int width_px = 0, height_px = 0;  // even, as H.264 needs
  PixelRect overhead;               // empty: no overhead pane
  PixelRect tiles;                  // the tiles' area; empty: no tile pane
  int tile_width_px = 0, tile_height_px = 0;
  int tile_rows = 0;  // tiles run down a column, then the next column
  double text_scale = 1.0;
  PixelRect tile(int index) const;  // tile `index`'s rectangle
};

// The frame for up to max_tiles camera tiles (4:3 each, as large as fit).
FrameLayout frame_layout(const VideoLayout& layout, int max_tiles);

// The overhead view's framing: its centre and width follow the box around the live robots
// (with a margin, never narrower than the minimum width) through a first-order lag, so that the
// view glides rather than jumps when the formation turns, spreads or loses a robot.
class OverheadFraming {
 public:
  // view_aspect: the view's width over its height; time_constant_s: the lag.
  OverheadFraming(double min_width_m, double view_aspect, double margin_m = 1.0,
                  double time_constant_s = 1.0);
  // The robots' positions now (world frame), dt_s after the last update; the first update
  // frames them at once. No positions keep the framing as it is.
  void update(const std::vector<Vec2>& positions_W, double dt_s);
  const Vec2& center_W() const { return center_W_; }
  double width_m() const { return width_m_; }

 private:
  double min_width_m_, aspect_, margin_m_, tau_s_;
  bool started_ = false;
  Vec2 center_W_ = Vec2::Zero();
  double width_m_;
};

// A scale bar's length: the largest of 1, 2 or 5 times a power of ten metres that fits in
// max_m (at least 0.1 m).
double scale_bar_length_m(double max_m);

}  // namespace formsim::eval
