#include "io/world_loader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <system_error>

#include "formation/builtin.h"
#include "io/mesh_loader.h"
#include "io/world_reader.h"
#include "io/world_schema.h"
#include "io/yaml_schema.h"

namespace formsim::io::detail {

void WorldReader::lights(const MapView& top, model::LightsSpec& out) {
  const MapView lights = top.map("lights", keys_at("lights"));
  read_fields(lights.map("ambient", keys_at("lights.ambient")), schema::ambient_fields(),
              out.ambient);

  out.point.clear();
  if (const Node* points = lights.list("point")) {
    if (points->items.size() > model::kMaxPointLights)
      d.error(lights.loc_of("point"), yaml::quote(lights.path_of("point")) + " has " +
                                          std::to_string(points->items.size()) +
                                          " lights; at most " +
                                          std::to_string(model::kMaxPointLights) + " are drawn");
    for (std::size_t i = 0; i < points->items.size(); ++i) {
      const MapView l(points->items[i], idx_path(lights.path_of("point"), i),
                      keys_at("lights.point[]"), d);
      model::PointLight light;
      l.require("position");
      read_fields(l, schema::point_light_fields(), light);
      out.point.push_back(light);
    }
  }

  out.directional.clear();
  if (!lights.has("directional")) {
    out.directional.emplace_back();
    return;
  }
  const Node* list = lights.list("directional");
  if (!list) return;
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const MapView l(list->items[i], idx_path(lights.path_of("directional"), i),
                    keys_at("lights.directional[]"), d);
    model::DirectionalLight light;
    const auto read = read_fields(l, schema::directional_light_fields(), light);
    if (l.has("direction") && read.ok("direction") && light.direction_W.isZero(0.0))
      d.error(l.loc_of("direction"), yaml::quote(l.path_of("direction")) + " must not be all zero");
    out.directional.push_back(light);
  }
}

void WorldReader::camera_optics(const MapView& cam, model::CameraSpec& c) {
  double fx = 0.0, fy = 0.0;
  if (cam.number("fx_px", fx, Range::gt(0))) {
    c.fx_px = fx;
    if (cam.has("hfov_deg"))
      d.error(cam.loc_of("fx_px"), "give either 'camera.hfov_deg' or 'camera.fx_px', not both");
  }
  if (cam.number("fy_px", fy, Range::gt(0))) c.fy_px = fy;
  if (c.fx_px) c.hfov_rad = 2.0 * std::atan(0.5 * c.width_px / *c.fx_px);  // kept consistent
  Vec2 pp;
  if (cam.vec2("principal_point_px", pp)) {
    if (pp.x() < 0 || pp.x() > c.width_px || pp.y() < 0 || pp.y() > c.height_px)
      d.error(cam.loc_of("principal_point_px"),
              "'camera.principal_point_px' must lie in the image (0..width, 0..height)");
    c.principal_point_px = pp;
  }

  const MapView ptz = cam.map("ptz", keys_at("camera.ptz"));
  std::string mode;
  if (ptz.string("mode", mode)) {
    if (mode == "position")
      c.ptz.mode = PtzMode::position;
    else if (mode == "velocity")
      c.ptz.mode = PtzMode::velocity;
    else
      d.error(ptz.loc_of("mode"),
              "unknown ptz mode " + yaml::quote(mode) + " (expected one of: position, velocity)");
  }
  read_fields(ptz, schema::ptz_fields(), c.ptz);

  const MapView fx_map = cam.map("effects", keys_at("camera.effects"));
  read_fields(fx_map, schema::effects_fields(), c.effects);
  read_fields(fx_map.map("distortion", keys_at("camera.effects.distortion")),
              schema::distortion_fields(), c.effects.distortion);

  const MapView ae = fx_map.map("auto_exposure", keys_at("camera.effects.auto_exposure"));
  const auto ae_read = read_fields(ae, schema::auto_exposure_fields(), c.effects.auto_exposure);
  if (ae.has("min_ev") && ae.has("max_ev") && ae_read.ok("min_ev") && ae_read.ok("max_ev") &&
      c.effects.auto_exposure.min_ev > c.effects.auto_exposure.max_ev)
    d.error(ae.loc_of("min_ev"), "'camera.effects.auto_exposure.min_ev' must be <= max_ev");
  const auto one_of = [&](const MapView& m, std::string_view key,
                          const std::vector<std::string_view>& names, auto set) {
    std::string word;
    if (!m.string(key, word)) return;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (word == names[i]) return set(i);
    std::string list;
    for (const auto n : names) list += (list.empty() ? "" : ", ") + std::string(n);
    std::string msg = "unknown ";
    msg += key;
    msg += " " + yaml::quote(word) + " in " + yaml::quote(m.path());
    msg += " (expected one of: " + list + ")";
    d.error(m.loc_of(key), msg);
  };
  const MapView bayer = fx_map.map("bayer", keys_at("camera.effects.bayer"));
  one_of(bayer, "pattern", {"none", "rggb", "bggr", "grbg", "gbrg"},
         [&](std::size_t i) { c.effects.bayer = static_cast<BayerPattern>(i); });
  one_of(bayer, "demosaic", {"bilinear", "vng", "edge_aware"},
         [&](std::size_t i) { c.effects.demosaic = static_cast<Demosaic>(i); });
  const MapView rs = fx_map.map("rolling_shutter", keys_at("camera.effects.rolling_shutter"));
  const auto rs_read = read_fields(rs, schema::rolling_shutter_fields(), c.effects.rolling_shutter);
  one_of(rs, "direction", {"top_to_bottom", "bottom_to_top"},
         [&](std::size_t i) { c.effects.rolling_shutter.bottom_to_top = i == 1; });
  if (rs.has("bands") && rs_read.ok("bands") && c.effects.rolling_shutter.bands > c.height_px) {
    std::string msg = "'camera.effects.rolling_shutter.bands' must be <= camera.height (";
    msg += std::to_string(c.height_px);
    msg += ")";
    d.error(rs.loc_of("bands"), msg);
  }
}

