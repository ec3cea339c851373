#include "io/world_loader.h"
#include "io/world_test_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace formsim::io {
namespace {

constexpr double kTol = 1e-12;

TEST(WorldLoader, FullWorldLandsInTheModel) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/full.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  EXPECT_TRUE(diags.ok());

  EXPECT_EQ(w->name, "full-test");
  EXPECT_EQ(w->source_path, data("worlds/full.yaml"));
  EXPECT_EQ(w->physics.step_hz, 480.0);
  EXPECT_EQ(w->physics.solver_iterations, 20);
  EXPECT_EQ(w->duration.conductor_travel_m, 12.5);
  EXPECT_EQ(w->duration.max_sim_s, 90.0);
  EXPECT_EQ(w->floor.size_m, Vec2(30, 10));
  EXPECT_EQ(w->floor.albedo, Vec3(0.5, 0.4, 0.3));

  EXPECT_EQ(w->lights.ambient.color, Vec3(0.9, 0.9, 1.0));
  EXPECT_EQ(w->lights.ambient.intensity, 0.25);
  ASSERT_EQ(w->lights.directional.size(), 2u);
  EXPECT_EQ(w->lights.directional[0].direction_W, Vec3(-0.3, 0.2, -1.0));
  EXPECT_EQ(w->lights.directional[0].color, Vec3(1, 0.97, 0.9));
  EXPECT_EQ(w->lights.directional[0].intensity, 0.8);
  EXPECT_TRUE(w->lights.directional[0].shadows);
  EXPECT_EQ(w->lights.directional[1].direction_W, Vec3(0, 0, -1));
  EXPECT_EQ(w->lights.directional[1].intensity, 0.2);
  EXPECT_EQ(w->lights.directional[1].color, model::DirectionalLight{}.color);  // default
  EXPECT_FALSE(w->lights.directional[1].shadows);

  ASSERT_EQ(w->obstacles.size(), 3u);
  const auto& box = w->obstacles[0];
  EXPECT_EQ(box.shape, model::ObstacleShape::box);
  EXPECT_EQ(box.box_size_m, Vec3(2, 1, 0.5));
  EXPECT_EQ(box.pose_W.x_m, 3.0);
  EXPECT_EQ(box.pose_W.y_m, -1.0);
  EXPECT_NEAR(box.pose_W.yaw_rad, kPi / 2, kTol);
  EXPECT_EQ(box.albedo, Vec3(0.2, 0.3, 0.4));
  const auto& cyl = w->obstacles[1];
  EXPECT_EQ(cyl.shape, model::ObstacleShape::cylinder);
  EXPECT_EQ(cyl.cylinder_radius_m, 0.3);
  EXPECT_EQ(cyl.cylinder_height_m, 1.2);
  EXPECT_EQ(cyl.pose_W.x_m, -2.0);
  EXPECT_EQ(cyl.pose_W.yaw_rad, 0.0);
  EXPECT_EQ(cyl.albedo, model::Obstacle{}.albedo);
  const auto& mesh = w->obstacles[2];
  EXPECT_EQ(mesh.shape, model::ObstacleShape::mesh);
  EXPECT_EQ(mesh.mesh_path, data("meshes/crate.obj"));
  EXPECT_EQ(mesh.mesh.triangle_count(), 12u);
  EXPECT_NEAR(mesh.pose_W.yaw_rad, -kPi / 4, kTol);

  EXPECT_EQ(w->robot.name, "test_bot");
  EXPECT_EQ(w->robot.source_path, data("robot/test_robot.yaml"));

  // Line layout: sorted ids from +y to -y, centred on origin.y, all at origin.x.
  ASSERT_EQ(w->robots.size(), 3u);
  const double ys[] = {0.5 + 0.8, 0.5, 0.5 - 0.8};
  for (int i = 0; i < 3; ++i) {
    const auto& r = w->robots[i];
    EXPECT_EQ(r.id, i + 1);
    EXPECT_NEAR(r.pose_W.x_m, 1.0, kTol);
    EXPECT_NEAR(r.pose_W.y_m, ys[i], kTol);
    EXPECT_NEAR(r.pose_W.yaw_rad, kPi / 2, kTol);
    ASSERT_TRUE(r.yaw_random_half_range_rad.has_value());
    EXPECT_NEAR(*r.yaw_random_half_range_rad, kPi / 6, kTol);
  }

  EXPECT_EQ(w->camera.width_px, 320);
  EXPECT_EQ(w->camera.height_px, 240);
  EXPECT_NEAR(w->camera.hfov_rad, kPi / 3, kTol);
  EXPECT_EQ(w->camera.rate_hz, 20.0);
  EXPECT_NEAR(w->camera.ptz.pan_max_rad, kPi / 2, kTol);
  EXPECT_NEAR(w->camera.ptz.pan_speed_max_rad_s, kPi / 4, kTol);
  EXPECT_EQ(w->camera.near_m, 0.1);
  EXPECT_EQ(w->camera.far_m, 25.0);

  EXPECT_NEAR(w->laser.fov_rad, 1.5 * kPi, kTol);
  EXPECT_EQ(w->laser.beams, 271);
  EXPECT_EQ(w->laser.range_m, 10.0);
  EXPECT_EQ(w->laser.rate_hz, 20.0);

  const auto& c = w->controller;
  EXPECT_EQ(c.rate_hz, 20.0);
  EXPECT_EQ(c.conductor_speed_m_s, 0.25);
  EXPECT_EQ(c.follower_speed_max_m_s, 0.5);
  EXPECT_NEAR(c.rspeed_max_rad_s, kPi / 2, kTol);
  EXPECT_EQ(c.k_bearing, 1.2);
  EXPECT_EQ(c.k_distance, 0.8);

  EXPECT_EQ(w->formation.initial, "zigzag");
  EXPECT_EQ(w->formation.d_desired_m, 0.9);
  ASSERT_EQ(w->formation.custom.size(), 2u);
  EXPECT_EQ(w->formation.custom[0].name, "zigzag");
  EXPECT_FALSE(w->formation.custom[0].centred);
  EXPECT_TRUE(w->formation.custom[0].left_camangle_rad.empty());
  ASSERT_EQ(w->formation.custom[0].right_camangle_rad.size(), 2u);
  EXPECT_NEAR(w->formation.custom[0].right_camangle_rad[0], kPi / 6, kTol);
  EXPECT_NEAR(w->formation.custom[0].right_camangle_rad[1], -kPi / 6, kTol);
  EXPECT_EQ(w->formation.custom[1].name, "arrow");
  EXPECT_TRUE(w->formation.custom[1].centred);
  ASSERT_EQ(w->formation.custom[1].left_camangle_rad.size(), 1u);
  EXPECT_NEAR(w->formation.custom[1].left_camangle_rad[0], -kPi / 4, kTol);
  EXPECT_NEAR(w->formation.custom[1].right_camangle_rad[1], kPi / 3, kTol);

