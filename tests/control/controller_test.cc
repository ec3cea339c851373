#include "control/controller.h"

#include <gtest/gtest.h>

#include "core/diagnostics.h"
#include "io/world_loader.h"
#include "model/robot_model.h"

namespace formsim::control {
namespace {

// The defaults of every section, on the Pioneer 2-DX of models/ (the body geometry has no
// defaults of its own).
ControllerParams pioneer_params() {
  Diagnostics diags;
  const auto robot =
      io::load_robot_model(FORMSIM_SOURCE_DIR "/models/pioneer2dx/pioneer2dx.yaml", diags);
  if (!robot) ADD_FAILURE() << diags.format_all();
  ControllerParams p;
  if (robot) p.body = model::body_geometry(*robot);
  return p;
}

// A camera/laser observation of a friend straight ahead at `range_m` of laser range.
Observation friend_ahead(int friend_id, double laser_range_m, double blob_cx_px) {
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160};
  Blob b;
  b.color_id = friend_id;
  b.cx_px = blob_cx_px;
  b.cy_px = 60;
  b.area_px = 100;
  b.left_px = static_cast<int>(blob_cx_px) - 6;
  b.right_px = static_cast<int>(blob_cx_px) + 6;
  b.top_px = 50;
  b.bottom_px = 70;
  o.blobs = {b};
  o.laser_fov_rad = kPi;
  o.laser_range_max_m = 8.0;
  o.laser_ranges_m.assign(181, 8.0);
  for (int i = 85; i <= 95; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = laser_range_m;
  return o;
}

TEST(Controller, LoneRobotLeadsAndDrivesStraight) {
  const ControllerParams p = pioneer_params();
  ControllerState s = initial_controller_state(p, 7, "line", 0.0);
  Observation o;
  o.t_s = 0.0;
  EXPECT_DOUBLE_EQ(control_step(p, s, o).tspeed_m_s, 0.0);  // still listening for heartbeats
  o.t_s = 1.0;
  const Command c = control_step(p, s, o);
  EXPECT_TRUE(s.know.slot.conductor);
  EXPECT_DOUBLE_EQ(c.tspeed_m_s, p.def.conductor_speed_m_s);
  EXPECT_DOUBLE_EQ(c.rspeed_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(c.pan_target_rad, 0.0);
}

TEST(Controller, LocatesFriendFromLaserAndBlob) {
  const ControllerParams p = pioneer_params();
  // Laser surface hit at 0.5 m straight ahead: friend's box centre is half a length further,
  // the B origin 4 cm ahead of the box centre (the marker axis comes from the float mesh).
  const auto fix = locate_friend(p, friend_ahead(1, 0.5, 80.0), 1);
  ASSERT_TRUE(fix.has_value());
  EXPECT_TRUE(fix->from_laser);
  EXPECT_NEAR(fix->p_B_m.x(), 0.16 + 0.5 + 0.22 + 0.04, 1e-6);
  EXPECT_NEAR(fix->p_B_m.y(), 0.0, 1e-9);
}

TEST(Controller, BlobLeftOfCentreIsPositiveBearing) {
  const ControllerParams p = pioneer_params();
  const auto fix = locate_friend(p, friend_ahead(1, 0.5, 40.0), 1);
  ASSERT_TRUE(fix.has_value());
  EXPECT_GT(fix->p_B_m.y(), 0.0);
}

TEST(Controller, FollowerTooFarSpeedsUpTooCloseBacksOff) {
  const ControllerParams p = pioneer_params();
  ControllerState s;
  s.know.slot = {2, false, 1, 1, 0.0};
  const Command far = control_step(p, s, friend_ahead(1, 1.5, 80.0));
  EXPECT_GT(far.tspeed_m_s, 0.3);
  EXPECT_NEAR(far.rspeed_rad_s, 0.0, 1e-6);
  ASSERT_EQ(far.watch_ids.size(), 1u);
  EXPECT_EQ(far.watch_ids[0], 1);
  ControllerState s2;
  s2.know.slot = s.know.slot;
  const Command close = control_step(p, s2, friend_ahead(1, 0.1, 80.0));
  EXPECT_LE(close.tspeed_m_s, 0.0);
}

TEST(Controller, SearchesByPanningWhenFriendUnseen) {
  const ControllerParams p = pioneer_params();
  ControllerState s;
  s.know.slot = {2, false, 1, 1, deg_to_rad(45)};
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160};
  const Command c = control_step(p, s, o);
  EXPECT_DOUBLE_EQ(c.tspeed_m_s, 0.0);
  EXPECT_NEAR(c.pan_target_rad, p.ptz.pan_max_rad, 1e-12);  // toward the camangle side first
  o.pan_rad = p.ptz.pan_max_rad;
  const Command c2 = control_step(p, s, o);
  EXPECT_NEAR(c2.pan_target_rad, -p.ptz.pan_max_rad, 1e-12);  // then sweeps back
}

// A friend tracked 2 m ahead, unseen for 1 s, with an occluder 1 m ahead on the line of sight
// (from 5 deg right to 10 deg left): the follower heads past the occluder's nearer edge, the
// right one (sideways, driving), with the camera on the friend's estimate, rather than pressing
// on toward its spot behind the occluder.
TEST(Controller, RegainsTheLineOfSightRoundAnOccluder) {
  ControllerParams p = pioneer_params();
  p.regain.enabled = true;
  ControllerState s;
  s.know.slot = {2, false, 1, 1, 0.0};
  s.know.n = 2;
  s.track.valid = true;
  s.track.p_odom_m = Vec2(2.0, 0.0);
  s.track.last_seen_odom_m = Vec2(2.0, 0.0);
  s.track.last_seen_s = s.track.last_update_s = 0.0;
  Observation o = friend_ahead(1, 1.0, 80.0);
  o.blobs.clear();  // hidden
  for (int i = 85; i <= 100; ++i) o.laser_ranges_m[static_cast<std::size_t>(i)] = 1.0;
  o.t_s = 1.0;
  const Command c = control_step(p, s, o);
  EXPECT_GT(c.tspeed_m_s, 0.0);
  EXPECT_LT(c.rspeed_rad_s, 0.0);                       // toward the right edge
  EXPECT_NEAR(c.pan_target_rad, 0.0, deg_to_rad(5.0));  // the camera stays on the estimate
  EXPECT_EQ(s.regain_side, -1.0);

  // The same without the regain: the follower goes on for its spot behind the occluder.
  p.regain.enabled = false;
  ControllerState s2 = s;
  s2.regain_side = 0.0;
  control_step(p, s2, o);
  EXPECT_EQ(s2.regain_side, 0.0);
}

// A friend never seen: the search turns in place at most turn_max_s, then drives on along the
// heading it began with (no turning in place for long).
TEST(Controller, SearchTurnsInPlaceOnlyForAWhile) {
  ControllerParams p = pioneer_params();
  p.regain.enabled = true;
  ControllerState s;
  s.know.slot = {2, false, 1, 1, 0.0};
  s.know.n = 2;
  Observation o;
  o.camera_fresh = true;
  o.camera = {177.0, 80.0, 160};
  o.laser_fov_rad = kPi;
  o.laser_range_max_m = 8.0;
  o.laser_ranges_m.assign(181, 8.0);
  s.search_sweeps = 1;  // a fruitless sweep done
  o.t_s = 10.0;
  Command c = control_step(p, s, o);
  EXPECT_EQ(c.tspeed_m_s, 0.0);
  EXPECT_NE(c.rspeed_rad_s, 0.0);  // turning in place, for now
  o.t_s = 10.0 + p.regain.turn_max_s + 0.1;
  o.odometry.yaw_rad = 0.1;  // nearly back on the heading the search began with
  c = control_step(p, s, o);
  EXPECT_GT(c.tspeed_m_s, 0.0);  // driving on
  EXPECT_TRUE(s.search_translating);
}

}  // namespace
}  // namespace formsim::control
