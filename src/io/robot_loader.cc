// load_robot_model (declared in world_loader.h): the robot description YAML.
#include <algorithm>
#include <limits>
#include <system_error>

#include "io/mesh_loader.h"
#include "io/robot_schema.h"
#include "io/world_loader.h"
#include "io/yaml_schema.h"

namespace formsim::io {
namespace {

using yaml::MapView;
using yaml::Range;

// Derives the marker cylinder from the axis-aligned bounds of the parts with role marker.
bool derive_marker(model::RobotModel& m) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  bool any = false;
  for (const auto& part : m.visual.parts) {
    if (part.role != model::PartRole::marker) continue;
    for (const auto& p : part.positions_m) {
      const Vec3 q = p.cast<double>();
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      any = true;
    }
  }
  if (!any) return false;
  const Vec3 ext = hi - lo;
  m.marker_center_B_m = 0.5 * (lo + hi);
  m.marker_radius_m = 0.5 * std::max(ext.x(), ext.y());
  m.marker_height_m = ext.z();
  return true;
}

void read_robot(const yaml::Node& root, const std::filesystem::path& path, model::RobotModel& m,
                Diagnostics& d, const InputLimits& input_limits) {
  using schema::read_fields;
  using schema::robot_keys_at;
  const MapView top(root, "", robot_keys_at(""), d);
  if (!top.valid()) return;

  if (top.require("name") && top.string("name", m.name) && m.name.empty())
    d.error(top.loc_of("name"), "'name' must not be empty");

  read_fields(top.map("chassis", robot_keys_at("chassis")), schema::robot_chassis_fields(), m);
  read_fields(top.map("wheels", robot_keys_at("wheels")), schema::robot_wheels_fields(), m);
  read_fields(top.map("caster", robot_keys_at("caster")), schema::robot_caster_fields(), m);
  read_fields(top.map("limits", robot_keys_at("limits")), schema::robot_limits_fields(), m);
  read_fields(top.map("sensors", robot_keys_at("sensors")), schema::robot_sensors_fields(), m);

  // Optional: absent means no sonar.
  const MapView sonar = top.map("sonar", robot_keys_at("sonar"));
  if (sonar.valid()) {
    const auto read = read_fields(sonar, schema::robot_sonar_fields(), m);
    if (read.ok("range_min_m") && read.ok("range_max_m") &&
        !(m.sonar_range_max_m > m.sonar_range_min_m)) {
      d.error(sonar.loc_of(sonar.has("range_max_m") ? "range_max_m" : "range_min_m"),
              "'sonar.range_max_m' (" + yaml::format_number(m.sonar_range_max_m) +
                  ") must be greater than 'sonar.range_min_m' (" +
                  yaml::format_number(m.sonar_range_min_m) + ")");
    }
    if (sonar.require("ring")) {
      if (const yaml::Node* ring = sonar.list("ring")) {
        for (std::size_t i = 0; i < ring->items.size(); ++i) {
          const MapView t(ring->items[i], yaml::join_path("sonar.ring", std::to_string(i)),
                          robot_keys_at("sonar.ring[]"), d);
          if (!t.valid()) continue;
          model::RobotModel::Sonar s{Vec3::Zero(), 0.0};
          // Both checked (no short circuit), so that both missing keys are reported.
          const bool has_position = t.require("position_m");
          const bool has_yaw = t.require("yaw_deg");
          const bool present = has_position && has_yaw;
          const auto element = read_fields(t, schema::robot_sonar_ring_fields(), s);
          if (present && element.ok("position_m") && element.ok("yaw_deg")) {
            s.yaw_rad = wrap_angle_rad(s.yaw_rad);
            m.sonars.push_back(s);
          }
        }
      }
    }
  }

  std::string mesh_file;
  if (top.require("visual_mesh") && top.string("visual_mesh", mesh_file)) {
    const SourceLocation& at = top.loc_of("visual_mesh");
    const std::filesystem::path resolved = (path.parent_path() / mesh_file).lexically_normal();
    std::error_code ec;
    if (mesh_file.empty()) {
      d.error(at, "'visual_mesh' must not be empty");
    } else if (!std::filesystem::exists(resolved, ec)) {
      d.error(at, "visual mesh '" + mesh_file + "' not found (resolved to '" + resolved.string() +
                      "')");
    } else if (auto mesh = load_mesh(resolved, d, input_limits)) {
      m.visual = std::move(*mesh);
      if (!derive_marker(m))
        d.error(at, "visual mesh '" + mesh_file +
                        "' has no part named 'marker*' (the colour marker's geometry)");
    }
  }
}

}  // namespace

std::optional<model::RobotModel> load_robot_model(const std::filesystem::path& path,
                                                  Diagnostics& diags, const InputLimits& limits) {
  Diagnostics local;
  model::RobotModel m;
  m.source_path = path.string();
  if (auto root = yaml::parse_file(path, local, limits)) read_robot(*root, path, m, local, limits);
  yaml::append_sorted(local, {path.string()}, diags);
  if (!local.ok()) return std::nullopt;
  return m;
}

}  // namespace formsim::io
