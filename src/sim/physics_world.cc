#include "sim/physics_world.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "sim/ptz_unit.h"

namespace formsim::sim {
namespace {

btScalar bt(double v) { return static_cast<btScalar>(v); }
btVector3 to_bt(const Vec3& v) { return {bt(v.x()), bt(v.y()), bt(v.z())}; }
Vec3 from_bt(const btVector3& v) {
  return {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())};
}

btTransform to_bt(const Isometry3& X) {
  const Mat3 R = X.linear();
  btMatrix3x3 b(bt(R(0, 0)), bt(R(0, 1)), bt(R(0, 2)), bt(R(1, 0)), bt(R(1, 1)), bt(R(1, 2)),
                bt(R(2, 0)), bt(R(2, 1)), bt(R(2, 2)));
  return btTransform(b, to_bt(Vec3(X.translation())));
}

Isometry3 from_bt(const btTransform& T) {
  Isometry3 X = Isometry3::Identity();
  const btMatrix3x3& b = T.getBasis();
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = static_cast<double>(b[r][c]);
  X.linear() = R;
  X.translation() = from_bt(T.getOrigin());
  return X;
}

Isometry3 planar(const Pose2& p, double z_m = 0.0) {
  Isometry3 X = Isometry3::Identity();
  X.translate(Vec3(p.x_m, p.y_m, z_m));
  X.rotate(Eigen::AngleAxisd(p.yaw_rad, Vec3::UnitZ()));
  return X;
}

Isometry3 translation(const Vec3& t) {
  Isometry3 X = Isometry3::Identity();
  X.translation() = t;
  return X;
}

bool finite(const btVector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

constexpr double kGravity_m_s2 = 9.81;

// Friction coefficients Bullet multiplies pairwise (wheel_friction * kFloorFriction is the tyre's).
constexpr double kFloorFriction = 1.0;
constexpr double kObstacleFriction = 0.5;
constexpr double kChassisFriction = 0.5;
constexpr double kCasterFriction = 0.5;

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

// A closest-hit ray that passes through a given robot's own bodies (the laser sits inside the
// chassis box).
struct IgnoringRayCallback : btCollisionWorld::ClosestRayResultCallback {
  IgnoringRayCallback(const btVector3& from, const btVector3& to,
                      const std::array<const btCollisionObject*, 4>& ignore)
      : ClosestRayResultCallback(from, to), ignore_(ignore) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    for (const auto* o : ignore_)
      if (o == obj) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  std::array<const btCollisionObject*, 4> ignore_;
};

// Any hit on the segment, skipping every part of the listed robots (by the robot index in the
// bodies' second user index). The first hit answers the query, so it ends the traversal.
struct AnyHitIgnoringRobotsCallback : btCollisionWorld::RayResultCallback {
  explicit AnyHitIgnoringRobotsCallback(const std::vector<int>& ignore) : ignore_(ignore) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (obj->getUserIndex() == kTagRobot &&
        std::find(ignore_.begin(), ignore_.end(), obj->getUserIndex2()) != ignore_.end())
      return false;
    return RayResultCallback::needsCollision(proxy);
  }
  btScalar addSingleResult(btCollisionWorld::LocalRayResult& result, bool) override {
    m_collisionObject = result.m_collisionObject;
    m_closestHitFraction = 0;  // rayTest stops once the closest fraction reaches zero
    return 0;
  }
  const std::vector<int>& ignore_;
};

struct Robot {
  explicit Robot(const model::CameraSpec& camera) : ptz(camera) {}

  int id = 0;
  btRigidBody* chassis = nullptr;
  btRigidBody* wheel_left = nullptr;
  btRigidBody* wheel_right = nullptr;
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

  std::array<const btCollisionObject*, 4> bodies() const {
    return {chassis, wheel_left, wheel_right, caster};
  }
};

}  // namespace

struct PhysicsWorld::Impl {
  model::World world;  // copy: the caller's World may not outlive us
  double dt = 1.0 / 240.0;
  long long steps = 0;
  double accel_limit_m_s2 = 0.0;  // 0: no ramp

  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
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
  int robot_robot_onsets = 0;
  int robot_obstacle_onsets = 0;

  btCollisionShape* chassis_shape = nullptr;
  btCollisionShape* wheel_shape = nullptr;
  btCollisionShape* caster_shape = nullptr;

