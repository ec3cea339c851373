#include "io/world_schema.h"

#include <algorithm>

#include "io/world_keys.h"

namespace formsim::io::schema {

using yaml::Range;

bool ReadResult::ok(std::string_view key) const {
  return std::find(failed_.begin(), failed_.end(), key) == failed_.end();
}

const std::vector<Field<model::PhysicsSpec>>& physics_fields() {
  using S = model::PhysicsSpec;
  static const std::vector<Field<S>> f = {
      number("step_hz", &S::step_hz, Range::open_closed(0, 10000)),
      integer("solver_iterations", &S::solver_iterations, Range::ge(1)),
      number("world_bound_m", &S::world_bound_m, Range::gt(0)),
      degrees("tip_limit_deg", &S::tip_limit_rad, Range::open_closed(0, 180)),
      number("speed_limit_factor", &S::speed_limit_factor, Range::ge(1)),
      boolean("exact_rays", &S::exact_rays),
      boolean("trim_roller_contacts", &S::trim_roller_contacts),
      boolean("lumped_caster", &S::lumped_caster),
  };
  return f;
}

const std::vector<Field<model::DurationSpec>>& duration_fields() {
  using S = model::DurationSpec;
  static const std::vector<Field<S>> f = {
      number("conductor_travel_m", &S::conductor_travel_m, Range::gt(0)),
      number("max_sim_s", &S::max_sim_s, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<model::FloorSpec>>& floor_fields() {
  using S = model::FloorSpec;
  static const std::vector<Field<S>> f = {
      vec2("size_m", &S::size_m, Range::gt(0)),
      vec3("albedo", &S::albedo, Range::closed(0, 1)),
  };
  return f;
}

const std::vector<Field<model::AmbientLight>>& ambient_fields() {
  using S = model::AmbientLight;
  static const std::vector<Field<S>> f = {
      vec3("color", &S::color, Range::closed(0, 1)),
      number("intensity", &S::intensity, Range::ge(0)),
  };
  return f;
}

const std::vector<Field<model::PointLight>>& point_light_fields() {
  using S = model::PointLight;
  static const std::vector<Field<S>> f = {
      vec3("position", &S::position_W),  // required
      vec3("color", &S::color, Range::closed(0, 1)),
      number("intensity", &S::intensity, Range::ge(0)),
      number("falloff_m", &S::falloff_m, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<model::DirectionalLight>>& directional_light_fields() {
  using S = model::DirectionalLight;
  static const std::vector<Field<S>> f = {
      vec3("direction", &S::direction_W),  // must not be all zero
      vec3("color", &S::color, Range::closed(0, 1)),
      number("intensity", &S::intensity, Range::ge(0)),
      boolean("shadows", &S::shadows),
  };
  return f;
}

const std::vector<Field<model::CameraSpec>>& camera_fields() {
  using S = model::CameraSpec;
  static const std::vector<Field<S>> f = {
      integer("width", &S::width_px, Range::closed(16, 4096)),
      integer("height", &S::height_px, Range::closed(16, 4096)),
      degrees("hfov_deg", &S::hfov_rad, Range::open(0, 170)),
      by_hand<S>("fx_px"),  // optional intrinsics, exclusive with hfov_deg
      by_hand<S>("fy_px"),
      by_hand<S>("principal_point_px"),
      number("rate_hz", &S::rate_hz, Range::ge(0.1)),  // slower: a schedule of huge step counts
      number("near_m", &S::near_m, Range::gt(0)),
      number("far_m", &S::far_m, Range::gt(0)),
      by_hand<S>("ptz"),
      by_hand<S>("effects"),
  };
  return f;
}

const std::vector<Field<PtzDef>>& pan_limit_fields() {
  using S = PtzDef;
  static const std::vector<Field<S>> f = {
      degrees("pan_max_deg", &S::pan_max_rad, Range::closed(0, 180)),
      degrees("pan_speed_max_deg_s", &S::pan_speed_max_rad_s, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<PtzDef>>& ptz_fields() {
  using S = PtzDef;
  static const std::vector<Field<S>> f = {
      by_hand<S>("mode"),
      degrees("accel_max_deg_s2", &S::accel_max_rad_s2, Range::ge(0)),
      number("command_latency_s", &S::command_latency_s, Range::closed(0, 10)),
      degrees("encoder_resolution_deg", &S::encoder_resolution_rad, Range::closed(0, 10)),
      degrees("backlash_deg", &S::backlash_rad, Range::closed(0, 10)),
      number("k_velocity", &S::k_velocity_rad_s_per_rad, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<CameraEffects>>& effects_fields() {
  using S = CameraEffects;
  static const std::vector<Field<S>> f = {
      by_hand<S>("distortion"),
      number("exposure_ev", &S::exposure_ev, Range::closed(-10, 10)),
      number("gain", &S::gain, Range::ge(0)),
      vec3("white_balance", &S::white_balance, Range::ge(0)),
      number("vignetting", &S::vignetting, Range::closed(0, 1)),
      number("gamma", &S::gamma, Range::gt(0)),
      number("read_noise_dn", &S::read_noise_dn, Range::closed(0, 255)),
      number("shot_noise_dn_per_dn", &S::shot_noise_dn_per_dn, Range::closed(0, 255)),
      number("salt_pepper_prob", &S::salt_pepper_prob, Range::closed(0, 1)),
      number("defocus_sigma_px", &S::defocus_sigma_px, Range::closed(0, 50)),
      number("exposure_time_s", &S::exposure_time_s, Range::closed(0, 1)),
      integer("jpeg_quality", &S::jpeg_quality, Range::closed(0, 100)),
      number("frame_drop_prob", &S::frame_drop_prob, Range::closed(0, 1)),
      integer("latency_frames", &S::latency_frames, Range::closed(0, 100)),
      vec3("chromatic_aberration", &S::chromatic_scale, Range::closed(0.5, 2)),
      by_hand<S>("auto_exposure"),
      by_hand<S>("bayer"),
      by_hand<S>("rolling_shutter"),
  };
  return f;
}

const std::vector<Field<AutoExposure>>& auto_exposure_fields() {
  using S = AutoExposure;
  static const std::vector<Field<S>> f = {
      boolean("enabled", &S::enabled),
      number("target_mean_dn", &S::target_mean_dn, Range::open_closed(0, 255)),
      number("metering_fraction", &S::metering_fraction, Range::open_closed(0, 1)),
      number("up_ev_s", &S::up_ev_s, Range::ge(0)),
      number("down_ev_s", &S::down_ev_s, Range::ge(0)),
      number("min_ev", &S::min_ev, Range::closed(-16, 16)),  // <= max_ev
      number("max_ev", &S::max_ev, Range::closed(-16, 16)),
  };
  return f;
}

const std::vector<Field<RollingShutter>>& rolling_shutter_fields() {
  using S = RollingShutter;
  static const std::vector<Field<S>> f = {
      number("readout_s", &S::readout_s, Range::closed(0, 1)),
      by_hand<S>("direction"),                              // top_to_bottom or bottom_to_top
      integer("bands", &S::bands, Range::closed(1, 4096)),  // <= camera.height
  };
  return f;
}

const std::vector<Field<LensDistortion>>& distortion_fields() {
  using S = LensDistortion;
  static const std::vector<Field<S>> f = {
      number("k1", &S::k1, Range::closed(-2, 2)),
      number("k2", &S::k2, Range::closed(-2, 2)),
      number("k3", &S::k3, Range::closed(-2, 2)),
      number("p1", &S::p1, Range::closed(-0.5, 0.5)),
      number("p2", &S::p2, Range::closed(-0.5, 0.5)),
  };
  return f;
}

const std::vector<Field<model::LaserSpec>>& laser_fields() {
  using S = model::LaserSpec;
  static const std::vector<Field<S>> f = {
      degrees("fov_deg", &S::fov_rad, Range::open_closed(0, 360)),
      integer("beams", &S::beams, Range::ge(2)),
      number("range_m", &S::range_m, Range::gt(0)),
      number("rate_hz", &S::rate_hz, Range::ge(0.1)),
  };
  return f;
}

const std::vector<Field<model::SonarSpec>>& sonar_fields() {
  using S = model::SonarSpec;
  static const std::vector<Field<S>> f = {number("rate_hz", &S::rate_hz, Range::ge(0.1))};
  return f;
}

const std::vector<Field<model::OdometrySpec>>& odometry_fields() {
  using S = model::OdometrySpec;
  static const std::vector<Field<S>> f = {number("rate_hz", &S::rate_hz, Range::ge(0.1))};
  return f;
}

const std::vector<Field<ControllerDef>>& controller_fields() {
  using S = ControllerDef;
  const Range ge0 = Range::ge(0), gt0 = Range::gt(0), frac = Range::closed(0, 1);
  static const std::vector<Field<S>> f = {
      number("rate_hz", &S::rate_hz, Range::ge(0.1)),
      number("conductor_speed_m_s", &S::conductor_speed_m_s, ge0),
      number("follower_speed_max_m_s", &S::follower_speed_max_m_s, gt0),
      degrees("rspeed_max_deg_s", &S::rspeed_max_rad_s, gt0),
      number("k_bearing", &S::k_bearing, ge0),
      number("k_distance", &S::k_distance, ge0),
      number("aheadbuffer_high_factor", &S::aheadbuffer_high_factor, ge0),
      number("lookahead_horizon_s", &S::lookahead_horizon_s, gt0),
      number("k_avoid", &S::k_avoid, ge0),
      number("out_of_place_long_s", &S::out_of_place_long_s, gt0),
      number("sonar_stop_m", &S::sonar_stop_m, ge0),
      number("heading_return_gain", &S::heading_return_gain, ge0),
      boolean("dead_zone", &S::dead_zone),
      number("dead_zone_m", &S::dead_zone_m, ge0),
      // The tunables below were constants of the controller until they became keys.
      number("reverse_speed_max_m_s", &S::reverse_speed_max_m_s, ge0),
      number("listen_heartbeat_periods", &S::listen_heartbeat_periods, ge0),
      number("announce_switch_msg_periods", &S::announce_switch_msg_periods, ge0),
      degrees("friend_laser_window_margin_deg", &S::friend_laser_window_margin_rad,
              Range::closed(0, 90)),
      number("friend_laser_residual_cap_m", &S::friend_laser_residual_cap_m, gt0),
      number("friend_scan_min_m", &S::friend_scan_min_m, gt0),
      number("friend_scan_step_m", &S::friend_scan_step_m, gt0),
      number("friend_refine_step_m", &S::friend_refine_step_m, gt0),
      number("friend_occluded_width_frac", &S::friend_occluded_width_frac, frac),
      number("friend_gate_m", &S::friend_gate_m, ge0),
      number("friend_gate_range_frac", &S::friend_gate_range_frac, ge0),
      number("friend_gate_s", &S::friend_gate_s, ge0),
      number("lost_timeout_s", &S::lost_timeout_s, ge0),
      number("velocity_filter_s", &S::velocity_filter_s, gt0),
      number("feedforward_filter_in_place_s", &S::feedforward_filter_in_place_s, gt0),
      number("feedforward_change_m_s", &S::feedforward_change_m_s, ge0),
      number("friend_moving_min_m_s", &S::friend_moving_min_m_s, ge0),
      number("occluded_velocity_baseline_s", &S::occluded_velocity_baseline_s, gt0),
      number("friend_ignore_margin_m", &S::friend_ignore_margin_m, ge0),
      number("friend_clearance_m", &S::friend_clearance_m, ge0),
      number("friend_obstacle_hold_s", &S::friend_obstacle_hold_s, ge0),
      degrees("search_pan_reached_deg", &S::search_pan_reached_rad, Range::gt(0)),
      degrees("search_turn_deg_s", &S::search_turn_rad_s, ge0),
      number("chase_lost_friend_s", &S::chase_lost_friend_s, ge0),
      number("chase_formation_filter_s", &S::chase_formation_filter_s, ge0),
      degrees("chase_tie_deg", &S::chase_tie_rad, Range::closed(0, 180)),
      number("chase_commit_s", &S::chase_commit_s, ge0),
      number("chase_speed_m_s", &S::chase_speed_m_s, ge0),
      number("chase_clearance_m", &S::chase_clearance_m, gt0),
      number("chase_arrival_frac", &S::chase_arrival_frac, ge0),
      degrees("chase_drive_half_angle_deg", &S::chase_drive_half_angle_rad, Range::closed(0, 180)),
      number("chase_backoff_m", &S::chase_backoff_m, ge0),
      degrees("chase_backoff_half_angle_deg", &S::chase_backoff_half_angle_rad,
              Range::closed(0, 180)),
      number("chase_reverse_frac", &S::chase_reverse_frac, ge0),
      degrees("chase_reverse_turn_deg_s", &S::chase_reverse_turn_rad_s, ge0),
      number("steer_min_command_m_s", &S::steer_min_command_m_s, ge0),
      number("backup_max_spot_distance_m", &S::backup_max_spot_distance_m, ge0),
      number("detour_min_spot_distance_m", &S::detour_min_spot_distance_m, ge0),
      number("detour_speed_floor_m_s", &S::detour_speed_floor_m_s, ge0),
      number("free_path_side_margin_m", &S::free_path_side_margin_m, ge0),
      degrees("free_direction_step_deg", &S::free_direction_step_rad, Range::open_closed(0, 90)),
      number("in_place_tolerance_frac", &S::in_place_tolerance_frac, gt0),
      number("aheadbuffer_low_factor", &S::aheadbuffer_low_factor, ge0),
      degrees("in_front_margin_deg", &S::in_front_margin_rad, Range::closed(0, 90)),
      number("lookahead_side_margin_m", &S::lookahead_side_margin_m, ge0),
      number("lookahead_slowdown", &S::lookahead_slowdown, frac),
      number("lookahead_widening_from_m", &S::lookahead_widening_from_m, ge0),
      number("widening_behind_frac", &S::widening_behind_frac, ge0),
      degrees("sonar_stop_half_angle_deg", &S::sonar_stop_half_angle_rad, Range::closed(0, 180)),
      number("min_clearance_m", &S::min_clearance_m, ge0),
      degrees("min_clearance_half_angle_deg", &S::min_clearance_half_angle_rad,
              Range::closed(0, 90)),
      number("min_clearance_side_margin_m", &S::min_clearance_side_margin_m, ge0),
      number("turn_clearance_margin_m", &S::turn_clearance_margin_m, ge0),
      number("stuck_after_s", &S::stuck_after_s, ge0),
      number("stuck_move_m", &S::stuck_move_m, ge0),
      degrees("stuck_turn_deg", &S::stuck_turn_rad, Range::closed(0, 180)),
      number("stuck_backoff_s", &S::stuck_backoff_s, ge0),
  };
  return f;
}

const std::vector<Field<RegainDef>>& regain_fields() {
  using S = RegainDef;
  const Range gt0 = Range::gt(0), ge0 = Range::ge(0);
  static const std::vector<Field<S>> f = {
      boolean("enabled", &S::enabled),
      number("after_s", &S::after_s, ge0),
      number("occlusion_margin_m", &S::occlusion_margin_m, ge0),
      degrees("window_deg", &S::window_rad, gt0),
      number("speed_m_s", &S::speed_m_s, gt0),
      number("prediction_max_s", &S::prediction_max_s, ge0),
      number("turn_max_s", &S::turn_max_s, gt0),
      number("translate_s", &S::translate_s, gt0),
  };
  return f;
}

const std::vector<Field<RadioParams>>& radio_fields() {
  using S = RadioParams;
  static const std::vector<Field<S>> f = {
      number("heartbeat_hz", &S::heartbeat_hz, Range::gt(0)),
      number("conductor_msg_hz", &S::conductor_msg_hz, Range::gt(0)),
      number("loss", &S::loss, Range::closed(0, 1)),
      number("latency_s", &S::latency_s, Range::ge(0)),
      number("range_m", &S::range_m, Range::ge(0)),
      number("timeout_s", &S::timeout_s, Range::gt(0)),
      boolean("obstacle_broadcast", &S::obstacle_broadcast),
  };
  return f;
}

const std::vector<Field<model::EvaluationSpec>>& evaluation_fields() {
  using S = model::EvaluationSpec;
  static const std::vector<Field<S>> f = {
      number("eps_d1_frac", &S::eps_d1_frac, Range::open(0, 1)),
      number("eps_d2_frac", &S::eps_d2_frac, Range::open(0, 1)),
      degrees("eps_a_deg", &S::eps_a_rad, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<OracleParams>>& oracle_fields() {
  using S = OracleParams;
  static const std::vector<Field<S>> f = {
      number("range_max_m", &S::range_max_m, Range::gt(0)),
      number("min_visible_fraction", &S::min_visible_fraction, Range::closed(0, 1)),
      integer("occlusion_samples", &S::occlusion_samples, Range::closed(1, 4096)),
  };
  return f;
}

const std::vector<Field<BlobDetectorParams>>& detector_fields() {
  using S = BlobDetectorParams;
  static const std::vector<Field<S>> f = {
      number("hue_tolerance_deg", &S::hue_tolerance_deg, Range::open_closed(0, 90)),
      integer("saturation_min", &S::saturation_min, Range::closed(0, 255)),
      integer("value_min", &S::value_min, Range::closed(0, 255)),
      number("area_min_px", &S::area_min_px, Range::ge(0)),
      integer("median_px", &S::median_px, Range::closed(0, 15)),  // 0 or odd >= 3
      integer("open_px", &S::open_px, Range::closed(0, 15)),
      by_hand<S>("mask"),
      integer("weak_value_min", &S::weak_value_min, Range::closed(0, 255)),
      integer("weak_saturation_min", &S::weak_saturation_min, Range::closed(0, 255)),
      number("weak_hue_tolerance_deg", &S::weak_hue_tolerance_deg, Range::open_closed(0, 90)),
  };
  return f;
}

const std::vector<Field<model::MarkerAppearance>>& marker_fields() {
  using S = model::MarkerAppearance;
  static const std::vector<Field<S>> f = {
      by_hand<S>("hues_deg"),
      integer("bands", &S::bands, Range::closed(1, 2)),
      number("hue_offset_deg", &S::hue_offset_deg, Range::closed(-180, 180)),
      number("saturation", &S::saturation, Range::closed(0, 1)),
      number("value", &S::value, Range::closed(0, 1)),
      number("scale", &S::scale, Range::closed(0.1, 4)),
      by_hand<S>("specular"),  // optional overrides of the mesh material
      by_hand<S>("shininess"),
  };
  return f;
}

namespace {

const std::vector<Section>& sections() {
  static const std::vector<std::string_view> pose = {"x", "y", "yaw_deg"};
  static const std::vector<Section> s = {
      {"", {"name",        "physics", "duration",   "floor",      "lights", "obstacles",
            "robot_model", "robots",  "camera",     "laser",      "sonar",  "odometry",
            "controller",  "radio",   "formation",  "evaluation", "events", "removal",
            "perception",  "oracle",  "appearance", "detector"}},
      {"physics", keys_of(physics_fields())},
      {"duration", keys_of(duration_fields())},
      {"floor", keys_of(floor_fields())},
      {"lights", {"ambient", "directional", "point"}},
      {"lights.ambient", keys_of(ambient_fields())},
      {"lights.directional[]", keys_of(directional_light_fields())},
      {"lights.point[]", keys_of(point_light_fields())},
      {"obstacles[]", {"box", "cylinder", "mesh"}},
      {"obstacles[].box", {"size_m", "footprint_robot_sizes", "pose", "albedo"}},
      {"obstacles[].box.pose", pose},
      {"obstacles[].cylinder", {"radius_m", "height_m", "pose", "albedo"}},
      {"obstacles[].cylinder.pose", pose},
      {"obstacles[].mesh", {"file", "pose", "albedo"}},
      {"obstacles[].mesh.pose", pose},
      {"robots", {"ids", "start", "list"}},
      {"robots.start", {"layout", "spacing_m", "origin", "heading_deg", "heading_random_deg"}},
      {"robots.start.origin", {"x", "y"}},
      {"robots.list[]", {"id", "pose", "heading_random_deg"}},
      {"robots.list[].pose", pose},
      {"camera", concat(keys_of(camera_fields()), keys_of(pan_limit_fields()))},
      {"camera.ptz", keys_of(ptz_fields())},
      {"camera.effects", keys_of(effects_fields())},
      {"camera.effects.distortion", keys_of(distortion_fields())},
      {"camera.effects.auto_exposure", keys_of(auto_exposure_fields())},
      {"camera.effects.bayer", {"pattern", "demosaic"}},
      {"camera.effects.rolling_shutter", keys_of(rolling_shutter_fields())},
      {"laser", keys_of(laser_fields())},
      {"sonar", keys_of(sonar_fields())},
      {"odometry", keys_of(odometry_fields())},
      {"controller", concat(keys_of(controller_fields()), {"robots", "regain"})},
      {"controller.regain", keys_of(regain_fields())},
      // controller.robots and detector.robots are maps keyed by robot id (id_keyed_maps()).
      {"controller.robots.<id>", {"plugin", "python", "params"}},
      {"radio", keys_of(radio_fields())},
      {"formation", {"initial", "d_desired_m", "custom"}},
      {"formation.custom[]", {"name", "centred", "left_camangles_deg", "right_camangles_deg"}},
      {"evaluation", keys_of(evaluation_fields())},
      {"events[]",
       {"at_conductor_travel_m", "at_time_s", "switch_to", "remove", "add", "conductor_speed_m_s",
        "fault"}},
      {"events[].fault", {"kind", "robots", "duration_s", "wheel", "groups"}},
      {"events[].add", {"id", "pose", "heading_random_deg"}},
      {"events[].add.pose", pose},
      {"oracle", keys_of(oracle_fields())},
      {"detector", concat(keys_of(detector_fields()), {"robots"})},
      {"detector.robots.<id>", {"plugin", "params"}},
      {"appearance", {"marker"}},
      {"appearance.marker", keys_of(marker_fields())},
  };
  return s;
}

}  // namespace

const std::vector<std::string_view>& keys_in(const std::vector<Section>& sections,
                                             std::string_view path) {
  static const std::vector<std::string_view> none;
  for (const auto& s : sections)
    if (s.path == path) return s.keys;
  return none;
}

std::vector<std::string> dotted_keys(const std::vector<Section>& sections) {
  std::vector<std::string> out;
  for (const auto& s : sections)
    for (std::string_view k : s.keys)
      out.push_back(s.path.empty() ? std::string(k) : s.path + "." + std::string(k));
  return out;
}

const std::vector<std::string_view>& keys_at(std::string_view path) {
  return keys_in(sections(), path);
}

const std::vector<std::string>& id_keyed_maps() {
  static const std::vector<std::string> m = {"controller.robots", "detector.robots"};
  return m;
}

}  // namespace formsim::io::schema

namespace formsim::io {

std::vector<std::string> world_keys() { return schema::dotted_keys(schema::sections()); }

}  // namespace formsim::io
