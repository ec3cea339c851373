#pragma once
// The immutable description of one robot type (a Pioneer 2-DX by default), compiled from a
// robot YAML file. Body frame B: origin on the floor below the midpoint of the drive axle,
// x forward, y left, z up. Every dimension lives here so no C++ file holds a magic number.
#include <string>
#include <vector>

#include "core/body_geometry.h"
#include "core/math.h"
#include "model/mesh.h"

namespace formsim::model {

struct RobotModel {
  std::string name;
  std::string source_path;

  // Chassis collision box, centred at chassis_center_B_m.
  Vec3 chassis_size_m{0.44, 0.38, 0.16};
  Vec3 chassis_center_B_m{-0.04, 0.0, 0.14};
  double chassis_mass_kg = 9.0;

  // Two driven wheels on the y axis of B, at +-track_m/2.
  double wheel_radius_m = 0.0825;
  double wheel_width_m = 0.047;
  double wheel_mass_kg = 0.5;
  double track_m = 0.33;
  double wheel_friction = 1.0;
  double wheel_max_torque_nm = 8.0;  // motor torque limit per wheel

  // Rear ball caster.
  double caster_radius_m = 0.03;
  Vec3 caster_center_B_m{-0.2, 0.0, 0.03};
  double caster_mass_kg = 0.2;

  double max_speed_m_s = 1.6;
  double max_rspeed_rad_s = 5.2;  // ~300 deg/s, Pioneer 2-DX firmware limit

  // Sensors (positions in B).
  Vec3 camera_mount_B_m{0.13, 0.0, 0.36};  // PTZ pan axis; optical centre lies on it
  Vec3 laser_mount_B_m{0.16, 0.0, 0.17};   // scan plane origin

  // Front sonar ring (Pioneer 2-DX: 8 transducers at -90, -50, -30, -10, 10, 30, 50, 90 deg).
  struct Sonar {
    Vec3 position_B_m;
    double yaw_rad;  // beam axis, CCW from B's x axis
  };
  std::vector<Sonar> sonars;  // empty: no sonar
  double sonar_range_min_m = 0.15;
  double sonar_range_max_m = 5.0;

  // Colour marker: a vertical cylinder, derived from the mesh part with role marker.
  Vec3 marker_center_B_m{0.0, 0.0, 0.0};
  double marker_radius_m = 0.0;
  double marker_height_m = 0.0;

  Mesh visual;  // low-poly visual mesh in B

  // A coarse stand-in for visual's body parts (role body only), drawn for a robot whose bounding
  // sphere is less than far_visual_below_px in radius in a camera image: at scale, far robots
  // were most of a frame's triangles. The ptz and marker parts always come from `visual`.
  // Empty: every robot is drawn in full.
  Mesh far_visual;
  double far_visual_below_px = 0.0;
};

inline constexpr double kGravity_m_s2 = 9.81;  // the simulation's gravity

// The drive's speed ramp (m/s^2; 0: none), as the Pioneer's firmware does it. The hinge motors
// alone stop a wheel within a few steps (8 N m per wheel decelerates the robot at ~19 m/s^2),
// and the reaction torque on the chassis then pitches it forward over the axle: braking from
// 0.6 m/s nose-dived 13 deg, from 1 m/s 21 deg (the chassis front hits the floor). The chassis
// tips once a * h > g * d, with h the chassis COM height and d its distance behind the axle;
// the ramp keeps the forward speed's rate of change at half that (1.4 m/s^2 for the Pioneer).
// Rotation needs no ramp: the two wheels' reaction torques cancel in pitch.
double drive_accel_limit_m_s2(const RobotModel& robot);

// What a controller may know of the robot type: its sensor mounts, chassis outline (laser
// height), marker and sonar directions, projected into the floor plane, and its drive's ramp.
BodyGeometry body_geometry(const RobotModel& robot);

// The camera frame C in W given the body pose and the head's pan angle: C sits on the pan axis at
// camera_mount_B_m, turned by pan_rad about B's z axis, with B's axes (x forward along the optical
// axis, y left, z up). Sim places the camera with this, the renderer turns the PTZ part with it.
inline Isometry3 X_W_C(const Isometry3& X_W_B, const Vec3& camera_mount_B_m, double pan_rad) {
  Isometry3 X_B_mount = Isometry3::Identity();
  X_B_mount.translation() = camera_mount_B_m;
  Isometry3 X = X_W_B * X_B_mount;
  X.rotate(Eigen::AngleAxisd(pan_rad, Vec3::UnitZ()));
  return X;
}
inline Isometry3 X_W_C(const RobotModel& robot, const Isometry3& X_W_B, double pan_rad) {
  return X_W_C(X_W_B, robot.camera_mount_B_m, pan_rad);
}

}  // namespace formsim::model
