#include "scoring/perception_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace formsim::scoring {
namespace {

io::PerceptionRow row(bool visible, bool seen_vision, bool vision_correct,
                      std::optional<double> bearing_error = std::nullopt) {
  io::PerceptionRow r{};
  r.truly_visible = visible;
  r.seen_vision = seen_vision;
  r.vision_correct = vision_correct;
  r.seen_oracle = visible;
  r.oracle_correct = visible;
  r.bearing_error_rad = bearing_error;
  r.oracle_bearing_error_rad = visible ? std::optional<double>(0.0) : std::nullopt;
  if (bearing_error) r.centroid_error_px = 2.0;
  return r;
}

TEST(DetectionStats, PrecisionRecallAndBearingErrors) {
  std::vector<io::PerceptionRow> rows;
  // 4 truly visible: 3 found correctly (errors +0.01, -0.02, +0.03), 1 missed.
  rows.push_back(row(true, true, true, 0.01));
  rows.push_back(row(true, true, true, -0.02));
  rows.push_back(row(true, true, true, 0.03));
  rows.push_back(row(true, false, false));
  // 2 not visible: one false detection, one correct rejection.
  rows.push_back(row(false, true, false));
  rows.push_back(row(false, false, false));
  const auto v = detection_stats(rows, PerceptionPath::vision);
  EXPECT_EQ(v.frames, 6);
  EXPECT_EQ(v.truly_visible, 4);
  EXPECT_EQ(v.detections, 4);
  EXPECT_EQ(v.true_positives, 3);
  EXPECT_DOUBLE_EQ(*v.precision, 0.75);
  EXPECT_DOUBLE_EQ(*v.recall, 0.75);
  EXPECT_NEAR(*v.bearing_error_rad_mean, 0.02 / 3, 1e-12);
  EXPECT_NEAR(*v.bearing_error_rad_rms, std::sqrt((1e-4 + 4e-4 + 9e-4) / 3), 1e-12);
  EXPECT_NEAR(*v.bearing_error_rad_p95, 0.03, 1e-12);
  EXPECT_NEAR(*v.centroid_error_px_rms, 2.0, 1e-12);

  const auto o = detection_stats(rows, PerceptionPath::oracle);
  EXPECT_DOUBLE_EQ(*o.precision, 1.0);
  EXPECT_DOUBLE_EQ(*o.recall, 1.0);
  EXPECT_DOUBLE_EQ(*o.bearing_error_rad_rms, 0.0);
}

TEST(DetectionStats, EmptyRunsHaveNoRates) {
  const auto v = detection_stats({}, PerceptionPath::vision);
  EXPECT_EQ(v.frames, 0);
  EXPECT_FALSE(v.precision);
  EXPECT_FALSE(v.recall);
  EXPECT_FALSE(v.bearing_error_rad_rms);
}

}  // namespace
}  // namespace formsim::scoring
