#pragma once
// The static triangle soup the renderer uploads once: the floor, the obstacles (in the world
// frame) and the robot's visual mesh (in the body frame B), grouped into index ranges by how
// they are drawn. Plain CPU data, no GL.
#include <cstdint>
#include <vector>

#include "core/math.h"
#include "model/world.h"

namespace formsim::render {

struct SceneVertex {
  float pos[3];
  float normal[3];
  float albedo[3];    // linear RGB
  float material[3];  // specular strength, shininess, floor-checker contrast (0 off the floor)
};
static_assert(sizeof(SceneVertex) == 12 * sizeof(float));

// A run of indices [first, first + count) into SceneGeometry::indices.
struct IndexRange {
  std::uint32_t first = 0;
  std::uint32_t count = 0;
};

struct SceneGeometry {
  std::vector<SceneVertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles, absolute vertex indices

  // In this order in `indices`, so that [obstacles_two_sided, floor) are contiguous:
  IndexRange obstacles_two_sided;  // mesh obstacles, world frame: winding unknown, not culled
  IndexRange obstacles_culled;     // boxes and cylinders, world frame, closed and wound CCW
  IndexRange floor;                // world frame, culled
  IndexRange robot_body;           // robot visual parts with PartRole::body, frame B
  IndexRange robot_ptz;            // PartRole::ptz, frame B
  IndexRange robot_marker;         // PartRole::marker, frame B (with two bands, the upper one)
  IndexRange robot_marker_lower;   // two-band markers: the lower band, frame B; else empty
  IndexRange robot_body_far;       // the robot's far_visual (body parts), frame B; else empty

  // Bounds for shadow maps: obstacles in W (empty when there are none); the robot, at any yaw
  // and pan, lies within robot_radius_m of B's z axis and within [robot_z_min_m, robot_z_max_m].
  Eigen::AlignedBox3d obstacles_bounds_W;
  double robot_radius_m = 0.0;
  double robot_z_min_m = 0.0;
  double robot_z_max_m = 0.0;
};

// Obstacle colours: boxes and cylinders take Obstacle::albedo, mesh obstacles their parts'
// albedo. Robot parts keep their own albedo (marker parts get the id colour when drawn; with
// appearance.marker.bands 2 they are cut at marker_center_B_m's height into two bands). Marker
// parts are scaled by world.appearance.marker.scale about world.robot.marker_center_B_m and take
// its specular/shininess when set (the robot bounds include the scaled marker). Parts whose
// normals are missing get area-weighted vertex normals.
SceneGeometry build_scene_geometry(const model::World& world, double floor_checker_contrast);

}  // namespace formsim::render
