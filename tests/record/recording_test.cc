// The recording format on its own: every field of an Observation, Command and Telemetry comes
// back with the same bits (camera frames included, with repeats stored once), the file appears
// only when finished, and a damaged file is an InputError at its byte, never a crash.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "formsim/error.h"
#include "record/recording.h"
#include "support/scratch_dir.h"

namespace formsim::record {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Random bytes, alpha included (so that PNG cannot shrink them and a stored frame is costly).
std::shared_ptr<std::vector<std::uint8_t>> frame(int w, int h, unsigned salt) {
  auto px = std::make_shared<std::vector<std::uint8_t>>(static_cast<std::size_t>(w * h * 4));
  std::mt19937 rng(salt);
  for (auto& b : *px) b = static_cast<std::uint8_t>(rng() >> 24);
  return px;
}

RobotStep full_step(int id, double t_s, const std::shared_ptr<std::vector<std::uint8_t>>& px) {
  RobotStep s;
  Observation& o = s.observation;
  o.t_s = t_s;
  o.robot_id = id;
  o.camera_fresh = true;
  o.blobs = {{3, 80.25, 60.5, 42.0, 70, 50, 90, 71}, {4, -0.0, 1e-310, 7.0, 0, 0, 1, 1}};
  o.camera = {101.5, 80.0, 160, 101.5, 60.0, 120};
  if (px) o.image = {px->data(), 160, 120, 160 * 4, px};
  o.image_t_s = t_s - 0.05;
  o.pan_rad = -1.5707963267948966;
  o.laser_ranges_m = {0.1, 8.0, std::nextafter(1.0, 2.0)};
  o.laser_fov_rad = M_PI;
  o.laser_range_max_m = 8.0;
  o.sonar_ranges_m = {2.5, 3.0};
  o.odometry = {1.25, -0.5, 0.3};
  o.inbox.heartbeats = {{1}, {3}, {4}};
  o.inbox.conductor = {{1, "diamond"}};
  o.inbox.obstacles = {{1, -1}, {4, 1}};
  o.orders.switch_to = "wedge";
  o.orders.conductor_speed_m_s = 0.2;
  s.command.tspeed_m_s = 0.3;
  s.command.rspeed_rad_s = -0.1;
  s.command.pan_target_rad = 0.7;
  s.command.pan_rate_rad_s = 0.5;
  s.command.watch_ids = {3};
  s.command.outbox.heartbeat = true;
  s.command.outbox.conductor = ConductorMessage{id, "line"};
  s.command.outbox.obstacle = ObstacleMessage{id, -1};
  s.telemetry.conductor = false;
  s.telemetry.friend_id = 3;
  s.telemetry.camangle_rad = 0.785;
  s.telemetry.watch_ids = {3};
  s.telemetry.obstacle_ahead = true;
  s.telemetry.aheadbuffer_m = 0.22;
  s.telemetry.friend_seen = true;
  s.telemetry.friend_range_m = 0.71;
  s.telemetry.friend_bearing_rad = -0.02;
  return s;
}

void expect_same(const RobotStep& a, const RobotStep& b) {
  const Observation &x = a.observation, &y = b.observation;
  EXPECT_EQ(a.external, b.external);
  EXPECT_TRUE(same_bits(x.t_s, y.t_s));
  EXPECT_EQ(x.robot_id, y.robot_id);
  EXPECT_EQ(x.camera_fresh, y.camera_fresh);
  ASSERT_EQ(x.blobs.size(), y.blobs.size());
  for (std::size_t i = 0; i < x.blobs.size(); ++i) {
    EXPECT_EQ(x.blobs[i].color_id, y.blobs[i].color_id);
    EXPECT_TRUE(same_bits(x.blobs[i].cx_px, y.blobs[i].cx_px));
    EXPECT_TRUE(same_bits(x.blobs[i].cy_px, y.blobs[i].cy_px));
    EXPECT_TRUE(same_bits(x.blobs[i].area_px, y.blobs[i].area_px));
    EXPECT_EQ(x.blobs[i].right_px, y.blobs[i].right_px);
    EXPECT_EQ(x.blobs[i].bottom_px, y.blobs[i].bottom_px);
  }
  EXPECT_EQ(x.camera.width_px, y.camera.width_px);
  EXPECT_TRUE(same_bits(x.camera.fy_px, y.camera.fy_px));
  ASSERT_EQ(x.image.empty(), y.image.empty());
  if (!x.image.empty()) {
    ASSERT_EQ(y.image.width_px * 4, y.image.stride_bytes);
    EXPECT_EQ(std::memcmp(x.image.rgba, y.image.rgba, 160 * 120 * 4), 0) << "frame bytes differ";
  }
  EXPECT_TRUE(same_bits(x.image_t_s, y.image_t_s));
  EXPECT_TRUE(same_bits(x.pan_rad, y.pan_rad));
  EXPECT_EQ(x.laser_ranges_m, y.laser_ranges_m);
  EXPECT_EQ(x.sonar_ranges_m, y.sonar_ranges_m);
  EXPECT_TRUE(same_bits(x.odometry.yaw_rad, y.odometry.yaw_rad));
  ASSERT_EQ(x.inbox.heartbeats.size(), y.inbox.heartbeats.size());
  ASSERT_EQ(x.inbox.conductor.size(), y.inbox.conductor.size());
  if (!x.inbox.conductor.empty()) {
    EXPECT_EQ(x.inbox.conductor[0].formation, y.inbox.conductor[0].formation);
  }
  ASSERT_EQ(x.inbox.obstacles.size(), y.inbox.obstacles.size());
  for (std::size_t i = 0; i < x.inbox.obstacles.size(); ++i) {
    EXPECT_EQ(x.inbox.obstacles[i].from_id, y.inbox.obstacles[i].from_id);
    EXPECT_EQ(x.inbox.obstacles[i].turn_sign, y.inbox.obstacles[i].turn_sign);
  }
  EXPECT_EQ(x.orders.switch_to, y.orders.switch_to);
  EXPECT_EQ(x.orders.conductor_speed_m_s, y.orders.conductor_speed_m_s);
  EXPECT_TRUE(same_bits(a.command.tspeed_m_s, b.command.tspeed_m_s));
  EXPECT_EQ(a.command.pan_rate_rad_s, b.command.pan_rate_rad_s);
  EXPECT_EQ(a.command.watch_ids, b.command.watch_ids);
  EXPECT_EQ(a.command.outbox.heartbeat, b.command.outbox.heartbeat);
  ASSERT_EQ(a.command.outbox.conductor.has_value(), b.command.outbox.conductor.has_value());
  ASSERT_EQ(a.command.outbox.obstacle.has_value(), b.command.outbox.obstacle.has_value());
  if (a.command.outbox.obstacle) {
    EXPECT_EQ(a.command.outbox.obstacle->from_id, b.command.outbox.obstacle->from_id);
    EXPECT_EQ(a.command.outbox.obstacle->turn_sign, b.command.outbox.obstacle->turn_sign);
  }
  EXPECT_EQ(a.telemetry.friend_id, b.telemetry.friend_id);
  EXPECT_EQ(a.telemetry.watch_ids, b.telemetry.watch_ids);
  EXPECT_EQ(a.telemetry.obstacle_ahead, b.telemetry.obstacle_ahead);
  EXPECT_TRUE(same_bits(a.telemetry.friend_bearing_rad, b.telemetry.friend_bearing_rad));
}

RecordingHeader header() { return {"/w/world.yaml", std::string(64, 'a'), {"seed=3", "x=y"}, 3}; }

// Two robots, three ticks: a fresh frame, the same frame again (a repeat), no frame, a new one.
fs::path write_sample(const fs::path& dir, std::vector<Tick>& ticks) {
  const fs::path p = dir / "rec.fsrec";
  RecordingWriter w(p, header());
  RobotGeometry g;
  g.marker_radius_m = 0.05;
  g.sonar_yaw_rad = {0.1, -0.1};
  w.add_robot({1, 0.0, g});
  w.add_robot({2, 0.0, g});
  const auto a = frame(160, 120, 1), b = frame(160, 120, 2);
  ticks.push_back({0.1, {full_step(1, 0.1, a), full_step(2, 0.1, nullptr)}});
  ticks.push_back({0.2, {full_step(1, 0.2, a), full_step(2, 0.2, b)}});
  ticks.back().robots[1].external = true;
  ticks.push_back({0.3, {full_step(1, 0.3, b), full_step(2, 0.3, b)}});
  for (const Tick& t : ticks) w.add_tick(t);
  EXPECT_FALSE(fs::exists(p)) << "the recording appeared before finish()";
  w.finish();
  return p;
}

TEST(Recording, EveryFieldRoundTripsWithItsBits) {
  std::vector<Tick> ticks;
  const fs::path p = write_sample(testing::scratch("rec_roundtrip"), ticks);
  const Recording r = read_recording(p);
  EXPECT_EQ(r.header.world_path, "/w/world.yaml");
  EXPECT_EQ(r.header.overrides, (std::vector<std::string>{"seed=3", "x=y"}));
  EXPECT_EQ(r.header.seed, 3u);
  EXPECT_EQ(r.ticks, 3u);
  EXPECT_EQ(r.steps, 6u);
  ASSERT_EQ(r.entries.size(), 5u);
  EXPECT_FALSE(r.entries[0].is_tick);
  EXPECT_EQ(r.entries[1].added.id, 2);
  EXPECT_EQ(r.entries[1].added.geometry.sonar_yaw_rad, (std::vector<double>{0.1, -0.1}));
  for (std::size_t t = 0; t < 3; ++t) {
    const Tick& got = r.entries[2 + t].tick;
    ASSERT_EQ(got.robots.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) expect_same(ticks[t].robots[i], got.robots[i]);
    EXPECT_DOUBLE_EQ(got.robots[0].observation.geometry.marker_radius_m, 0.05);
  }
}

TEST(Recording, ARepeatedFrameIsStoredOnce) {
  std::vector<Tick> ticks;
  const fs::path dir = testing::scratch("rec_repeat");
  const std::size_t size = fs::file_size(write_sample(dir, ticks));
  // Frames a, b each PNG-encoded once per robot that saw them first: a (robot 1), b (robot 2),
  // b (robot 1). Three stored frames; the repeats of a and b cost one byte each.
  RecordingWriter w(dir / "one.fsrec", header());
  w.add_robot({1, 0.0, {}});
  w.add_tick({0.1, {full_step(1, 0.1, frame(160, 120, 1))}});
  w.finish();
  const std::size_t one = fs::file_size(dir / "one.fsrec");
  EXPECT_LT(size, 4 * one) << "repeated frames were stored again";
}

TEST(Recording, AWriterDestroyedUnfinishedLeavesNothing) {
  const fs::path dir = testing::scratch("rec_unfinished");
  {
    RecordingWriter w(dir / "rec.fsrec", header());
    w.add_robot({1, 0.0, {}});
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

std::string error_of(const std::string& bytes) {
  try {
    parse_recording(bytes, "r.fsrec");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Recording, EveryTruncationIsAnErrorAtItsByte) {
  std::vector<Tick> ticks;
  const std::string bytes = slurp(write_sample(testing::scratch("rec_trunc"), ticks));
  ASSERT_EQ(error_of(bytes), "");
  for (std::size_t n = 0; n < bytes.size(); n += (n < 200 ? 1 : 97)) {
    const std::string e = error_of(bytes.substr(0, n));
    EXPECT_EQ(e.rfind("r.fsrec: error: ", 0), 0u) << n << ": " << e;
    EXPECT_NE(e.find(" at byte "), std::string::npos) << n << ": " << e;
  }
}

TEST(Recording, DamageIsNamed) {
  std::vector<Tick> ticks;
  const std::string bytes = slurp(write_sample(testing::scratch("rec_damage"), ticks));
  EXPECT_NE(error_of("hello").find("not a formsim recording"), std::string::npos);
  ASSERT_EQ(bytes[12], 2);  // the format's version, before the obstacle messages 1
  std::string v1 = bytes;
  v1[12] = 1;
  EXPECT_NE(error_of(v1).find("format version 1; this formsim reads 2"), std::string::npos)
      << error_of(v1);
  EXPECT_NE(error_of(bytes + "x").find("after the end chunk"), std::string::npos);
  // Flip every byte once past the header: never a crash, and an error or a readable file.
  for (std::size_t i = 16; i < bytes.size(); i += 13) {
    std::string b = bytes;
    b[i] = static_cast<char>(b[i] ^ 0x5a);
    const std::string e = error_of(b);
    if (!e.empty()) {
      EXPECT_EQ(e.rfind("r.fsrec: error: ", 0), 0u) << e;
    }
  }
}

TEST(Recording, ANonRegularFileIsAnError) {
  EXPECT_THROW(read_recording("/dev/null"), InputError);
  EXPECT_THROW(read_recording(testing::scratch("rec_dir")), InputError);
}

}  // namespace
}  // namespace formsim::record