  EXPECT_EQ(w->evaluation.eps_d1_frac, 0.2);
  EXPECT_EQ(w->evaluation.eps_d2_frac, 0.15);
  EXPECT_NEAR(w->evaluation.eps_a_rad, deg_to_rad(5.0), kTol);
  EXPECT_EQ(w->perception, model::Perception::vision);

  // Look-ahead, sonar and dead-zone parameters of the controller.
  EXPECT_EQ(c.aheadbuffer_high_factor, 0.8);
  EXPECT_EQ(c.lookahead_horizon_s, 1.5);
  EXPECT_EQ(c.k_avoid, 0.9);
  EXPECT_EQ(c.out_of_place_long_s, 4.0);
  EXPECT_EQ(c.sonar_stop_m, 0.3);
  EXPECT_EQ(c.turn_clearance_margin_m, 0.05);
  EXPECT_EQ(c.chase_commit_s, 1.5);
  EXPECT_EQ(c.heading_return_gain, 0.7);
  EXPECT_TRUE(c.dead_zone);
  EXPECT_EQ(c.dead_zone_m, 0.08);
  // The line-of-sight regain: the keys given, the rest RegainDef's.
  EXPECT_TRUE(c.regain.enabled);
  EXPECT_NEAR(c.regain.window_rad, deg_to_rad(6.0), kTol);
  EXPECT_EQ(c.regain.turn_max_s, 3.0);
  EXPECT_EQ(c.regain.after_s, RegainDef{}.after_s);

  EXPECT_EQ(w->radio.heartbeat_hz, 4.0);
  EXPECT_EQ(w->radio.conductor_msg_hz, 1.0);
  EXPECT_EQ(w->radio.loss, 0.1);
  EXPECT_EQ(w->radio.latency_s, 0.05);
  EXPECT_EQ(w->radio.range_m, 6.0);
  EXPECT_EQ(w->radio.timeout_s, 1.5);
  EXPECT_TRUE(w->radio.obstacle_broadcast);

  ASSERT_EQ(w->events.size(), 2u);
  EXPECT_EQ(w->events[0].at_conductor_travel_m, 3.0);
  EXPECT_EQ(w->events[0].switch_to, "arrow");
  EXPECT_EQ(w->events[1].at_time_s, 20.0);
  ASSERT_EQ(w->events[1].remove.size(), 1u);
  EXPECT_EQ(w->events[1].remove[0].kind, model::RemoveTarget::Kind::id);
  EXPECT_EQ(w->events[1].remove[0].value, 2);
  EXPECT_EQ(w->removal, model::RemovalMode::remove);
}

TEST(WorldLoader, MinimalWorldTakesTheDefaults) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/minimal.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  const model::World def;
  EXPECT_EQ(w->physics.step_hz, def.physics.step_hz);
  EXPECT_EQ(w->camera.width_px, def.camera.width_px);
  EXPECT_EQ(w->camera.hfov_rad, def.camera.hfov_rad);
  EXPECT_EQ(w->controller.k_bearing, def.controller.k_bearing);
  EXPECT_EQ(w->formation.initial, def.formation.initial);
  EXPECT_EQ(w->evaluation.eps_a_rad, def.evaluation.eps_a_rad);
  const ControllerDef& c = w->controller;
  EXPECT_EQ(c.aheadbuffer_high_factor, def.controller.aheadbuffer_high_factor);
  EXPECT_EQ(c.lookahead_horizon_s, def.controller.lookahead_horizon_s);
  EXPECT_EQ(c.k_avoid, def.controller.k_avoid);
  EXPECT_EQ(c.out_of_place_long_s, def.controller.out_of_place_long_s);
  EXPECT_EQ(c.sonar_stop_m, def.controller.sonar_stop_m);
  EXPECT_EQ(c.heading_return_gain, def.controller.heading_return_gain);
  EXPECT_EQ(c.dead_zone, def.controller.dead_zone);
  EXPECT_EQ(c.dead_zone_m, def.controller.dead_zone_m);
  EXPECT_FALSE(c.regain.enabled);
  EXPECT_EQ(w->radio.heartbeat_hz, def.radio.heartbeat_hz);
  EXPECT_EQ(w->radio.conductor_msg_hz, def.radio.conductor_msg_hz);
  EXPECT_EQ(w->radio.loss, def.radio.loss);
  EXPECT_EQ(w->radio.latency_s, def.radio.latency_s);
  EXPECT_EQ(w->radio.range_m, def.radio.range_m);
  EXPECT_EQ(w->radio.timeout_s, def.radio.timeout_s);
  EXPECT_FALSE(w->radio.obstacle_broadcast);
  EXPECT_TRUE(w->events.empty());
  EXPECT_EQ(w->removal, def.removal);
  EXPECT_TRUE(w->obstacles.empty());
  ASSERT_EQ(w->lights.directional.size(), 1u);  // absent -> one default light
  EXPECT_EQ(w->lights.directional[0].direction_W, model::DirectionalLight{}.direction_W);
  // Default spacing 0.7, centred on y = 0, heading 0, fixed.
  ASSERT_EQ(w->robots.size(), 4u);
  const double ys[] = {1.05, 0.35, -0.35, -1.05};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(w->robots[i].id, i + 1);
    EXPECT_NEAR(w->robots[i].pose_W.x_m, 0.0, kTol);
    EXPECT_NEAR(w->robots[i].pose_W.y_m, ys[i], kTol);
    EXPECT_EQ(w->robots[i].pose_W.yaw_rad, 0.0);
    EXPECT_FALSE(w->robots[i].yaw_random_half_range_rad.has_value());
  }
}

// A robot-sized box follows the robot model, also one that an override picks; its height stays.
TEST(WorldLoader, RobotSizedBoxFollowsTheRobotModel) {
  const std::vector<std::string> box = {"obstacles.0.box.size_m=[2, 3, 0.5]",
                                        "obstacles.0.box.footprint_robot_sizes=[1, 0.5]",
                                        "obstacles.1.box.size_m=[2, 3, 0.5]"};
  Diagnostics diags;
  const auto test_bot = load_world(data("worlds/minimal.yaml"), box, diags);
  ASSERT_TRUE(test_bot.has_value()) << diags.format_all();
  EXPECT_EQ(test_bot->obstacles[0].box_size_m, Vec3(0.40, 0.20, 0.5));  // robot-size 0.40 m
  EXPECT_EQ(test_bot->obstacles[1].box_size_m, Vec3(2, 3, 0.5));        // not robot-sized
  auto with_paper = box;
  with_paper.push_back("robot_model=" + std::string(FORMSIM_SOURCE_DIR) +
                       "/models/paper-25cm/paper-25cm.yaml");
  const auto paper = load_world(data("worlds/minimal.yaml"), with_paper, diags);
  ASSERT_TRUE(paper.has_value()) << diags.format_all();
  EXPECT_EQ(paper->obstacles[0].box_size_m, Vec3(0.25, 0.125, 0.5));
  EXPECT_EQ(paper->obstacles[1].box_size_m, Vec3(2, 3, 0.5));
  EXPECT_NE(errors_of("worlds/minimal.yaml", {"obstacles.0.box.footprint_robot_sizes=[1, 0]"})
                .find("footprint_robot_sizes"),
            std::string::npos);
}