  template <class S, class... A>
  S* make_shape(A&&... args) {
    auto s = std::make_unique<S>(std::forward<A>(args)...);
    S* raw = s.get();
    shapes.push_back(std::move(s));
    return raw;
  }

  btRigidBody* add_body(btCollisionShape* shape, double mass_kg, const Isometry3& X_W,
                        double friction, BodyTag tag, int index) {
    btVector3 inertia(0, 0, 0);
    if (mass_kg > 0.0) shape->calculateLocalInertia(bt(mass_kg), inertia);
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
  void scan(const Robot& r, const Vec3& from_B, const Vec3& dir_B, double range_m, double backoff_m,
            double& out_m) const;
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

void PhysicsWorld::Impl::build_static() {
  // Floor: an infinite static plane at z = 0. Convex-vs-plane contacts are exact and robust,
  // unlike GJK against a 40 m box in single precision; floor.size_m is what the renderer draws.
  auto* floor_shape = make_shape<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(0));
  add_body(floor_shape, 0.0, Isometry3::Identity(), kFloorFriction, kTagFloor, 0);

  for (std::size_t oi = 0; oi < world.obstacles.size(); ++oi) {
    const model::Obstacle& ob = world.obstacles[oi];
    btCollisionShape* shape = nullptr;
    double z = 0.0;
    switch (ob.shape) {
      case model::ObstacleShape::box:
        shape = make_shape<btBoxShape>(to_bt(Vec3(0.5 * ob.box_size_m)));
        shape->setMargin(bt(kBoxMargin));
        z = 0.5 * ob.box_size_m.z();
        break;
      case model::ObstacleShape::cylinder:
        shape = make_shape<btCylinderShapeZ>(btVector3(
            bt(ob.cylinder_radius_m), bt(ob.cylinder_radius_m), bt(0.5 * ob.cylinder_height_m)));
        shape->setMargin(bt(kBoxMargin));
        z = 0.5 * ob.cylinder_height_m;
        break;
      case model::ObstacleShape::mesh: {
        auto tm = std::make_unique<btTriangleMesh>(true, false);
        for (const auto& part : ob.mesh.parts) {
          for (std::size_t i = 0; i + 2 < part.indices.size(); i += 3) {
            const auto& a = part.positions_m.at(part.indices[i]);
            const auto& b = part.positions_m.at(part.indices[i + 1]);
            const auto& c = part.positions_m.at(part.indices[i + 2]);
            tm->addTriangle(btVector3(a.x(), a.y(), a.z()), btVector3(b.x(), b.y(), b.z()),
                            btVector3(c.x(), c.y(), c.z()));
          }
        }
        if (tm->getNumTriangles() == 0) continue;  // nothing to collide with
        shape = make_shape<btBvhTriangleMeshShape>(tm.get(), true);
        meshes.push_back(std::move(tm));
        break;
      }
    }
    // Tagged with its index in world.obstacles (skipped empty meshes leave gaps, not shifts).
    add_body(shape, 0.0, planar(ob.pose_W, z), kObstacleFriction, kTagObstacle,
             static_cast<int>(oi));
  }
}

void PhysicsWorld::Impl::add_robot(const RobotInit& init) {
  const model::RobotModel& m = world.robot;
  Robot r(world.camera);
  r.id = init.id;
  const Isometry3 X_W_B0 = planar(init.pose_W);
  const int index = static_cast<int>(robots.size());

  // The chassis body's frame is the centre of its box (its COM), so B is recovered exactly as
  // X_W_chassis * translation(-chassis_center_B_m).
  r.chassis = add_body(chassis_shape, m.chassis_mass_kg, X_W_B0 * translation(m.chassis_center_B_m),
                       kChassisFriction, kTagRobot, index);

  const double half_track = 0.5 * m.track_m;
  const Vec3 p_left_B(0.0, half_track, m.wheel_radius_m);
  const Vec3 p_right_B(0.0, -half_track, m.wheel_radius_m);
  r.wheel_left = add_body(wheel_shape, m.wheel_mass_kg, X_W_B0 * translation(p_left_B),
                          m.wheel_friction, kTagRobot, index);
  r.wheel_right = add_body(wheel_shape, m.wheel_mass_kg, X_W_B0 * translation(p_right_B),
                           m.wheel_friction, kTagRobot, index);
  r.caster = add_body(caster_shape, m.caster_mass_kg, X_W_B0 * translation(m.caster_center_B_m),
                      kCasterFriction, kTagRobot, index);

  for (btRigidBody* b : {r.chassis, r.wheel_left, r.wheel_right, r.caster})
    b->setActivationState(DISABLE_DEACTIVATION);
  // Parts of one robot never collide with each other (the wheels sit in the chassis box's wheel
  // wells); joined pairs are handled by addConstraint below, these are the unjoined ones.
  r.wheel_left->setIgnoreCollisionCheck(r.wheel_right, true);
  r.wheel_right->setIgnoreCollisionCheck(r.wheel_left, true);
  r.wheel_left->setIgnoreCollisionCheck(r.caster, true);
  r.caster->setIgnoreCollisionCheck(r.wheel_left, true);
  r.wheel_right->setIgnoreCollisionCheck(r.caster, true);
  r.caster->setIgnoreCollisionCheck(r.wheel_right, true);

  const Vec3& c = m.chassis_center_B_m;
  const btVector3 axis(0, 1, 0);
  auto hinge = [&](btRigidBody* wheel, const Vec3& p_B) {
    auto h = std::make_unique<btHingeConstraint>(*r.chassis, *wheel, to_bt(Vec3(p_B - c)),
                                                 btVector3(0, 0, 0), axis, axis);
    btHingeConstraint* raw = h.get();
    constraints.push_back(std::move(h));
    dyn->addConstraint(raw, true);
    raw->enableAngularMotor(true, 0, bt(m.wheel_max_torque_nm * dt));
    return raw;
  };
  r.hinge_left = hinge(r.wheel_left, p_left_B);
  r.hinge_right = hinge(r.wheel_right, p_right_B);

  auto p2p = std::make_unique<btPoint2PointConstraint>(
      *r.chassis, *r.caster, to_bt(Vec3(m.caster_center_B_m - c)), btVector3(0, 0, 0));
  dyn->addConstraint(p2p.get(), true);
  r.caster_joint = p2p.get();
  constraints.push_back(std::move(p2p));

  r.last_hinge_left_rad = static_cast<double>(r.hinge_left->getHingeAngle());
  r.last_hinge_right_rad = static_cast<double>(r.hinge_right->getHingeAngle());
  robots.push_back(r);
}

PhysicsWorld::PhysicsWorld(const model::World& world, const std::vector<RobotInit>& robots)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.world = world;
  if (!(world.physics.step_hz > 0.0)) throw std::invalid_argument("sim: step_hz must be > 0");
  I.dt = 1.0 / world.physics.step_hz;
  I.contact_hold_steps = std::max(1LL, std::llround(kContactHold_s * world.physics.step_hz));

