#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "io/world_loader.h"
#include "support/scratch_dir.h"

namespace formsim::io {
namespace {

std::string data(const std::string& rel) {
  return std::string(FORMSIM_SOURCE_DIR) + "/tests/io/data/" + rel;
}

constexpr double kTol = 1e-6;  // mesh coordinates are floats

TEST(RobotModel, FieldsLandInTheModel) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/test_robot.yaml"), diags);
  ASSERT_TRUE(m.has_value()) << diags.format_all();
  EXPECT_EQ(m->name, "test_bot");
  EXPECT_EQ(m->source_path, data("robot/test_robot.yaml"));
  EXPECT_EQ(m->chassis_size_m, Vec3(0.40, 0.30, 0.15));
  EXPECT_EQ(m->chassis_center_B_m, Vec3(-0.05, 0.0, 0.12));
  EXPECT_EQ(m->chassis_mass_kg, 7.5);
  EXPECT_EQ(m->wheel_radius_m, 0.08);
  EXPECT_EQ(m->wheel_width_m, 0.05);
  EXPECT_EQ(m->wheel_mass_kg, 0.4);
  EXPECT_EQ(m->track_m, 0.30);
  EXPECT_EQ(m->wheel_friction, 0.9);
  EXPECT_EQ(m->wheel_max_torque_nm, 6.0);
  EXPECT_EQ(m->caster_radius_m, 0.025);
  EXPECT_EQ(m->caster_center_B_m, Vec3(-0.18, 0.0, 0.025));
  EXPECT_EQ(m->caster_mass_kg, 0.1);
  EXPECT_EQ(m->max_speed_m_s, 1.2);
  EXPECT_NEAR(m->max_rspeed_rad_s, kPi, 1e-12);
  EXPECT_EQ(m->camera_mount_B_m, Vec3(0.12, 0.0, 0.35));
  EXPECT_EQ(m->laser_mount_B_m, Vec3(0.15, 0.0, 0.18));
  EXPECT_EQ(m->visual.parts.size(), 4u);
  EXPECT_EQ(m->visual.triangle_count(), 38u);
}

TEST(RobotModel, SonarRing) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/test_robot.yaml"), diags);
  ASSERT_TRUE(m.has_value()) << diags.format_all();
  EXPECT_EQ(m->sonar_range_min_m, 0.2);
  EXPECT_EQ(m->sonar_range_max_m, 4.0);
  ASSERT_EQ(m->sonars.size(), 3u);
  EXPECT_EQ(m->sonars[0].position_B_m, Vec3(0.15, 0.10, 0.2));
  EXPECT_NEAR(m->sonars[0].yaw_rad, kPi / 4, 1e-12);
  EXPECT_EQ(m->sonars[1].position_B_m, Vec3(0.15, -0.10, 0.2));
  EXPECT_NEAR(m->sonars[1].yaw_rad, -kPi / 4, 1e-12);
  EXPECT_EQ(m->sonars[2].position_B_m, Vec3(-0.15, 0.0, 0.2));
  EXPECT_NEAR(m->sonars[2].yaw_rad, -kPi / 2, 1e-12);  // 270 deg, wrapped
}

TEST(RobotModel, NoSonarSectionMeansNoSonar) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/no_sonar.yaml"), diags);
  ASSERT_TRUE(m.has_value()) << diags.format_all();
  const model::RobotModel def;
  EXPECT_TRUE(m->sonars.empty());
  EXPECT_EQ(m->sonar_range_min_m, def.sonar_range_min_m);
  EXPECT_EQ(m->sonar_range_max_m, def.sonar_range_max_m);
  EXPECT_EQ(m->chassis_size_m, def.chassis_size_m);
}

std::string robot_errors(const std::string& rel) {
  Diagnostics diags;
  const auto m = load_robot_model(data(rel), diags);
  EXPECT_FALSE(m.has_value()) << rel;
  return diags.format_all();
}