// The paper's obstacle field is the same 0.4 m boxes for the Pioneer as before they followed the
// robot (so that the Pioneer's runs stay the same), and 10/11 of 0.25 m for the 25 cm robot.
TEST(WorldLoader, PaperObstacleFieldFollowsTheRobot) {
  const std::string world =
      std::string(FORMSIM_SOURCE_DIR) + "/worlds/paper/t5-diamond-obstacles-n4.yaml";
  Diagnostics diags;
  const auto pioneer = load_world(world, {}, diags);
  const auto paper =
      load_world(world, {"robot_model=../../models/paper-25cm/paper-25cm.yaml"}, diags);
  ASSERT_TRUE(pioneer && paper) << diags.format_all();
  ASSERT_EQ(pioneer->obstacles.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(pioneer->obstacles[i].box_size_m, Vec3(0.4, 0.4, 0.5)) << i;
    EXPECT_NEAR(paper->obstacles[i].box_size_m.x(), 0.25 * 10 / 11, 1e-12) << i;
    EXPECT_NEAR(paper->obstacles[i].box_size_m.y(), 0.25 * 10 / 11, 1e-12) << i;
  }
}

TEST(WorldLoader, ColumnLayout) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/column.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  ASSERT_EQ(w->robots.size(), 3u);
  const int ids[] = {2, 4, 7};
  for (int i = 0; i < 3; ++i) {
    const auto& r = w->robots[i];
    EXPECT_EQ(r.id, ids[i]);
    EXPECT_NEAR(r.pose_W.x_m, 2.0 - 1.5 * i, kTol);  // lowest id in front, then along -x
    EXPECT_NEAR(r.pose_W.y_m, -1.0, kTol);
    EXPECT_NEAR(r.pose_W.yaw_rad, -kPi / 6, kTol);
  }
  EXPECT_EQ(w->formation.initial, "column");
}

TEST(WorldLoader, RobotListIsSortedById) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/list.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  EXPECT_TRUE(w->lights.directional.empty());  // an explicit empty list means no light
  ASSERT_EQ(w->robots.size(), 2u);
  EXPECT_EQ(w->robots[0].id, 2);
  EXPECT_EQ(w->robots[0].pose_W.x_m, -1.0);
  EXPECT_EQ(w->robots[0].pose_W.y_m, 0.5);
  ASSERT_TRUE(w->robots[0].yaw_random_half_range_rad.has_value());
  EXPECT_NEAR(*w->robots[0].yaw_random_half_range_rad, kPi / 4, kTol);
  EXPECT_EQ(w->robots[1].id, 5);
  EXPECT_NEAR(w->robots[1].pose_W.yaw_rad, kPi, kTol);
  EXPECT_FALSE(w->robots[1].yaw_random_half_range_rad.has_value());
}

TEST(WorldLoader, EventsEveryTriggerAndAction) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/events.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  using Kind = model::RemoveTarget::Kind;
  const auto& ev = w->events;
  ASSERT_EQ(ev.size(), 10u);
  // Exactly one trigger and one action each.
  for (const auto& e : ev) {
    EXPECT_EQ(int(e.at_conductor_travel_m.has_value()) + int(e.at_time_s.has_value()), 1);
    EXPECT_EQ(int(e.switch_to.has_value()) + int(!e.remove.empty()) + int(e.add.has_value()) +
                  int(e.conductor_speed_m_s.has_value()),
              1);
  }
  EXPECT_EQ(ev[0].at_conductor_travel_m, 2.5);
  EXPECT_EQ(ev[0].switch_to, "wedge");
  EXPECT_EQ(ev[1].at_time_s, 10.0);
  EXPECT_EQ(ev[1].switch_to, "hook");  // a custom formation

  ASSERT_EQ(ev[2].remove.size(), 1u);
  EXPECT_EQ(ev[2].remove[0].kind, Kind::id);
  EXPECT_EQ(ev[2].remove[0].value, 3);
  ASSERT_EQ(ev[3].remove.size(), 1u);
  EXPECT_EQ(ev[3].remove[0].kind, Kind::conductor);
  ASSERT_EQ(ev[4].remove.size(), 1u);
  EXPECT_EQ(ev[4].remove[0].kind, Kind::peripheral);
  EXPECT_EQ(ev[4].remove[0].value, 2);

  ASSERT_TRUE(ev[5].add.has_value());
  EXPECT_EQ(ev[5].at_time_s, 12.5);
  EXPECT_EQ(ev[5].add->id, 9);
  EXPECT_EQ(ev[5].add->pose_W.x_m, -3.0);
  EXPECT_EQ(ev[5].add->pose_W.y_m, 1.5);
  EXPECT_NEAR(ev[5].add->pose_W.yaw_rad, kPi / 2, kTol);
  ASSERT_TRUE(ev[5].add->yaw_random_half_range_rad.has_value());
  EXPECT_NEAR(*ev[5].add->yaw_random_half_range_rad, kPi / 6, kTol);
  ASSERT_TRUE(ev[6].add.has_value());
  EXPECT_EQ(ev[6].add->id, 7);
  EXPECT_EQ(ev[6].add->pose_W.x_m, -4.0);
  EXPECT_EQ(ev[6].add->pose_W.y_m, 0.0);
  EXPECT_FALSE(ev[6].add->yaw_random_half_range_rad.has_value());

  // A list of every kind; 9 was added by an earlier event.
  ASSERT_EQ(ev[7].remove.size(), 4u);
  EXPECT_EQ(ev[7].remove[0].kind, Kind::id);
  EXPECT_EQ(ev[7].remove[0].value, 1);
  EXPECT_EQ(ev[7].remove[1].kind, Kind::conductor);
  EXPECT_EQ(ev[7].remove[2].kind, Kind::peripheral);
  EXPECT_EQ(ev[7].remove[2].value, 1);
  EXPECT_EQ(ev[7].remove[3].kind, Kind::id);
  EXPECT_EQ(ev[7].remove[3].value, 9);

  EXPECT_EQ(ev[8].at_time_s, 0.0);
  EXPECT_EQ(ev[8].conductor_speed_m_s, 0.45);
  EXPECT_EQ(ev[9].at_conductor_travel_m, 0.0);
  EXPECT_EQ(ev[9].conductor_speed_m_s, 0.0);
  EXPECT_EQ(w->removal, model::RemovalMode::inert);
}

