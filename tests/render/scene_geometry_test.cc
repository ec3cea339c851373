// build_scene_geometry's robot groups; two-band markers are cut at the marker centre's height.
#include "render/scene_geometry.h"

#include <gtest/gtest.h>

#include <string>

#include "test_support.h"

namespace formsim::render {
namespace {

const std::string kObj = std::string(FORMSIM_SOURCE_DIR) + "/models/pioneer2dx/pioneer2dx.obj";

double area_of(const SceneGeometry& g, const IndexRange& r) {
  double area = 0.0;
  for (std::uint32_t t = r.first; t + 2 < r.first + r.count; t += 3) {
    const auto at = [&](std::uint32_t k) {
      const float* p = g.vertices[g.indices[t + k]].pos;
      return Vec3(p[0], p[1], p[2]);
    };
    area += 0.5 * (at(1) - at(0)).cross(at(2) - at(0)).norm();
  }
  return area;
}

TEST(SceneGeometry, TwoBandMarkerIsCutAtItsCentreHeightAndNothingIsLost) {
  const auto mesh = testing::read_simple_obj(kObj);
  ASSERT_TRUE(mesh);
  model::World w;
  w.robot.visual = *mesh;
  Eigen::AlignedBox3f marker;  // as io's robot loader derives the marker's centre
  for (const auto& p : mesh->parts)
    if (p.role == model::PartRole::marker)
      for (const Vec3f& q : p.positions_m) marker.extend(q);
  w.robot.marker_center_B_m = marker.center().cast<double>();
  const SceneGeometry one = build_scene_geometry(w, 0.0);
  EXPECT_EQ(one.robot_marker_lower.count, 0u);  // one band: as it always was

  w.appearance.marker.bands = 2;
  w.appearance.marker.scale = 1.5;  // scaled about the centre, so the cut stays there
  const SceneGeometry two = build_scene_geometry(w, 0.0);
  const double z_cut = w.robot.marker_center_B_m.z();
  ASSERT_GT(two.robot_marker.count, 0u);
  ASSERT_GT(two.robot_marker_lower.count, 0u);
  const auto z_range = [&](const IndexRange& r) {
    Eigen::Vector2d lo_hi(1e9, -1e9);
    for (std::uint32_t i = r.first; i < r.first + r.count; ++i) {
      const double z = two.vertices[two.indices[i]].pos[2];
      lo_hi = Eigen::Vector2d(std::min(lo_hi.x(), z), std::max(lo_hi.y(), z));
    }
    return lo_hi;
  };
  EXPECT_NEAR(z_range(two.robot_marker).x(), z_cut, 1e-6);
  EXPECT_NEAR(z_range(two.robot_marker_lower).y(), z_cut, 1e-6);
  EXPECT_GT(z_range(two.robot_marker).y(), z_cut + 0.05);
  EXPECT_LT(z_range(two.robot_marker_lower).x(), z_cut - 0.05);
  // The bands together are the whole (scaled) marker, and the rest is untouched.
  model::World scaled = w;
  scaled.appearance.marker.bands = 1;
  const SceneGeometry whole = build_scene_geometry(scaled, 0.0);
  EXPECT_NEAR(area_of(two, two.robot_marker) + area_of(two, two.robot_marker_lower),
              area_of(whole, whole.robot_marker), 1e-9);
  EXPECT_NEAR(area_of(two, two.robot_marker), area_of(two, two.robot_marker_lower), 1e-4);
  EXPECT_EQ(two.robot_body.count, whole.robot_body.count);
  EXPECT_EQ(two.robot_ptz.count, whole.robot_ptz.count);
  EXPECT_EQ(two.robot_z_max_m, whole.robot_z_max_m);
  // Normals stay unit length across the cut.
  for (std::uint32_t i = two.robot_marker.first;
       i < two.robot_marker_lower.first + two.robot_marker_lower.count; ++i) {
    const float* n = two.vertices[two.indices[i]].normal;
    EXPECT_NEAR(Vec3(n[0], n[1], n[2]).norm(), 1.0, 1e-5);
  }
}

}  // namespace
}  // namespace formsim::render