TEST(RobotModel, SonarErrors) {
  const std::string f = data("robot/bad_sonar.yaml");
  EXPECT_EQ(robot_errors("robot/bad_sonar.yaml"),
            f +
                ":5:16: error: 'sonar.range_max_m' (0.4) must be greater than "
                "'sonar.range_min_m' (0.5)\n" +
                f +
                ":7:20: error: expected a list of 3 numbers for 'sonar.ring.0.position_m', got 2 "
                "elements\n" +
                f + ":8:7: error: missing required key 'yaw_deg' in 'sonar.ring.1'\n" + f +
                ":9:46: error: expected a number for 'sonar.ring.2.yaw_deg', got 'left'\n" + f +
                ":9:52: error: unknown key 'pitch_deg' in 'sonar.ring.2' (expected one of: "
                "position_m, yaw_deg)\n" +
                f + ":10:7: error: expected a map for 'sonar.ring.3', got '12'\n");
  const std::string f2 = data("robot/bad_sonar2.yaml");
  EXPECT_EQ(robot_errors("robot/bad_sonar2.yaml"),
            f2 + ":4:16: error: 'sonar.range_min_m' must be > 0, got 0\n" + f2 +
                ":5:9: error: expected a list for 'sonar.ring', got a map\n");
  // range_max_m below the default range_min_m; ring is required in a sonar section.
  const std::string f3 = data("robot/bad_sonar3.yaml");
  EXPECT_EQ(robot_errors("robot/bad_sonar3.yaml"),
            f3 + ":3:8: error: missing required key 'ring' in 'sonar'\n" + f3 +
                ":3:22: error: 'sonar.range_max_m' (0.1) must be greater than 'sonar.range_min_m' "
                "(0.15)\n");
}

TEST(RobotModel, MarkerGeometryComesFromTheMesh) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/test_robot.yaml"), diags);
  ASSERT_TRUE(m.has_value()) << diags.format_all();
  // The marker part spans x [-0.12, 0.08], y [-0.08, 0.08], z [0.40, 0.48].
  EXPECT_NEAR(m->marker_center_B_m.x(), -0.02, kTol);
  EXPECT_NEAR(m->marker_center_B_m.y(), 0.0, kTol);
  EXPECT_NEAR(m->marker_center_B_m.z(), 0.44, kTol);
  EXPECT_NEAR(m->marker_radius_m, 0.10, kTol);  // half the larger horizontal extent
  EXPECT_NEAR(m->marker_height_m, 0.08, kTol);
}

TEST(RobotModel, FarVisualIsItsOwnBodyMesh) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/test_robot.yaml"), diags);
  ASSERT_TRUE(m.has_value()) << diags.format_all();
  ASSERT_EQ(m->far_visual.parts.size(), 1u);
  EXPECT_EQ(m->far_visual.parts[0].role, model::PartRole::body);
  EXPECT_EQ(m->far_visual.triangle_count(), 12u);
  EXPECT_EQ(m->far_visual_below_px, 6.0);
}

// Both errors in one pass: the far body must not carry the marker or the camera head (they are
// always drawn from visual_mesh), and its size threshold must be positive.
TEST(RobotModel, FarVisualErrors) {
  const std::string f = data("robot/bad_far.yaml");
  EXPECT_EQ(robot_errors("robot/bad_far.yaml"),
            f +
                ":5:9: error: 'far_visual.mesh' stands in for the body only: it must have no part "
                "named 'marker*' or 'ptz*' (those are always drawn from 'visual_mesh')\n" +
                f + ":6:13: error: 'far_visual.below_px' must be > 0, got 0\n");
}

// The renderer culls robots by the visual mesh's bounds, so a far body may not reach past them.
TEST(RobotModel, AFarVisualLargerThanTheBodyIsAnError) {
  const std::string f = data("robot/bad_far_big.yaml");
  EXPECT_EQ(robot_errors("robot/bad_far_big.yaml"),
            f + ":5:9: error: 'far_visual.mesh' reaches outside the visual mesh's body (its radius "
                "about the z axis or its height): the renderer culls robots by the visual mesh\n");
}

