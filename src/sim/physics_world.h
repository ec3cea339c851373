#pragma once
// The Bullet world of one trial (MuJoCo's mjData in spirit: all mutable physical state). Built
// fresh per trial from the immutable model::World, stepped at a fixed rate; deterministic: the
// same world and inputs give the same trajectory bit for bit. Bullet types never appear in this
// header.
#include <memory>
#include <vector>

#include "core/math.h"
#include "core/pose2.h"
#include "model/world.h"
#include "sim/ptz_unit.h"

namespace formsim::sim {

struct RobotInit {
  int id = 0;
  Pose2 pose_W;  // body frame B on the floor
};

// Wheel state read back from the hinge joints, as a robot's encoders would.
struct WheelOdometry {
  double left_angle_rad = 0.0;
  double right_angle_rad = 0.0;
};

class PhysicsWorld {
 public:
  // Robots are added in the order given (callers pass them sorted by id).
  PhysicsWorld(const model::World& world, const std::vector<RobotInit>& robots);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  int robot_count() const;
  double step_s() const;
  double time_s() const;

  // Commanded body speeds (B frame), converted to wheel velocity targets for the hinge motors
  // and clamped to the robot's top speed. Held until the next call.
  void set_drive(int robot, double tspeed_m_s, double rspeed_rad_s);
  // The forward speed sent to the motors follows tspeed at most at this rate (a firmware-style
  // ramp that keeps the chassis from pitching over its axle when braking); rspeed is not ramped.
  double drive_accel_limit_m_s2() const;
  // Pan commands to the robot's PtzUnit (sim/ptz_unit.h: latency, speed and acceleration limits,
  // +-pan_max, backlash, encoder quantisation per world.camera), stamped with time_s(); they take
  // effect from the next step on (plus the command latency). set_pan_target is a position command
  // (rad, relative to B's x axis, CCW positive). With the PtzDef defaults the head slews toward
  // the target at most at the camera's max pan speed.
  void set_pan_target(int robot, double pan_rad);
  void set_pan_command(int robot, const PanCommand& command);

  // Faults. A failed motor gives its wheel neither torque nor a velocity target from the next
  // step on (the wheel rolls free; the other one still drives). A stuck pan unit stops where it
  // is at once and ignores pan commands until it is freed. Neither is part of state_values().
  void set_motor_failed(int robot, model::Wheel wheel, bool failed);
  void set_pan_stuck(int robot, bool stuck);

  // Advances the world by one fixed step.
  void step();

  Pose2 robot_pose_W(int robot) const;      // B projected to the floor
  Isometry3 X_W_B(int robot) const;         // full 3-D pose of B (pitch/roll included)
  double pan_rad(int robot) const;          // true head angle (what the camera sees)
  double pan_rate_rad_s(int robot) const;   // true head rate over the last step
  double pan_encoder_rad(int robot) const;  // what the controller reads (motor side, quantised)
  WheelOdometry wheel_odometry(int robot) const;
  Vec2 robot_velocity_W_m_s(int robot) const;
  Vec3 robot_angular_velocity_W_rad_s(int robot) const;  // of the chassis; zero when removed

  // Camera optical frame C in the world: origin at the camera mount, x along the optical axis
  // (B's x rotated by pan about B's z), y left, z up.
  Isometry3 X_W_C(int robot) const;

  // SICK laser: `beams` rays evenly spanning fov, first beam at -fov/2 (right), in the scan plane
  // through laser_mount; returns the hit distance from the mount, or range_m when nothing is hit.
  // The robot's own bodies are not hit.
  void laser_scan(int robot, std::vector<double>& ranges_m) const;

  // Sonar ring (world.robot.sonars): one range per transducer along its beam axis (a single ray;
  // the cone is not modelled), clamped to [sonar_range_min_m, sonar_range_max_m]; max on a miss.
  void sonar_scan(int robot, std::vector<double>& ranges_m) const;

  // How laser_scan and sonar_scan find their hits. filtered (the default) bounds each ray's hit
  // on every object analytically and runs Bullet's own per-object ray test only on the objects
  // that could give the closest hit (sim/ray_filter.h); bullet runs Bullet's rayTest over the
  // whole world. Both give the same ranges bit for bit (tests/sim/ray_filter_test.cc); bullet is
  // kept as the reference for tests and benchmarks. exact (world key physics.exact_rays) hits
  // boxes, spheres, cylinders and planes by their geometry (RayFilter::cast_exact): no convex
  // cast, so no hit up to 1 cm short of a round shape or beside a grazed one.
  enum class RayQuery { filtered, bullet, exact };
  void set_ray_query(RayQuery query);
  RayQuery ray_query() const;
  // Bullet per-object ray tests the filtered query has run since construction (a statistic for
  // benchmarks/roofline.cc).
  long long filtered_ray_tests() const;

  // Line of sight: true if the segment from_W -> to_W passes through any collision object (floor,
  // obstacles, robot chassis, wheels and casters) other than the parts of the robots listed in
  // ignore_robots (robot indices; unknown ones are skipped). Only collision geometry counts: the
  // PTZ head, mast and colour marker are visual only (the chassis box tops out at
  // chassis_center_B_m.z + chassis_size_m.z / 2, 0.22 m on the Pioneer). A segment that starts
  // inside a body does not hit that body (Bullet's ray test only sees surfaces entered).
  bool segment_blocked(const Vec3& from_W, const Vec3& to_W,
                       const std::vector<int>& ignore_robots) const;

  // False once any body's state is not finite (a numerical blow-up).
  bool state_finite() const;
  // The state the next step starts from, as numbers: the time, every body's centre of mass,
  // orientation and velocities (in Bullet's body order), each robot's pan unit (head, motor,
  // rate) and drive ramp. For the summary's state hash.
  std::vector<double> state_values() const;

  // Contacts after the last step between a robot and another robot or an obstacle (the floor and
  // a robot's own parts do not count; an inert robot still counts as a robot). A pair comes into
  // contact when its bodies penetrate (deeper than 10 um, past solver noise), touches while its
  // gap stays under 0.1 mm (a lasting push rests at a few um either side of zero), and leaves
  // contact after 25 ms without touching (Bullet drops a pressed box-box manifold for a step now
  // and then). Sorted by (a, b, kind), one entry per pair; robot indices, index into
  // world.obstacles for robot-obstacle pairs.
  struct Contact {
    enum class Kind { robot_robot, robot_obstacle };
    Kind kind;
    int a;  // robot index
    int b;  // robot index (> a) or obstacle index
  };
  const std::vector<Contact>& contacts() const;
  // Distinct contact onsets since construction (a pair touching over many steps counts once).
  int robot_robot_contact_count() const;
  int robot_obstacle_contact_count() const;

  // Drop-outs and late-comers. remove_robot takes the robot's bodies out of the world; its poses
  // stay readable (frozen at removal). make_inert keeps it as an obstacle: motors brake the wheels
  // and drive/pan commands are ignored from then on (the PTZ stops where it is, pending commands
  // dropped). add_robot appends a robot (index = robot_count() before the call) at a pose; call
  // it only between steps. A removed robot's velocity reads zero, its scans read max range, and
  // its indices are never reused; both calls are idempotent. state_finite() looks only at bodies
  // still in the world.
  void remove_robot(int robot);
  void make_inert(int robot);
  int add_robot(const RobotInit& init);
  bool robot_in_world(int robot) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim::sim
