#pragma once
// The immutable compiled world (MuJoCo's mjModel in spirit): everything a trial needs that does not
// change while it runs. Built and validated by io::load_world; the runner never edits it.
// Angles are radians and lengths metres unless a name says otherwise; frames are named in suffixes.
// The settings of the modules that read the world directly (controller, radio, oracle, detector,
// camera effects) are their own plain structs from core/, held here as they are.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/blob_detector_params.h"
#include "core/camera_effects.h"
#include "core/controller_def.h"
#include "core/math.h"
#include "core/oracle_params.h"
#include "core/pinhole.h"
#include "core/pose2.h"
#include "core/ptz_def.h"
#include "core/radio_params.h"
#include "formation/formation_def.h"
#include "model/mesh.h"
#include "model/plugin_ref.h"
#include "model/robot_model.h"

namespace formsim::model {

struct PhysicsSpec {
  double step_hz = 240.0;
  int solver_iterations = 10;
  // Blow-up detection (eval/blow_up.h): a live robot past these fails the trial.
  double world_bound_m = 100.0;             // beyond the floor's edge
  double tip_limit_rad = deg_to_rad(60.0);  // tilt of the body's z axis from the vertical
  double speed_limit_factor = 10.0;         // x the robot's max_speed_m_s and max_rspeed_deg_s
  // Laser and sonar rays hit boxes, spheres, cylinders and planes by their exact geometry rather
  // than by Bullet's convex cast (sim::PhysicsWorld::RayQuery).
  bool exact_rays = false;
  // A wheel keeps two of its floor contact points and a caster one after each narrowphase
  // (sim/roller_contacts.h): cheaper steps, slightly different rolling.
  bool trim_roller_contacts = false;
  // The caster ball is a child shape of the chassis body with a rolling resistance as its
  // friction, not a body of its own on a ball joint (sim/roller_contacts.h): cheaper steps.
  bool lumped_caster = false;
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

// A point light: radiance falls off as intensity / (1 + (d / falloff_m)^2) with distance d.
struct PointLight {
  Vec3 position_W{0.0, 0.0, 3.0};
  Vec3 color{1.0, 1.0, 1.0};
  double intensity = 1.0;
  double falloff_m = 3.0;
};

inline constexpr std::size_t kMaxPointLights = 8;  // what the shaders draw

struct LightsSpec {
  AmbientLight ambient;
  std::vector<DirectionalLight> directional;
  std::vector<PointLight> point;
};

// How the colour markers look. The detector always looks for the nominal hue of an id
// (hues_deg, else model::marker_hue_deg); hue_offset_deg shifts only the painted colour, so it
// ablates a colour calibration that no longer matches the scene.
struct MarkerAppearance {
  std::vector<double> hues_deg;    // the palette; empty: the built-in one (model/marker_color.h)
  int bands = 1;                   // 1: one hue per id; 2: an upper and a lower hue per id
  double hue_offset_deg = 0.0;     // painted hue = nominal hue + this
  double saturation = 1.0;         // HSV saturation of the painted albedo, in [0, 1]
  double value = 0.9;              // HSV value of the painted albedo, in [0, 1]
  double scale = 1.0;              // radius and height about the marker's centre
  std::optional<double> specular;  // overrides the mesh material's specular strength
  std::optional<double> shininess;
};

struct AppearanceSpec {
  MarkerAppearance marker;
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
  std::optional<double> fx_px, fy_px;      // override hfov_rad (fy defaults to fx)
  std::optional<Vec2> principal_point_px;  // default: the image centre
  double rate_hz = 10.0;
  double near_m = 0.05;
  double far_m = 30.0;
  PtzDef ptz;  // the pan unit: its limits (camera.pan_*) and servo (camera.ptz)
  CameraEffects effects;

