// The camera model, the oracle and the ground truth in the closed loop: what perception.csv and
// summary.json report, which path drives the controllers, and that corrupted runs stay
// deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

io::TrialRecord run(const std::vector<std::string>& overrides, std::uint64_t seed = 1,
                    const std::string& world = "worlds/demo-diamond-n4.yaml") {
  const model::World w = testing::load_project_world(world, overrides);
  TrialConfig cfg;
  cfg.seed = seed;
  Trial trial(w, cfg, testing::gl_context());
  io::TrialRecord rec = trial.run();
  EXPECT_FALSE(trial.failed()) << rec.summary.failure_reason;
  return rec;
}

// With the ideal camera the pixel pipeline and the oracle agree with the ground truth: every
// truly visible friend is found, nothing else is, and the bearings agree to a few mrad.
TEST(Perception, IdealCameraVisionMatchesTheOracleAndTheTruth) {
  const auto rec = run({});
  const auto& v = rec.summary.vision_detection;
  const auto& o = rec.summary.oracle_detection;
  ASSERT_GT(v.truly_visible, 500);
  EXPECT_GE(*v.recall, 0.98);
  EXPECT_GE(*v.precision, 0.98);
  EXPECT_LT(*v.bearing_error_rad_rms, 0.005);
  EXPECT_LT(*v.centroid_error_px_rms, 1.0);
  EXPECT_DOUBLE_EQ(*o.recall, 1.0);
  EXPECT_DOUBLE_EQ(*o.precision, 1.0);
  EXPECT_LT(*o.bearing_error_rad_rms, 0.005);
  EXPECT_EQ(rec.summary.perception, "vision");
  EXPECT_EQ(rec.summary.camera_frames_dropped, 0);
  // One row per camera tick and follower with a friend (3 in the diamond of 4), once the robots
  // have heard each other.
  EXPECT_LE(static_cast<int>(rec.perception.size()), 3 * rec.summary.control_ticks);
  EXPECT_GE(static_cast<int>(rec.perception.size()), 3 * (rec.summary.control_ticks - 5));
  for (const auto& row : rec.perception) {
    EXPECT_NE(row.id, row.friend_id);
    EXPECT_TRUE(row.frame_delivered);
    if (row.seen_vision) {
      EXPECT_TRUE(row.centroid_error_px.has_value());
    }
    EXPECT_GE(row.visible_fraction, 0.0);
    EXPECT_LE(row.visible_fraction, 1.0);
  }
}

TEST(Perception, OracleDrivesTheControllersWhenAsked) {
  const auto rec = run({"perception=oracle"});
  EXPECT_EQ(rec.summary.perception, "oracle");
  EXPECT_TRUE(rec.summary.success) << rec.summary.failure_reason;
  // The pixel pipeline still runs beside it and is scored.
  EXPECT_GT(rec.summary.vision_detection.detections, 500);
  const std::string json = io::summary_json(rec.summary);
  EXPECT_NE(json.find("\"perception\": \"oracle\""), std::string::npos);
  EXPECT_NE(json.find("\"oracle_detection\""), std::string::npos);
}

// Read noise degrades the pixel pipeline (centroid error) while the oracle is untouched.
TEST(Perception, ReadNoiseDegradesVisionNotTheOracle) {
  const auto clean = run({"duration.max_sim_s=10"});
  const auto noisy = run({"duration.max_sim_s=10", "camera.effects.read_noise_dn=40"});
  EXPECT_GT(*noisy.summary.vision_detection.centroid_error_px_rms,
            2.0 * *clean.summary.vision_detection.centroid_error_px_rms);
  EXPECT_DOUBLE_EQ(*noisy.summary.oracle_detection.recall, 1.0);
}

TEST(Perception, DroppedFramesGiveNoFreshBlobs) {
  const auto rec = run({"duration.max_sim_s=10", "camera.effects.frame_drop_prob=0.5"});
  const long views = 4L * rec.summary.control_ticks;
  const double rate = double(rec.summary.camera_frames_dropped) / double(views);
  EXPECT_NEAR(rate, 0.5, 0.08);
  int undelivered = 0;
  for (const auto& row : rec.perception) {
    if (row.frame_delivered) continue;
    ++undelivered;
    EXPECT_FALSE(row.seen_vision);
  }
  EXPECT_GT(undelivered, 0);
}

// Every operator of the camera model, the pan unit's imperfections and velocity mode on at once:
// the run is still bit-for-bit repeatable, and another seed gives other noise.
TEST(Perception, CorruptedRunsAreDeterministic) {
  const std::vector<std::string> o = {"duration.max_sim_s=6",
                                      "camera.effects.read_noise_dn=6",
                                      "camera.effects.shot_noise_dn_per_dn=0.3",
                                      "camera.effects.salt_pepper_prob=0.002",
                                      "camera.effects.defocus_sigma_px=0.7",
                                      "camera.effects.exposure_time_s=0.02",
                                      "camera.effects.vignetting=0.3",
                                      "camera.effects.distortion.k1=-0.1",
                                      "camera.effects.jpeg_quality=80",
                                      "camera.effects.frame_drop_prob=0.1",
                                      "camera.effects.latency_frames=1",
                                      "camera.ptz.mode=velocity",
                                      "camera.ptz.accel_max_deg_s2=300",
                                      "camera.ptz.backlash_deg=0.5",
                                      "camera.ptz.encoder_resolution_deg=0.1",
                                      "camera.ptz.command_latency_s=0.03"};
  const auto a = run(o, 3), b = run(o, 3), c = run(o, 4);
  EXPECT_EQ(io::trajectory_csv(a.trajectory), io::trajectory_csv(b.trajectory));
  EXPECT_EQ(io::perception_csv(a.perception), io::perception_csv(b.perception));
  EXPECT_NE(io::perception_csv(a.perception), io::perception_csv(c.perception));
}

// The controller reads the pan encoder: with gear backlash the bearing it computes is off from
// the truth by up to the play, which the ground truth shows.
TEST(Perception, BacklashShowsAsBearingError) {
  const auto clean = run({"duration.max_sim_s=15"});
  const auto play = run({"duration.max_sim_s=15", "camera.ptz.backlash_deg=3"});
  EXPECT_GT(*play.summary.vision_detection.bearing_error_rad_rms,
            3.0 * *clean.summary.vision_detection.bearing_error_rad_rms);
  EXPECT_LT(*play.summary.vision_detection.bearing_error_rad_p95, deg_to_rad(3.0) + 0.01);
}

// A robot standing between a follower and its friend hides most of the friend's marker from the
// oracle (occlusion by the in-between robot's marker, which is visual only in the physics world;
// the strip seen under it is where the mast, not modelled for occlusion, would be).
double mean_visible_fraction(const io::TrialRecord& rec, int id, int friend_id) {
  double sum = 0.0;
  int n = 0;
  for (const auto& row : rec.perception) {
    if (row.id != id || row.friend_id != friend_id) continue;
    sum += row.visible_fraction;
    ++n;
  }
  EXPECT_GT(n, 0);
  return n > 0 ? sum / n : -1.0;
}

TEST(Perception, ARobotInBetweenOccludesTheFriend) {
  const std::string world = "tests/eval/data/occlusion-column.yaml";
  const double hidden = mean_visible_fraction(run({}, 1, world), 2, 1);
  const double clear = mean_visible_fraction(run({"robots.list.1.pose.y=1.5"}, 1, world), 2, 1);
  EXPECT_LT(hidden, 0.5);
  EXPECT_GT(clear, 0.95);
}

}  // namespace
}  // namespace formsim::eval