TEST(WorldLoaderErrors, UnknownKey) {
  EXPECT_EQ(errors_of("worlds/bad/unknown_key.yaml"),
            data("worlds/bad/unknown_key.yaml") +
                ":6:3: error: unknown key 'widht' in 'camera' (expected one of: width, height, "
                "hfov_deg, fx_px, fy_px, principal_point_px, rate_hz, near_m, far_m, ptz, "
                "effects, pan_max_deg, pan_speed_max_deg_s)\n");
}

TEST(WorldLoaderErrors, WrongType) {
  EXPECT_EQ(errors_of("worlds/bad/wrong_type.yaml"),
            data("worlds/bad/wrong_type.yaml") +
                ":5:13: error: expected a number for 'camera.hfov_deg', got 'abc'\n");
}

TEST(WorldLoaderErrors, OutOfRange) {
  EXPECT_EQ(
      errors_of("worlds/bad/out_of_range.yaml"),
      data("worlds/bad/out_of_range.yaml") + ":4:17: error: 'camera.width' must be >= 16, got 4\n");
}

TEST(WorldLoaderErrors, DuplicateRobotId) {
  EXPECT_EQ(errors_of("worlds/bad/duplicate_id.yaml"),
            data("worlds/bad/duplicate_id.yaml") +
                ":4:18: error: duplicate robot id 2 (first at 4:12)\n");
}

TEST(WorldLoaderErrors, MissingRequiredKeysAreLocatedAtTheParentMap) {
  const std::string f = data("worlds/bad/missing_required.yaml");
  EXPECT_EQ(errors_of("worlds/bad/missing_required.yaml"),
            f + ":2:1: error: missing required key 'robot_model' at top level\n" + f +
                ":4:3: error: missing required key 'start' in 'robots'\n");
}

TEST(WorldLoaderErrors, BadFormationName) {
  EXPECT_EQ(errors_of("worlds/bad/bad_formation.yaml"),
            data("worlds/bad/bad_formation.yaml") +
                ":5:12: error: unknown formation 'triangle' for 'formation.initial' (expected one "
                "of: line, column, diamond, wedge, circle)\n");
}

TEST(WorldLoaderErrors, YamlSyntaxError) {
  EXPECT_EQ(errors_of("worlds/bad/syntax_error.yaml"),
            data("worlds/bad/syntax_error.yaml") +
                ":4:1: error: invalid YAML: end of map flow not found\n");
}

TEST(WorldLoaderErrors, DuplicateKey) {
  EXPECT_EQ(errors_of("worlds/bad/duplicate_key.yaml"),
            data("worlds/bad/duplicate_key.yaml") +
                ":7:3: error: duplicate key 'width' in 'camera' (first at 5:3)\n");
}

TEST(WorldLoaderErrors, AllErrorsInOnePassInFileOrder) {
  const std::string f = data("worlds/bad/many_errors.yaml");
  EXPECT_EQ(errors_of("worlds/bad/many_errors.yaml"),
            f + ":2:20: error: expected a number for 'physics.step_hz', got 'fast'\n" +  //
                f + ":5:12: error: duplicate robot id 1 (first at 5:9)\n" +              //
                f + ":8:10: error: 'camera.width' must be >= 16, got 8\n" +              //
                f +
                ":9:3: error: unknown key 'colour' in 'camera' (expected one of: width, height, "
                "hfov_deg, fx_px, fy_px, principal_point_px, rate_hz, near_m, far_m, ptz, "
                "effects, pan_max_deg, pan_speed_max_deg_s)\n" +
                f +
                ":10:22: error: unknown formation 'blob' for 'formation.initial' (expected one "
                "of: line, column, diamond, wedge, circle)\n" +
                f +
                ":11:13: error: unknown perception 'stage' (expected one of: vision, oracle)\n");
}

TEST(WorldLoaderErrors, RatesMustMatchThePhysicsStep) {
  const std::string f = data("worlds/bad/rates.yaml");
  // Camera and laser rates may differ from the controller's (each sensor has its own schedule).
  EXPECT_EQ(errors_of("worlds/bad/rates.yaml"),
            f + ":6:23: error: 'controller.rate_hz' (7) must divide 'physics.step_hz' (240) into "
                "a whole number of physics steps\n");
}

TEST(WorldLoaderErrors, Obstacles) {
  const std::string f = data("worlds/bad/obstacles.yaml");
  EXPECT_EQ(
      errors_of("worlds/bad/obstacles.yaml"),
      f +
          ":5:5: error: 'obstacles.0' must have exactly one of the keys box, cylinder, mesh, "
          "found 2\n" +
          f +
          ":7:5: error: unknown key 'sphere' in 'obstacles.1' (expected one of: box, "
          "cylinder, mesh)\n" +
          f + ":7:5: error: 'obstacles.1' must have exactly one of the keys box, cylinder, mesh\n" +
          f + ":8:18: error: mesh file 'nothere.obj' not found (resolved to '" +
          data("worlds/bad/nothere.obj") + "')\n");
}

TEST(WorldLoaderErrors, CustomFormations) {
  const std::string f = data("worlds/bad/custom_formation.yaml");
  EXPECT_EQ(
      errors_of("worlds/bad/custom_formation.yaml"),
      f +
          ":7:56: error: 'formation.custom.0.left_camangles_deg' must be empty for a formation "
          "that is not centred\n" +
          f + ":7:84: error: 'formation.custom.0.right_camangles_deg.0' must be < 180, got 200\n" +
          f +
          ":8:7: error: 'formation.custom.1.left_camangles_deg' must list at least one camangle "
          "for a centred formation\n" +
          f + ":8:14: error: duplicate custom formation 'hook' (first at 7:14)\n" + f +
          ":8:41: error: 'formation.custom.1.right_camangles_deg' must list at least one "
          "camangle\n");
}

TEST(WorldLoaderErrors, CustomFormationsMustFoldForward) {
  // formation_def_problem()'s message, located at the entry; a formation named by an event is
  // still known (no follow-on error).
  const std::string f = data("worlds/bad/custom_behind.yaml");
  EXPECT_EQ(errors_of("worlds/bad/custom_behind.yaml"),
            f +
                ":7:7: error: custom formation 'bad': right cadre position 2 looks behind it "
                "(camangle 120.000000 deg; the chain must fold forward, |camangle| <= 90 deg)\n" +
                f +
                ":8:7: error: custom formation 'worse': left cadre position 2 looks behind it "
                "(camangle -95.000000 deg; the chain must fold forward, |camangle| <= 90 deg)\n");
}