  Intrinsics intrinsics() const {
    Intrinsics k = Intrinsics::from_hfov(width_px, height_px, hfov_rad);
    if (fx_px) k.fx_px = k.fy_px = *fx_px;
    if (fy_px) k.fy_px = *fy_px;
    if (principal_point_px) {
      k.cx_px = principal_point_px->x();
      k.cy_px = principal_point_px->y();
    }
    return k;
  }
};

struct LaserSpec {
  double fov_rad = kPi;
  int beams = 181;
  double range_m = 8.0;
  double rate_hz = 10.0;
};

// The sonar ring's hardware (transducers, ranges) is the robot type's (the robot file); the world
// sets how often it reports.
struct SonarSpec {
  double rate_hz = 10.0;
};

// Wheel odometry and the gyro.
struct OdometrySpec {
  double rate_hz = 10.0;
};

// The radio's section keeps the name eval/radio uses.
using RadioSpec = RadioParams;

// Scheduled events; exactly one trigger and one action per event.
struct RemoveTarget {
  enum class Kind { id, conductor, peripheral };
  Kind kind = Kind::id;
  int value = 0;  // the id, or k for peripheral:k (k robots from the chain's ends, alternating
                  // lowest id first)
};

// A scheduled fault: a sensor, actuator or the radio misbehaves for duration_s from the event's
// time (or for good). Controllers meet it only through what their sensors and actuators do.
enum class FaultKind {
  camera_blackout,  // frames are rendered but delivered black
  frozen_frame,     // the camera keeps delivering its last delivered frame
  laser_failure,    // every beam reads the laser's max range (no returns)
  pan_stuck,        // pan commands are ignored; the head stays where it is
  motor_failure,    // one wheel's motor gives no torque (the wheel rolls free)
  radio_partition,  // robots in different groups do not hear each other
  radio_jamming,    // nothing is delivered to the robots
};
enum class Wheel { left, right };

struct FaultKindName {
  std::string_view name;  // as in the world file
  FaultKind kind;
};
inline constexpr FaultKindName kFaultKinds[] = {
    {"camera_blackout", FaultKind::camera_blackout},
    {"frozen_frame", FaultKind::frozen_frame},
    {"laser_failure", FaultKind::laser_failure},
    {"pan_stuck", FaultKind::pan_stuck},
    {"motor_failure", FaultKind::motor_failure},
    {"radio_partition", FaultKind::radio_partition},
    {"radio_jamming", FaultKind::radio_jamming},
};
inline std::string_view fault_kind_name(FaultKind kind) {
  for (const auto& k : kFaultKinds)
    if (k.kind == kind) return k.name;
  return "?";
}

struct FaultSpec {
  FaultKind kind = FaultKind::camera_blackout;
  std::vector<int> robots;               // robot ids affected; empty: every robot
  std::optional<double> duration_s;      // absent: for good (only motor_failure allows it)
  Wheel wheel = Wheel::left;             // motor_failure
  std::vector<std::vector<int>> groups;  // radio_partition; unnamed robots form one more group
};

struct WorldEvent {
  std::optional<double> at_conductor_travel_m;
  std::optional<double> at_time_s;
  std::optional<std::string> switch_to;       // formation name
  std::vector<RemoveTarget> remove;           // robots that die
  std::optional<RobotStart> add;              // a late-comer
  std::optional<double> conductor_speed_m_s;  // new default speed of the conductor
  std::optional<FaultSpec> fault;             // a fault starts
};

// What becomes of a removed robot: taken out of the physics world, or left as an inert obstacle.
enum class RemovalMode { remove, inert };

using FormationDef = formation::FormationDef;

struct FormationSpec {
  std::string initial = "diamond";
  double d_desired_m = formation::kDefaultDesiredDistance_m;
  std::vector<FormationDef> custom;  // user formations, looked up by name before built-ins
};

struct EvaluationSpec {
  double eps_d1_frac = 0.10;
  double eps_d2_frac = 0.10;
  double eps_a_rad = deg_to_rad(3.6);
};

// What drives the controllers: blobs found in the rendered, corrupted pixels, or the Stage-style
// geometric oracle. Both are computed every camera tick and logged either way.
enum class Perception { vision, oracle };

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
  SonarSpec sonar;
  OdometrySpec odometry;
  ControllerDef controller;
  FormationSpec formation;
  EvaluationSpec evaluation;
  RadioParams radio;
  std::vector<WorldEvent> events;  // in file order
  RemovalMode removal = RemovalMode::inert;
  Perception perception = Perception::vision;
  OracleParams oracle;
  AppearanceSpec appearance;
  BlobDetectorParams detector;  // the pixel pipeline's colour-blob detector
  // Robots whose controller or detector is a plugin (by robot id); the others run the built-in.
  std::map<int, PluginRef> controller_plugins;
  std::map<int, PluginRef> detector_plugins;
};

}  // namespace formsim::model