void WorldReader::obstacles(const MapView& top, std::vector<model::Obstacle>& out) {
  const Node* list = top.list("obstacles");
  if (!list) return;
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const MapView e(list->items[i], idx_path("obstacles", i), keys_at("obstacles[]"), d);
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
      const MapView b = e.map("box", keys_at("obstacles[].box"));
      b.vec3("size_m", o.box_size_m, Range::gt(0));
      if (Vec2 f; b.vec2("footprint_robot_sizes", f, Range::gt(0)))
        robot_sized_boxes.emplace_back(out.size(), f);
      read_pose(b, "obstacles[].box", o.pose_W);
      b.vec3("albedo", o.albedo, Range::closed(0, 1));
    } else if (e.has("cylinder")) {
      o.shape = model::ObstacleShape::cylinder;
      const MapView c = e.map("cylinder", keys_at("obstacles[].cylinder"));
      c.number("radius_m", o.cylinder_radius_m, Range::gt(0));
      c.number("height_m", o.cylinder_height_m, Range::gt(0));
      read_pose(c, "obstacles[].cylinder", o.pose_W);
      c.vec3("albedo", o.albedo, Range::closed(0, 1));
    } else {
      o.shape = model::ObstacleShape::mesh;
      const MapView m = e.map("mesh", keys_at("obstacles[].mesh"));
      read_pose(m, "obstacles[].mesh", o.pose_W);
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
          if (auto mesh = load_mesh(resolved, d, limits)) o.mesh = std::move(*mesh);
        }
      }
    }
    out.push_back(std::move(o));
  }
}

void WorldReader::robot_model(const MapView& top, model::RobotModel& out) {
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
    d.error(at,
            "robot model file '" + file + "' not found (resolved to '" + resolved.string() + "')");
    return;
  }
  if (auto m = load_robot_model(resolved, d, limits)) out = std::move(*m);
}

bool WorldReader::claim_id(std::map<int, SourceLocation>& ids, int id, const SourceLocation& at) {
  const auto [it, inserted] = ids.emplace(id, at);
  if (!inserted) {
    std::string msg = "duplicate robot id " + std::to_string(id);
    if (it->second.line > 0) msg += " (first at " + yaml::location_text(it->second, at.file) + ")";
    d.error(at, msg);
  }
  return inserted;
}

