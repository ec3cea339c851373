#pragma once
// PhysicsWorld's private state, shared by its two sources (physics_world.cc: building and
// stepping; physics_sensing.cc: rays and contacts). Internal to src/sim: Bullet types appear here.
#include <btBulletDynamicsCommon.h>

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/physics_world.h"
#include "sim/ptz_unit.h"
#include "sim/ray_filter.h"
#include "sim/roller_contacts.h"

namespace formsim::sim {

inline btScalar bt(double v) { return static_cast<btScalar>(v); }
inline btVector3 to_bt(const Vec3& v) { return {bt(v.x()), bt(v.y()), bt(v.z())}; }
inline Vec3 from_bt(const btVector3& v) {
  return {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())};
}

inline btTransform to_bt(const Isometry3& X) {
  const Mat3 R = X.linear();
  btMatrix3x3 b(bt(R(0, 0)), bt(R(0, 1)), bt(R(0, 2)), bt(R(1, 0)), bt(R(1, 1)), bt(R(1, 2)),
                bt(R(2, 0)), bt(R(2, 1)), bt(R(2, 2)));
  return btTransform(b, to_bt(Vec3(X.translation())));
}

inline Isometry3 from_bt(const btTransform& T) {
  Isometry3 X = Isometry3::Identity();
  const btMatrix3x3& b = T.getBasis();
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = static_cast<double>(b[r][c]);
  X.linear() = R;
  X.translation() = from_bt(T.getOrigin());
  return X;
}

inline Isometry3 planar(const Pose2& p, double z_m = 0.0) {
  Isometry3 X = Isometry3::Identity();
  X.translate(Vec3(p.x_m, p.y_m, z_m));
  X.rotate(Eigen::AngleAxisd(p.yaw_rad, Vec3::UnitZ()));
  return X;
}

inline Isometry3 translation(const Vec3& t) {
  Isometry3 X = Isometry3::Identity();
  X.translation() = t;
  return X;
}

inline bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

using model::kGravity_m_s2;

// Friction coefficients Bullet multiplies pairwise (wheel_friction * kFloorFriction is the tyre's).
constexpr double kFloorFriction = 1.0;
constexpr double kObstacleFriction = 0.5;
constexpr double kChassisFriction = 0.5;
constexpr double kCasterFriction = 0.5;  // the ball body's (a lumped caster: roller_contacts.h)

// Bullet's default convex margin (4 cm) rounds box corners and shifts ray hits on boxes; 5 mm
// keeps contacts stable while making chassis and walls as sharp as the laser needs.
constexpr double kBoxMargin = 0.005;

// Both wheel hinges have the chassis as body A and axis +y of B (left). Bullet's hinge motor
// velocity and getHingeAngle() are both measured as A relative to B, i.e. minus the wheel's spin
// about +y; a wheel spinning +y (top moving forward) rolls B forward, so both are negated.
constexpr double kHingeSign = -1.0;

// Every body carries a tag in its user index and, for robots and obstacles, the robot or obstacle
// index in its second user index, so contacts map to stable indices without pointer lookups.
enum BodyTag : int { kTagNone = -1, kTagFloor = 0, kTagObstacle = 1, kTagRobot = 2 };

// Contact detection with hysteresis on the closest manifold point of a pair (Bullet's
// getDistance(), measured in this step's collision pass; negative = penetration). Measured with
// the Pioneer at 240 Hz (single-precision Bullet):
//  - impacts: 0.01 m/s -> -3.7e-5 m, 0.02 -> -7.7e-5, 0.05 -> -2.1e-4, 0.3 -> -4e-4 .. -1e-3;
//  - a robot stalled against a wall or robot, or two robots driving flank to flank touching,
//    settles at -3e-5 .. +3e-6 m (the split-impulse solver pushes bodies back out, so a lasting
//    push mostly reads a small positive distance);
//  - bodies further apart read their true gap; single-precision positions 20 m from the origin
//    resolve ~2e-6 m.
// So a pair enters contact when it penetrates deeper than 10 um (-1e-4 m would miss every bump
// slower than ~0.04 m/s) and touches while its gap stays under 0.1 mm, 30x the resting gap;
// without the hysteresis a lasting push would flicker in and out and count an onset per flicker.
// A negative distance only occurs for overlapping geometry, so the entry threshold never fires
// for bodies apart (resting on the floor does not count at all). Box-box pairs also report an
// empty manifold for a step now and then while pressed (the chassis rocks a micrometre off the
// face), so a pair leaves contact only after kContactHold_s without touching; a rebound that
// separates the bodies for longer is a new contact.
constexpr double kContactEnter_m = -1e-5;
constexpr double kContactRelease_m = 1e-4;
constexpr double kContactHold_s = 0.025;

// Sonar rays start this far behind the transducer, inside the robot's own (ignored) chassis: the
// Pioneer's front transducers sit on the chassis face, and a ray that starts inside a wall the
// robot is pressed against does not hit it (it read max range instead of min).
constexpr double kSonarRayBackoff_m = 0.05;

struct Robot {
  explicit Robot(const model::CameraSpec& camera) : ptz(camera) {}

  int id = 0;
  btRigidBody* chassis = nullptr;
  btRigidBody* wheel_left = nullptr;
  btRigidBody* wheel_right = nullptr;
  // The caster ball and its joint; null with physics.lumped_caster, where the ball is the
  // chassis body's second child shape (kCasterChild).
  btRigidBody* caster = nullptr;
  btHingeConstraint* hinge_left = nullptr;
  btHingeConstraint* hinge_right = nullptr;
  btTypedConstraint* caster_joint = nullptr;