TEST(RobotModel, MissingMarkerPartIsAnError) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/no_marker.yaml"), diags);
  EXPECT_FALSE(m.has_value());
  EXPECT_EQ(diags.format_all(),
            data("robot/no_marker.yaml") +
                ":2:14: error: visual mesh 'no_marker.obj' has no part named 'marker*' (the "
                "colour marker's geometry)\n");
}

TEST(RobotModel, AllErrorsOfABadFile) {
  Diagnostics diags;
  const auto m = load_robot_model(data("robot/bad_robot.yaml"), diags);
  EXPECT_FALSE(m.has_value());
  EXPECT_EQ(diags.items().size(), 5u) << diags.format_all();
}

// The project's robot. Its mesh is generated by another module; skip only while it is absent.
TEST(RobotModel, Pioneer2dx) {
  const std::string yaml = std::string(FORMSIM_SOURCE_DIR) + "/models/pioneer2dx/pioneer2dx.yaml";
  const std::string obj = std::string(FORMSIM_SOURCE_DIR) + "/models/pioneer2dx/pioneer2dx.obj";
  if (!std::filesystem::exists(obj)) GTEST_SKIP() << obj << " does not exist yet";
  Diagnostics diags;
  const auto m = load_robot_model(yaml, diags);
  ASSERT_TRUE(m.has_value()) << diags.format_all();
  EXPECT_EQ(m->name, "pioneer2dx");
  EXPECT_EQ(m->chassis_size_m, Vec3(0.44, 0.38, 0.16));
  EXPECT_EQ(m->wheel_radius_m, 0.0825);
  EXPECT_EQ(m->track_m, 0.33);
  EXPECT_NEAR(m->max_rspeed_rad_s, deg_to_rad(300), 1e-12);
  EXPECT_EQ(m->camera_mount_B_m, Vec3(0.13, 0.0, 0.36));
  EXPECT_GT(m->visual.triangle_count(), 0u);
  EXPECT_GT(m->marker_radius_m, 0.0);
  EXPECT_GT(m->marker_height_m, 0.0);
  // The front ring of 8 at -90, -50, -30, -10, 10, 30, 50, 90 deg, 0.15-5 m.
  EXPECT_EQ(m->sonar_range_min_m, 0.15);
  EXPECT_EQ(m->sonar_range_max_m, 5.0);
  ASSERT_EQ(m->sonars.size(), 8u);
  const double yaws_deg[] = {90, 50, 30, 10, -10, -30, -50, -90};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(m->sonars[i].yaw_rad, deg_to_rad(yaws_deg[i]), 1e-12) << i;
    EXPECT_GT(m->sonars[i].position_B_m.x(), 0.0) << i;  // on the front half
  }
  bool has_ptz = false;
  for (const auto& p : m->visual.parts) has_ptz |= p.role == model::PartRole::ptz;
  EXPECT_TRUE(has_ptz);
}

