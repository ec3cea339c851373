// Scheduled faults act closed loop, through the robots' sensors and actuators only: on
// worlds/follow-n2.yaml (robot 1 conducts, robot 2 follows) each fault is scheduled by an
// override, and what the follower's camera, laser, pan encoder, wheels and inbox deliver is
// watched tick by tick through eval::Trial, before, during and after the fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "eval/faults.h"
#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

constexpr double kStart_s = 6.0;
constexpr double kDuration_s = 3.0;
constexpr double kEps_s = 1e-6;

model::World world_with(const std::string& fault, double max_sim_s = 13.0,
                        double start_s = kStart_s) {
  return testing::load_project_world(
      "worlds/follow-n2.yaml",
      {"events.0.at_time_s=" + std::to_string(start_s), "events.0.fault=" + fault,
       "duration.max_sim_s=" + std::to_string(max_sim_s)});
}

std::string timed(const std::string& kind, const std::string& extra = "robots: [2]") {
  return "{kind: " + kind + ", " + extra + ", duration_s: " + std::to_string(kDuration_s) + "}";
}

bool during(double t_s, double start_s = kStart_s) {
  return t_s >= start_s - kEps_s && t_s < start_s + kDuration_s - kEps_s;
}

TEST(FaultsUnit, PartitionGroupsAndTheRest) {
  Faults f;
  model::FaultSpec p;
  p.kind = model::FaultKind::radio_partition;
  p.duration_s = 2.0;
  p.groups = {{1, 2}, {3}};
  f.start(0, p, 1.0);
  EXPECT_FALSE(f.radio_blocked(1, 2));
  EXPECT_TRUE(f.radio_blocked(1, 3));
  EXPECT_TRUE(f.radio_blocked(3, 4));  // 4 is of the unnamed rest
  EXPECT_FALSE(f.radio_blocked(4, 5));
  EXPECT_TRUE(f.take_ended(2.5).empty());
  EXPECT_EQ(f.take_ended(3.0).size(), 1u);
  EXPECT_FALSE(f.radio_blocked(1, 3));

  model::FaultSpec jam;
  jam.kind = model::FaultKind::radio_jamming;
  jam.robots = {2};
  f.start(1, jam, 0.0);  // for good
  EXPECT_TRUE(f.radio_blocked(1, 2));
  EXPECT_FALSE(f.radio_blocked(2, 1));
  EXPECT_TRUE(f.take_ended(1e9).empty());
}

TEST(Faults, CameraBlackoutDeliversBlackFramesAndDetectionsVanish) {
  const model::World world = world_with(timed("camera_blackout"));
  Trial trial(world, {}, testing::gl_context());
  const int k = trial.robot_index(2);
  int black_frames = 0, lit_frames_during = 0;
  while (!trial.done()) {
    trial.begin_tick();
    const auto& frame = trial.robots()[static_cast<std::size_t>(k)].camera_frame;
    if (frame && during(trial.time_s())) {
      bool black = true;
      for (std::size_t p = 0; p < frame->pixels.size(); p += 4)
        black = black && frame->pixels[p] == 0 && frame->pixels[p + 1] == 0 &&
                frame->pixels[p + 2] == 0;
      ++(black ? black_frames : lit_frames_during);
    }
    trial.end_tick();
  }
  const io::TrialRecord rec = trial.finish();
  EXPECT_GE(black_frames, 29);
  EXPECT_EQ(lit_frames_during, 0);
  int seen_before = 0, seen_during = 0, rows_during = 0, seen_after = 0;
  for (const auto& row : rec.perception) {
    if (row.id != 2) continue;
    if (row.t_s < kStart_s - kEps_s && row.t_s >= kStart_s - 2.0) seen_before += row.seen_vision;
    if (during(row.t_s)) {
      ++rows_during;
      seen_during += row.seen_vision + row.seen_oracle;
    }
    if (row.t_s >= kStart_s + kDuration_s + 1.0) seen_after += row.seen_vision;
  }
  EXPECT_GT(seen_before, 15);
  EXPECT_GT(rows_during, 20);
  EXPECT_EQ(seen_during, 0);
  EXPECT_GT(seen_after, 10) << "the follower finds its friend again";
  // The summary lists the fault's start and its end.
  std::vector<std::string> actions;
  for (const auto& e : rec.summary.events) actions.push_back(e.action);
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0], "fault camera_blackout robots 2 for 3 s");
  EXPECT_EQ(actions[1], "fault ends camera_blackout robots 2");
  EXPECT_NEAR(rec.summary.events[1].t_s, kStart_s + kDuration_s, 1e-9);
}

