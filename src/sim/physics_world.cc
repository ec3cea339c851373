#include "sim/physics_world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

#include "model/robot_model.h"
#include "sim/physics_world_impl.h"
#include "sim/ptz_unit.h"

namespace formsim::sim {

void PhysicsWorld::Impl::build_static() {
  // Floor: an infinite static plane at z = 0. Convex-vs-plane contacts are exact and robust,
  // unlike GJK against a 40 m box in single precision; floor.size_m is what the renderer draws.
  auto* floor_shape = make_shape<btStaticPlaneShape>(btVector3(0, 0, 1), btScalar(0));
  btRigidBody* floor =
      add_body(floor_shape, 0.0, Isometry3::Identity(), kFloorFriction, kTagFloor, 0);
  if (world.physics.trim_roller_contacts) dispatcher->set_floor(floor);
  dispatcher->set_lumped_casters(world.physics.lumped_caster);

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
  // X_W_chassis * translation(-chassis_center_B_m). A lumped caster is part of it.
  const bool lumped = world.physics.lumped_caster;
  r.chassis = add_body(chassis_shape, m.chassis_mass_kg + (lumped ? m.caster_mass_kg : 0.0),
                       X_W_B0 * translation(m.chassis_center_B_m), kChassisFriction, kTagRobot,
                       index, chassis_inertia);

  const double half_track = 0.5 * m.track_m;
  const Vec3 p_left_B(0.0, half_track, m.wheel_radius_m);
  const Vec3 p_right_B(0.0, -half_track, m.wheel_radius_m);
  r.wheel_left = add_body(wheel_shape, m.wheel_mass_kg, X_W_B0 * translation(p_left_B),
                          m.wheel_friction, kTagRobot, index);
  r.wheel_right = add_body(wheel_shape, m.wheel_mass_kg, X_W_B0 * translation(p_right_B),
                           m.wheel_friction, kTagRobot, index);
  if (!lumped)
    r.caster = add_body(caster_shape, m.caster_mass_kg, X_W_B0 * translation(m.caster_center_B_m),
                        kCasterFriction, kTagRobot, index);

  for (btRigidBody* b : {r.chassis, r.wheel_left, r.wheel_right, r.caster})
    if (b) b->setActivationState(DISABLE_DEACTIVATION);
  // What the contact pass looks for (roller_contacts.h): a lumped caster always, the rollers
  // with trim_roller_contacts.
  r.wheel_left->setUserIndex3(kRollerWheel);
  r.wheel_right->setUserIndex3(kRollerWheel);
  if (lumped)
    r.chassis->setUserIndex3(kCasterCarrier);
  else
    r.caster->setUserIndex3(kRollerCaster);
  // Parts of one robot never collide with each other (the wheels sit in the chassis box's wheel
  // wells); joined pairs are handled by addConstraint below, these are the unjoined ones.
  r.wheel_left->setIgnoreCollisionCheck(r.wheel_right, true);
  r.wheel_right->setIgnoreCollisionCheck(r.wheel_left, true);
  if (r.caster) {
    r.wheel_left->setIgnoreCollisionCheck(r.caster, true);
    r.caster->setIgnoreCollisionCheck(r.wheel_left, true);
    r.wheel_right->setIgnoreCollisionCheck(r.caster, true);
    r.caster->setIgnoreCollisionCheck(r.wheel_right, true);
  }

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

  if (r.caster) {
    auto p2p = std::make_unique<btPoint2PointConstraint>(
        *r.chassis, *r.caster, to_bt(Vec3(m.caster_center_B_m - c)), btVector3(0, 0, 0));
    dyn->addConstraint(p2p.get(), true);
    r.caster_joint = p2p.get();
    constraints.push_back(std::move(p2p));
  }

  r.last_hinge_left_rad = static_cast<double>(r.hinge_left->getHingeAngle());
  r.last_hinge_right_rad = static_cast<double>(r.hinge_right->getHingeAngle());
  robots.push_back(r);
}

PhysicsWorld::PhysicsWorld(const model::World& world, const std::vector<RobotInit>& robots)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.world = world;
  if (world.physics.exact_rays) I.ray_query = RayQuery::exact;
  if (!(world.physics.step_hz > 0.0)) throw std::invalid_argument("sim: step_hz must be > 0");
  I.dt = 1.0 / world.physics.step_hz;
  I.contact_hold_steps = std::max(1LL, std::llround(kContactHold_s * world.physics.step_hz));

