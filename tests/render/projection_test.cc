#include "render/projection.h"

#include <gtest/gtest.h>

#include "core/rng.h"

namespace formsim::render {
namespace {

TEST(Intrinsics, FromViewUsesHorizontalFovAndSquarePixels) {
  CameraView v;
  v.width_px = 160;
  v.height_px = 120;
  v.hfov_rad = deg_to_rad(48.8);
  const Intrinsics k = intrinsics_of(v);
  EXPECT_NEAR(k.fx_px, 80.0 / std::tan(deg_to_rad(24.4)), 1e-9);
  EXPECT_DOUBLE_EQ(k.fy_px, k.fx_px);
  EXPECT_DOUBLE_EQ(k.cx_px, 80.0);
  EXPECT_DOUBLE_EQ(k.cy_px, 60.0);
  // A point on the edge of the horizontal field of view lands on the image's left edge.
  const Vec2 left = project_C(k, Vec3(1.0, std::tan(v.hfov_rad / 2.0), 0.0));
  EXPECT_NEAR(left.x(), 0.0, 1e-9);
  EXPECT_NEAR(left.y(), 60.0, 1e-9);
  // Up is a smaller row.
  EXPECT_LT(project_C(k, Vec3(2.0, 0.0, 0.3)).y(), 60.0);
}

// The GL matrix reproduces project_C exactly (to rounding) for any intrinsics, including an
// off-centre principal point, and maps depth near -> -1, far -> +1.
TEST(CameraClip, MatchesProjectC) {
  RngStream rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 40 + static_cast<int>(rng.uniform(0, 600));
    const int h = 30 + static_cast<int>(rng.uniform(0, 400));
    const Intrinsics k{rng.uniform(50, 900), rng.uniform(50, 900), rng.uniform(0, w),
                       rng.uniform(0, h)};
    const double n = rng.uniform(0.01, 0.5), f = rng.uniform(5, 100);
    const Mat4 P = camera_clip_from_C(k, w, h, n, f);
    const Vec3 p(rng.uniform(n, f), rng.uniform(-3, 3), rng.uniform(-3, 3));
    const Eigen::Vector4d c = P * p.homogeneous();
    const Vec2 uv((c.x() / c.w() + 1.0) * w / 2.0, (c.y() / c.w() + 1.0) * h / 2.0);
    const Vec2 expect = project_C(k, p);
    EXPECT_NEAR(uv.x(), expect.x(), 1e-9 * std::max(1.0, std::abs(expect.x())));
    EXPECT_NEAR(uv.y(), expect.y(), 1e-9 * std::max(1.0, std::abs(expect.y())));
    EXPECT_NEAR((P * Vec3(n, 0.3, -0.2).homogeneous()).hnormalized().z(), -1.0, 1e-9);
    EXPECT_NEAR((P * Vec3(f, 0.3, -0.2).homogeneous()).hnormalized().z(), 1.0, 1e-9);
  }
}

TEST(Overhead, MatrixMatchesProjectOverhead) {
  const Vec2 c(3.0, -1.5);
  const double width_m = 8.0;
  const int w = 320, h = 200;
  const Mat4 P = overhead_clip_from_W(c, width_m, w, h);
  // Centre and corners.
  EXPECT_NEAR(project_overhead(c, width_m, w, h, Vec3(3.0, -1.5, 0.0)).x(), 160.0, 1e-12);
  EXPECT_NEAR(project_overhead(c, width_m, w, h, Vec3(3.0, -1.5, 0.0)).y(), 100.0, 1e-12);
  const Vec2 tl = project_overhead(c, width_m, w, h, Vec3(-1.0, -1.5 + 2.5, 0.0));
  EXPECT_NEAR(tl.x(), 0.0, 1e-12);  // x - 4 m: left edge
  EXPECT_NEAR(tl.y(), 0.0, 1e-12);  // y + 2.5 m (height 5 m): top edge
  RngStream rng(3);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p(rng.uniform(-5, 10), rng.uniform(-6, 3), rng.uniform(0, 2));
    const Eigen::Vector4d clip = P * p.homogeneous();
    const Vec2 uv((clip.x() + 1.0) * w / 2.0, (clip.y() + 1.0) * h / 2.0);
    const Vec2 e = project_overhead(c, width_m, w, h, p);
    EXPECT_NEAR(uv.x(), e.x(), 1e-9);
    EXPECT_NEAR(uv.y(), e.y(), 1e-9);
    EXPECT_GT(clip.z(), -1.0);
    EXPECT_LT(clip.z(), 1.0);
  }
  // Higher points are nearer the viewer.
  EXPECT_LT((P * Vec3(0, 0, 1.0).homogeneous()).z(), (P * Vec3(0, 0, 0.0).homogeneous()).z());
}

}  // namespace
}  // namespace formsim::render