  bool in_world = true;                            // false once remove_robot took its bodies out
  bool inert = false;                              // make_inert: braking, commands ignored
  Isometry3 X_W_B_frozen = Isometry3::Identity();  // the pose at removal

  // Encoders: hinge angles wrap at +-pi, so increments are accumulated each step.
  double last_hinge_left_rad = 0.0;
  double last_hinge_right_rad = 0.0;
  double odo_left_rad = 0.0;
  double odo_right_rad = 0.0;

  // Drive: commanded body speeds (clamped) and the ramped forward speed sent to the motors.
  double tspeed_cmd_m_s = 0.0;
  double rspeed_cmd_rad_s = 0.0;
  double tspeed_ramped_m_s = 0.0;

  PtzUnit ptz;  // kinematic pan axis

  // Scheduled faults (eval's events): a failed motor gives its wheel no torque; a stuck pan unit
  // ignores commands.
  bool motor_failed_left = false;
  bool motor_failed_right = false;
  bool pan_stuck = false;

  RobotBodies bodies() const { return {chassis, wheel_left, wheel_right, caster}; }
};

struct PhysicsWorld::Impl {
  model::World world;  // copy: the caller's World may not outlive us
  double dt = 1.0 / 240.0;
  long long steps = 0;
  double accel_limit_m_s2 = 0.0;  // 0: no ramp

  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<RollerContactDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> dyn;

  // Declaration order is destruction order in reverse: bodies go before the shapes they use,
  // shapes before the triangle meshes they point into.
  std::vector<std::unique_ptr<btTriangleMesh>> meshes;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;
  std::vector<Robot> robots;

  // Contacts of the last step (sorted, unique), the step each last touched, and onset counts
  // since construction.
  std::vector<PhysicsWorld::Contact> contacts;
  std::vector<long long> contact_last_touch;  // parallel to contacts
  long long contact_hold_steps = 1;
  // update_contacts' scratch (swapped with the two above each step).
  std::vector<std::pair<PhysicsWorld::Contact, double>> contact_candidates;
  std::vector<PhysicsWorld::Contact> contacts_next;
  std::vector<long long> contact_last_touch_next;
  int robot_robot_onsets = 0;
  int robot_obstacle_onsets = 0;

  PhysicsWorld::RayQuery ray_query = PhysicsWorld::RayQuery::filtered;
  mutable RayFilter ray_filter;            // scratch of the filtered ray query, refilled per scan
  mutable std::vector<Vec3> laser_dirs_B;  // the laser's beam directions, computed once

  // The chassis box, or with lumped_caster a compound of the box and the caster ball
  // (kCasterChild) with the inertia of both about the box's centre.
  btCollisionShape* chassis_shape = nullptr;
  std::optional<btVector3> chassis_inertia;
  btCollisionShape* wheel_shape = nullptr;
  btCollisionShape* caster_shape = nullptr;  // the ball body's (not with lumped_caster)

  template <class S, class... A>
  S* make_shape(A&&... args) {
    auto s = std::make_unique<S>(std::forward<A>(args)...);
    S* raw = s.get();
    shapes.push_back(std::move(s));
    return raw;
  }

  // inertia: the body's principal moments; by default the shape's for mass_kg.
  btRigidBody* add_body(btCollisionShape* shape, double mass_kg, const Isometry3& X_W,
                        double friction, BodyTag tag, int index,
                        std::optional<btVector3> inertia_kg_m2 = std::nullopt) {
    btVector3 inertia(0, 0, 0);
    if (inertia_kg_m2)
      inertia = *inertia_kg_m2;
    else if (mass_kg > 0.0)
      shape->calculateLocalInertia(bt(mass_kg), inertia);
    btRigidBody::btRigidBodyConstructionInfo info(bt(mass_kg), nullptr, shape, inertia);
    info.m_startWorldTransform = to_bt(X_W);
    info.m_friction = bt(friction);
    info.m_restitution = 0;
    auto body = std::make_unique<btRigidBody>(info);
    btRigidBody* raw = body.get();
    raw->setUserIndex(tag);
    raw->setUserIndex2(index);
    bodies.push_back(std::move(body));
    dyn->addRigidBody(raw);
    return raw;
  }

  void build_static();
  void update_motors(Robot& r);
  void add_robot(const RobotInit& init);
  void update_contacts();
  void scan(const Robot& r, const Isometry3& X_W_B, const Vec3& from_B, const Vec3& dir_B,
            double range_m, double backoff_m, const std::vector<int>* subset, double& out_m) const;
  const Robot& robot(int i) const {
    if (i < 0 || i >= static_cast<int>(robots.size()))
      throw std::out_of_range("sim: robot index " + std::to_string(i) + " out of range");
    return robots[static_cast<std::size_t>(i)];
  }
  Robot& robot(int i) { return const_cast<Robot&>(static_cast<const Impl*>(this)->robot(i)); }
  Isometry3 X_W_B(const Robot& r) const {
    if (!r.in_world) return r.X_W_B_frozen;
    return from_bt(r.chassis->getCenterOfMassTransform()) *
           translation(-world.robot.chassis_center_B_m);
  }

  ~Impl() {
    if (!dyn) return;
    for (auto it = constraints.rbegin(); it != constraints.rend(); ++it)
      dyn->removeConstraint(it->get());
    for (auto it = bodies.rbegin(); it != bodies.rend(); ++it) dyn->removeRigidBody(it->get());
    dyn.reset();
  }
};

}  // namespace formsim::sim
