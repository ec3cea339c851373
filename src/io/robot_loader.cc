// load_robot_model (declared in world_loader.h): the robot description YAML.
#include <algorithm>
#include <limits>
#include <system_error>

#include "io/mesh_loader.h"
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
                Diagnostics& d) {
  const MapView top(
      root, "",
      {"name", "visual_mesh", "chassis", "wheels", "caster", "limits", "sensors", "sonar"}, d);
  if (!top.valid()) return;

  if (top.require("name") && top.string("name", m.name) && m.name.empty())
    d.error(top.loc_of("name"), "'name' must not be empty");

  const MapView chassis = top.map("chassis", {"size_m", "center_m", "mass_kg"});
  chassis.vec3("size_m", m.chassis_size_m, Range::gt(0));
  chassis.vec3("center_m", m.chassis_center_B_m);
  chassis.number("mass_kg", m.chassis_mass_kg, Range::gt(0));

  const MapView wheels =
      top.map("wheels", {"radius_m", "width_m", "mass_kg", "track_m", "friction", "max_torque_nm"});
  wheels.number("radius_m", m.wheel_radius_m, Range::gt(0));
  wheels.number("width_m", m.wheel_width_m, Range::gt(0));
  wheels.number("mass_kg", m.wheel_mass_kg, Range::gt(0));
  wheels.number("track_m", m.track_m, Range::gt(0));
  wheels.number("friction", m.wheel_friction, Range::ge(0));
  wheels.number("max_torque_nm", m.wheel_max_torque_nm, Range::gt(0));

  const MapView caster = top.map("caster", {"radius_m", "center_m", "mass_kg"});
  caster.number("radius_m", m.caster_radius_m, Range::gt(0));
  caster.vec3("center_m", m.caster_center_B_m);
  caster.number("mass_kg", m.caster_mass_kg, Range::gt(0));

  const MapView limits = top.map("limits", {"max_speed_m_s", "max_rspeed_deg_s"});
  limits.number("max_speed_m_s", m.max_speed_m_s, Range::gt(0));
  limits.degrees("max_rspeed_deg_s", m.max_rspeed_rad_s, Range::gt(0));

  const MapView sensors = top.map("sensors", {"camera_mount_m", "laser_mount_m"});
  sensors.vec3("camera_mount_m", m.camera_mount_B_m);
  sensors.vec3("laser_mount_m", m.laser_mount_B_m);

  // Optional: absent means no sonar.
  const MapView sonar = top.map("sonar", {"range_min_m", "range_max_m", "ring"});
  if (sonar.valid()) {
    const bool min_ok =
        sonar.number("range_min_m", m.sonar_range_min_m, Range::gt(0)) || !sonar.has("range_min_m");
    const bool max_ok =
        sonar.number("range_max_m", m.sonar_range_max_m, Range::gt(0)) || !sonar.has("range_max_m");
    if (min_ok && max_ok && !(m.sonar_range_max_m > m.sonar_range_min_m)) {
      d.error(sonar.loc_of(sonar.has("range_max_m") ? "range_max_m" : "range_min_m"),
              "'sonar.range_max_m' (" + yaml::format_number(m.sonar_range_max_m) +
                  ") must be greater than 'sonar.range_min_m' (" +
                  yaml::format_number(m.sonar_range_min_m) + ")");
    }
    if (sonar.require("ring")) {
      if (const yaml::Node* ring = sonar.list("ring")) {
        for (std::size_t i = 0; i < ring->items.size(); ++i) {
          const MapView t(ring->items[i], yaml::join_path("sonar.ring", std::to_string(i)),
                          {"position_m", "yaw_deg"}, d);
          if (!t.valid()) continue;
          model::RobotModel::Sonar s{Vec3::Zero(), 0.0};
          const bool pos_ok = t.require("position_m") && t.vec3("position_m", s.position_B_m);
          const bool yaw_ok = t.require("yaw_deg") && t.degrees("yaw_deg", s.yaw_rad);
          if (pos_ok && yaw_ok) {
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
    } else if (auto mesh = load_mesh(resolved, d)) {
      m.visual = std::move(*mesh);
      if (!derive_marker(m))
        d.error(at, "visual mesh '" + mesh_file +
                        "' has no part named 'marker*' (the colour marker's geometry)");
    }
  }
}

}  // namespace

std::optional<model::RobotModel> load_robot_model(const std::filesystem::path& path,
                                                  Diagnostics& diags) {
  Diagnostics local;
  model::RobotModel m;
  m.source_path = path.string();
  if (auto root = yaml::parse_file(path, local)) read_robot(*root, path, m, local);
  yaml::append_sorted(local, {path.string()}, diags);
  if (!local.ok()) return std::nullopt;
  return m;
}

}  // namespace formsim::io
