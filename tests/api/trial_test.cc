// formsim::Trial as an outside program uses it: only formsim/*.h and libformsim.so.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "formsim/formsim.h"

namespace {

const std::string kFollow = std::string(FORMSIM_SOURCE_DIR) + "/worlds/follow-n2.yaml";

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

formsim::TrialOptions options(std::uint64_t seed, std::vector<std::string> overrides) {
  formsim::TrialOptions o;
  o.seed = seed;
  o.overrides = std::move(overrides);
  return o;
}

double distance_m(const formsim::GroundTruth& a, const formsim::GroundTruth& b) {
  return std::hypot(a.pose_W.x_m - b.pose_W.x_m, a.pose_W.y_m - b.pose_W.y_m);
}

// A follower written against the public API alone: keeps its friend's marker centred in the
// image with the pan unit, turns the body to bring the marker straight ahead, and holds the
// B-origin distance at d from the laser (PI, so that it keeps up with a moving friend).
class CentreFollower final : public formsim::Controller {
 public:
  CentreFollower(int friend_id, double d_m) : friend_(friend_id), d_m_(d_m) {}
  formsim::Command step(const formsim::Observation& obs, formsim::Telemetry& tel) override {
    formsim::Command cmd;
    cmd.watch_ids = {friend_};
    cmd.outbox.heartbeat = true;
    tel.friend_id = friend_;
    for (const formsim::Blob& b : obs.blobs) {
      if (b.color_id != friend_) continue;
      const double bearing =
          obs.pan_rad + std::atan((obs.camera.cx_px - b.cx_px) / obs.camera.fx_px);
      const auto n = static_cast<long>(obs.laser_ranges_m.size());
      const long beam = std::lround((bearing + obs.laser_fov_rad / 2.0) / obs.laser_fov_rad *
                                    static_cast<double>(n - 1));
      const double range =
          obs.laser_ranges_m[static_cast<std::size_t>(std::clamp(beam, 0L, n - 1))];
      // The laser sees the friend's rear; d is between the B origins.
      const formsim::RobotGeometry& g = obs.geometry;
      const double e =
          g.laser_mount_x_m + range + g.chassis_half_length_m - g.chassis_center_x_m - d_m_;
      integral_m_s_ = std::clamp(integral_m_s_ + 0.1 * e, -1.0, 2.0);
      cmd.pan_target_rad = bearing;
      cmd.rspeed_rad_s = std::clamp(1.5 * bearing, -1.0, 1.0);
      cmd.tspeed_m_s =
          std::clamp(0.8 * e + 0.4 * integral_m_s_, 0.0, 0.5) * std::max(0.0, std::cos(bearing));
      tel.friend_seen = true;
      last_seen_s_ = obs.t_s;
      sweep_rad_ = bearing;
      last_ = cmd;
      return cmd;
    }
    if (obs.t_s - last_seen_s_ < 1.0) return last_;
    sweep_rad_ += 0.08 * sweep_dir_;  // sweep the camera until the friend shows
    if (std::abs(sweep_rad_) > 1.5) sweep_dir_ = -sweep_dir_;
    cmd.pan_target_rad = sweep_rad_;
    return cmd;
  }

