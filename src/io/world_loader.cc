#include "io/world_loader.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <system_error>

#include "io/mesh_loader.h"
#include "io/yaml_schema.h"

namespace formsim::io {
namespace {

using yaml::MapView;
using yaml::Node;
using yaml::Range;

const std::vector<std::string> kBuiltinFormations = {"line", "column", "diamond", "wedge",
                                                     "circle"};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

std::string idx_path(const std::string& parent, std::size_t i) {
  return yaml::join_path(parent, std::to_string(i));
}

// The location of `key` in `v` when present, else of the map, else `fallback`.
SourceLocation loc_in(const MapView& v, std::string_view key, const SourceLocation& fallback) {
  if (v.has(key)) return v.get(key)->loc;
  if (v.valid()) return v.loc();
  return fallback;
}

void read_pose(const MapView& parent, Pose2& out) {
  const MapView p = parent.map("pose", {"x", "y", "yaw_deg"});
  p.number("x", out.x_m);
  p.number("y", out.y_m);
  if (p.degrees("yaw_deg", out.yaw_rad)) out.yaw_rad = wrap_angle_rad(out.yaw_rad);
}

struct WorldReader {
  std::filesystem::path dir;
  Diagnostics& d;

  std::filesystem::path resolve(const std::string& rel) const {
    return (dir / rel).lexically_normal();
  }

  void lights(const MapView& top, model::LightsSpec& out) {
    const MapView lights = top.map("lights", {"ambient", "directional"});
    const MapView amb = lights.map("ambient", {"color", "intensity"});
    amb.vec3("color", out.ambient.color, Range::closed(0, 1));
    amb.number("intensity", out.ambient.intensity, Range::ge(0));

    out.directional.clear();
    if (!lights.has("directional")) {
      out.directional.emplace_back();
      return;
    }
    const Node* list = lights.list("directional");
    if (!list) return;
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const MapView l(list->items[i], idx_path(lights.path_of("directional"), i),
                      {"direction", "color", "intensity", "shadows"}, d);
      model::DirectionalLight light;
      if (l.vec3("direction", light.direction_W) && light.direction_W.isZero(0.0))
        d.error(l.loc_of("direction"),
                yaml::quote(l.path_of("direction")) + " must not be all zero");
      l.vec3("color", light.color, Range::closed(0, 1));
      l.number("intensity", light.intensity, Range::ge(0));
      l.boolean("shadows", light.shadows);
      out.directional.push_back(light);
    }
  }

  void obstacles(const MapView& top, std::vector<model::Obstacle>& out) {
    const Node* list = top.list("obstacles");
    if (!list) return;
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const MapView e(list->items[i], idx_path("obstacles", i), {"box", "cylinder", "mesh"}, d);
      if (!e.valid()) continue;
      const int shapes = int(e.has("box")) + int(e.has("cylinder")) + int(e.has("mesh"));
      if (shapes != 1) {
        d.error(e.loc(), yaml::quote(e.path()) +
                             " must have exactly one of the keys box, cylinder, mesh" +
                             (shapes ? std::string(", found ") + std::to_string(shapes) : ""));
        continue;
      }
      model::Obstacle o;
      if (e.has("box")) {
        o.shape = model::ObstacleShape::box;
        const MapView b = e.map("box", {"size_m", "pose", "albedo"});
        b.vec3("size_m", o.box_size_m, Range::gt(0));
        read_pose(b, o.pose_W);
        b.vec3("albedo", o.albedo, Range::closed(0, 1));
      } else if (e.has("cylinder")) {
        o.shape = model::ObstacleShape::cylinder;
        const MapView c = e.map("cylinder", {"radius_m", "height_m", "pose", "albedo"});
        c.number("radius_m", o.cylinder_radius_m, Range::gt(0));
        c.number("height_m", o.cylinder_height_m, Range::gt(0));
        read_pose(c, o.pose_W);
        c.vec3("albedo", o.albedo, Range::closed(0, 1));
      } else {
        o.shape = model::ObstacleShape::mesh;
        const MapView m = e.map("mesh", {"file", "pose", "albedo"});
        read_pose(m, o.pose_W);
        m.vec3("albedo", o.albedo, Range::closed(0, 1));
        std::string file;
        if (m.require("file") && m.string("file", file)) {
          const std::filesystem::path resolved = resolve(file);
          std::error_code ec;
          if (file.empty()) {
            d.error(m.loc_of("file"), yaml::quote(m.path_of("file")) + " must not be empty");
          } else if (!std::filesystem::exists(resolved, ec)) {
            d.error(m.loc_of("file"),
                    "mesh file '" + file + "' not found (resolved to '" + resolved.string() + "')");
          } else {
            o.mesh_path = std::filesystem::absolute(resolved, ec).lexically_normal().string();
            if (auto mesh = load_mesh(resolved, d)) o.mesh = std::move(*mesh);
          }
        }
      }
      out.push_back(std::move(o));
    }
  }

