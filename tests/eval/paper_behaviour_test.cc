// The paper's behaviours, closed loop with real rendering and blob detection: each shape forms,
// the conductor's death promotes the next middle id and the rest re-form, line -> column
// re-assigns friends and the column forms, wall1 is passed without contact, and 30 % radio loss
// causes no spurious promotion.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

// Every follower of the true chain within tol_frac * d of its spot relative to its friend and
// its friend's bearing within tol_deg of camangle, in the conductor's heading frame.
bool shape_matches(const Trial& t, double d, double tol_frac, double tol_deg, std::string* why) {
  const auto& chain = t.true_chain();
  int conductor = -1;
  for (const auto& s : chain)
    if (s.conductor) conductor = t.robot_index(s.id);
  const double heading = t.physics().robot_pose_W(conductor).yaw_rad;
  bool ok = true;
  std::ostringstream out;
  for (const auto& s : chain) {
    if (s.conductor) continue;
    const Pose2 me = t.physics().robot_pose_W(t.robot_index(s.id));
    const Vec2 rel = Pose2{me.x_m, me.y_m, heading}.to_local(
        t.physics().robot_pose_W(t.robot_index(s.friend_id)).position());
    const Vec2 want = d * Vec2(std::cos(s.camangle_rad), std::sin(s.camangle_rad));
    const double bearing_err =
        rad_to_deg(std::abs(wrap_angle_rad(std::atan2(rel.y(), rel.x()) - s.camangle_rad)));
    if ((rel - want).norm() > tol_frac * d || bearing_err > tol_deg) {
      ok = false;
      out << "robot " << s.id << " -> " << s.friend_id << ": off its spot by "
          << (rel - want).norm() << " m, bearing error " << bearing_err << " deg; ";
    }
  }
  if (why) *why = out.str();
  return ok;
}

class ShapeForms : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

// The paper's own remedy for friends at +-90 deg (its line "would occasionally move in and out
// of formation") is a dead zone around the correct spot; the line is tested with it on, and
// without it below (it forms, but does not hold the final shape reliably).
std::vector<std::string> remedies_for(const std::string& world) {
  if (world.find("line") != std::string::npos) return {"controller.dead_zone=true"};
  return {};
}

TEST(ShapeForms, LineFormsWithoutTheDeadZoneToo) {
  for (std::uint64_t seed : {1u, 2u}) {
    const model::World world = testing::load_project_world("worlds/paper/t1-line-n4.yaml");
    TrialConfig cfg;
    cfg.seed = seed;
    Trial trial(world, cfg, testing::gl_context());
    const io::TrialRecord rec = trial.run();
    EXPECT_TRUE(rec.summary.ft2_m[0].has_value()) << "seed " << seed;
  }
}

TEST_P(ShapeForms, WithVisionWithinTheCourse) {
  const std::string path = std::get<0>(GetParam());
  const model::World world = testing::load_project_world(path, remedies_for(path));
  TrialConfig cfg;
  cfg.seed = static_cast<std::uint64_t>(std::get<1>(GetParam()));
  Trial trial(world, cfg, testing::gl_context());
  // The final relative positions: judged over the last 5 s of the course rather than at one
  // tick, because robots at +-90 deg (the line) move in and out of place by a few cm all along,
  // as the paper reports of them; the shape must hold in most of those ticks.
  const double course_s = world.duration.conductor_travel_m / world.controller.conductor_speed_m_s;
  int final_ticks = 0, matching = 0;
  std::string why;
  while (!trial.done()) {
    trial.tick();
    if (trial.conductor_travel_m() < world.duration.conductor_travel_m - 5.0 * 0.3) continue;
    ++final_ticks;
    if (shape_matches(trial, world.formation.d_desired_m, 0.10, 5.0, &why)) ++matching;
  }
  const io::TrialRecord rec = trial.finish();
  ASSERT_FALSE(trial.failed()) << rec.summary.failure_reason;
  ASSERT_TRUE(rec.summary.ft2_m[0].has_value()) << "never in formation";
  EXPECT_LT(*rec.summary.ft2_m[0], world.duration.conductor_travel_m);
  EXPECT_LT(trial.time_s(), course_s * 1.5) << "the conductor was held up";
  ASSERT_GT(final_ticks, 40);
  EXPECT_GE(matching, final_ticks * 6 / 10)
      << matching << " of the last " << final_ticks << " ticks in shape; last miss: " << why;
  // And at the very end the robots are not far off: within twice the tolerance.
  EXPECT_TRUE(shape_matches(trial, world.formation.d_desired_m, 0.20, 10.0, &why)) << why;
}

