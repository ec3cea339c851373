#include "io/world_json.h"

#include <algorithm>
#include <limits>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "model/robot_model.h"

namespace formsim::io {
namespace {

nlohmann::ordered_json obstacle_json(const model::Obstacle& o) {
  nlohmann::ordered_json j;
  j["x_m"] = o.pose_W.x_m;
  j["y_m"] = o.pose_W.y_m;
  j["yaw_rad"] = o.pose_W.yaw_rad;
  switch (o.shape) {
    case model::ObstacleShape::box:
      j["shape"] = "box";
      j["size_m"] = {o.box_size_m.x(), o.box_size_m.y(), o.box_size_m.z()};
      break;
    case model::ObstacleShape::cylinder:
      j["shape"] = "cylinder";
      j["radius_m"] = o.cylinder_radius_m;
      j["height_m"] = o.cylinder_height_m;
      break;
    case model::ObstacleShape::mesh: {
      // The footprint of a mesh is its bounding box in the obstacle frame.
      double lo[2] = {std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity()};
      double hi[2] = {-lo[0], -lo[1]};
      for (const auto& part : o.mesh.parts)
        for (const auto& p : part.positions_m)
          for (int k = 0; k < 2; ++k) {
            lo[k] = std::min(lo[k], static_cast<double>(p[k]));
            hi[k] = std::max(hi[k], static_cast<double>(p[k]));
          }
      j["shape"] = "mesh";
      if (lo[0] <= hi[0]) {
        j["min_m"] = {lo[0], lo[1]};
        j["max_m"] = {hi[0], hi[1]};
      }
      break;
    }
  }
  return j;
}

}  // namespace

std::string world_json(const model::World& world) {
  const BodyGeometry body = model::body_geometry(world.robot);
  nlohmann::ordered_json j;
  j["world"] = world.name;
  j["source_path"] = world.source_path;
  j["floor"] = {{"size_m", {world.floor.size_m.x(), world.floor.size_m.y()}}};
  j["robot"] = {
      {"size_m", body.robot_size_m},
      {"chassis_center_B_m", {body.chassis_center_B_m.x(), body.chassis_center_B_m.y()}},
      {"chassis_half_size_m", {body.chassis_half_size_m.x(), body.chassis_half_size_m.y()}}};
  j["formation"] = {{"initial", world.formation.initial},
                    {"d_desired_m", world.formation.d_desired_m}};
  j["evaluation"] = {{"eps_d1_frac", world.evaluation.eps_d1_frac},
                     {"eps_d2_frac", world.evaluation.eps_d2_frac},
                     {"eps_a_rad", world.evaluation.eps_a_rad}};
  auto obstacles = nlohmann::ordered_json::array();
  for (const auto& o : world.obstacles) obstacles.push_back(obstacle_json(o));
  j["obstacles"] = obstacles;
  return j.dump(2) + "\n";
}

void write_world_json(const std::filesystem::path& dir, const model::World& world) {
  write_file_atomic(dir / "world.json", world_json(world));
}

}  // namespace formsim::io