  I.config = std::make_unique<btDefaultCollisionConfiguration>();
  I.dispatcher = std::make_unique<btCollisionDispatcher>(I.config.get());
  I.broadphase = std::make_unique<btDbvtBroadphase>();
  I.solver = std::make_unique<btSequentialImpulseConstraintSolver>();
  I.dyn = std::make_unique<btDiscreteDynamicsWorld>(I.dispatcher.get(), I.broadphase.get(),
                                                    I.solver.get(), I.config.get());
  I.dyn->setGravity(btVector3(0, 0, bt(-kGravity_m_s2)));
  btContactSolverInfo& si = I.dyn->getSolverInfo();
  si.m_numIterations = std::max(1, world.physics.solver_iterations);
  si.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  I.dyn->getDispatchInfo().m_deterministicOverlappingPairs = true;

  const model::RobotModel& m = world.robot;
  // Speed ramp, as the Pioneer's firmware does it. The hinge motors alone stop a wheel within a
  // few steps (8 N m per wheel decelerates the robot at ~19 m/s^2), and the reaction torque on
  // the chassis then pitches it forward over the axle: braking from 0.6 m/s nose-dived 13 deg,
  // from 1 m/s 21 deg (the chassis front hits the floor). The chassis tips once a * h > g * d,
  // with h the chassis COM height and d its distance behind the axle; the ramp keeps the forward
  // speed's rate of change at half that (1.4 m/s^2 for the Pioneer). Rotation needs no ramp: the
  // two wheels' reaction torques cancel in pitch.
  {
    const double d = -m.chassis_center_B_m.x();
    const double h = m.chassis_center_B_m.z();
    if (d > 0.0 && h > 0.0) I.accel_limit_m_s2 = 0.5 * kGravity_m_s2 * d / h;
  }
  I.chassis_shape = I.make_shape<btBoxShape>(to_bt(Vec3(0.5 * m.chassis_size_m)));
  I.chassis_shape->setMargin(bt(kBoxMargin));
  I.wheel_shape = I.make_shape<btCylinderShape>(
      btVector3(bt(m.wheel_radius_m), bt(0.5 * m.wheel_width_m), bt(m.wheel_radius_m)));
  I.caster_shape = I.make_shape<btSphereShape>(bt(m.caster_radius_m));