TEST(WorldLoaderErrors, ControllerLookAheadSonarAndDeadZone) {
  const std::string f = data("worlds/bad/controller_new.yaml");
  EXPECT_EQ(errors_of("worlds/bad/controller_new.yaml"),
            f + ":5:28: error: 'controller.aheadbuffer_high_factor' must be >= 0, got -1\n" +  //
                f + ":6:24: error: 'controller.lookahead_horizon_s' must be > 0, got 0\n" +    //
                f + ":7:12: error: 'controller.k_avoid' must be >= 0, got -0.1\n" +            //
                f + ":8:24: error: 'controller.out_of_place_long_s' must be > 0, got 0\n" +    //
                f + ":9:17: error: 'controller.sonar_stop_m' must be >= 0, got -1\n" +         //
                f + ":10:24: error: 'controller.heading_return_gain' must be >= 0, got -0.5\n" + f +
                ":11:14: error: expected true or false for 'controller.dead_zone', got 'yes'\n" +
                f + ":12:16: error: 'controller.dead_zone_m' must be >= 0, got -0.01\n" + f +
                ":13:23: error: 'controller.regain.speed_m_s' must be > 0, got 0\n" + f +
                ":13:26: error: unknown key 'turns' in 'controller.regain' (expected one of: "
                "enabled, after_s, occlusion_margin_m, window_deg, speed_m_s, prediction_max_s, "
                "turn_max_s, translate_s)\n");
}

TEST(WorldLoaderErrors, RadioValues) {
  const std::string f = data("worlds/bad/radio.yaml");
  EXPECT_EQ(errors_of("worlds/bad/radio.yaml"),
            f + ":5:17: error: 'radio.heartbeat_hz' must be > 0, got 0\n" +           //
                f + ":6:21: error: 'radio.conductor_msg_hz' must be > 0, got -1\n" +  //
                f + ":7:9: error: 'radio.loss' must be <= 1, got 1.5\n" +             //
                f + ":8:14: error: 'radio.latency_s' must be >= 0, got -0.1\n" +      //
                f + ":9:12: error: 'radio.range_m' must be >= 0, got -1\n" +          //
                f + ":10:14: error: 'radio.timeout_s' must be > 0, got 0\n" +         //
                f +
                ":11:3: error: unknown key 'power_dbm' in 'radio' (expected one of: "
                "heartbeat_hz, conductor_msg_hz, loss, latency_s, range_m, timeout_s, "
                "obstacle_broadcast)\n");
}

TEST(WorldLoaderErrors, RadioCrossChecks) {
  const std::string f = data("worlds/bad/radio_cross.yaml");
  EXPECT_EQ(errors_of("worlds/bad/radio_cross.yaml"),
            f +
                ":5:23: error: 'radio.heartbeat_hz' (20) must be <= 'controller.rate_hz' (10): "
                "messages are sent on control ticks\n" +
                f +
                ":5:45: error: 'radio.conductor_msg_hz' (12) must be <= 'controller.rate_hz' "
                "(10): messages are sent on control ticks\n" +
                f +
                ":5:60: error: 'radio.timeout_s' (0.05) must be greater than the heartbeat period "
                "(1 / 'radio.heartbeat_hz' = 0.05 s), else every robot times out between "
                "heartbeats\n");
}

TEST(WorldLoaderErrors, Events) {
  const std::string f = data("worlds/bad/events.yaml");
  const std::string e = ": error: ";
  EXPECT_EQ(
      errors_of("worlds/bad/events.yaml"),
      // No trigger, two triggers, no action, two actions: at the event map.
      f + ":8:5" + e + "event 0 has no trigger (expected at_conductor_travel_m or at_time_s)\n" +
          f + ":9:5" + e +
          "event 1 has 2 triggers (at_conductor_travel_m, at_time_s); an event has exactly "
          "one\n" +
          f + ":10:5" + e +
          "event 2 has no action (expected one of: switch_to, remove, add, "
          "conductor_speed_m_s, fault)\n" +
          f + ":11:5" + e +
          "event 3 has 2 actions (switch_to, remove); an event has exactly one\n" +
          // Unknown formation (custom names are known).
          f + ":12:31" + e +
          "unknown formation 'triangle' for 'events.4.switch_to' (expected one of: line, column, "
          "diamond, wedge, circle, hook)\n" +
          // Remove of an unknown id.
          f + ":13:28" + e +
          "'events.5.remove' names robot 8, which is neither a robot of the world nor added by "
          "an earlier event (known ids: 1, 2, 3, 4)\n" +
          // Add with the id of a robot of the world, then with that of an earlier add.
          f + ":14:30" + e + "duplicate robot id 2 (first at 3:19)\n" +  //
          f + ":16:30" + e + "duplicate robot id 6 (first at 15:30)\n" +
          // peripheral:0
          f + ":17:29" + e +
          "K in 'peripheral:K' for 'events.9.remove' must be >= 1, got 'peripheral:0'\n" +
          // A list: a wrong kind, a robot added earlier (fine), id 0, bad K, a repeat.
          f + ":18:30" + e +
          "expected a robot id, 'conductor' or 'peripheral:K' for 'events.10.remove.0', got "
          "'leader'\n" +
          f + ":18:41" + e + "'events.10.remove.2' must be a robot id > 0, got 0\n" +  //
          f + ":18:44" + e +
          "expected an integer K in 'peripheral:K' for 'events.10.remove.3', got "
          "'peripheral:x'\n" +
          f + ":18:58" + e + "'events.10.remove.4' repeats '6'\n" +
          // Ranges of a trigger and of conductor_speed_m_s.
          f + ":19:29" + e + "'events.11.at_conductor_travel_m' must be >= 0, got -1\n" +  //
          f + ":19:54" + e + "'events.11.conductor_speed_m_s' must be >= 0, got -0.2\n" +  //
          f + ":20:29" + e + "'events.12.remove' must name at least one robot\n" +         //
          f + ":21:26" + e + "missing required key 'id' in 'events.13.add'\n" +            //
          f + ":21:42" + e +
          "unknown key 'when' in 'events.13' (expected one of: at_conductor_travel_m, "
          "at_time_s, switch_to, remove, add, conductor_speed_m_s, fault)\n" +
          f + ":22:5" + e + "expected a map for 'events.14', got '5'\n" +
          // 10 is added only by a later event.
          f + ":23:29" + e +
          "'events.15.remove' names robot 10, which is neither a robot of the world nor added "
          "by an earlier event (known ids: 1, 2, 3, 4, 6)\n" +
          f + ":25:29" + e +
          "'peripheral:6' for 'events.17.remove' would leave no robot: at most 6 exist (the "
          "world's and those added by earlier events)\n" +
          f + ":26:29" + e +
          "expected a robot id, 'conductor' or 'peripheral:K' for 'events.18.remove', got a "
          "map\n" +
          f + ":27:10" + e + "unknown removal mode 'vanish' (expected one of: remove, inert)\n");
}

TEST(WorldLoaderErrors, RobotsNeedIdsOrAList) {
  EXPECT_EQ(errors_of("worlds/bad/robots_both.yaml"),
            data("worlds/bad/robots_both.yaml") +
                ":4:3: error: 'robots' takes either 'ids' with 'start' or 'list', not both\n");
}

