// The committed Pioneer 2-DX mesh (models/pioneer2dx, written by generate_mesh.py), read with a
// minimal OBJ parser here; the assimp path is io's.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "render/scene_geometry.h"
#include "test_support.h"

namespace formsim::render {
namespace {

const std::string kObj = std::string(FORMSIM_SOURCE_DIR) + "/models/pioneer2dx/pioneer2dx.obj";

TEST(RobotMesh, ObjHasAtMost600TrianglesAndTheSpecialParts) {
  std::ifstream f(kObj);
  ASSERT_TRUE(f) << kObj;
  std::map<std::string, int> tris_per_object;
  std::string line, object;
  int total = 0, normals = 0;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "o") in >> object;
    if (tag == "vn") ++normals;
    if (tag != "f") continue;
    int corners = 0;
    std::string c;
    while (in >> c) {
      ++corners;
      EXPECT_NE(c.find("//"), std::string::npos) << "face corners carry normals: " << line;
    }
    ASSERT_GE(corners, 3) << line;
    total += corners - 2;
    tris_per_object[object] += corners - 2;
  }
  EXPECT_GT(total, 100);
  EXPECT_LE(total, 600);
  EXPECT_GT(normals, 0);
  int markers = 0, ptz = 0;
  for (const auto& [name, n] : tris_per_object) {
    markers += name.rfind("marker", 0) == 0 ? 1 : 0;
    ptz += name.rfind("ptz", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(markers, 1);
  EXPECT_GE(ptz, 1);
  std::ifstream mtl(std::string(FORMSIM_SOURCE_DIR) + "/models/pioneer2dx/pioneer2dx.mtl");
  EXPECT_TRUE(mtl);
}

// Dimensions that other modules rely on: footprint of the collision box, marker above every
// camera, ptz head around the camera mount.
TEST(RobotMesh, GeometryMatchesTheRobotModel) {
  const auto mesh = testing::read_simple_obj(kObj);
  ASSERT_TRUE(mesh);
  const model::RobotModel robot;  // defaults = pioneer2dx.yaml
  Eigen::AlignedBox3f all, marker, ptz;
  for (const auto& p : mesh->parts) {
    ASSERT_EQ(p.normals.size(), p.positions_m.size()) << p.name;
    for (const Vec3f& n : p.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-4f) << p.name;
    for (const Vec3f& q : p.positions_m) {
      all.extend(q);
      if (p.role == model::PartRole::marker) marker.extend(q);
      if (p.role == model::PartRole::ptz) ptz.extend(q);
    }
  }
  const Vec3f lo = (robot.chassis_center_B_m - robot.chassis_size_m / 2).cast<float>();
  const Vec3f hi = (robot.chassis_center_B_m + robot.chassis_size_m / 2).cast<float>();
  EXPECT_NEAR(all.min().x(), lo.x(), 0.005f);
  EXPECT_NEAR(all.max().y(), hi.y(), 0.005f);
  EXPECT_NEAR(all.min().y(), lo.y(), 0.005f);
  EXPECT_NEAR(all.min().z(), 0.0f, 1e-4f);                  // wheels and caster touch the floor
  EXPECT_GT(marker.min().z(), robot.camera_mount_B_m.z());  // seen over other robots' heads
  EXPECT_NEAR(marker.center().x(), -0.04f, 1e-3f);
  EXPECT_NEAR(marker.center().y(), 0.0f, 1e-3f);
  EXPECT_TRUE(ptz.contains(robot.camera_mount_B_m.cast<float>()));

  // Grouped by role for instanced drawing, nothing lost.
  model::World w;
  w.robot.visual = *mesh;
  const SceneGeometry g = build_scene_geometry(w, 0.0);
  EXPECT_EQ((g.robot_body.count + g.robot_ptz.count + g.robot_marker.count) / 3,
            mesh->triangle_count());
  EXPECT_EQ(g.robot_ptz.first, g.robot_body.first + g.robot_body.count);
  EXPECT_GT(g.robot_radius_m, 0.25);
  EXPECT_NEAR(g.robot_z_max_m, marker.max().z(), 1e-6);
}

}  // namespace
}  // namespace formsim::render