  I.build_static();
  for (const auto& r : robots) I.add_robot(r);
}

PhysicsWorld::~PhysicsWorld() = default;

int PhysicsWorld::robot_count() const { return static_cast<int>(impl_->robots.size()); }
double PhysicsWorld::step_s() const { return impl_->dt; }
double PhysicsWorld::time_s() const { return static_cast<double>(impl_->steps) * impl_->dt; }

void PhysicsWorld::set_drive(int robot, double tspeed_m_s, double rspeed_rad_s) {
  Robot& r = impl_->robot(robot);
  if (!r.in_world || r.inert) return;
  const model::RobotModel& m = impl_->world.robot;
  r.tspeed_cmd_m_s = std::clamp(tspeed_m_s, -m.max_speed_m_s, m.max_speed_m_s);
  r.rspeed_cmd_rad_s = std::clamp(rspeed_rad_s, -m.max_rspeed_rad_s, m.max_rspeed_rad_s);
}

double PhysicsWorld::drive_accel_limit_m_s2() const { return impl_->accel_limit_m_s2; }

void PhysicsWorld::Impl::update_motors(Robot& r) {
  const model::RobotModel& m = world.robot;
  if (accel_limit_m_s2 > 0.0) {
    const double dv = accel_limit_m_s2 * dt;
    r.tspeed_ramped_m_s += std::clamp(r.tspeed_cmd_m_s - r.tspeed_ramped_m_s, -dv, dv);
  } else {
    r.tspeed_ramped_m_s = r.tspeed_cmd_m_s;
  }
  const double v = r.tspeed_ramped_m_s;
  const double w = r.rspeed_cmd_rad_s;
  const double half_track = 0.5 * m.track_m;
  const double w_left = (v - w * half_track) / m.wheel_radius_m;
  const double w_right = (v + w * half_track) / m.wheel_radius_m;
  const btScalar max_impulse = bt(m.wheel_max_torque_nm * dt);
  r.hinge_left->enableAngularMotor(true, bt(kHingeSign * w_left), max_impulse);
  r.hinge_right->enableAngularMotor(true, bt(kHingeSign * w_right), max_impulse);
}

void PhysicsWorld::set_pan_target(int robot, double pan_rad) {
  set_pan_command(robot, PanCommand{model::PtzMode::position, pan_rad});
}

void PhysicsWorld::set_pan_command(int robot, const PanCommand& c) {
  Robot& r = impl_->robot(robot);
  if (!r.in_world || r.inert) return;
  r.ptz.command(c, time_s());
}

void PhysicsWorld::step() {
  Impl& I = *impl_;
  const double t0_s = time_s();  // the time commands sent before this step carry
  for (Robot& r : I.robots)
    if (r.in_world) I.update_motors(r);
  // maxSubSteps = 0: exactly one internal step of dt, no interpolation or time accumulator.
  I.dyn->stepSimulation(bt(I.dt), 0, bt(I.dt));
  ++I.steps;
  I.update_contacts();

  for (Robot& r : I.robots) {
    if (!r.in_world) continue;
    const double hl = static_cast<double>(r.hinge_left->getHingeAngle());
    const double hr = static_cast<double>(r.hinge_right->getHingeAngle());
    r.odo_left_rad += kHingeSign * wrap_angle_rad(hl - r.last_hinge_left_rad);
    r.odo_right_rad += kHingeSign * wrap_angle_rad(hr - r.last_hinge_right_rad);
    r.last_hinge_left_rad = hl;
    r.last_hinge_right_rad = hr;

    r.ptz.step(t0_s, I.dt);
  }
}