TEST(Faults, FrozenFrameRedeliversTheLastFrame) {
  const model::World world = world_with(timed("frozen_frame"));
  Trial trial(world, {}, testing::gl_context());
  const int k = trial.robot_index(2);
  std::vector<std::uint8_t> last, frozen;
  int same_during = 0, differs_during = 0, changes_outside = 0, frames_outside = 0;
  while (!trial.done()) {
    trial.begin_tick();
    const double t = trial.time_s();
    const auto& frame = trial.robots()[static_cast<std::size_t>(k)].camera_frame;
    if (frame) {
      if (during(t)) {
        if (frozen.empty()) frozen = last;  // the frame before the fault
        ++(frame->pixels == frozen ? same_during : differs_during);
      } else if (!last.empty()) {
        ++frames_outside;
        changes_outside += frame->pixels != last;
      }
      last = frame->pixels;
    }
    trial.end_tick();
  }
  EXPECT_GE(same_during, 29);
  EXPECT_EQ(differs_during, 0);
  EXPECT_GT(changes_outside, frames_outside * 9 / 10) << "a moving camera's frames change";
}

TEST(Faults, LaserFailureReadsMaxRange) {
  const model::World world = world_with(timed("laser_failure"));
  Trial trial(world, {}, testing::gl_context());
  const int k = trial.robot_index(2);
  const double max_m = world.laser.range_m;
  int all_max_during = 0, returns_during = 0, returns_outside = 0;
  while (!trial.done()) {
    trial.begin_tick();
    const auto& ranges = trial.robots()[static_cast<std::size_t>(k)].laser_ranges_m;
    ASSERT_EQ(ranges.size(), static_cast<std::size_t>(world.laser.beams));
    const bool any_return =
        std::any_of(ranges.begin(), ranges.end(), [&](double r) { return r < max_m; });
    if (during(trial.time_s()))
      ++(any_return ? returns_during : all_max_during);
    else
      returns_outside += any_return;  // the conductor ahead is in view
    trial.end_tick();
  }
  EXPECT_GE(all_max_during, 29);
  EXPECT_EQ(returns_during, 0);
  EXPECT_GT(returns_outside, 50);
}

// While the follower still searches for its friend (its head sweeps; the friend is found and
// centred only after the fault).
TEST(Faults, PanStuckHoldsTheHeadWhileCommandedElsewhere) {
  constexpr double kPanStart_s = 1.0;
  const model::World world = world_with(timed("pan_stuck"), 8.0, kPanStart_s);
  Trial trial(world, {}, testing::gl_context());
  const int k = trial.robot_index(2);
  std::vector<double> encoder_during;
  int commanded_elsewhere = 0;
  double pan_after_min = 1e9, pan_after_max = -1e9;
  while (!trial.done()) {
    trial.begin_tick();
    const double t = trial.time_s();
    const double encoder = trial.physics().pan_encoder_rad(k);
    const auto& cmd = trial.robots()[static_cast<std::size_t>(k)].command;
    if (during(t, kPanStart_s)) {
      encoder_during.push_back(encoder);
      if (!cmd.pan_rate_rad_s && std::abs(cmd.pan_target_rad - encoder) > deg_to_rad(1.0))
        ++commanded_elsewhere;
    } else if (t > kPanStart_s + kDuration_s) {
      pan_after_min = std::min(pan_after_min, encoder);
      pan_after_max = std::max(pan_after_max, encoder);
    }
    trial.end_tick();
  }
  ASSERT_GE(encoder_during.size(), 29u);
  for (double e : encoder_during) EXPECT_EQ(e, encoder_during.front());
  EXPECT_GT(commanded_elsewhere, 5);
  EXPECT_GT(pan_after_max - pan_after_min, deg_to_rad(1.0)) << "the head moves again after";
}

