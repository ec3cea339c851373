#include "io/robot_schema.h"

#include <string>

#include "io/world_keys.h"

namespace formsim::io::schema {

using yaml::Range;
using R = model::RobotModel;

// Bounds on the body's geometry: wider than any small mobile robot, narrow enough to reject
// nonsense such as a 100 m chassis or a 1e-6 m wheel, which the physics would turn into a blow-up
// instead of an error.
const Range kBody_m = Range::closed(0.01, 5);
const Range kCentre_m = Range::closed(-5, 5);
const Range kMass_kg = Range::open_closed(0, 1000);

const std::vector<Field<R>>& robot_chassis_fields() {
  static const std::vector<Field<R>> f = {
      vec3("size_m", &R::chassis_size_m, kBody_m),
      vec3("center_m", &R::chassis_center_B_m, kCentre_m),
      number("mass_kg", &R::chassis_mass_kg, kMass_kg),
  };
  return f;
}

const std::vector<Field<R>>& robot_wheels_fields() {
  static const std::vector<Field<R>> f = {
      number("radius_m", &R::wheel_radius_m, Range::closed(0.01, 1)),
      number("width_m", &R::wheel_width_m, Range::closed(0.005, 1)),
      number("mass_kg", &R::wheel_mass_kg, kMass_kg),
      number("track_m", &R::track_m, Range::closed(0.02, 5)),
      number("friction", &R::wheel_friction, Range::ge(0)),
      number("max_torque_nm", &R::wheel_max_torque_nm, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<R>>& robot_caster_fields() {
  static const std::vector<Field<R>> f = {
      number("radius_m", &R::caster_radius_m, Range::closed(0.005, 0.5)),
      vec3("center_m", &R::caster_center_B_m, kCentre_m),
      number("mass_kg", &R::caster_mass_kg, kMass_kg),
  };
  return f;
}

const std::vector<Field<R>>& robot_limits_fields() {
  static const std::vector<Field<R>> f = {
      number("max_speed_m_s", &R::max_speed_m_s, Range::gt(0)),
      degrees("max_rspeed_deg_s", &R::max_rspeed_rad_s, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<R>>& robot_sensors_fields() {
  static const std::vector<Field<R>> f = {
      vec3("camera_mount_m", &R::camera_mount_B_m),
      vec3("laser_mount_m", &R::laser_mount_B_m),
  };
  return f;
}

const std::vector<Field<R>>& robot_sonar_fields() {
  static const std::vector<Field<R>> f = {
      number("range_min_m", &R::sonar_range_min_m, Range::gt(0)),
      number("range_max_m", &R::sonar_range_max_m, Range::gt(0)),
      by_hand<R>("ring"),  // required in a sonar section
  };
  return f;
}

const std::vector<Field<R>>& robot_far_visual_fields() {
  static const std::vector<Field<R>> f = {
      by_hand<R>("mesh"),  // required in a far_visual section
      number("below_px", &R::far_visual_below_px, Range::gt(0)),
  };
  return f;
}

const std::vector<Field<R::Sonar>>& robot_sonar_ring_fields() {
  using S = R::Sonar;
  static const std::vector<Field<S>> f = {
      vec3("position_m", &S::position_B_m),  // required
      degrees("yaw_deg", &S::yaw_rad),       // required; wrapped to (-180, 180]
  };
  return f;
}

namespace {

const std::vector<Section>& robot_sections() {
  static const std::vector<Section> s = {
      {"",
       {"name", "visual_mesh", "far_visual", "chassis", "wheels", "caster", "limits", "sensors",
        "sonar"}},
      {"far_visual", keys_of(robot_far_visual_fields())},
      {"chassis", keys_of(robot_chassis_fields())},
      {"wheels", keys_of(robot_wheels_fields())},
      {"caster", keys_of(robot_caster_fields())},
      {"limits", keys_of(robot_limits_fields())},
      {"sensors", keys_of(robot_sensors_fields())},
      {"sonar", keys_of(robot_sonar_fields())},
      {"sonar.ring[]", keys_of(robot_sonar_ring_fields())},
  };
  return s;
}

}  // namespace

const std::vector<std::string_view>& robot_keys_at(std::string_view path) {
  return keys_in(robot_sections(), path);
}

}  // namespace formsim::io::schema

namespace formsim::io {

std::vector<std::string> robot_keys() { return schema::dotted_keys(schema::robot_sections()); }

}  // namespace formsim::io