Pose2 PhysicsWorld::robot_pose_W(int robot) const {
  const Isometry3 X = impl_->X_W_B(impl_->robot(robot));
  const Mat3 R = X.linear();
  return {X.translation().x(), X.translation().y(), std::atan2(R(1, 0), R(0, 0))};
}

Isometry3 PhysicsWorld::X_W_B(int robot) const { return impl_->X_W_B(impl_->robot(robot)); }

double PhysicsWorld::pan_rad(int robot) const { return impl_->robot(robot).ptz.pan_rad(); }
double PhysicsWorld::pan_rate_rad_s(int robot) const {
  return impl_->robot(robot).ptz.pan_rate_rad_s();
}
double PhysicsWorld::pan_encoder_rad(int robot) const {
  return impl_->robot(robot).ptz.encoder_rad();
}

WheelOdometry PhysicsWorld::wheel_odometry(int robot) const {
  const Robot& r = impl_->robot(robot);
  return {r.odo_left_rad, r.odo_right_rad};
}

Vec2 PhysicsWorld::robot_velocity_W_m_s(int robot) const {
  const Robot& r = impl_->robot(robot);
  if (!r.in_world) return Vec2::Zero();
  // Velocity of B's origin (not of the chassis COM, which also moves when turning in place).
  const btVector3 rel = r.chassis->getCenterOfMassTransform().getBasis() *
                        to_bt(Vec3(-impl_->world.robot.chassis_center_B_m));
  const Vec3 v = from_bt(r.chassis->getVelocityInLocalPoint(rel));
  return {v.x(), v.y()};
}

Isometry3 PhysicsWorld::X_W_C(int robot) const {
  const Robot& r = impl_->robot(robot);
  return model::X_W_C(impl_->world.robot, impl_->X_W_B(r), r.ptz.pan_rad());
}

// One ray from a point of B along a unit direction of B (both taken through the current 3-D
// X_W_B), cast from backoff_m behind the point; out_m (the distance from the point, negative for
// a hit behind it) is left unchanged on a miss.
void PhysicsWorld::Impl::scan(const Robot& r, const Vec3& from_B, const Vec3& dir_B, double range_m,
                              double backoff_m, double& out_m) const {
  const Isometry3 X = X_W_B(r);
  const Vec3 dir = X.linear() * dir_B;
  const Vec3 from = X * from_B - dir * backoff_m;
  const double length = range_m + backoff_m;
  const btVector3 from_b = to_bt(from);
  const btVector3 to_b = to_bt(Vec3(from + dir * length));
  IgnoringRayCallback cb(from_b, to_b, r.bodies());
  dyn->rayTest(from_b, to_b, cb);
  if (cb.hasHit()) out_m = static_cast<double>(cb.m_closestHitFraction) * length - backoff_m;
}

void PhysicsWorld::laser_scan(int robot, std::vector<double>& ranges_m) const {
  const Impl& I = *impl_;
  const Robot& r = I.robot(robot);
  const model::LaserSpec& L = I.world.laser;
  const int n = std::max(0, L.beams);
  ranges_m.assign(static_cast<std::size_t>(n), L.range_m);
  if (n == 0 || !r.in_world) return;
  for (int i = 0; i < n; ++i) {
    const double a = n == 1 ? 0.0 : -0.5 * L.fov_rad + L.fov_rad * i / (n - 1);
    I.scan(r, I.world.robot.laser_mount_B_m, Vec3(std::cos(a), std::sin(a), 0.0), L.range_m, 0.0,
           ranges_m[static_cast<std::size_t>(i)]);
  }
}

void PhysicsWorld::sonar_scan(int robot, std::vector<double>& ranges_m) const {
  const Impl& I = *impl_;
  const Robot& r = I.robot(robot);
  const model::RobotModel& m = I.world.robot;
  const double lo = m.sonar_range_min_m, hi = m.sonar_range_max_m;
  ranges_m.assign(m.sonars.size(), hi);
  if (!r.in_world) return;
  for (std::size_t i = 0; i < m.sonars.size(); ++i) {
    const auto& s = m.sonars[i];
    double d = hi;
    I.scan(r, s.position_B_m, Vec3(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0.0), hi,
           kSonarRayBackoff_m, d);
    ranges_m[i] = std::clamp(d, std::min(lo, hi), hi);
  }
}

