#pragma once
// The immutable compiled world (MuJoCo's mjModel in spirit): everything a trial needs that does not
// change while it runs. Built and validated by io::load_world; the runner never edits it.
// Angles are radians and lengths metres unless a name says otherwise; frames are named in suffixes.
#include <optional>
#include <string>
#include <vector>

#include "core/formation_def.h"
#include "core/math.h"
#include "core/pose2.h"
#include "model/mesh.h"
#include "model/robot_model.h"

namespace formsim::model {

struct PhysicsSpec {
  double step_hz = 240.0;
  int solver_iterations = 10;
};

struct DurationSpec {
  double conductor_travel_m = 19.0;  // the trial ends when the conductor has travelled this far
  double max_sim_s = 180.0;          // ... or at this simulated time
};

struct FloorSpec {
  Vec2 size_m{40.0, 12.0};  // centred on the world origin
  Vec3 albedo{0.55, 0.55, 0.55};
};

struct AmbientLight {
  Vec3 color{1.0, 1.0, 1.0};
  double intensity = 0.35;
};

struct DirectionalLight {
  Vec3 direction_W{-0.3, 0.2, -1.0};  // direction the light travels, need not be unit
  Vec3 color{1.0, 0.97, 0.9};
  double intensity = 0.9;
  bool shadows = false;
};

struct LightsSpec {
  AmbientLight ambient;
  std::vector<DirectionalLight> directional;
};

enum class ObstacleShape { box, cylinder, mesh };

struct Obstacle {
  ObstacleShape shape = ObstacleShape::box;
  Vec3 box_size_m{1.0, 1.0, 0.5};  // box: full extents; the box stands on the floor
  double cylinder_radius_m = 0.125;
  double cylinder_height_m = 0.5;
  std::string mesh_path;  // mesh: resolved absolute path
  Mesh mesh;              // mesh: loaded geometry in the obstacle frame (z up, base at z = 0)
  Pose2 pose_W;
  Vec3 albedo{0.8, 0.8, 0.75};
};

struct RobotStart {
  int id = 0;
  Pose2 pose_W;
  // When set, the start yaw is drawn per seed uniformly in pose_W.yaw_rad +- this half-range.
  std::optional<double> yaw_random_half_range_rad;
};

struct CameraSpec {
  int width_px = 160;
  int height_px = 120;
  double hfov_rad = deg_to_rad(48.8);
  double rate_hz = 10.0;
  double pan_max_rad = deg_to_rad(100.0);
  double pan_speed_max_rad_s = deg_to_rad(80.0);
  double near_m = 0.05;
  double far_m = 30.0;
};

struct LaserSpec {
  double fov_rad = kPi;
  int beams = 181;
  double range_m = 8.0;
  double rate_hz = 10.0;
};

struct ControllerSpec {
  double rate_hz = 10.0;
  double conductor_speed_m_s = 0.3;
  double follower_speed_max_m_s = 0.6;
  double rspeed_max_rad_s = 1.5;
  // Proportional gains of the follower.
  double k_bearing = 1.5;        // rad/s of rspeed per rad of bearing error
  double k_distance = 1.0;       // m/s of tspeed per m of distance error
  double k_pan = 2.0;            // rad/s of pan per rad toward camangle
  double pan_near_factor = 1.5;  // pan toward camangle once friend is within this * d_desired
  double search_pan_speed_rad_s = deg_to_rad(60.0);
};

using FormationDef = formsim::FormationDef;

struct FormationSpec {
  std::string initial = "diamond";
  double d_desired_m = 0.7;
  std::vector<FormationDef> custom;  // user formations, looked up by name before built-ins
};

struct EvaluationSpec {
  double eps_d1_frac = 0.10;
  double eps_d2_frac = 0.10;
  double eps_a_rad = deg_to_rad(3.6);
};

enum class Perception { vision };

struct World {
  std::string name;
  std::string source_path;
  PhysicsSpec physics;
  DurationSpec duration;
  FloorSpec floor;
  LightsSpec lights;
  std::vector<Obstacle> obstacles;
  RobotModel robot;
  std::vector<RobotStart> robots;  // sorted by id, ids unique
  CameraSpec camera;
  LaserSpec laser;
  ControllerSpec controller;
  FormationSpec formation;
  EvaluationSpec evaluation;
  Perception perception = Perception::vision;
};

}  // namespace formsim::model
