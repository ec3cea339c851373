// The rolling shutter on frames of the real renderer: a pan head slewing at its speed limit
// skews a vertical edge by omega x readout x fx from the first row to the last (rows read top to
// bottom: the top row is the oldest, so the scene is further left there as the head turns left),
// the other way round bottom to top, not at all with a global shutter; the last row is now's.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "eval/camera_pipeline.h"
#include "sim/physics_world.h"
#include "test_world.h"

namespace formsim {
namespace {

// A dark box, 3 m tall, 1 m ahead of robot 2's camera; its right edge (seen from the camera) is a
// vertical line over every row. Robot 1 stands behind robot 2, out of view.
model::World edge_world(double readout_s, bool bottom_to_top) {
  model::World w = testing::load_project_world("worlds/follow-n2.yaml");
  model::Obstacle box;
  box.box_size_m = {0.4, 0.4, 3.0};
  box.pose_W = Pose2{1.2, 0.3, 0.0};
  box.albedo = {0.03, 0.03, 0.03};
  w.obstacles.push_back(box);
  w.camera.effects.rolling_shutter.readout_s = readout_s;
  w.camera.effects.rolling_shutter.bottom_to_top = bottom_to_top;
  w.camera.effects.rolling_shutter.bands = 40;
  return w;
}

// The edge's column (continuous, pixel centres at +0.5) in each row: where the green channel
// first rises through the middle of its row's darkest and brightest values, from the left.
std::vector<double> edge_columns(const ImageRgba& im) {
  std::vector<double> cols;
  for (int v = 0; v < im.height; ++v) {
    const std::uint8_t* row = im.row(v);
    int lo = 255, hi = 0;
    for (int u = 0; u < im.width; ++u) {
      lo = std::min<int>(lo, row[4 * u + 1]);
      hi = std::max<int>(hi, row[4 * u + 1]);
    }
    const double mid = 0.5 * (lo + hi);
    double col = -1.0;
    for (int u = 1; u < im.width; ++u) {
      const double a = row[4 * (u - 1) + 1], b = row[4 * u + 1];
      if (a < mid && b >= mid) {
        col = (u - 0.5) + (mid - a) / (b - a);
        break;
      }
    }
    cols.push_back(col);
  }
  return cols;
}

// Least-squares slope of the edge column over the rows, times (H - 1): first-to-last-row skew.
double skew_px(const std::vector<double>& cols) {
  double n = 0, sr = 0, sc = 0, srr = 0, src = 0;
  for (std::size_t r = 0; r < cols.size(); ++r) {
    EXPECT_GE(cols[r], 0.0) << "row " << r << " has no edge";
    const double x = static_cast<double>(r);
    n += 1;
    sr += x;
    sc += cols[r];
    srr += x * x;
    src += x * cols[r];
  }
  const double slope = (n * src - sr * sc) / (n * srr - sr * sr);
  return slope * (static_cast<double>(cols.size()) - 1.0);
}

struct Shot {
  ImageRgba rolling, global;
  double pan_rate_rad_s = 0.0;
  double fx_px = 0.0;
};

Shot shoot(double readout_s, bool bottom_to_top) {
  const model::World w = edge_world(readout_s, bottom_to_top);
  render::Renderer renderer(testing::gl_context(), w);
  sim::PhysicsWorld phys(w, {{1, Pose2{-2.0, 0.0, 0.0}}, {2, Pose2{0.0, 0.0, 0.0}}});
  for (int i = 0; i < 240; ++i) phys.step();  // settle on the floor
  phys.set_pan_target(1, 1.5);                // slew left at the speed limit
  for (int i = 0; i < 12; ++i) phys.step();
  Shot s;
  s.pan_rate_rad_s = phys.pan_rate_rad_s(1);
  s.fx_px = w.camera.intrinsics().fx_px;
  render::SceneState now;
  for (int i = 0; i < 2; ++i) now.robots.push_back({i + 1, phys.X_W_B(i), phys.pan_rad(i), true});
  std::vector<render::CameraView> views;
  std::vector<ImageRgba> scratch, out;
  eval::render_rolling_shutter(renderer, w, phys, now, {1}, views, scratch, out);
  s.rolling = out[0];
  renderer.render_camera(now, render::camera_view(w.camera, phys.X_W_C(1)), s.global);
  return s;
}

TEST(RollingShutter, PanSkewsAVerticalEdgeByRateTimesReadoutTimesFx) {
  for (const double readout_s : {0.01, 0.03}) {
    const Shot s = shoot(readout_s, false);
    // The head slews at the world's pan speed limit (80 deg/s).
    ASSERT_NEAR(s.pan_rate_rad_s, deg_to_rad(80.0), 1e-6);
    const double expected = s.pan_rate_rad_s * readout_s * s.fx_px;  // 2.5 and 7.4 px
    // Against the global shutter's picture of the same instant (whose edge leans by under a
    // pixel: the chassis sits slightly pitched); edges are not antialiased, so a row's edge is
    // found to about half a pixel.
    const std::vector<double> g = edge_columns(s.global), r = edge_columns(s.rolling);
    EXPECT_NEAR(skew_px(r) - skew_px(g), expected, 1.0) << "readout " << readout_s;
    EXPECT_LT(std::fabs(skew_px(g)), 1.0);
    EXPECT_NEAR(r.back(), g.back(), 1.0);  // the last row read is now's
    EXPECT_NEAR(r.front(), g.front() - expected, 1.0);
  }
}

TEST(RollingShutter, BottomToTopSkewsTheOtherWay) {
  const Shot s = shoot(0.03, true);
  const double expected = s.pan_rate_rad_s * 0.03 * s.fx_px;
  const std::vector<double> g = edge_columns(s.global), r = edge_columns(s.rolling);
  EXPECT_NEAR(skew_px(r) - skew_px(g), -expected, 1.0);
  EXPECT_NEAR(r.front(), g.front(), 1.0);  // the top row is read last
  EXPECT_NEAR(r.back(), g.back() - expected, 1.0);
}

}  // namespace
}  // namespace formsim