INSTANTIATE_TEST_SUITE_P(Paper, ShapeForms,
                         ::testing::Combine(::testing::Values("worlds/paper/t1-line-n4.yaml",
                                                              "worlds/paper/t1-column-n4.yaml",
                                                              "worlds/paper/t1-diamond-n4.yaml",
                                                              "worlds/paper/t1-wedge-n4.yaml",
                                                              "worlds/paper/t2-circle-n6.yaml"),
                                            ::testing::Values(1, 2)),
                         [](const auto& p) {
                           std::string name = std::get<0>(p.param);
                           name = name.substr(name.rfind('/') + 1);
                           name = name.substr(0, name.find('.'));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name + "_seed" + std::to_string(std::get<1>(p.param));
                         });

// Which robots believe they lead, by their own WhatDoIKnow.
std::vector<int> believed_conductors(const Trial& t) {
  std::vector<int> ids;
  for (const auto& r : t.robots())
    if (r.alive && testing::fm_state(r).know.slot.conductor) ids.push_back(r.id);
  return ids;
}

TEST(Robustness, ConductorDeathPromotesNextMiddleIdAndTheRestReform) {
  const model::World world =
      testing::load_project_world("worlds/paper/t3-circle-n6-conductor-out.yaml");
  Trial trial(world, TrialConfig{}, testing::gl_context());
  double removed_s = -1, promoted_s = -1;
  while (!trial.done()) {
    trial.tick();
    if (removed_s < 0 && !trial.robots()[static_cast<std::size_t>(trial.robot_index(4))].alive)
      removed_s = trial.time_s();
    if (removed_s >= 0 && promoted_s < 0 && believed_conductors(trial) == std::vector<int>{3})
      promoted_s = trial.time_s();
  }
  const io::TrialRecord rec = trial.finish();
  ASSERT_GE(removed_s, 0.0) << "the conductor was never removed";
  ASSERT_GE(promoted_s, 0.0) << "robot 3 (the middle of 1, 2, 3, 5, 6) was never promoted";
  EXPECT_LE(promoted_s - removed_s, 2 * world.radio.timeout_s);
  ASSERT_EQ(rec.summary.ft2_m.size(), 2u);
  EXPECT_TRUE(rec.summary.ft2_m[1].has_value()) << "the five did not re-form";
  std::string why;
  EXPECT_TRUE(shape_matches(trial, world.formation.d_desired_m, 0.10, 5.0, &why)) << why;
}

TEST(Switching, LineToColumnReassignsFriendsAndTheColumnForms) {
  const model::World world = testing::load_project_world("worlds/paper/t4-line-to-column-n4.yaml");
  Trial trial(world, TrialConfig{}, testing::gl_context());
  bool line_seen = false;
  while (!trial.done()) {
    trial.tick();
    if (trial.formation() == "line" && trial.time_s() > 5.0) {
      // Before the switch: conductor 3, friends 1 -> 2, 2 -> 3, 4 -> 3.
      const auto& r = trial.robots();
      line_seen = testing::fm_state(r[0]).know.slot.friend_id == 2 &&
                  testing::fm_state(r[1]).know.slot.friend_id == 3 && testing::fm_state(r[2]).know.slot.conductor &&
                  testing::fm_state(r[3]).know.slot.friend_id == 3;
    }
  }
  const io::TrialRecord rec = trial.finish();
  EXPECT_TRUE(line_seen);
  // After it: conductor 1 (the lowest id), friends 2 -> 1, 3 -> 2, 4 -> 3.
  const auto& r = trial.robots();
  EXPECT_TRUE(testing::fm_state(r[0]).know.slot.conductor);
  EXPECT_EQ(testing::fm_state(r[1]).know.slot.friend_id, 1);
  EXPECT_EQ(testing::fm_state(r[2]).know.slot.friend_id, 2);
  EXPECT_EQ(testing::fm_state(r[3]).know.slot.friend_id, 3);
  ASSERT_EQ(rec.summary.ft2_m.size(), 2u);
  EXPECT_TRUE(rec.summary.ft2_m[1].has_value()) << "the column never formed";
}