bool PhysicsWorld::segment_blocked(const Vec3& from_W, const Vec3& to_W,
                                   const std::vector<int>& ignore_robots) const {
  const btVector3 from = to_bt(from_W);
  const btVector3 to = to_bt(to_W);
  if (from == to) return false;
  AnyHitIgnoringRobotsCallback cb(ignore_robots);
  impl_->dyn->rayTest(from, to, cb);
  return cb.hasHit();
}

bool PhysicsWorld::state_finite() const {
  for (const auto& b : impl_->bodies) {
    if (!finite(b->getCenterOfMassPosition()) || !finite(b->getLinearVelocity()) ||
        !finite(b->getAngularVelocity()))
      return false;
    const btMatrix3x3& B = b->getCenterOfMassTransform().getBasis();
    for (int i = 0; i < 3; ++i)
      if (!finite(B[i])) return false;
  }
  return true;
}

namespace {

bool contact_less(const PhysicsWorld::Contact& x, const PhysicsWorld::Contact& y) {
  if (x.a != y.a) return x.a < y.a;
  if (x.b != y.b) return x.b < y.b;
  return static_cast<int>(x.kind) < static_cast<int>(y.kind);
}

bool contact_equal(const PhysicsWorld::Contact& x, const PhysicsWorld::Contact& y) {
  return x.a == y.a && x.b == y.b && x.kind == y.kind;
}

}  // namespace

void PhysicsWorld::Impl::update_contacts() {
  using Kind = PhysicsWorld::Contact::Kind;
  // Candidate pairs with the closest point over all their manifolds (a robot pair may touch
  // through several body pairs, e.g. chassis-chassis and chassis-wheel).
  std::vector<std::pair<PhysicsWorld::Contact, double>> cand;
  const int n = dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* mf = dispatcher->getManifoldByIndexInternal(i);
    if (mf->getNumContacts() == 0) continue;
    const btCollisionObject* o0 = mf->getBody0();
    const btCollisionObject* o1 = mf->getBody1();
    int t0 = o0->getUserIndex(), t1 = o1->getUserIndex();
    int i0 = o0->getUserIndex2(), i1 = o1->getUserIndex2();
    if (t0 != kTagRobot) {  // put a robot first
      std::swap(t0, t1);
      std::swap(i0, i1);
    }
    PhysicsWorld::Contact c{};
    if (t0 != kTagRobot) continue;
    if (t1 == kTagRobot) {
      if (i0 == i1) continue;  // a robot's own parts
      c = {Kind::robot_robot, std::min(i0, i1), std::max(i0, i1)};
    } else if (t1 == kTagObstacle) {
      c = {Kind::robot_obstacle, i0, i1};
    } else {
      continue;  // the floor
    }
    double d = static_cast<double>(mf->getContactPoint(0).getDistance());
    for (int k = 1; k < mf->getNumContacts(); ++k)
      d = std::min(d, static_cast<double>(mf->getContactPoint(k).getDistance()));
    cand.emplace_back(c, d);
  }
  // The manifolds' order follows Bullet's pair cache; sorting makes the list (and the onset count
  // below) independent of it. Ties sort by distance, so each pair's first entry is its closest.
  std::sort(cand.begin(), cand.end(), [](const auto& x, const auto& y) {
    if (contact_less(x.first, y.first)) return true;
    if (contact_less(y.first, x.first)) return false;
    return x.second < y.second;
  });
  // Merge the pairs touching this step with those in contact before (both sorted).
  std::vector<PhysicsWorld::Contact> now;
  std::vector<long long> now_touch;
  std::size_t j = 0;  // into contacts
  const auto keep_old_until = [&](const PhysicsWorld::Contact* c) {
    for (; j < contacts.size() && (c == nullptr || contact_less(contacts[j], *c)); ++j) {
      if (steps - contact_last_touch[j] < contact_hold_steps) {  // not touching, still held
        now.push_back(contacts[j]);
        now_touch.push_back(contact_last_touch[j]);
      }
    }
  };
  for (std::size_t i = 0; i < cand.size(); ++i) {
    const auto& [c, d] = cand[i];
    if (i > 0 && contact_equal(cand[i - 1].first, c)) continue;
    keep_old_until(&c);
    const bool was = j < contacts.size() && contact_equal(contacts[j], c);
    const bool touching = d < kContactEnter_m || (was && d < kContactRelease_m);
    if (was) {
      const long long last = touching ? steps : contact_last_touch[j];
      if (steps - last < contact_hold_steps) {
        now.push_back(c);
        now_touch.push_back(last);
      }
      ++j;
    } else if (touching) {
      now.push_back(c);
      now_touch.push_back(steps);
      if (c.kind == Kind::robot_robot)
        ++robot_robot_onsets;
      else
        ++robot_obstacle_onsets;
    }
  }
  keep_old_until(nullptr);
  contacts = std::move(now);
  contact_last_touch = std::move(now_touch);
}