TEST(WorldLoaderErrors, MissingRobotFileAndBadLayout) {
  const std::string f = data("worlds/bad/missing_robot_file.yaml");
  EXPECT_EQ(errors_of("worlds/bad/missing_robot_file.yaml"),
            f + ":2:14: error: robot model file 'no/such/robot.yaml' not found (resolved to '" +
                data("worlds/bad/no/such/robot.yaml") + "')\n" + f +
                ":3:36: error: unknown layout 'chain' for 'robots.start.layout' (expected one "
                "of: line, column)\n");
}

TEST(WorldLoaderErrors, EmptyAndMissingFiles) {
  EXPECT_EQ(
      errors_of("worlds/bad/empty.yaml"),
      data("worlds/bad/empty.yaml") + ": error: expected a map at top level, got an empty value\n");
  EXPECT_EQ(errors_of("worlds/bad/no_such_file.yaml"),
            data("worlds/bad/no_such_file.yaml") +
                ": error: cannot read file: No such file or directory\n");
}

TEST(WorldLoaderErrors, ErrorsInTheRobotFileNameThatFile) {
  // The robot file's own errors are reported against it, after the world file's.
  const std::string robot = data("robot/bad_robot.yaml");
  EXPECT_EQ(
      errors_of("worlds/minimal.yaml", {"robot_model=../robot/bad_robot.yaml", "camera.width=2"}),
      "--set camera.width=2: error: 'camera.width' must be >= 16, got 2\n" + robot +
          ":4:11: error: expected a list of 3 numbers for 'chassis.size_m', got 2 "
          "elements\n" +
          robot + ":5:12: error: expected a number for 'chassis.mass_kg', got 'heavy'\n" + robot +
          ":7:13: error: 'wheels.radius_m' must be >= 0.01, got -0.08\n" + robot +
          ":8:3: error: unknown key 'tyre' in 'wheels' (expected one of: radius_m, "
          "width_m, mass_kg, track_m, friction, max_torque_nm)\n" +
          robot + ":10:21: error: 'limits.max_rspeed_deg_s' must be > 0, got 0\n");
}

TEST(WorldLoader, CameraOpticsPtzEffectsLightsAppearanceAndOracle) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/camera.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  const auto& c = w->camera;
  const Intrinsics k = c.intrinsics();
  EXPECT_EQ(k.fx_px, 200.0);
  EXPECT_EQ(k.fy_px, 190.0);
  EXPECT_EQ(k.cx_px, 81.5);
  EXPECT_EQ(k.cy_px, 58.0);
  EXPECT_NEAR(c.hfov_rad, 2.0 * std::atan(80.0 / 200.0), kTol);  // consistent with fx
  EXPECT_EQ(c.ptz.mode, PtzMode::velocity);
  EXPECT_NEAR(c.ptz.accel_max_rad_s2, deg_to_rad(200), kTol);
  EXPECT_EQ(c.ptz.command_latency_s, 0.05);
  EXPECT_NEAR(c.ptz.encoder_resolution_rad, deg_to_rad(0.1), kTol);
  EXPECT_NEAR(c.ptz.backlash_rad, deg_to_rad(0.5), kTol);
  EXPECT_EQ(c.ptz.k_velocity_rad_s_per_rad, 3.0);
  const auto& e = c.effects;
  EXPECT_EQ(e.distortion.k1, -0.2);
  EXPECT_EQ(e.distortion.k2, 0.05);
  EXPECT_EQ(e.distortion.k3, 0.01);
  EXPECT_EQ(e.distortion.p1, 0.001);
  EXPECT_EQ(e.distortion.p2, -0.002);
  EXPECT_EQ(e.exposure_ev, 0.5);
  EXPECT_EQ(e.gain, 1.2);
  EXPECT_EQ(e.white_balance, Vec3(1.1, 1.0, 0.9));
  EXPECT_EQ(e.vignetting, 0.3);
  EXPECT_EQ(e.gamma, 2.2);
  EXPECT_EQ(e.read_noise_dn, 8.0);
  EXPECT_EQ(e.shot_noise_dn_per_dn, 0.5);
  EXPECT_EQ(e.salt_pepper_prob, 0.001);
  EXPECT_EQ(e.defocus_sigma_px, 0.8);
  EXPECT_EQ(e.exposure_time_s, 0.02);
  EXPECT_EQ(e.jpeg_quality, 75);
  EXPECT_EQ(e.frame_drop_prob, 0.1);
  EXPECT_EQ(e.latency_frames, 2);
  EXPECT_TRUE(e.any_pixel_operator());
  ASSERT_EQ(w->lights.point.size(), 2u);
  EXPECT_EQ(w->lights.point[0].position_W, Vec3(1, 2, 3));
  EXPECT_EQ(w->lights.point[0].color, Vec3(1, 0.5, 0.25));
  EXPECT_EQ(w->lights.point[0].intensity, 2.0);
  EXPECT_EQ(w->lights.point[0].falloff_m, 4.0);
  EXPECT_EQ(w->lights.point[1].intensity, model::PointLight{}.intensity);
  const auto& m = w->appearance.marker;
  EXPECT_EQ(m.hues_deg, (std::vector<double>{60, 180, 300}));
  EXPECT_EQ(m.hue_offset_deg, -10.0);
  EXPECT_EQ(m.saturation, 0.6);
  EXPECT_EQ(m.value, 0.8);
  EXPECT_EQ(m.scale, 1.5);
  EXPECT_EQ(m.specular, 0.1);
  EXPECT_EQ(m.shininess, 8.0);
  EXPECT_EQ(w->perception, model::Perception::oracle);
  EXPECT_EQ(w->oracle.range_max_m, 6.0);
  EXPECT_EQ(w->oracle.min_visible_fraction, 0.1);
  EXPECT_EQ(w->oracle.occlusion_samples, 12);
  EXPECT_EQ(w->detector.hue_tolerance_deg, 10.0);
  EXPECT_EQ(w->detector.saturation_min, 120);
  EXPECT_EQ(w->detector.value_min, 40);
  EXPECT_EQ(w->detector.area_min_px, 5.0);
  EXPECT_EQ(w->detector.median_px, 3);
  EXPECT_EQ(w->detector.open_px, 2);
}

TEST(WorldLoader, CameraDefaultsAreTheIdealCamera) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/minimal.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  EXPECT_FALSE(w->camera.effects.any_pixel_operator());
  EXPECT_EQ(w->camera.effects.frame_drop_prob, 0.0);
  EXPECT_EQ(w->camera.effects.latency_frames, 0);
  EXPECT_EQ(w->camera.ptz.mode, PtzMode::position);
  EXPECT_EQ(w->camera.ptz.backlash_rad, 0.0);
  const Intrinsics k = w->camera.intrinsics();
  EXPECT_EQ(k.cx_px, 80.0);
  EXPECT_EQ(k.fx_px, k.fy_px);
  EXPECT_TRUE(w->lights.point.empty());
  EXPECT_EQ(w->perception, model::Perception::vision);
  EXPECT_EQ(w->detector.open_px, 0);
  EXPECT_EQ(w->detector.median_px, 0);
}

