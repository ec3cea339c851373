// Where a video's panes go for each layout and size, and how the overhead view frames the
// formation: plain arithmetic, no rendering.
#include "eval/video_layout.h"

#include <gtest/gtest.h>

namespace formsim::eval {
namespace {

bool inside(const PixelRect& r, const FrameLayout& f) {
  return r.x_px >= 0 && r.y_px >= 0 && r.x_px + r.width_px <= f.width_px &&
         r.y_px + r.height_px <= f.height_px;
}

TEST(VideoLayout, DefaultSizeKeepsTheLayoutVideosHaveAlwaysHad) {
  VideoLayout l;
  FrameLayout f = frame_layout(l, 4);
  EXPECT_EQ(f.width_px, 640);
  EXPECT_EQ(f.height_px, 480);
  EXPECT_EQ(f.overhead.width_px, 480);
  EXPECT_EQ(f.tile(3).y_px, 360);
  EXPECT_EQ(frame_layout(l, 6).width_px, 800);  // a second column
  l.panes = VideoPanes::overhead;
  f = frame_layout(l, 6);
  EXPECT_EQ(f.width_px, 480);
  EXPECT_EQ(f.height_px, 480);
  EXPECT_EQ(f.tiles.width_px, 0);
  l.panes = VideoPanes::tiles;
  f = frame_layout(l, 6);
  EXPECT_EQ(f.width_px, 320);
  EXPECT_EQ(f.height_px, 480);
  EXPECT_EQ(f.overhead.width_px, 0);
  EXPECT_EQ(f.tile(0).x_px, 0);
}

TEST(VideoLayout, FixedSizeFitsEveryTileInTheFrame) {
  for (VideoPanes panes : {VideoPanes::both, VideoPanes::overhead, VideoPanes::tiles}) {
    VideoLayout l;
    l.panes = panes;
    l.frame_width_px = kVideo1080pWidthPx;
    l.frame_height_px = kVideo1080pHeightPx;
    for (int n : {1, 2, 4, 6, 9, 12}) {
      const FrameLayout f = frame_layout(l, n);
      EXPECT_EQ(f.width_px, 1920);
      EXPECT_EQ(f.height_px, 1080);
      EXPECT_DOUBLE_EQ(f.text_scale, 1080 / 480.0);
      if (panes == VideoPanes::overhead) {
        EXPECT_EQ(f.overhead.width_px, 1920);
        continue;
      }
      EXPECT_GT(f.tile_width_px, 0);
      EXPECT_EQ(f.tile_width_px * 3, f.tile_height_px * 4);
      EXPECT_EQ(f.tile_width_px % 2, 0);
      for (int i = 0; i < n; ++i) EXPECT_TRUE(inside(f.tile(i), f)) << n << " tile " << i;
      if (panes == VideoPanes::both) {
        EXPECT_EQ(f.overhead.width_px, 1080);  // square, as tall as the frame
        EXPECT_GE(f.tile(0).x_px, 1080);
      }
    }
  }
}

TEST(VideoLayout, PanesParse) {
  EXPECT_EQ(parse_video_panes("both"), VideoPanes::both);
  EXPECT_EQ(parse_video_panes("overhead"), VideoPanes::overhead);
  EXPECT_EQ(parse_video_panes("tiles"), VideoPanes::tiles);
  EXPECT_FALSE(parse_video_panes("Both"));
  EXPECT_FALSE(parse_video_panes(""));
}

TEST(OverheadFraming, FramesAtOnceThenGlidesAndNeverNarrowsPastTheMinimum) {
  OverheadFraming f(6.0, 1.0, 1.0, 1.0);
  f.update({{0, 0}, {2, 0}}, 0.1);
  EXPECT_DOUBLE_EQ(f.width_m(), 6.0);  // a small group: the minimum width
  EXPECT_DOUBLE_EQ(f.center_W().x(), 1.0);
  // The formation spreads to 10 m: the view widens towards 12 m (with a 1 m margin a side),
  // a step at a time.
  f.update({{0, 0}, {10, 0}}, 0.1);
  EXPECT_GT(f.width_m(), 6.0);
  EXPECT_LT(f.width_m(), 7.0);
  for (int i = 0; i < 100; ++i) f.update({{0, 0}, {10, 0}}, 0.1);
  EXPECT_NEAR(f.width_m(), 12.0, 1e-3);
  EXPECT_NEAR(f.center_W().x(), 5.0, 1e-3);
  // Tall groups widen a wide view by its aspect.
  OverheadFraming wide(6.0, 16.0 / 9.0);
  wide.update({{0, 0}, {0, 8}}, 0.1);
  EXPECT_DOUBLE_EQ(wide.width_m(), 10.0 * 16.0 / 9.0);
  // No robots: no change.
  wide.update({}, 0.1);
  EXPECT_DOUBLE_EQ(wide.width_m(), 10.0 * 16.0 / 9.0);
}

TEST(OverheadFraming, ScaleBarIsARoundLength) {
  EXPECT_DOUBLE_EQ(scale_bar_length_m(1.5), 1.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(2.0), 2.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(4.9), 2.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(7.0), 5.0);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(0.6), 0.5);
  EXPECT_DOUBLE_EQ(scale_bar_length_m(0.01), 0.1);
}

}  // namespace
}  // namespace formsim::eval