// The paper's 25 x 25 cm Stage robot: the Pioneer's sensors, sensor heights, marker and limits
// on the paper's footprint, its mesh inside that footprint (but for the marker and camera head,
// which may overhang as on the Pioneer), its sensors on or inside the body.
TEST(RobotModel, Paper25cmIsThePioneersSensorsOnThePapersFootprint) {
  const std::string dir = std::string(FORMSIM_SOURCE_DIR) + "/models/";
  Diagnostics diags;
  const auto pioneer = load_robot_model(dir + "pioneer2dx/pioneer2dx.yaml", diags);
  const auto paper = load_robot_model(dir + "paper-25cm/paper-25cm.yaml", diags);
  ASSERT_TRUE(pioneer && paper) << diags.format_all();
  EXPECT_EQ(paper->name, "paper-25cm");
  EXPECT_EQ(paper->chassis_size_m.head<2>(), Vec2(0.25, 0.25));
  EXPECT_EQ(model::body_geometry(*paper).robot_size_m, 0.25);
  EXPECT_EQ(paper->max_speed_m_s, pioneer->max_speed_m_s);
  EXPECT_EQ(paper->max_rspeed_rad_s, pioneer->max_rspeed_rad_s);
  EXPECT_EQ(paper->camera_mount_B_m.z(), pioneer->camera_mount_B_m.z());
  EXPECT_EQ(paper->laser_mount_B_m.z(), pioneer->laser_mount_B_m.z());
  EXPECT_EQ(paper->sonar_range_min_m, pioneer->sonar_range_min_m);
  EXPECT_EQ(paper->sonar_range_max_m, pioneer->sonar_range_max_m);
  ASSERT_EQ(paper->sonars.size(), pioneer->sonars.size());
  for (std::size_t i = 0; i < paper->sonars.size(); ++i)
    EXPECT_EQ(paper->sonars[i].yaw_rad, pioneer->sonars[i].yaw_rad) << i;
  EXPECT_NEAR(paper->marker_radius_m, pioneer->marker_radius_m, kTol);
  EXPECT_NEAR(paper->marker_height_m, pioneer->marker_height_m, kTol);
  EXPECT_NEAR(paper->marker_center_B_m.z(), pioneer->marker_center_B_m.z(), kTol);
  // The marker stands on the chassis centre, above the camera (seen from all sides).
  EXPECT_NEAR(paper->marker_center_B_m.x(), paper->chassis_center_B_m.x(), kTol);
  EXPECT_GT(paper->marker_center_B_m.z() - 0.5 * paper->marker_height_m,
            paper->camera_mount_B_m.z());

  const Vec2 lo = paper->chassis_center_B_m.head<2>() - 0.5 * paper->chassis_size_m.head<2>();
  const Vec2 hi = paper->chassis_center_B_m.head<2>() + 0.5 * paper->chassis_size_m.head<2>();
  auto inside = [&](const Vec3& q) {
    return q.x() >= lo.x() - kTol && q.x() <= hi.x() + kTol && q.y() >= lo.y() - kTol &&
           q.y() <= hi.y() + kTol;
  };
  EXPECT_TRUE(inside(paper->camera_mount_B_m));
  EXPECT_TRUE(inside(paper->laser_mount_B_m));
  EXPECT_TRUE(inside(paper->caster_center_B_m));
  for (const auto& s : paper->sonars) EXPECT_TRUE(inside(s.position_B_m));
  // The laser's scan plane cuts the chassis box, so that other robots' lasers see it.
  const double z0 = paper->chassis_center_B_m.z() - 0.5 * paper->chassis_size_m.z();
  const double z1 = paper->chassis_center_B_m.z() + 0.5 * paper->chassis_size_m.z();
  EXPECT_GT(paper->laser_mount_B_m.z(), z0);
  EXPECT_LT(paper->laser_mount_B_m.z(), z1);
  // Wheels within the footprint's width.
  EXPECT_LE(0.5 * paper->track_m + 0.5 * paper->wheel_width_m, 0.5 * paper->chassis_size_m.y());
  for (const model::Mesh* mesh : {&paper->visual, &paper->far_visual})
    for (const auto& part : mesh->parts) {
      if (part.role == model::PartRole::marker) continue;
      for (const auto& p : part.positions_m)
        EXPECT_TRUE(inside(p.cast<double>())) << part.name << " at " << p.transpose();
    }
}

// A robot of models/ (models/<name>/<name>.yaml); nullopt, with the loader's errors reported as
// a test failure, when it does not load.
std::optional<model::RobotModel> load_shipped_robot(const std::string& name) {
  Diagnostics diags;
  auto m = load_robot_model(
      std::string(FORMSIM_SOURCE_DIR) + "/models/" + name + "/" + name + ".yaml", diags);
  if (!m) ADD_FAILURE() << diags.format_all();
  return m;
}

