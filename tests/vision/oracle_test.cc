// The geometric oracle: marker ground truth (bearing, range, projected silhouette, visible
// fraction) against closed-form pinhole geometry, with image clipping, a synthetic occluder,
// lens distortion and the blobfinder's filtering and ordering.
#include "vision/oracle.h"

#include <gtest/gtest.h>

#include <cmath>

namespace formsim::vision {
namespace {

constexpr int kW = 160, kH = 120;
constexpr double kCamZ = 0.36;  // the Pioneer's optical centre height
constexpr double kR = 0.05, kHeight = 0.12;

OracleCamera camera(double yaw_rad = 0.0, double pitch_down_rad = 0.0, Vec3 at = {0, 0, kCamZ}) {
  OracleCamera c;
  c.X_W_C.linear() =
      (Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch_down_rad, Vec3::UnitY()))
          .toRotationMatrix();
  c.X_W_C.translation() = at;
  c.k = Intrinsics::from_hfov(kW, kH, deg_to_rad(48.8));
  c.width_px = kW;
  c.height_px = kH;
  return c;
}

// A marker at distance d_m and bearing b_rad from the origin, centred dz_m above the camera.
MarkerCylinder marker_at(double d_m, double b_rad, double dz_m = 0.0, int id = 1) {
  return {id, Vec3(d_m * std::cos(b_rad), d_m * std::sin(b_rad), kCamZ + dz_m), kR, kHeight};
}

const SegmentBlocked kNothing;

TEST(Oracle, MarkerStraightAheadIsAtTheImageCentre) {
  const OracleCamera cam = camera();
  const MarkerTruth t = marker_truth(cam, marker_at(2.0, 0.0), kNothing, 24);
  EXPECT_EQ(t.id, 1);
  EXPECT_TRUE(t.in_front);
  EXPECT_NEAR(t.bearing_rad, 0.0, 1e-12);
  EXPECT_NEAR(t.range_m, 2.0, 1e-12);
  EXPECT_NEAR(t.visible_fraction, 1.0, 1e-9);
  EXPECT_NEAR(t.centroid_px.x(), cam.k.cx_px, 1e-6);
  EXPECT_NEAR(t.centroid_px.y(), cam.k.cy_px, 1e-6);
  EXPECT_NEAR(t.box.cx_px, cam.k.cx_px, 1e-6);
  EXPECT_EQ(t.box.color_id, 1);
  EXPECT_GT(t.box.area_px, 0.0);
  // The column of the centroid is the optical axis.
  EXPECT_NEAR(bearing_of_column_rad(cam.k, t.box.cx_px), 0.0, 1e-9);
}

TEST(Oracle, BearingAndCentroidColumnMatchTheGeometry) {
  for (const double yaw : {0.0, 0.7}) {
    const OracleCamera cam = camera(yaw);
    for (const double b_deg : {-20.0, -15.0, 15.0, 20.0}) {
      const double b = deg_to_rad(b_deg);
      const MarkerCylinder m = marker_at(2.0, yaw + b);
      const MarkerTruth t = marker_truth(cam, m, kNothing, 24);
      const Vec3 p_C = cam.X_W_C.inverse() * m.center_W;
      EXPECT_NEAR(t.bearing_rad, std::atan2(p_C.y(), p_C.x()), 1e-9) << b_deg;
      EXPECT_NEAR(t.bearing_rad, b, 1e-9) << b_deg;
      EXPECT_NEAR(t.visible_fraction, 1.0, 1e-9) << b_deg;
      EXPECT_NEAR(t.centroid_px.x(), cam.k.cx_px - cam.k.fx_px * std::tan(b), 0.1) << b_deg;
      EXPECT_NEAR(t.box.cx_px, t.centroid_px.x(), 1e-9) << b_deg;  // all of it is in the image
      EXPECT_NEAR(t.centroid_px.y(), cam.k.cy_px, 0.05) << b_deg;
    }
  }
}

TEST(Oracle, BoxFollowsTheTangentGeometry) {
  const OracleCamera cam = camera();
  for (const double d : {0.8, 1.5, 3.0, 6.0}) {
    const MarkerTruth t = marker_truth(cam, marker_at(d, 0.0), kNothing, 24);
    const double width = 2.0 * cam.k.fx_px * kR / std::sqrt(d * d - kR * kR);
    // Level with the marker's centre: the near generator (depth d - r) is the tallest.
    const double height = cam.k.fy_px * kHeight / (d - kR);
    EXPECT_NEAR(t.size_px.x(), width, 0.5) << d;
    EXPECT_NEAR(t.size_px.y(), height, 0.5) << d;
    EXPECT_NEAR(t.box.right_px - t.box.left_px, width, 1.0) << d;
    EXPECT_NEAR(t.box.bottom_px - t.box.top_px, height, 1.0) << d;
    // The silhouette's height runs from the tangent lines' to the near generator's.
    const double h_edge = cam.k.fy_px * kHeight / std::sqrt(d * d - kR * kR);
    EXPECT_GT(t.box.area_px, 0.99 * width * h_edge) << d;
    EXPECT_LT(t.box.area_px, width * height) << d;
  }
}

TEST(Oracle, VisibleEndCapIsPartOfTheSilhouette) {
  // Camera 8 cm below the marker's bottom: the bottom cap's far rim is the silhouette's bottom.
  const OracleCamera cam = camera();
  const double d = 1.0, dz = 0.5 * kHeight + 0.08;
  const MarkerTruth t = marker_truth(cam, marker_at(d, 0.0, dz), kNothing, 24);
  const double v_top = cam.k.cy_px - cam.k.fy_px * (dz + 0.5 * kHeight) / (d - kR);
  const double v_bottom = cam.k.cy_px - cam.k.fy_px * (dz - 0.5 * kHeight) / (d + kR);
  EXPECT_NEAR(t.size_px.y(), v_bottom - v_top, 1e-6);
  EXPECT_NEAR(t.visible_fraction, 1.0, 1e-9);
}

TEST(Oracle, MarkerHalfOutsideTheImage) {
  const OracleCamera cam = camera();
  // Axis on the left image edge (u = 0).
  const double b = std::atan(cam.k.cx_px / cam.k.fx_px);
  const MarkerTruth t = marker_truth(cam, marker_at(2.0, b), kNothing, 24);
  EXPECT_NEAR(t.visible_fraction, 0.5, 0.1);
  EXPECT_GE(t.box.cx_px, 0.0);
  EXPECT_LT(t.box.cx_px, kW);
  EXPECT_LT(t.box.cx_px, 0.5 * t.size_px.x());
  EXPECT_EQ(t.box.left_px, 0);
  EXPECT_GT(t.box.right_px, 0);
  EXPECT_NEAR(t.centroid_px.x(), 0.0, 0.1);  // the unclipped centroid sits on the edge
  EXPECT_GT(t.box.area_px, 0.0);

  // Almost all of it outside: below min_visible_fraction, no blob.
  const double b_out = std::atan((cam.k.cx_px + 0.48 * t.size_px.x()) / cam.k.fx_px);
  const MarkerCylinder m_out = marker_at(2.0, b_out);
  const MarkerTruth t_out = marker_truth(cam, m_out, kNothing, 24);
  EXPECT_GT(t_out.visible_fraction, 0.0);
  EXPECT_LT(t_out.visible_fraction, 0.05);
  std::vector<Blob> blobs;
  oracle_detect(cam, {m_out}, {1}, kNothing, {}, blobs);
  EXPECT_TRUE(blobs.empty());
  OracleParams lax;
  lax.min_visible_fraction = 0.01;
  oracle_detect(cam, {m_out}, {1}, kNothing, lax, blobs);
  EXPECT_EQ(blobs.size(), 1u);
}

TEST(Oracle, HalfOccluderHalvesTheFractionAndShiftsTheCentroid) {
  const OracleCamera cam = camera();
  const MarkerCylinder m = marker_at(2.0, 0.0);
  int calls = 0;
  const Vec3 cam_W = cam.X_W_C.translation();
  const SegmentBlocked left_blocked = [&](const Vec3& from_W, const Vec3& to_W) {
    ++calls;
    EXPECT_NEAR((from_W - cam_W).norm(), 0.0, 1e-12);
    EXPECT_NEAR(std::hypot(to_W.x() - m.center_W.x(), to_W.y() - m.center_W.y()), kR, 1e-9);
    return to_W.y() > 0.0;  // everything left of the optical axis
  };
  const MarkerTruth free = marker_truth(cam, m, kNothing, 24);
  const MarkerTruth t = marker_truth(cam, m, left_blocked, 24);
  EXPECT_EQ(calls, 24);
  EXPECT_NEAR(t.visible_fraction, 0.5, 0.1);
  EXPECT_NEAR(t.box.area_px, 0.5 * free.box.area_px, 0.1 * free.box.area_px);
  // The visible half is right of the centre (y < 0 is right in the image).
  EXPECT_GT(t.box.cx_px, cam.k.cx_px + 0.2 * free.size_px.x());
  EXPECT_GT(t.centroid_px.x(), cam.k.cx_px + 0.2 * free.size_px.x());
  EXPECT_GE(t.box.left_px, static_cast<int>(std::floor(cam.k.cx_px)));
  EXPECT_EQ(t.box.right_px, free.box.right_px);

  // Everything blocked: nothing visible, the centroid falls back to the whole silhouette's.
  const MarkerTruth none = marker_truth(
      cam, m, [](const Vec3&, const Vec3&) { return true; }, 24);
  EXPECT_EQ(none.visible_fraction, 0.0);
  EXPECT_EQ(none.box.area_px, 0.0);
  EXPECT_NEAR(none.centroid_px.x(), free.centroid_px.x(), 1e-9);
}

TEST(Oracle, NoBlobBehindBeyondRangeOrMostlyOccluded) {
  const OracleCamera cam = camera();
  std::vector<Blob> blobs;
  const MarkerCylinder behind = marker_at(2.0, kPi);
  const MarkerTruth tb = marker_truth(cam, behind, kNothing, 24);
  EXPECT_FALSE(tb.in_front);
  EXPECT_EQ(tb.visible_fraction, 0.0);
  EXPECT_TRUE(std::isfinite(tb.centroid_px.x()) && std::isfinite(tb.centroid_px.y()));
  oracle_detect(cam, {behind}, {1}, kNothing, {}, blobs);
  EXPECT_TRUE(blobs.empty());

  const MarkerCylinder far = marker_at(9.0, 0.0);
  EXPECT_NEAR(marker_truth(cam, far, kNothing, 24).visible_fraction, 1.0, 1e-9);
  oracle_detect(cam, {far}, {1}, kNothing, {}, blobs);  // range_max_m = 8
  EXPECT_TRUE(blobs.empty());
  OracleParams farther;
  farther.range_max_m = 10.0;
  oracle_detect(cam, {far}, {1}, kNothing, farther, blobs);
  EXPECT_EQ(blobs.size(), 1u);

  // Only the rightmost eighth unoccluded.
  blobs.clear();
  const MarkerCylinder m = marker_at(2.0, 0.0);
  const SegmentBlocked mostly = [](const Vec3&, const Vec3& to_W) { return to_W.y() > -0.04; };
  const double f = marker_truth(cam, m, mostly, 24).visible_fraction;
  EXPECT_GT(f, 0.05);
  EXPECT_LT(f, 0.3);
  OracleParams strict;
  strict.min_visible_fraction = 0.3;
  oracle_detect(cam, {m}, {1}, mostly, strict, blobs);
  EXPECT_TRUE(blobs.empty());
  oracle_detect(cam, {m}, {1}, mostly, {}, blobs);
  EXPECT_EQ(blobs.size(), 1u);
}

TEST(Oracle, DistortionMovesTheCentroidWithTheLens) {
  OracleCamera cam = camera();
  cam.distortion.k1 = -0.2;
  const MarkerCylinder m = marker_at(5.0, deg_to_rad(18.0), 0.8);  // off-axis in u and v
  const MarkerTruth t = marker_truth(cam, m, kNothing, 24);
  const Vec3 p_C = cam.X_W_C.inverse() * m.center_W;
  const Vec2 xy_d =
      distort_normalised(cam.distortion, Vec2(-p_C.y() / p_C.x(), -p_C.z() / p_C.x()));
  const Vec2 expected(cam.k.cx_px + cam.k.fx_px * xy_d.x(), cam.k.cy_px + cam.k.fy_px * xy_d.y());
  EXPECT_NEAR(t.centroid_px.x(), expected.x(), 0.3);
  EXPECT_NEAR(t.centroid_px.y(), expected.y(), 0.3);
  EXPECT_NEAR(t.box.cx_px, expected.x(), 0.3);
  EXPECT_NEAR(t.box.cy_px, expected.y(), 0.3);
  EXPECT_NEAR(t.visible_fraction, 1.0, 1e-9);
  // The lens really moved it: the pinhole projection is more than a pixel away.
  const Vec2 pinhole = project_C(cam.k, p_C);
  EXPECT_GT((pinhole - expected).norm(), 1.0);
  EXPECT_GT((t.centroid_px - pinhole).norm(), 1.0);
}

TEST(Oracle, CameraInsideOrAboveTheMarker) {
  const MarkerCylinder m{4, Vec3(0.0, 0.0, 0.44), kR, kHeight};
  // Inside: no silhouette, no blob, nothing undefined.
  const OracleCamera inside = camera(0.0, 0.0, Vec3(0.01, 0.0, 0.44));
  const MarkerTruth ti = marker_truth(inside, m, kNothing, 24);
  EXPECT_EQ(ti.visible_fraction, 0.0);
  EXPECT_EQ(ti.box.area_px, 0.0);
  EXPECT_TRUE(std::isfinite(ti.centroid_px.x()) && std::isfinite(ti.bearing_rad));

  // Straight above, looking down: the top cap is a disc at the image centre.
  const double above = 0.30;
  const OracleCamera down = camera(0.0, kPi / 2, Vec3(0.0, 0.0, 0.5 + above));
  const MarkerTruth td = marker_truth(down, m, kNothing, 24);
  EXPECT_NEAR(td.visible_fraction, 1.0, 1e-9);
  EXPECT_NEAR(td.box.cx_px, down.k.cx_px, 0.5);
  EXPECT_NEAR(td.box.cy_px, down.k.cy_px, 0.5);
  const double disc_px = kPi * std::pow(down.k.fx_px * kR / above, 2);
  EXPECT_GT(td.box.area_px, 0.85 * disc_px);  // 8 sectors: an octagon inscribed in the disc
  EXPECT_LT(td.box.area_px, 1.0 * disc_px);
  std::vector<Blob> blobs;
  oracle_detect(down, {m}, {4}, kNothing, {}, blobs);
  EXPECT_EQ(blobs.size(), 1u);
}

TEST(Oracle, DetectKeepsRequestOrderAndSkipsMissingIds) {
  const OracleCamera cam = camera();
  const std::vector<MarkerCylinder> markers = {marker_at(2.0, deg_to_rad(10.0), 0.0, 3),
                                               marker_at(3.0, deg_to_rad(-10.0), 0.0, 1),
                                               marker_at(4.0, 0.0, 0.0, 2)};
  std::vector<Blob> blobs;
  std::vector<MarkerTruth> truths;
  oracle_detect(cam, markers, {2, 5, 1, 2}, kNothing, {}, blobs, &truths);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].color_id, 2);
  EXPECT_EQ(blobs[1].color_id, 1);
  EXPECT_NEAR(blobs[1].cx_px, cam.k.cx_px - cam.k.fx_px * std::tan(deg_to_rad(-10.0)), 0.1);
  ASSERT_EQ(truths.size(), 2u);
  EXPECT_EQ(truths[0].id, 2);
  EXPECT_EQ(truths[1].id, 1);
  EXPECT_NEAR(truths[0].range_m, 4.0, 1e-12);
  // Appends, like BlobDetector::detect.
  oracle_detect(cam, markers, {3}, kNothing, {}, blobs);
  ASSERT_EQ(blobs.size(), 3u);
  EXPECT_EQ(blobs[2].color_id, 3);
}

TEST(Oracle, SampleCountSetsTheRayBudget) {
  const OracleCamera cam = camera();
  for (const int n : {1, 2, 8, 24, 100}) {
    int calls = 0;
    const MarkerTruth t = marker_truth(
        cam, marker_at(2.0, 0.1), [&](const Vec3&, const Vec3&) { return ++calls, false; }, n);
    EXPECT_LE(calls, n);
    EXPECT_GE(calls, n * 3 / 4);
    EXPECT_NEAR(t.visible_fraction, 1.0, 1e-9);
    EXPECT_NEAR(t.centroid_px.x(), cam.k.cx_px - cam.k.fx_px * std::tan(0.1), 0.2) << n;
  }
}

}  // namespace
}  // namespace formsim::vision