  I.config = std::make_unique<btDefaultCollisionConfiguration>();
  I.dispatcher = std::make_unique<RollerContactDispatcher>(I.config.get());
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
  I.accel_limit_m_s2 = model::drive_accel_limit_m_s2(m);  // the firmware's ramp (robot_model.h)
  auto* box = I.make_shape<btBoxShape>(to_bt(Vec3(0.5 * m.chassis_size_m)));
  box->setMargin(bt(kBoxMargin));
  if (world.physics.lumped_caster) {
    // The box and the caster ball as the second child (kCasterChild).
    const Vec3 caster_C = m.caster_center_B_m - m.chassis_center_B_m;  // in the box's frame
    auto* compound = I.make_shape<btCompoundShape>(/*enableDynamicAabbTree=*/false, 2);
    compound->addChildShape(to_bt(Isometry3::Identity()), box);
    compound->addChildShape(to_bt(translation(caster_C)),
                            I.make_shape<btSphereShape>(bt(m.caster_radius_m)));
    I.chassis_shape = compound;
    // The box's principal moments for its mass, plus the ball's about the box's centre (its
    // own and the parallel-axis terms; roller_contacts.h says what is left out).
    btVector3 inertia;
    box->calculateLocalInertia(bt(m.chassis_mass_kg), inertia);
    const double ball = 0.4 * m.caster_mass_kg * m.caster_radius_m * m.caster_radius_m;
    for (int k = 0; k < 3; ++k)
      inertia[k] +=
          bt(ball + m.caster_mass_kg * (caster_C.squaredNorm() - caster_C[k] * caster_C[k]));
    I.chassis_inertia = inertia;
  } else {
    I.chassis_shape = box;
    I.caster_shape = I.make_shape<btSphereShape>(bt(m.caster_radius_m));
  }
  I.wheel_shape = I.make_shape<btCylinderShape>(
      btVector3(bt(m.wheel_radius_m), bt(0.5 * m.wheel_width_m), bt(m.wheel_radius_m)));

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
  // A failed motor's wheel rolls free: no target, no torque.
  r.hinge_left->enableAngularMotor(!r.motor_failed_left, bt(kHingeSign * w_left), max_impulse);
  r.hinge_right->enableAngularMotor(!r.motor_failed_right, bt(kHingeSign * w_right), max_impulse);
}

void PhysicsWorld::set_pan_target(int robot, double pan_rad) {
  set_pan_command(robot, PanCommand{PtzMode::position, pan_rad});
}

void PhysicsWorld::set_pan_command(int robot, const PanCommand& c) {
  Robot& r = impl_->robot(robot);
  if (!r.in_world || r.inert || r.pan_stuck) return;
  r.ptz.command(c, time_s());
}

void PhysicsWorld::set_motor_failed(int robot, model::Wheel wheel, bool failed) {
  Robot& r = impl_->robot(robot);
  (wheel == model::Wheel::left ? r.motor_failed_left : r.motor_failed_right) = failed;
}

void PhysicsWorld::set_pan_stuck(int robot, bool stuck) {
  Robot& r = impl_->robot(robot);
  if (stuck && !r.pan_stuck && r.in_world) r.ptz.halt();
  r.pan_stuck = stuck;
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

Vec3 PhysicsWorld::robot_angular_velocity_W_rad_s(int robot) const {
  const Robot& r = impl_->robot(robot);
  if (!r.in_world) return Vec3::Zero();
  return from_bt(r.chassis->getAngularVelocity());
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

std::vector<double> PhysicsWorld::state_values() const {
  std::vector<double> v{time_s()};
  const auto put = [&v](const btVector3& x) { v.insert(v.end(), {x.x(), x.y(), x.z()}); };
  for (const auto& b : impl_->bodies) {
    put(b->getCenterOfMassPosition());
    const btMatrix3x3& B = b->getCenterOfMassTransform().getBasis();
    for (int i = 0; i < 3; ++i) put(B[i]);
    put(b->getLinearVelocity());
    put(b->getAngularVelocity());
  }
  for (const auto& r : impl_->robots)
    v.insert(v.end(), {r.ptz.pan_rad(), r.ptz.motor_rad(), r.ptz.pan_rate_rad_s(),
                       r.tspeed_ramped_m_s, r.in_world ? 1.0 : 0.0});
  return v;
}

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
  r.motor_failed_left = r.motor_failed_right = false;  // a dead robot's wheels brake, both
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