  void robot_model(const MapView& top, model::RobotModel& out) {
    std::string file;
    if (!top.require("robot_model") || !top.string("robot_model", file)) return;
    const SourceLocation at = top.loc_of("robot_model");
    if (file.empty()) {
      d.error(at, "'robot_model' must not be empty");
      return;
    }
    const std::filesystem::path resolved = resolve(file);
    std::error_code ec;
    if (!std::filesystem::exists(resolved, ec)) {
      d.error(at, "robot model file '" + file + "' not found (resolved to '" + resolved.string() +
                      "')");
      return;
    }
    if (auto m = load_robot_model(resolved, d)) out = std::move(*m);
  }

  void robots(const MapView& top, std::vector<model::RobotStart>& out) {
    if (!top.require("robots")) return;
    const MapView r = top.map("robots", {"ids", "start", "list"});
    if (!r.valid()) return;
    const bool has_ids = r.has("ids"), has_start = r.has("start"), has_list = r.has("list");
    // id -> where it was first given
    std::map<int, SourceLocation> seen;
    bool ok = true;
    auto add_id = [&](int id, const SourceLocation& at) {
      const auto [it, inserted] = seen.emplace(id, at);
      if (!inserted) {
        std::string msg = "duplicate robot id " + std::to_string(id);
        if (it->second.line > 0)
          msg += " (first at " + yaml::location_text(it->second, at.file) + ")";
        d.error(at, msg);
        ok = false;
      }
      return inserted;
    };

    if (has_list && (has_ids || has_start)) {
      d.error(r.loc(), "'robots' takes either 'ids' with 'start' or 'list', not both");
      return;
    }
    if (has_list) {
      const Node* list = r.list("list");
      if (!list) return;
      for (std::size_t i = 0; i < list->items.size(); ++i) {
        const MapView e(list->items[i], idx_path("robots.list", i),
                        {"id", "pose", "heading_random_deg"}, d);
        if (!e.valid()) {
          ok = false;
          continue;
        }
        model::RobotStart s;
        const bool have_id = e.require("id") && e.integer("id", s.id, Range::gt(0));
        e.require("pose");
        read_pose(e, s.pose_W);
        double half_deg = 0.0;
        if (e.number("heading_random_deg", half_deg, Range::closed(0, 180)) && half_deg > 0)
          s.yaw_random_half_range_rad = deg_to_rad(half_deg);
        if (!have_id || !add_id(s.id, e.loc_of("id"))) {
          ok = false;
          continue;
        }
        out.push_back(s);
      }
      if (ok && out.empty())
        d.error(r.loc_of("list"), "'robots.list' must hold at least one robot");
    } else if (has_ids || has_start) {
      r.require("ids");
      r.require("start");
      std::vector<int> ids;
      if (const Node* list = r.list("ids")) {
        for (std::size_t i = 0; i < list->items.size(); ++i) {
          const Node& item = list->items[i];
          const auto id = yaml::read_int(item, idx_path("robots.ids", i), Range::gt(0), d);
          if (id && add_id(*id, item.loc))
            ids.push_back(*id);
          else
            ok = false;
        }
        if (ok && list->items.empty())
          d.error(list->loc, "'robots.ids' must hold at least one robot id");
      }
      const MapView s =
          r.map("start", {"layout", "spacing_m", "origin", "heading_deg", "heading_random_deg"});
      std::string layout;
      double spacing = 0.7, heading = 0.0, half_deg = 0.0;
      Vec2 origin(0, 0);
      if (s.require("layout") && s.string("layout", layout) && layout != "line" &&
          layout != "column") {
        d.error(s.loc_of("layout"),
                "unknown layout '" + layout +
                    "' for 'robots.start.layout' (expected one of: line, column)");
        layout.clear();
      }
      s.number("spacing_m", spacing, Range::gt(0));
      const MapView o = s.map("origin", {"x", "y"});
      o.number("x", origin.x());
      o.number("y", origin.y());
      s.number("heading_deg", heading);
      s.number("heading_random_deg", half_deg, Range::closed(0, 180));
      std::sort(ids.begin(), ids.end());
      const double n = static_cast<double>(ids.size());
      for (std::size_t i = 0; i < ids.size(); ++i) {
        model::RobotStart st;
        st.id = ids[i];
        const double k = static_cast<double>(i);
        if (layout == "column") {
          st.pose_W.x_m = origin.x() - k * spacing;
          st.pose_W.y_m = origin.y();
        } else {  // line: lowest id on the left (+y)
          st.pose_W.x_m = origin.x();
          st.pose_W.y_m = origin.y() + (0.5 * (n - 1.0) - k) * spacing;
        }
        st.pose_W.yaw_rad = wrap_angle_rad(deg_to_rad(heading));
        if (half_deg > 0) st.yaw_random_half_range_rad = deg_to_rad(half_deg);
        out.push_back(st);
      }
    } else {
      d.error(r.loc(), "'robots' needs either 'ids' with 'start', or 'list'");
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  }

  void formation(const MapView& top, model::FormationSpec& out) {
    const MapView f = top.map("formation", {"initial", "d_desired_m", "custom"});
    f.number("d_desired_m", out.d_desired_m, Range::gt(0));
    std::vector<std::string> names = kBuiltinFormations;
    if (const Node* list = f.list("custom")) {
      std::map<std::string, SourceLocation> seen;
      for (std::size_t i = 0; i < list->items.size(); ++i) {
        const MapView c(list->items[i], idx_path("formation.custom", i),
                        {"name", "centred", "left_camangles_deg", "right_camangles_deg"}, d);
        if (!c.valid()) continue;
        model::FormationDef def;
        if (c.require("name") && c.string("name", def.name)) {
          const SourceLocation at = c.loc_of("name");
          if (def.name.empty()) {
            d.error(at, yaml::quote(c.path_of("name")) + " must not be empty");
          } else if (const auto [it, inserted] = seen.emplace(def.name, at); !inserted) {
            std::string msg = "duplicate custom formation '" + def.name + "'";
            if (it->second.line > 0)
              msg += " (first at " + yaml::location_text(it->second, at.file) + ")";
            d.error(at, msg);
          } else if (std::find(names.begin(), names.end(), def.name) == names.end()) {
            names.push_back(def.name);
          }
        }
        c.boolean("centred", def.centred);
        auto camangles = [&](std::string_view key, std::vector<double>& dst) {
          const Node* n = c.get(key);
          if (!n) return;
          if (auto v = yaml::read_number_list(*n, c.path_of(key), Range::open(-180, 180), d))
            for (double deg : *v) dst.push_back(deg_to_rad(deg));
        };
        camangles("left_camangles_deg", def.left_camangle_rad);
        camangles("right_camangles_deg", def.right_camangle_rad);
        auto given = [&](std::string_view key) {  // a non-empty list
          const Node* n = c.get(key);
          return n && n->is_sequence() && !n->items.empty();
        };
        auto not_a_list = [&](std::string_view key) {  // reported already
          const Node* n = c.get(key);
          return n && !n->is_sequence();
        };
        const std::string left_path = c.path_of("left_camangles_deg");
        const std::string right_path = c.path_of("right_camangles_deg");
        if (!def.centred && given("left_camangles_deg"))
          d.error(c.loc_of("left_camangles_deg"),
                  yaml::quote(left_path) + " must be empty for a formation that is not centred");
        if (def.centred && !given("left_camangles_deg") && !not_a_list("left_camangles_deg"))
          d.error(
              c.loc_of("left_camangles_deg"),
              yaml::quote(left_path) + " must list at least one camangle for a centred formation");
        if (!given("right_camangles_deg") && !not_a_list("right_camangles_deg"))
          d.error(c.loc_of("right_camangles_deg"),
                  yaml::quote(right_path) + " must list at least one camangle");
        out.custom.push_back(std::move(def));
      }
    }
    if (f.string("initial", out.initial) &&
        std::find(names.begin(), names.end(), out.initial) == names.end()) {
      d.error(f.loc_of("initial"),
              "unknown formation '" + out.initial +
                  "' for 'formation.initial' (expected one of: " + join(names) + ")");
    }
  }

  void read(const Node& root, model::World& w) {
    const MapView top(
        root, "",
        {"name", "physics", "duration", "floor", "lights", "obstacles", "robot_model", "robots",
         "camera", "laser", "controller", "formation", "evaluation", "perception"},
        d);
    if (!top.valid()) return;

    if (top.require("name") && top.string("name", w.name) && w.name.empty())
      d.error(top.loc_of("name"), "'name' must not be empty");

    const MapView physics = top.map("physics", {"step_hz", "solver_iterations"});
    const bool step_ok =
        physics.number("step_hz", w.physics.step_hz, Range::open_closed(0, 10000)) ||
        !physics.has("step_hz");
    physics.integer("solver_iterations", w.physics.solver_iterations, Range::ge(1));

    const MapView duration = top.map("duration", {"conductor_travel_m", "max_sim_s"});
    duration.number("conductor_travel_m", w.duration.conductor_travel_m, Range::gt(0));
    duration.number("max_sim_s", w.duration.max_sim_s, Range::gt(0));

    const MapView floor = top.map("floor", {"size_m", "albedo"});
    floor.vec2("size_m", w.floor.size_m, Range::gt(0));
    floor.vec3("albedo", w.floor.albedo, Range::closed(0, 1));

    lights(top, w.lights);
    obstacles(top, w.obstacles);
    robot_model(top, w.robot);
    robots(top, w.robots);

    const MapView cam = top.map("camera", {"width", "height", "hfov_deg", "rate_hz", "pan_max_deg",
                                           "pan_speed_max_deg_s", "near_m", "far_m"});
    cam.integer("width", w.camera.width_px, Range::closed(16, 4096));
    cam.integer("height", w.camera.height_px, Range::closed(16, 4096));
    cam.degrees("hfov_deg", w.camera.hfov_rad, Range::open(0, 170));
    const bool cam_rate_ok =
        cam.number("rate_hz", w.camera.rate_hz, Range::gt(0)) || !cam.has("rate_hz");
    cam.degrees("pan_max_deg", w.camera.pan_max_rad, Range::closed(0, 180));
    cam.degrees("pan_speed_max_deg_s", w.camera.pan_speed_max_rad_s, Range::gt(0));
    const bool near_ok = cam.number("near_m", w.camera.near_m, Range::gt(0)) || !cam.has("near_m");
    const bool far_ok = cam.number("far_m", w.camera.far_m, Range::gt(0)) || !cam.has("far_m");
    if (near_ok && far_ok && !(w.camera.far_m > w.camera.near_m)) {
      d.error(loc_in(cam, cam.has("far_m") ? "far_m" : "near_m", top.loc()),
              "'camera.far_m' (" + yaml::format_number(w.camera.far_m) +
                  ") must be greater than 'camera.near_m' (" +
                  yaml::format_number(w.camera.near_m) + ")");
    }

    const MapView laser = top.map("laser", {"fov_deg", "beams", "range_m", "rate_hz"});
    laser.degrees("fov_deg", w.laser.fov_rad, Range::open_closed(0, 360));
    laser.integer("beams", w.laser.beams, Range::ge(2));
    laser.number("range_m", w.laser.range_m, Range::gt(0));
    const bool laser_rate_ok =
        laser.number("rate_hz", w.laser.rate_hz, Range::gt(0)) || !laser.has("rate_hz");

    const MapView ctl =
        top.map("controller",
                {"rate_hz", "conductor_speed_m_s", "follower_speed_max_m_s", "rspeed_max_deg_s",
                 "k_bearing", "k_distance", "k_pan", "pan_near_factor", "search_pan_speed_deg_s"});
    auto& c = w.controller;
    const bool ctl_rate_ok = ctl.number("rate_hz", c.rate_hz, Range::gt(0)) || !ctl.has("rate_hz");
    ctl.number("conductor_speed_m_s", c.conductor_speed_m_s, Range::ge(0));
    ctl.number("follower_speed_max_m_s", c.follower_speed_max_m_s, Range::gt(0));
    ctl.degrees("rspeed_max_deg_s", c.rspeed_max_rad_s, Range::gt(0));
    ctl.number("k_bearing", c.k_bearing, Range::ge(0));
    ctl.number("k_distance", c.k_distance, Range::ge(0));
    ctl.number("k_pan", c.k_pan, Range::ge(0));
    ctl.number("pan_near_factor", c.pan_near_factor, Range::ge(1));
    ctl.degrees("search_pan_speed_deg_s", c.search_pan_speed_rad_s, Range::gt(0));

    formation(top, w.formation);

    const MapView ev = top.map("evaluation", {"eps_d1_frac", "eps_d2_frac", "eps_a_deg"});
    ev.number("eps_d1_frac", w.evaluation.eps_d1_frac, Range::open(0, 1));
    ev.number("eps_d2_frac", w.evaluation.eps_d2_frac, Range::open(0, 1));
    ev.degrees("eps_a_deg", w.evaluation.eps_a_rad, Range::gt(0));

    std::string perception;
    if (top.string("perception", perception)) {
      if (perception == "oracle")
        d.error(top.loc_of("perception"), "perception 'oracle' is not implemented yet");
      else if (perception != "vision")
        d.error(top.loc_of("perception"),
                "unknown perception '" + perception + "' (expected vision)");
    }
    w.perception = model::Perception::vision;

    // Cross-field checks, each located at the key most likely to be wrong.
    const SourceLocation ctl_rate_at =
        ctl.has("rate_hz") ? ctl.loc_of("rate_hz") : loc_in(physics, "step_hz", top.loc());
    if (step_ok && ctl_rate_ok) {
      const double ratio = w.physics.step_hz / c.rate_hz;
      const double k = std::round(ratio);
      if (k < 1.0 || std::fabs(ratio - k) > 1e-9 * std::max(1.0, ratio)) {
        d.error(ctl_rate_at, "'controller.rate_hz' (" + yaml::format_number(c.rate_hz) +
                                 ") must divide 'physics.step_hz' (" +
                                 yaml::format_number(w.physics.step_hz) +
                                 ") into a whole number of physics steps");
      }
    }
    auto same_rate = [&](const MapView& v, const std::string& name, bool rate_ok, double rate) {
      if (!rate_ok || !ctl_rate_ok || rate == c.rate_hz) return;
      d.error(v.has("rate_hz") ? v.loc_of("rate_hz") : ctl_rate_at,
              yaml::quote(name + ".rate_hz") + " (" + yaml::format_number(rate) +
                  ") must equal 'controller.rate_hz' (" + yaml::format_number(c.rate_hz) +
                  ") for now");
    };
    same_rate(cam, "camera", cam_rate_ok, w.camera.rate_hz);
    same_rate(laser, "laser", laser_rate_ok, w.laser.rate_hz);
  }
};

}  // namespace

std::optional<model::World> load_world(const std::filesystem::path& path,
                                       const std::vector<std::string>& overrides,
                                       Diagnostics& diags) {
  Diagnostics local;
  std::vector<std::string> order;
  for (const auto& o : overrides) order.push_back(yaml::override_origin(o));
  order.push_back(path.string());

  model::World w;
  w.source_path = path.string();
  if (std::optional<Node> root = yaml::parse_file(path, local)) {
    if (root->is_map()) {
      for (const auto& o : overrides) yaml::apply_override(*root, o, local);
    }
    WorldReader reader{path.parent_path(), local};
    reader.read(*root, w);
  } else {
    // Still report malformed overrides.
    Node scratch;
    for (const auto& o : overrides) yaml::apply_override(scratch, o, local);
  }
  yaml::append_sorted(local, order, diags);
  if (!local.ok()) return std::nullopt;
  return w;
}

}  // namespace formsim::io