// The camera effects of issue 16 and the hysteresis detector, through --set as a sweep gives them.
TEST(WorldLoader, CameraSensorEffectsAndHysteresisDetector) {
  Diagnostics diags;
  const auto w = load_world(
      data("worlds/minimal.yaml"),
      {"camera.effects.chromatic_aberration=[1.01, 1, 0.99]",
       "camera.effects.auto_exposure={enabled: true, target_mean_dn: 90, metering_fraction: 0.5, "
       "up_ev_s: 3, down_ev_s: 1, min_ev: -2, max_ev: 3}",
       "camera.effects.bayer={pattern: gbrg, demosaic: vng}",
       "camera.effects.rolling_shutter={readout_s: 0.02, direction: bottom_to_top, bands: 12}",
       "detector.mask=hysteresis", "detector.weak_value_min=8", "detector.weak_saturation_min=90",
       "detector.weak_hue_tolerance_deg=20"},
      diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  const CameraEffects& e = w->camera.effects;
  EXPECT_EQ(e.chromatic_scale, Vec3(1.01, 1, 0.99));
  EXPECT_TRUE(e.auto_exposure.enabled);
  EXPECT_EQ(e.auto_exposure.target_mean_dn, 90.0);
  EXPECT_EQ(e.auto_exposure.metering_fraction, 0.5);
  EXPECT_EQ(e.auto_exposure.up_ev_s, 3.0);
  EXPECT_EQ(e.auto_exposure.down_ev_s, 1.0);
  EXPECT_EQ(e.auto_exposure.min_ev, -2.0);
  EXPECT_EQ(e.auto_exposure.max_ev, 3.0);
  EXPECT_EQ(e.bayer, BayerPattern::gbrg);
  EXPECT_EQ(e.demosaic, Demosaic::vng);
  EXPECT_EQ(e.rolling_shutter.readout_s, 0.02);
  EXPECT_TRUE(e.rolling_shutter.bottom_to_top);
  EXPECT_EQ(e.rolling_shutter.bands, 12);
  EXPECT_TRUE(e.any_pixel_operator());
  EXPECT_EQ(w->detector.mask, BlobMask::hysteresis);
  EXPECT_EQ(w->detector.weak_value_min, 8);
  EXPECT_EQ(w->detector.weak_saturation_min, 90);
  EXPECT_EQ(w->detector.weak_hue_tolerance_deg, 20.0);
  // The rolling shutter alone is no pixel operator (it acts in the renderer).
  CameraEffects rs_only;
  rs_only.rolling_shutter.readout_s = 0.01;
  EXPECT_FALSE(rs_only.any_pixel_operator());
}

TEST(WorldLoaderErrors, CameraSensorEffectsAndHysteresisDetector) {
  const std::string e =
      errors_of("worlds/minimal.yaml",
                {"camera.effects.bayer.pattern=rgb", "camera.effects.bayer.demosaic=cubic",
                 "camera.effects.rolling_shutter.direction=sideways",
                 "camera.effects.rolling_shutter.bands=500",
                 "camera.effects.auto_exposure.min_ev=2", "camera.effects.auto_exposure.max_ev=1",
                 "camera.effects.chromatic_aberration=[3, 1, 1]", "detector.mask=adaptive"});
  for (const char* want :
       {"unknown pattern 'rgb' in 'camera.effects.bayer' (expected one of: none, rggb, bggr, "
        "grbg, gbrg)",
        "unknown demosaic 'cubic' in 'camera.effects.bayer' (expected one of: bilinear, vng, "
        "edge_aware)",
        "unknown direction 'sideways' in 'camera.effects.rolling_shutter' (expected one of: "
        "top_to_bottom, bottom_to_top)",
        "'camera.effects.rolling_shutter.bands' must be <= camera.height (120)",
        "'camera.effects.auto_exposure.min_ev' must be <= max_ev",
        "'camera.effects.chromatic_aberration.0' must be <= 2, got 3",
        "unknown detector mask 'adaptive'"})
    EXPECT_NE(e.find(want), std::string::npos) << want << "\n" << e;
}

TEST(WorldLoaderErrors, CameraOpticsPtzEffectsLightsAppearance) {
  const std::string f = data("worlds/bad/camera.yaml");
  EXPECT_EQ(errors_of("worlds/bad/camera.yaml"),
            f + ":6:10: error: give either 'camera.hfov_deg' or 'camera.fx_px', not both\n" +  //
                f +
                ":7:23: error: 'camera.principal_point_px' must lie in the image (0..width, "
                "0..height)\n" +
                f +
                ":8:15: error: unknown ptz mode 'servo' (expected one of: position, "
                "velocity)\n" +
                f + ":8:58: error: 'camera.ptz.backlash_deg' must be <= 10, got 20\n" +  //
                f + ":10:22: error: 'camera.effects.distortion.k1' must be <= 2, got 3\n" + f +
                ":11:20: error: 'camera.effects.read_noise_dn' must be >= 0, got -1\n" + f +
                ":12:19: error: 'camera.effects.jpeg_quality' must be <= 100, got 101\n" + f +
                ":13:5: error: unknown key 'blur' in 'camera.effects' (expected one of: "
                "distortion, exposure_ev, gain, white_balance, vignetting, gamma, "
                "read_noise_dn, shot_noise_dn_per_dn, salt_pepper_prob, defocus_sigma_px, "
                "exposure_time_s, jpeg_quality, frame_drop_prob, latency_frames, "
                "chromatic_aberration, auto_exposure, bayer, rolling_shutter)\n" +
                f + ":15:11: error: missing required key 'position' in 'lights.point.0'\n" + f +
                ":17:24: error: 'appearance.marker.saturation' must be <= 1, got 2\n" + f +
                ":18:29: error: 'oracle.occlusion_samples' must be >= 1, got 0\n" + f +
                ":19:23: error: 'detector.median_px' must be 0 (off) or odd and >= 3, got 4\n" + f +
                ":19:35: error: 'detector.open_px' must be <= 15, got 16\n");
}

TEST(WorldLoader, TwoBandMarkers) {
  const std::string f = data("worlds/full.yaml");
  Diagnostics ok;
  const auto w = load_world(f, {"appearance.marker.bands=2"}, ok);
  ASSERT_TRUE(w) << ok.format_all();
  EXPECT_EQ(w->appearance.marker.bands, 2);
  EXPECT_EQ(model::MarkerAppearance{}.bands, 1);

  Diagnostics three;
  EXPECT_FALSE(load_world(f, {"appearance.marker.bands=3"}, three));
  EXPECT_NE(three.format_all().find("error: 'appearance.marker.bands' must be <= 2, got 3"),
            std::string::npos)
      << three.format_all();
  // Two bands need two hues at least (an ordered pair of distinct ones per id).
  Diagnostics one_hue;
  EXPECT_FALSE(
      load_world(f, {"appearance.marker.bands=2", "appearance.marker.hues_deg=[100]"}, one_hue));
  EXPECT_NE(one_hue.format_all().find("error: 'appearance.marker.hues_deg' needs at least 2 hues "
                                      "for two-band markers (bands: 2)"),
            std::string::npos)
      << one_hue.format_all();
}

// Resource limits: each error names the limit and the flag that lifts them; without limits the
// same world loads. Rates below 0.1 Hz are out of range (not a limit).
TEST(WorldLoaderErrors, ResourceLimitsNameTheFlagThatLiftsThem) {
  const std::vector<std::string> big = {"laser.beams=200000", "physics.solver_iterations=20000",
                                        "duration.max_sim_s=1e6"};
  EXPECT_EQ(errors_of("worlds/minimal.yaml", big),
            "--set laser.beams=200000: error: 'laser.beams' (200000) is more than the limit of "
            "100000 (formsim run --no-limits lifts the limits)\n"
            "--set physics.solver_iterations=20000: error: 'physics.solver_iterations' (20000) is "
            "more than the limit of 10000 (formsim run --no-limits lifts the limits)\n"
            "--set duration.max_sim_s=1e6: error: 'duration.max_sim_s' x 'physics.step_hz', the "
            "physics steps, (240000000) is more than the limit of 100000000 (formsim run "
            "--no-limits lifts the limits)\n");
  Diagnostics diags;
  EXPECT_TRUE(load_world(data("worlds/minimal.yaml"), big, diags, InputLimits::none()))
      << diags.format_all();
  const std::string slow = errors_of("worlds/minimal.yaml", {"camera.rate_hz=0.01"});
  EXPECT_NE(slow.find("'camera.rate_hz' must be >= 0.1, got 0.01"), std::string::npos) << slow;
}

TEST(WorldLoader, FaultsEveryKind) {
  Diagnostics diags;
  const auto w = load_world(data("worlds/faults.yaml"), {}, diags);
  ASSERT_TRUE(w.has_value()) << diags.format_all();
  using K = model::FaultKind;
  const auto& ev = w->events;
  ASSERT_EQ(ev.size(), 10u);
  const K kinds[] = {K::camera_blackout, K::frozen_frame,  K::laser_failure,   K::pan_stuck,
                     K::motor_failure,   K::motor_failure, K::radio_partition, K::radio_jamming};
  for (std::size_t i = 0; i < 8; ++i) {
    ASSERT_TRUE(ev[i].fault.has_value()) << i;
    EXPECT_EQ(ev[i].fault->kind, kinds[i]) << i;
  }
  EXPECT_EQ(ev[0].fault->robots, (std::vector<int>{2, 3}));
  EXPECT_EQ(ev[0].fault->duration_s, 3.0);
  EXPECT_EQ(ev[1].at_conductor_travel_m, 2.0);
  EXPECT_EQ(ev[1].fault->robots, (std::vector<int>{4}));  // one id, not a list
  EXPECT_TRUE(ev[2].fault->robots.empty());               // every robot
  EXPECT_EQ(ev[4].fault->wheel, model::Wheel::right);
  EXPECT_FALSE(ev[4].fault->duration_s.has_value());  // for good
  EXPECT_EQ(ev[5].fault->wheel, model::Wheel::left);
  EXPECT_EQ(ev[5].fault->duration_s, 1.5);
  EXPECT_EQ(ev[6].fault->groups, (std::vector<std::vector<int>>{{1, 2}, {3, 4}}));
  EXPECT_EQ(ev[9].fault->robots, (std::vector<int>{9}));  // added by an earlier event
}

TEST(WorldLoader, FaultErrorsAllLocatedInOnePass) {
  const std::string f = data("worlds/bad/faults.yaml");
  const std::string e = ": error: ";
  EXPECT_EQ(
      errors_of("worlds/bad/faults.yaml"),
      f + ":5:34" + e +
          "unknown fault kind 'blackout' for 'events.0.fault.kind' (expected one of: "
          "camera_blackout, frozen_frame, laser_failure, pan_stuck, motor_failure, "
          "radio_partition, radio_jamming)\n" +
          f + ":6:27" + e + "missing required key 'kind' in 'events.1.fault'\n" +  //
          f + ":7:27" + e +
          "missing required key 'duration_s' in 'events.2.fault' (a pan_stuck fault lasts a "
          "given time; only motor_failure may last for good)\n" +
          f + ":8:27" + e +
          "missing required key 'wheel' in 'events.3.fault' (left or right, for a motor_failure "
          "fault)\n" +
          f + ":9:27" + e +
          "missing required key 'groups' in 'events.4.fault' (the robot id lists that cannot "
          "hear each other)\n" +
          f + ":9:59" + e +
          "'events.4.fault.robots' does not apply to a radio_partition fault (its groups name "
          "the robots)\n" +
          f + ":10:56" + e +
          "'events.5.fault.wheel' does not apply to a laser_failure fault (only to "
          "motor_failure)\n" +
          f + ":10:70" + e +
          "'events.5.fault.groups' does not apply to a laser_failure fault (only to "
          "radio_partition)\n" +
          f + ":10:89" + e + "'events.5.fault.duration_s' must be > 0, got 0\n" + f + ":11:56" + e +
          "expected 'left' or 'right' for 'events.6.fault.wheel', got 'middle'\n" + f + ":11:73" +
          e +
          "'events.6.fault.robots.0' names robot 9, which is neither a robot of the world nor "
          "added by an earlier event (known ids: 1, 2)\n" +
          f + ":11:76" + e + "'events.6.fault.robots.1' must be a robot id > 0, got '0'\n" + f +
          ":11:82" + e + "'events.6.fault.robots.3' repeats robot 1\n" + f + ":12:69" + e +
          "'events.7.fault.groups.1.0' names robot 1, already in 'events.7.fault.groups.0'\n" + f +
          ":12:73" + e + "'events.7.fault.groups.2' must name at least one robot\n" + f + ":12:77" +
          e + "expected a list of robot ids for 'events.7.fault.groups.3', got '3'\n" + f +
          ":13:57" + e + "'events.8.fault.robots' must name at least one robot\n" + f + ":13:76" +
          e +
          "unknown key 'when' in 'events.8.fault' (expected one of: kind, robots, duration_s, "
          "wheel, groups)\n" +
          f + ":14:27" + e + "expected a map for 'events.9.fault', got '5'\n" + f + ":15:5" + e +
          "event 10 has 2 actions (switch_to, fault); an event has exactly one\n");
}

}  // namespace
}  // namespace formsim::io