bool WorldReader::robot_start(const MapView& e, const std::string& schema_path,
                              model::RobotStart& s) {
  const bool have_id = e.require("id") && e.integer("id", s.id, Range::gt(0));
  e.require("pose");
  read_pose(e, schema_path, s.pose_W);
  double half_deg = 0.0;
  if (e.number("heading_random_deg", half_deg, Range::closed(0, 180)) && half_deg > 0)
    s.yaw_random_half_range_rad = deg_to_rad(half_deg);
  return have_id;
}

void WorldReader::robots(const MapView& top, std::vector<model::RobotStart>& out) {
  if (!top.require("robots")) return;
  const MapView r = top.map("robots", keys_at("robots"));
  if (!r.valid()) return;
  const bool has_ids = r.has("ids"), has_start = r.has("start"), has_list = r.has("list");
  bool ok = true;
  auto add_id = [&](int id, const SourceLocation& at) {
    const bool inserted = claim_id(robot_ids, id, at);
    ok = ok && inserted;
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
      const MapView e(list->items[i], idx_path("robots.list", i), keys_at("robots.list[]"), d);
      if (!e.valid()) {
        ok = false;
        continue;
      }
      model::RobotStart s;
      const bool have_id = robot_start(e, "robots.list[]", s);
      if (!have_id || !add_id(s.id, e.loc_of("id"))) {
        ok = false;
        continue;
      }
      out.push_back(s);
    }
    if (ok && out.empty()) d.error(r.loc_of("list"), "'robots.list' must hold at least one robot");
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
    const MapView s = r.map("start", keys_at("robots.start"));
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
    const MapView o = s.map("origin", keys_at("robots.start.origin"));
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

void WorldReader::read(const Node& root, model::World& w) {
  const MapView top(root, "", keys_at(""), d);
  if (!top.valid()) return;

  if (top.require("name") && top.string("name", w.name) && w.name.empty())
    d.error(top.loc_of("name"), "'name' must not be empty");

  const MapView physics = top.map("physics", keys_at("physics"));
  const bool step_ok = read_fields(physics, schema::physics_fields(), w.physics).ok("step_hz");
  read_fields(top.map("duration", keys_at("duration")), schema::duration_fields(), w.duration);
  read_fields(top.map("floor", keys_at("floor")), schema::floor_fields(), w.floor);

  lights(top, w.lights);
  obstacles(top, w.obstacles);
  robot_model(top, w.robot);
  // Robot-sized obstacles follow the robot model, whichever the world (or --set) names.
  const double robot_size_m = model::body_geometry(w.robot).robot_size_m;
  for (const auto& [i, f] : robot_sized_boxes)
    w.obstacles[i].box_size_m.head<2>() = f * robot_size_m;
  const std::size_t errors_before_robots = d.items().size();
  robots(top, w.robots);
  robots_ok = d.items().size() == errors_before_robots && !w.robots.empty();

  const MapView cam = top.map("camera", keys_at("camera"));
  const auto cam_read = read_fields(cam, schema::camera_fields(), w.camera);
  read_fields(cam, schema::pan_limit_fields(), w.camera.ptz);
  const bool cam_rate_ok = cam_read.ok("rate_hz");
  const bool near_ok = cam_read.ok("near_m"), far_ok = cam_read.ok("far_m");
  if (near_ok && far_ok && !(w.camera.far_m > w.camera.near_m)) {
    d.error(loc_in(cam, cam.has("far_m") ? "far_m" : "near_m", top.loc()),
            "'camera.far_m' (" + yaml::format_number(w.camera.far_m) +
                ") must be greater than 'camera.near_m' (" + yaml::format_number(w.camera.near_m) +
                ")");
  }

  camera_optics(cam, w.camera);

  const MapView laser = top.map("laser", keys_at("laser"));
  const bool laser_rate_ok = read_fields(laser, schema::laser_fields(), w.laser).ok("rate_hz");
  const MapView sonar = top.map("sonar", keys_at("sonar"));
  const bool sonar_rate_ok = read_fields(sonar, schema::sonar_fields(), w.sonar).ok("rate_hz");
  const MapView odometry = top.map("odometry", keys_at("odometry"));
  const bool odometry_rate_ok =
      read_fields(odometry, schema::odometry_fields(), w.odometry).ok("rate_hz");

  const MapView ctl = top.map("controller", keys_at("controller"));
  auto& c = w.controller;
  const bool ctl_rate_ok = read_fields(ctl, schema::controller_fields(), c).ok("rate_hz");
  read_fields(ctl.map("regain", keys_at("controller.regain")), schema::regain_fields(), c.regain);

  const MapView radio = top.map("radio", keys_at("radio"));
  auto& ra = w.radio;
  const auto radio_read = read_fields(radio, schema::radio_fields(), ra);
  const bool hb_ok = radio_read.ok("heartbeat_hz"), cm_ok = radio_read.ok("conductor_msg_hz");
  const bool timeout_ok = radio_read.ok("timeout_s");

  formation(top, w.formation);
  events(top, w.events);
  // After the events: a plugin may drive a robot that an event adds.
  plugins(ctl, true, w.controller_plugins);

  std::string removal;
  if (top.string("removal", removal)) {
    if (removal == "remove")
      w.removal = model::RemovalMode::remove;
    else if (removal == "inert")
      w.removal = model::RemovalMode::inert;
    else
      d.error(top.loc_of("removal"),
              "unknown removal mode '" + removal + "' (expected one of: remove, inert)");
  }

  read_fields(top.map("evaluation", keys_at("evaluation")), schema::evaluation_fields(),
              w.evaluation);

  std::string perception;
  if (top.string("perception", perception)) {
    if (perception == "oracle")
      w.perception = model::Perception::oracle;
    else if (perception == "vision")
      w.perception = model::Perception::vision;
    else
      d.error(top.loc_of("perception"),
              "unknown perception '" + perception + "' (expected one of: vision, oracle)");
  }
  read_fields(top.map("oracle", keys_at("oracle")), schema::oracle_fields(), w.oracle);

  const MapView det = top.map("detector", keys_at("detector"));
  const auto det_read = read_fields(det, schema::detector_fields(), w.detector);
  plugins(det, false, w.detector_plugins);
  std::string mask;
  if (det.string("mask", mask)) {
    if (mask == "threshold")
      w.detector.mask = BlobMask::threshold;
    else if (mask == "hysteresis")
      w.detector.mask = BlobMask::hysteresis;
    else
      d.error(det.loc_of("mask"), "unknown detector mask " + yaml::quote(mask) +
                                      " (expected one of: threshold, hysteresis)");
  }
  if (det.has("median_px") && det_read.ok("median_px") && w.detector.median_px != 0 &&
      (w.detector.median_px < 3 || w.detector.median_px % 2 == 0)) {
    std::string m = "'detector.median_px' must be 0 (off) or odd and >= 3, got ";
    m += std::to_string(w.detector.median_px);
    d.error(det.loc_of("median_px"), m);
  }

  const MapView appearance = top.map("appearance", keys_at("appearance"));
  const MapView marker = appearance.map("marker", keys_at("appearance.marker"));
  auto& ma = w.appearance.marker;
  read_fields(marker, schema::marker_fields(), ma);
  if (const Node* hues = marker.get("hues_deg")) {
    if (auto v =
            yaml::read_number_list(*hues, marker.path_of("hues_deg"), Range::closed(0, 360), d)) {
      ma.hues_deg = *v;
      if (ma.hues_deg.empty())
        d.error(marker.loc_of("hues_deg"),
                yaml::quote(marker.path_of("hues_deg")) + " must not be empty");
      else if (ma.bands == 2 && ma.hues_deg.size() < 2)
        d.error(marker.loc_of("hues_deg"),
                yaml::quote(marker.path_of("hues_deg")) +
                    " needs at least 2 hues for two-band markers (bands: 2)");
    }
  }
  double specular = 0.0, shininess = 0.0;
  if (marker.number("specular", specular, Range::closed(0, 1))) ma.specular = specular;
  if (marker.number("shininess", shininess, Range::gt(0))) ma.shininess = shininess;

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
  // Each sensor runs on its own schedule on the physics clock: at most one update per step.
  auto sensor_rate = [&](const MapView& v, const std::string& name, bool rate_ok, double rate) {
    if (!rate_ok || !step_ok || rate <= w.physics.step_hz) return;
    d.error(v.has("rate_hz") ? v.loc_of("rate_hz") : loc_in(physics, "step_hz", top.loc()),
            yaml::quote(name + ".rate_hz") + " (" + yaml::format_number(rate) +
                ") must be <= 'physics.step_hz' (" + yaml::format_number(w.physics.step_hz) +
                "): a sensor updates at most once per physics step");
  };
  sensor_rate(cam, "camera", cam_rate_ok, w.camera.rate_hz);
  sensor_rate(laser, "laser", laser_rate_ok, w.laser.rate_hz);
  sensor_rate(sonar, "sonar", sonar_rate_ok, w.sonar.rate_hz);
  sensor_rate(odometry, "odometry", odometry_rate_ok, w.odometry.rate_hz);
  // Radio messages leave on control ticks: at most one per tick.
  auto at_most_rate = [&](std::string_view key, bool ok, double hz) {
    if (!ok || !ctl_rate_ok || hz <= c.rate_hz) return;
    d.error(radio.has(key) ? radio.loc_of(key) : ctl_rate_at,
            yaml::quote(radio.path_of(key)) + " (" + yaml::format_number(hz) +
                ") must be <= 'controller.rate_hz' (" + yaml::format_number(c.rate_hz) +
                "): messages are sent on control ticks");
  };
  at_most_rate("heartbeat_hz", hb_ok, ra.heartbeat_hz);
  at_most_rate("conductor_msg_hz", cm_ok, ra.conductor_msg_hz);
  if (hb_ok && timeout_ok && !(ra.timeout_s > 1.0 / ra.heartbeat_hz)) {
    d.error(loc_in(radio, radio.has("timeout_s") ? "timeout_s" : "heartbeat_hz", top.loc()),
            "'radio.timeout_s' (" + yaml::format_number(ra.timeout_s) +
                ") must be greater than the heartbeat period (1 / 'radio.heartbeat_hz' = " +
                yaml::format_number(1.0 / ra.heartbeat_hz) +
                " s), else every robot times out between heartbeats");
  }
}

void WorldReader::check_limits(const Node& root, const model::World& w) {
  // Located at the key when the file (or an override) gives it, else at the top of the file.
  auto at = [&](std::string_view section, std::string_view key) {
    const Node* s = root.is_map() ? root.find(section) : nullptr;
    const Node* k = s && s->is_map() ? s->find(key) : nullptr;
    return k ? k->loc : s ? s->loc : root.loc;
  };
  auto past = [&](const SourceLocation& loc, const std::string& what, double value, double limit) {
    if (value > limit)
      d.error(loc, what + " (" + std::to_string(static_cast<long long>(value)) +
                       ") is more than the limit of " +
                       std::to_string(static_cast<long long>(limit)) + kLiftLimits);
  };
  past(at("laser", "beams"), "'laser.beams'", w.laser.beams, limits.laser_beams);
  past(at("physics", "solver_iterations"), "'physics.solver_iterations'",
       w.physics.solver_iterations, limits.solver_iterations);
  past(at("duration", "max_sim_s"), "'duration.max_sim_s' x 'physics.step_hz', the physics steps,",
       std::ceil(w.duration.max_sim_s * w.physics.step_hz), limits.physics_steps);
}

}  // namespace formsim::io::detail

namespace formsim::io {

using detail::WorldReader;
using yaml::Node;

std::optional<model::World> load_world(const std::filesystem::path& path,
                                       const std::vector<std::string>& overrides,
                                       Diagnostics& diags, const InputLimits& limits) {
  Diagnostics local;
  std::vector<std::string> order;
  for (const auto& o : overrides) order.push_back(yaml::override_origin(o));
  order.push_back(path.string());

  model::World w;
  w.source_path = path.string();
  if (std::optional<Node> root = yaml::parse_file(path, local, limits)) {
    if (root->is_map()) {
      for (const auto& o : overrides)
        yaml::apply_override(*root, o, local, schema::id_keyed_maps());
    }
    WorldReader reader{path.parent_path(), local, {}, false, {}, {}, limits, {}};
    reader.read(*root, w);
    reader.check_limits(*root, w);
  } else {
    // Still report malformed overrides.
    Node scratch;
    for (const auto& o : overrides)
      yaml::apply_override(scratch, o, local, schema::id_keyed_maps());
  }
  yaml::append_sorted(local, order, diags);
  if (!local.ok()) return std::nullopt;
  return w;
}

}  // namespace formsim::io