 private:
  int friend_;
  double d_m_;
  double integral_m_s_ = 0.0;
  double last_seen_s_ = -1e9;
  double sweep_rad_ = 0.0, sweep_dir_ = 1.0;
  formsim::Command last_;
};

TEST(ApiTrial, BadWorldIsAnInputErrorWithEveryLocatedProblem) {
  namespace fs = std::filesystem;
  const fs::path bad =
      fs::temp_directory_path() / ("formsim-api-bad-" + std::to_string(getpid()) + ".yaml");
  {
    std::ofstream out(bad);
    out << "name: bad\nrobot_model: " << FORMSIM_SOURCE_DIR
        << "/models/pioneer2dx/pioneer2dx.yaml\nrobots:\n  list:\n    - {id: 1, pose: {x: 0, y: "
           "0}}\n"
        << "camera: {rate_hz: -3, colour: red}\n";
  }
  try {
    formsim::Trial t(bad, options(1, {"no.such.key=1"}));
    FAIL() << "no error";
  } catch (const formsim::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(bad.string() + ":6:"), std::string::npos) << m;  // file:line:col
    EXPECT_NE(m.find("rate_hz"), std::string::npos) << m;
    EXPECT_NE(m.find("colour"), std::string::npos) << m;
    EXPECT_NE(m.find("--set no.such.key=1: error:"), std::string::npos) << m;
  }
  fs::remove(bad);
  EXPECT_THROW(formsim::Trial("/nonexistent/world.yaml"), formsim::InputError);
}

TEST(ApiTrial, ObservationsCarryTheDeliveredFrameWithoutACopy) {
  formsim::Trial trial(kFollow, options(3, {"duration.max_sim_s=5"}));
  const auto& obs = trial.observations();
  ASSERT_EQ(obs.size(), 2u);
  const formsim::Observation& o = obs.at(2);
  EXPECT_EQ(o.robot_id, 2);
  ASSERT_FALSE(o.image.empty());
  EXPECT_EQ(o.image.width_px, o.camera.width_px);
  EXPECT_EQ(o.image.height_px, o.camera.height_px);
  EXPECT_EQ(o.image.stride_bytes, o.image.width_px * 4);
  EXPECT_LE(o.image_t_s, o.t_s);
  // A held view keeps its pixels: they do not change while the trial goes on.
  const formsim::ImageView held = o.image;
  const std::vector<std::uint8_t> copy(held.rgba, held.rgba + held.stride_bytes * held.height_px);
  for (int k = 0; k < 20; ++k) trial.step();
  EXPECT_EQ(0, std::memcmp(copy.data(), held.rgba, copy.size()));
  EXPECT_NE(trial.observations().at(2).image.rgba, held.rgba);
}

// What a detector is handed is the frame the next observation carries, byte for byte.
class RecordingDetector final : public formsim::Detector {
 public:
  void detect(const formsim::ImageView& image, const std::vector<formsim::ColorTarget>& targets,
              std::vector<formsim::Blob>& out) override {
    last.assign(image.rgba, image.rgba + image.stride_bytes * image.height_px);
    targets_seen = targets.size();
    for (const auto& t : targets) out.push_back({t.id, 1.0, 2.0, 3.0, 0, 0, 1, 1});
  }
  std::vector<std::uint8_t> last;
  std::size_t targets_seen = 0;
};

TEST(ApiTrial, AnOwnDetectorSeesTheObservationsFrameAndFeedsItsBlobs) {
  formsim::Trial trial(kFollow, options(1, {"duration.max_sim_s=5"}));
  auto detector = std::make_unique<RecordingDetector>();
  RecordingDetector* d = detector.get();
  trial.set_detector(2, std::move(detector));
  int compared = 0;
  while (!trial.done()) {
    trial.step();
    if (trial.done()) break;
    const formsim::Observation& o = trial.observations().at(2);
    if (!o.camera_fresh || d->targets_seen == 0) continue;
    ASSERT_EQ(d->last.size(), static_cast<std::size_t>(o.image.stride_bytes * o.image.height_px));
    EXPECT_EQ(0, std::memcmp(d->last.data(), o.image.rgba, d->last.size()));
    ASSERT_EQ(o.blobs.size(), 1u);  // the built-in controller asked for its friend
    EXPECT_EQ(o.blobs[0].color_id, 1);
    EXPECT_EQ(o.blobs[0].area_px, 3.0);
    ++compared;
  }
  EXPECT_GT(compared, 3);
}