TEST(Events, LateComerJoinsAndConductorSpeedChanges) {
  // A column of ids 1, 2, 3, 9; robot 10 appears behind it at 20 s and must join at the chain's
  // end (it follows 9, the highest id before it); at 30 s the conductor slows to 0.2 m/s.
  const model::World world = testing::load_project_world(
      "worlds/paper/t1-column-n4.yaml",
      {"robots.ids.3=9", "events.0.at_time_s=20", "events.0.add.id=10", "events.0.add.pose.x=-8",
       "events.0.add.pose.y=0", "events.0.add.pose.yaw_deg=0", "events.1.at_time_s=30",
       "events.1.conductor_speed_m_s=0.2", "duration.max_sim_s=60",
       "duration.conductor_travel_m=100"});
  ASSERT_EQ(world.robots.size(), 4u);
  Trial trial(world, TrialConfig{}, testing::gl_context());
  Vec2 conductor_at_40{0, 0};
  while (!trial.done()) {
    trial.tick();
    if (std::abs(trial.time_s() - 40.0) < 1e-6)
      conductor_at_40 = trial.physics().robot_pose_W(0).position();
  }
  const io::TrialRecord rec = trial.finish();
  ASSERT_EQ(rec.summary.events.size(), 2u);
  EXPECT_EQ(rec.summary.events[0].action, "add 10");
  const int late = trial.robot_index(10);
  ASSERT_GE(late, 0);
  EXPECT_EQ(testing::fm_state(trial.robots()[static_cast<std::size_t>(late)]).know.slot.friend_id, 9);
  for (const auto& r : trial.robots()) EXPECT_EQ(testing::fm_state(r).know.n, 5);
  ASSERT_EQ(rec.summary.ft2_m.size(), 2u);
  EXPECT_TRUE(rec.summary.ft2_m[1].has_value()) << "the column of five never formed";
  // 40 s -> 60 s at 0.2 m/s: 4 m (the conductor had 0.3 m/s before).
  const double travelled = (trial.physics().robot_pose_W(0).position() - conductor_at_40).norm();
  EXPECT_NEAR(travelled, 4.0, 0.2);
}

TEST(Obstacles, ColumnPassesWall1WithoutContact) {
  const model::World world = testing::load_project_world("worlds/paper/t5-column-wall1-n4.yaml");
  Trial trial(world, TrialConfig{}, testing::gl_context());
  int rr_at_formed = -1, ro_at_formed = -1;
  const double wall_x = world.obstacles.at(0).pose_W.x_m;
  while (!trial.done()) {
    trial.tick();
    // Count from 4 m on (formed by then, the wall is at 7.5 m): bumps while the robots sort
    // themselves out at the start are not the look-ahead's business.
    if (rr_at_formed < 0 && trial.conductor_travel_m() > 4.0) {
      rr_at_formed = trial.physics().robot_robot_contact_count();
      ro_at_formed = trial.physics().robot_obstacle_contact_count();
    }
  }
  ASSERT_GE(rr_at_formed, 0);
  // The wall was in the way: the conductor's look-ahead sighted it (a phase of its own).
  const io::TrialRecord rec = trial.finish();
  ASSERT_FALSE(rec.summary.events.empty());
  EXPECT_EQ(rec.summary.events[0].action, "conductor sights an obstacle");
  ASSERT_EQ(rec.summary.ft2_m.size(), 2u);
  EXPECT_TRUE(rec.summary.ft2_m[1].has_value()) << "did not re-form after the wall";
  EXPECT_EQ(trial.physics().robot_obstacle_contact_count(), 0);
  EXPECT_EQ(trial.physics().robot_robot_contact_count(), rr_at_formed);
  EXPECT_EQ(ro_at_formed, 0);
  // Everybody got past the wall.
  for (std::size_t i = 0; i < trial.robots().size(); ++i)
    EXPECT_GT(trial.physics().robot_pose_W(static_cast<int>(i)).x_m, wall_x + 1.0);
}

TEST(Radio, ThirtyPercentLossCausesNoSpuriousPromotion) {
  // With a 1 s timeout, 5 lost heartbeats in a row (0.3^5 = 0.24 % per second and pair) would
  // declare a robot dead about twice a minute among 12 pairs; a 2 s timeout (10 in a row) makes
  // that 6e-6. The test checks that loss itself does not disturb N or the election.
  const model::World world =
      testing::load_project_world("worlds/paper/t1-diamond-n4.yaml",
                                  {"radio.loss=0.3", "radio.timeout_s=2.0", "duration.max_sim_s=60",
                                   "duration.conductor_travel_m=100"});
  Trial trial(world, TrialConfig{}, testing::gl_context());
  int bad_ticks = 0;
  while (!trial.done()) {
    trial.tick();
    if (trial.time_s() < 1.0) continue;  // everybody has been heard by then
    for (const auto& r : trial.robots())
      if (testing::fm_state(r).know.n != 4) ++bad_ticks;
    if (believed_conductors(trial) != std::vector<int>{3}) ++bad_ticks;
  }
  const io::TrialRecord rec = trial.finish();
  EXPECT_GE(trial.time_s(), 59.9);
  EXPECT_EQ(bad_ticks, 0);
  EXPECT_GT(rec.summary.radio_lost, rec.summary.radio_delivered / 3);  // the loss was real
}

}  // namespace
}  // namespace formsim::eval
