// load_robot_model (declared in world_loader.h): the robot description YAML.
#include <algorithm>
#include <limits>
#include <string>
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

// Whether every vertex of `far` lies within the radius about B's z axis and the height range of
// the body parts of `full` (1 mm of slack for the files' rounding).
bool within_body_bounds(const model::Mesh& far, const model::Mesh& full) {
  double radius = 0.0, z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (const model::MeshPart& part : full.parts) {
    if (part.role != model::PartRole::body) continue;
    for (const Vec3f& p : part.positions_m) {
      radius = std::max(radius, static_cast<double>(p.head<2>().norm()));
      z_lo = std::min(z_lo, static_cast<double>(p.z()));
      z_hi = std::max(z_hi, static_cast<double>(p.z()));
    }
  }
  constexpr double kSlack_m = 1e-3;
  for (const model::MeshPart& part : far.parts)
    for (const Vec3f& p : part.positions_m)
      if (p.head<2>().norm() > radius + kSlack_m || p.z() < z_lo - kSlack_m ||
          p.z() > z_hi + kSlack_m)
        return false;
  return true;
}

// The mesh file named by `key` of `map` (its dotted name `label`, the file called `noun` in
// messages), resolved beside the robot file; nullopt, with an error at the key, when the name
// is empty or the file missing or unreadable. `file` is the name as written.
std::optional<model::Mesh> read_mesh_file(const MapView& map, const char* key, const char* label,
                                          const char* noun, const std::filesystem::path& path,
                                          Diagnostics& d, const InputLimits& input_limits,
                                          std::string& file) {
  if (!map.string(key, file)) return std::nullopt;
  const SourceLocation& at = map.loc_of(key);
  const std::filesystem::path resolved = (path.parent_path() / file).lexically_normal();
  std::error_code ec;
  if (file.empty()) {
    d.error(at, std::string("'") + label + "' must not be empty");
  } else if (!std::filesystem::exists(resolved, ec)) {
    d.error(at, std::string(noun) + " '" + file + "' not found (resolved to '" + resolved.string() +
                    "')");
  } else {
    return load_mesh(resolved, d, input_limits);
  }
  return std::nullopt;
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

  std::string file;
  if (top.require("visual_mesh")) {
    if (auto mesh = read_mesh_file(top, "visual_mesh", "visual_mesh", "visual mesh", path, d,
                                   input_limits, file)) {
      m.visual = std::move(*mesh);
      if (!derive_marker(m))
        d.error(top.loc_of("visual_mesh"),
                "visual mesh '" + file +
                    "' has no part named 'marker*' (the colour marker's geometry)");
    }
  }

  // Optional: absent means every robot is drawn in full.
  const MapView far = top.map("far_visual", robot_keys_at("far_visual"));
  if (far.valid()) {
    const bool has_mesh = far.require("mesh");
    const bool has_below = far.require("below_px");
    read_fields(far, schema::robot_far_visual_fields(), m);
    // Without a visual mesh (its error is reported) there is no body to hold the far one to.
    if (has_mesh && has_below && !m.visual.parts.empty()) {
      if (auto mesh = read_mesh_file(far, "mesh", "far_visual.mesh", "far visual mesh", path, d,
                                     input_limits, file)) {
        bool body_only = true;
        for (const model::MeshPart& part : mesh->parts)
          body_only &= part.role == model::PartRole::body;
        if (!body_only)
          d.error(far.loc_of("mesh"),
                  "'far_visual.mesh' stands in for the body only: it must have no part named "
                  "'marker*' or 'ptz*' (those are always drawn from 'visual_mesh')");
        else if (!within_body_bounds(*mesh, m.visual))
          d.error(far.loc_of("mesh"),
                  "'far_visual.mesh' reaches outside the visual mesh's body (its radius about "
                  "the z axis or its height): the renderer culls robots by the visual mesh");
        else
          m.far_visual = std::move(*mesh);
      }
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