// Both shipped robots have a far body (drawn for a robot a few pixels tall in an image) that is
// body parts only and well under half the triangles of the body it stands in for.
TEST(RobotModel, ShippedRobotsHaveACheaperFarBody) {
  for (const char* name : {"pioneer2dx", "paper-25cm"}) {
    const auto m = load_shipped_robot(name);
    ASSERT_TRUE(m.has_value()) << name;
    std::size_t body_triangles = 0;
    for (const auto& part : m->visual.parts)
      if (part.role == model::PartRole::body) body_triangles += part.triangle_count();
    ASSERT_FALSE(m->far_visual.parts.empty()) << name;
    for (const auto& part : m->far_visual.parts)
      EXPECT_EQ(part.role, model::PartRole::body) << name << " " << part.name;
    EXPECT_GT(m->far_visual.triangle_count(), 0u) << name;
    EXPECT_LT(2 * m->far_visual.triangle_count(), body_triangles) << name;
    EXPECT_GT(m->far_visual_below_px, 0.0) << name;
  }
}

// No part but the marker has a colour the blob detector could take for a marker: the markers'
// hues lie in [45, 315] deg (model/marker_color.cc), so a saturated body colour must be red. A
// blue body (an early paper-25cm) was read as robot 3's marker and sent followers chasing it.
TEST(RobotModel, NoBodyPartHasAMarkerHue) {
  for (const char* name : {"pioneer2dx", "paper-25cm"}) {
    const auto m = load_shipped_robot(name);
    ASSERT_TRUE(m.has_value()) << name;
    for (const model::Mesh* mesh : {&m->visual, &m->far_visual})
      for (const auto& part : mesh->parts) {
        if (part.role == model::PartRole::marker) continue;
        const Vec3& c = part.albedo;
        const double hi = c.maxCoeff(), lo = c.minCoeff();
        // Grey or dark enough (the detector wants saturation >= 140/255, value >= 50/255): no hue.
        if (hi < 0.1 || (hi - lo) / hi < 0.3) continue;
        double hue_deg;
        if (hi == c.x())
          hue_deg = 60.0 * (c.y() - c.z()) / (hi - lo);
        else if (hi == c.y())
          hue_deg = 60.0 * (2.0 + (c.z() - c.x()) / (hi - lo));
        else
          hue_deg = 60.0 * (4.0 + (c.x() - c.y()) / (hi - lo));
        if (hue_deg < 0.0) hue_deg += 360.0;
        EXPECT_TRUE(hue_deg < 30.0 || hue_deg > 330.0)
            << name << " part " << part.name << " has hue " << hue_deg << " deg";
      }
  }
}

// Geometry that no small robot has (a 100 m chassis, a 1 m caster, a 1e-6 m wheel) made the physics
// blow up; it is a located error of the robot file.
TEST(RobotModel, AbsurdBodyGeometryIsALocatedError) {
  const auto dir = formsim::testing::scratch("absurd_robot");
  const std::string f = (dir / "absurd.yaml").string();
  std::ofstream(f) << "name: absurd\n"
                      "visual_mesh: "
                   << FORMSIM_SOURCE_DIR << "/models/pioneer2dx/pioneer2dx.obj"
                   << "\n"
                      "chassis: {size_m: [100, 0.4, 0.2], mass_kg: 1e6}\n"
                      "wheels: {radius_m: 1e-6, track_m: 40}\n"
                      "caster: {radius_m: 1, center_m: [-0.2, 0, 90]}\n";
  Diagnostics diags;
  EXPECT_FALSE(load_robot_model(f, diags).has_value());
  const std::string all = diags.format_all();
  for (const std::string& e : {
           f + ":3:20: error: 'chassis.size_m.0' must be <= 5, got 100",
           f + ":3:45: error: 'chassis.mass_kg' must be <= 1000, got 1e6",
           f + ":4:20: error: 'wheels.radius_m' must be >= 0.01, got 1e-6",
           f + ":4:35: error: 'wheels.track_m' must be <= 5, got 40",
           f + ":5:20: error: 'caster.radius_m' must be <= 0.5, got 1",
           f + ":5:43: error: 'caster.center_m.2' must be <= 5, got 90",
       })
    EXPECT_NE(all.find(e + "\n"), std::string::npos) << e << "\n" << all;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace formsim::io