TEST(ApiTrial, CommandsFromOutsideDriveTheRobotTheOthersKeepTheirController) {
  formsim::Trial trial(kFollow, options(1, {"duration.max_sim_s=3"}));
  const formsim::GroundTruth start = trial.ground_truth(2);
  while (!trial.done()) {
    trial.observations();
    formsim::Command stay;  // zero speeds
    trial.step({{2, stay}});
  }
  EXPECT_LT(distance_m(trial.ground_truth(2), start), 0.02);
  EXPECT_GT(trial.ground_truth(1).pose_W.x_m, -4.0 + 0.1);  // the conductor drove on
  EXPECT_EQ(trial.telemetry(2).friend_id, -1);              // no controller reported for it
  EXPECT_TRUE(trial.ground_truth(1).conductor);
  EXPECT_EQ(trial.ground_truth(2).friend_id, 1);
  EXPECT_THROW(trial.ground_truth(7), formsim::Error);
}

TEST(ApiTrial, AnOwnControllerFollowsTheConductor) {
  formsim::Trial trial(kFollow, options(1, {"duration.max_sim_s=30"}));
  trial.set_controller(2, std::make_unique<CentreFollower>(1, 0.7));
  trial.run();
  const double d = distance_m(trial.ground_truth(1), trial.ground_truth(2));
  EXPECT_NEAR(d, 0.7, 0.07);
  EXPECT_EQ(trial.telemetry(2).friend_id, 1);
  const std::string summary = trial.summary_json();
  EXPECT_NE(summary.find("\"success\": true"), std::string::npos) << summary;
}

class Throwing final : public formsim::Controller {
 public:
  formsim::Command step(const formsim::Observation& obs, formsim::Telemetry&) override {
    if (obs.t_s > 1.0) throw std::runtime_error("my controller gave up");
    return {};
  }
};

TEST(ApiTrial, AControllerThatThrowsFailsTheTrialWithItsMessage) {
  formsim::Trial trial(kFollow);
  trial.set_controller(2, std::make_unique<Throwing>());
  trial.run();
  EXPECT_TRUE(trial.failed());
  const std::string s = trial.summary_json();
  EXPECT_NE(s.find("the controller of robot 2 failed: my controller gave up"), std::string::npos)
      << s;
}

// Each trial has its own EGL context: creating or destroying one must not break another.
TEST(ApiTrial, SeveralTrialsOnOneThread) {
  auto a = std::make_unique<formsim::Trial>(kFollow, options(1, {"duration.max_sim_s=2"}));
  a->observations();
  a->step();
  formsim::Trial b(kFollow, options(1, {"duration.max_sim_s=2"}));
  a->step();  // after b's context became current
  a.reset();  // destroys a's GL objects, in a's context
  b.run();
  EXPECT_FALSE(b.failed());
  formsim::Trial alone(kFollow, options(1, {"duration.max_sim_s=2"}));
  alone.run();
  EXPECT_EQ(b.ground_truth(2).pose_W.x_m, alone.ground_truth(2).pose_W.x_m);  // the same trial
  EXPECT_EQ(b.ground_truth(2).pose_W.yaw_rad, alone.ground_truth(2).pose_W.yaw_rad);
}

TEST(ApiTrial, SameSeedSameBytes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("formsim-api-" + std::to_string(getpid()));
  for (int k = 0; k < 2; ++k) {
    formsim::Trial trial(kFollow, options(5, {"duration.max_sim_s=4"}));
    while (!trial.done()) {
      const auto& obs = trial.observations();
      formsim::Command c;
      c.tspeed_m_s = 0.05 * static_cast<double>(obs.at(2).blobs.size());
      trial.step({{2, c}});
    }
    trial.write_outputs(dir / std::to_string(k));
  }
  for (const char* f : {"trajectory.csv", "formation.csv", "links.csv", "perception.csv"})
    EXPECT_EQ(read_file(dir / "0" / f), read_file(dir / "1" / f)) << f;
  fs::remove_all(dir);
}

}  // namespace
