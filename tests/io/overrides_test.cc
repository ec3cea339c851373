// --set dotted.key=value overrides, applied to the YAML tree before validation.
#include <gtest/gtest.h>

#include <string>

#include "io/world_loader.h"

namespace formsim::io {
namespace {

std::string minimal() {
  return std::string(FORMSIM_SOURCE_DIR) + "/tests/io/data/worlds/minimal.yaml";
}

model::World load_ok(const std::vector<std::string>& overrides) {
  Diagnostics diags;
  auto w = load_world(minimal(), overrides, diags);
  EXPECT_TRUE(w.has_value()) << diags.format_all();
  return w.value_or(model::World{});
}

std::string load_errors(const std::vector<std::string>& overrides) {
  Diagnostics diags;
  const auto w = load_world(minimal(), overrides, diags);
  EXPECT_FALSE(w.has_value());
  return diags.format_all();
}

TEST(Overrides, Number) {
  const auto w = load_ok({"camera.width=320", "camera.hfov_deg=90"});
  EXPECT_EQ(w.camera.width_px, 320);
  EXPECT_NEAR(w.camera.hfov_rad, kPi / 2, 1e-12);
}

// The controller's former inline tunables are keys like the others: degrees in the file,
// radians in the model, defaults untouched when absent, ranges checked.
TEST(Overrides, ControllerTunables) {
  const auto w =
      load_ok({"controller.min_clearance_half_angle_deg=25", "controller.friend_scan_step_m=0.01",
               "controller.lookahead_slowdown=0.5"});
  EXPECT_NEAR(w.controller.min_clearance_half_angle_rad, deg_to_rad(25.0), 1e-15);
  EXPECT_EQ(w.controller.friend_scan_step_m, 0.01);
  EXPECT_EQ(w.controller.lookahead_slowdown, 0.5);
  EXPECT_EQ(w.controller.chase_reverse_turn_rad_s, ControllerDef{}.chase_reverse_turn_rad_s);
  EXPECT_EQ(load_errors({"controller.lookahead_slowdown=2"}),
            "--set controller.lookahead_slowdown=2: error: 'controller.lookahead_slowdown' must be "
            "<= 1, got 2\n");
}

TEST(Overrides, String) {
  EXPECT_EQ(load_ok({"formation.initial=line"}).formation.initial, "line");
  EXPECT_EQ(load_ok({"name=renamed"}).name, "renamed");
}

TEST(Overrides, ReplacesAValueInTheFile) {
  // robots.start.layout is `line` in the file.
  const auto w = load_ok({"robots.start.layout=column"});
  ASSERT_EQ(w.robots.size(), 4u);
  EXPECT_NEAR(w.robots[3].pose_W.x_m, -3 * 0.7, 1e-12);
  EXPECT_EQ(w.robots[3].pose_W.y_m, 0.0);
}

TEST(Overrides, ListElementByIndex) {
  const auto w = load_ok({"robots.ids.0=9"});  // [1, 2, 3, 4] -> [9, 2, 3, 4]
  ASSERT_EQ(w.robots.size(), 4u);
  EXPECT_EQ(w.robots[0].id, 2);
  EXPECT_EQ(w.robots[3].id, 9);
  // Index == length appends.
  EXPECT_EQ(load_ok({"robots.ids.4=5"}).robots.size(), 5u);
}

TEST(Overrides, ListElementOfAnAbsentList) {
  const auto w = load_ok({"lights.directional.0.intensity=0.5"});
  ASSERT_EQ(w.lights.directional.size(), 1u);
  EXPECT_EQ(w.lights.directional[0].intensity, 0.5);
  EXPECT_EQ(w.lights.directional[0].direction_W, model::DirectionalLight{}.direction_W);
}

TEST(Overrides, KeyAbsentFromTheFile) {
  const auto w = load_ok({"physics.step_hz=480", "controller.k_bearing=2"});
  EXPECT_EQ(w.physics.step_hz, 480.0);
  EXPECT_EQ(w.controller.k_bearing, 2.0);
}

TEST(Overrides, FlowListValue) {
  const auto w = load_ok({"floor.size_m=[10, 5]"});
  EXPECT_EQ(w.floor.size_m, Vec2(10, 5));
}

TEST(Overrides, UnknownKey) {
  EXPECT_EQ(load_errors({"camera.widht=3"}),
            "--set camera.widht=3: error: unknown key 'widht' in 'camera' (expected one of: "
            "width, height, hfov_deg, fx_px, fy_px, principal_point_px, rate_hz, near_m, far_m, "
            "ptz, effects, pan_max_deg, pan_speed_max_deg_s)\n");
  EXPECT_EQ(load_errors({"cmaera.width=3"}),
            "--set cmaera.width=3: error: unknown key 'cmaera' at top level (expected one of: "
            "name, physics, duration, floor, lights, obstacles, robot_model, robots, camera, "
            "laser, sonar, odometry, controller, radio, formation, evaluation, events, removal, "
            "perception, oracle, appearance, detector)\n");
}

TEST(Overrides, NotAScalarOfTheSchema) {
  EXPECT_EQ(load_errors({"camera=3"}),
            "--set camera=3: error: expected a map for 'camera', got '3'\n");
  EXPECT_EQ(load_errors({"name.first=x"}),
            "--set name.first=x: error: cannot set 'name.first': 'name' is 'minimal', not a map "
            "or list\n");
  EXPECT_EQ(load_errors({"robots.ids.7=3"}),
            "--set robots.ids.7=3: error: index 7 out of range for 'robots.ids' (4 elements)\n");
  EXPECT_EQ(load_errors({"robots.ids.first=3"}),
            "--set robots.ids.first=3: error: 'robots.ids' is a list: 'first' is not an index\n");
}

TEST(Overrides, BadValue) {
  EXPECT_EQ(load_errors({"camera.width=abc"}),
            "--set camera.width=abc: error: expected an integer for 'camera.width', got 'abc'\n");
  EXPECT_EQ(load_errors({"physics.step_hz="}),
            "--set physics.step_hz=: error: expected a number for 'physics.step_hz', got an "
            "empty value\n");
}

TEST(Overrides, Malformed) {
  EXPECT_EQ(load_errors({"camera.width"}),
            "--set camera.width: error: malformed override (expected dotted.key=value)\n");
  EXPECT_EQ(load_errors({"=3"}),
            "--set =3: error: malformed override (expected dotted.key=value)\n");
  EXPECT_EQ(load_errors({"camera..width=3"}),
            "--set camera..width=3: error: malformed override (expected dotted.key=value)\n");
}

TEST(Overrides, ErrorsOfSeveralOverridesComeFirstInTheirOrder) {
  EXPECT_EQ(load_errors({"camera.width=3", "bogus", "camera.height=5000"}),
            "--set camera.width=3: error: 'camera.width' must be >= 16, got 3\n"
            "--set bogus: error: malformed override (expected dotted.key=value)\n"
            "--set camera.height=5000: error: 'camera.height' must be <= 4096, got 5000\n");
}

std::string data(const std::string& rel) {
  return std::string(FORMSIM_SOURCE_DIR) + "/tests/io/data/" + rel;
}

TEST(Overrides, EventFieldByIndex) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/events.yaml"),
                            {"events.0.at_conductor_travel_m=8", "events.7.remove.3=peripheral:3",
                             "events.5.add.pose.yaw_deg=-90"},
                            diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  EXPECT_EQ(w->events[0].at_conductor_travel_m, 8.0);
  EXPECT_EQ(w->events[0].switch_to, "wedge");
  ASSERT_EQ(w->events[7].remove.size(), 4u);
  EXPECT_EQ(w->events[7].remove[3].kind, model::RemoveTarget::Kind::peripheral);
  EXPECT_EQ(w->events[7].remove[3].value, 3);
  EXPECT_NEAR(w->events[5].add->pose_W.yaw_rad, -kPi / 2, 1e-12);
}

TEST(Overrides, EventsCreatedFromTheCommandLine) {
  // An index equal to the length appends: a new event on a file without events.
  const auto w = load_ok({"events.0.at_time_s=3", "events.0.switch_to=line",
                          "events.1.at_conductor_travel_m=2", "events.1.remove=[1, peripheral:1]",
                          "removal=remove"});
  ASSERT_EQ(w.events.size(), 2u);
  EXPECT_EQ(w.events[0].at_time_s, 3.0);
  EXPECT_EQ(w.events[0].switch_to, "line");
  ASSERT_EQ(w.events[1].remove.size(), 2u);
  EXPECT_EQ(w.events[1].remove[0].value, 1);
  EXPECT_EQ(w.events[1].remove[1].kind, model::RemoveTarget::Kind::peripheral);
  EXPECT_EQ(w.removal, model::RemovalMode::remove);
}

TEST(Overrides, EventErrorsNameTheOverride) {
  EXPECT_EQ(load_errors({"events.0.at_conductor_travel_m=8"}),
            "--set events.0.at_conductor_travel_m=8: error: event 0 has no action (expected one "
            "of: switch_to, remove, add, conductor_speed_m_s, fault)\n");
  EXPECT_EQ(load_errors({"events.0.at_time_s=1", "events.0.remove=7"}),
            "--set events.0.remove=7: error: 'events.0.remove' names robot 7, which is neither a "
            "robot of the world nor added by an earlier event (known ids: 1, 2, 3, 4)\n");
  EXPECT_EQ(load_errors({"removal=vanish"}),
            "--set removal=vanish: error: unknown removal mode 'vanish' (expected one of: "
            "remove, inert)\n");
}

TEST(Overrides, RadioCrossChecksWithDefaults) {
  // The default timeout (1 s) is not longer than one heartbeat period at 0.5 Hz: reported at
  // the heartbeat, since timeout_s is not given.
  EXPECT_EQ(load_errors({"radio.heartbeat_hz=0.5"}),
            "--set radio.heartbeat_hz=0.5: error: 'radio.timeout_s' (1) must be greater than the "
            "heartbeat period (1 / 'radio.heartbeat_hz' = 2 s), else every robot times out "
            "between heartbeats\n");
  EXPECT_EQ(load_ok({"radio.heartbeat_hz=0.5", "radio.timeout_s=2.5"}).radio.timeout_s, 2.5);
  // A slower control rate than the default heartbeat: at controller.rate_hz.
  EXPECT_EQ(load_errors({"controller.rate_hz=4", "camera.rate_hz=4", "laser.rate_hz=4"}),
            "--set controller.rate_hz=4: error: 'radio.heartbeat_hz' (5) must be <= "
            "'controller.rate_hz' (4): messages are sent on control ticks\n");
  // Sensors run on their own schedules: any rate up to one update per physics step.
  EXPECT_EQ(load_ok({"camera.rate_hz=15", "laser.rate_hz=5"}).camera.rate_hz, 15.0);
  EXPECT_EQ(load_errors({"physics.step_hz=240", "camera.rate_hz=480"}),
            "--set camera.rate_hz=480: error: 'camera.rate_hz' (480) must be <= "
            "'physics.step_hz' (240): a sensor updates at most once per physics step\n");
}

TEST(Overrides, FixAnErrorInTheFile) {
  Diagnostics diags;
  const auto w =
      load_world(std::string(FORMSIM_SOURCE_DIR) + "/tests/io/data/worlds/bad/wrong_type.yaml",
                 {"camera.hfov_deg=50"}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  EXPECT_NEAR(w->camera.hfov_rad, deg_to_rad(50), 1e-12);
}

}  // namespace
}  // namespace formsim::io