const std::vector<PhysicsWorld::Contact>& PhysicsWorld::contacts() const { return impl_->contacts; }
int PhysicsWorld::robot_robot_contact_count() const { return impl_->robot_robot_onsets; }
int PhysicsWorld::robot_obstacle_contact_count() const { return impl_->robot_obstacle_onsets; }

void PhysicsWorld::remove_robot(int robot) {
  Impl& I = *impl_;
  Robot& r = I.robot(robot);
  if (!r.in_world) return;
  r.X_W_B_frozen = I.X_W_B(r);
  r.in_world = false;
  r.ptz.halt();
  r.tspeed_cmd_m_s = r.rspeed_cmd_rad_s = r.tspeed_ramped_m_s = 0.0;

  // Constraints first (they reference the bodies), then the bodies; removing a body also drops
  // its broadphase pairs and their manifolds. Erasing keeps the other entries in their order.
  const std::array<const btTypedConstraint*, 3> joints{r.hinge_left, r.hinge_right, r.caster_joint};
  for (const btTypedConstraint* j : joints)
    for (auto& c : I.constraints)
      if (c.get() == j) I.dyn->removeConstraint(c.get());
  std::erase_if(I.constraints, [&](const std::unique_ptr<btTypedConstraint>& c) {
    return std::find(joints.begin(), joints.end(), c.get()) != joints.end();
  });
  const auto parts = r.bodies();
  for (const btCollisionObject* p : parts)
    for (auto& b : I.bodies)
      if (b.get() == p) I.dyn->removeRigidBody(b.get());
  std::erase_if(I.bodies, [&](const std::unique_ptr<btRigidBody>& b) {
    return std::find(parts.begin(), parts.end(), b.get()) != parts.end();
  });
  r.chassis = r.wheel_left = r.wheel_right = r.caster = nullptr;
  r.hinge_left = r.hinge_right = nullptr;
  r.caster_joint = nullptr;

  // It touches nothing any more (it can never come back, so its onsets stay counted).
  for (std::size_t k = I.contacts.size(); k-- > 0;) {
    const Contact& c = I.contacts[k];
    if (c.a == robot || (c.kind == Contact::Kind::robot_robot && c.b == robot)) {
      I.contacts.erase(I.contacts.begin() + static_cast<std::ptrdiff_t>(k));
      I.contact_last_touch.erase(I.contact_last_touch.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
}

void PhysicsWorld::make_inert(int robot) {
  Impl& I = *impl_;
  Robot& r = I.robot(robot);
  if (!r.in_world || r.inert) return;
  r.inert = true;
  // Brake: zero wheel velocity targets from the next step on (no ramp: a dead robot's wheels
  // lock), at the motors' full torque; the PTZ stops where it is.
  r.tspeed_cmd_m_s = r.rspeed_cmd_rad_s = r.tspeed_ramped_m_s = 0.0;
  r.ptz.halt();
  const btScalar max_impulse = bt(I.world.robot.wheel_max_torque_nm * I.dt);
  r.hinge_left->enableAngularMotor(true, 0, max_impulse);
  r.hinge_right->enableAngularMotor(true, 0, max_impulse);
}

int PhysicsWorld::add_robot(const RobotInit& init) {
  const int index = robot_count();
  impl_->add_robot(init);
  return index;
}

bool PhysicsWorld::robot_in_world(int robot) const { return impl_->robot(robot).in_world; }

}  // namespace formsim::sim