// The conductor drives straight ahead; with one motor dead only the other wheel drives and the
// robot no longer tracks straight (its heading control, steering against the turn, spins it
// about the free wheel), for good.
TEST(Faults, MotorFailureTurnsTheRobot) {
  auto yaw_change = [](const model::World& world) {
    Trial trial(world, {}, testing::gl_context());
    const int k = trial.robot_index(1);
    double turned = 0.0, last = 0.0;
    while (!trial.done()) {
      trial.tick();
      const double yaw = trial.physics().robot_pose_W(k).yaw_rad;
      if (trial.time_s() <= kStart_s + kEps_s) {
        last = yaw;
        turned = 0.0;
      } else {
        turned += wrap_angle_rad(yaw - last);
        last = yaw;
      }
    }
    return turned;
  };
  const double healthy = yaw_change(world_with(timed("camera_blackout", "robots: [1]"), 10.0));
  const double failed =
      yaw_change(world_with("{kind: motor_failure, robots: [1], wheel: left}", 10.0));
  EXPECT_LT(std::abs(healthy), deg_to_rad(5.0));
  EXPECT_GT(std::abs(failed), deg_to_rad(20.0));
  const double right =
      yaw_change(world_with("{kind: motor_failure, robots: [1], wheel: right}", 10.0));
  EXPECT_GT(std::abs(right), deg_to_rad(20.0));
  EXPECT_LT(failed * right, 0.0) << "the two wheels' failures turn it opposite ways";
}

// Heartbeats heard by each robot at the control point, before, during and after the fault.
struct Heard {
  int during = 0, outside = 0;
};
std::vector<Heard> heartbeats_heard(const model::World& world, long* delivered) {
  Trial trial(world, {}, testing::gl_context());
  std::vector<Heard> heard(2);
  while (!trial.done()) {
    trial.begin_tick();
    const bool in_fault = during(trial.time_s());
    for (std::size_t i = 0; i < 2; ++i) {
      const int n = static_cast<int>(trial.observations()[i].inbox.heartbeats.size());
      (in_fault ? heard[i].during : heard[i].outside) += n;
    }
    trial.end_tick();
  }
  *delivered = trial.finish().summary.radio_delivered;
  return heard;
}

TEST(Faults, RadioJammingDeliversNothing) {
  long base = 0, jammed = 0;
  heartbeats_heard(world_with(timed("camera_blackout", "robots: [1]")), &base);
  const auto heard =
      heartbeats_heard(world_with(timed("radio_jamming", "robots: [1, 2]")), &jammed);
  for (const Heard& h : heard) {
    EXPECT_EQ(h.during, 0);
    EXPECT_GT(h.outside, 30);
  }
  // 3 s of 5 Hz heartbeats each way (and the conductor's 2 Hz messages) do not arrive.
  EXPECT_LE(jammed, base - 30);
}

TEST(Faults, RadioPartitionSeparatesTheGroups) {
  // Robot 1 alone; robot 2 is the unnamed rest.
  long delivered = 0;
  const auto heard =
      heartbeats_heard(world_with(timed("radio_partition", "groups: [[1]]")), &delivered);
  for (const Heard& h : heard) {
    EXPECT_EQ(h.during, 0);
    EXPECT_GT(h.outside, 30);
  }
}

// The summary counts what the faults kept from arriving (summary.json's radio.blocked).
TEST(Faults, BlockedReceptionsAreCounted) {
  auto blocked = [](const std::string& fault) {
    const model::World world = world_with(fault);  // the trial keeps a reference
    Trial trial(world, {}, testing::gl_context());
    return trial.run().summary.radio_blocked;
  };
  EXPECT_EQ(blocked(timed("camera_blackout", "robots: [1]")), 0);
  // 3 s of 5 Hz heartbeats each way at least.
  EXPECT_GE(blocked(timed("radio_jamming", "robots: [1, 2]")), 30);
  EXPECT_GE(blocked(timed("radio_partition", "groups: [[1]]")), 30);
}

TEST(Faults, SameWorldAndSeedSameRecords) {
  const model::World world = world_with(timed("radio_jamming", "robots: [2]"));
  auto run = [&] {
    Trial trial(world, {}, testing::gl_context());
    return trial.run();
  };
  const io::TrialRecord a = run(), b = run();
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    EXPECT_EQ(a.trajectory[i].x_m, b.trajectory[i].x_m);
    EXPECT_EQ(a.trajectory[i].yaw_rad, b.trajectory[i].yaw_rad);
  }
  EXPECT_EQ(a.summary.state_sha256, b.summary.state_sha256);
}

}  // namespace
}  // namespace formsim::eval
