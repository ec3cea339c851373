// The contact pass of sim/roller_contacts.h: the floor-contact trim on a hand-made manifold
// (which points stay) and in a real Bullet world where a wheel and a ball roll over the floor
// plane and a box slides beside them; a lumped caster's friction in a real world.
#include "sim/roller_contacts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

namespace formsim::sim {
namespace {

btManifoldPoint point(const btVector3& on_a, const btVector3& on_b, btScalar distance) {
  return btManifoldPoint(on_a, on_b, btVector3(0, 0, 1), distance);
}

struct Manifold {
  btCollisionObject a, b;
  btPersistentManifold m{&a, &b, 0, 0.02f, 0.02f};
};

TEST(RollerContacts, ACasterKeepsItsDeepestPoint) {
  Manifold f;
  for (btScalar d : {0.004f, -0.001f, 0.012f, 0.0002f}) {
    const int i = f.m.addManifoldPoint(point(btVector3(d, 0, 0), btVector3(d, 1, 0), d));
    f.m.getContactPoint(i).m_appliedImpulse = 10 * d;
  }
  ASSERT_EQ(f.m.getNumContacts(), 4);
  trim_roller_manifold(f.m, kRollerCaster, true);
  ASSERT_EQ(f.m.getNumContacts(), 1);
  EXPECT_EQ(f.m.getContactPoint(0).getDistance(), -0.001f);
  EXPECT_EQ(f.m.getContactPoint(0).m_appliedImpulse, 10 * -0.001f);  // warm start kept
}

TEST(RollerContacts, AWheelKeepsItsDeepestPointAndTheFarthestFromItOnTheWheel) {
  for (const bool roller_is_body0 : {true, false}) {
    Manifold f;
    // On the roller, the points sit 3, 0, 1 and 2 cm from the deepest (the second); on the
    // other body 1, 0, 2 and 3 cm, so reading the wrong side keeps the fourth.
    const btScalar on_roller[] = {0.03f, 0.0f, 0.01f, 0.02f};
    const btScalar on_other[] = {0.01f, 0.0f, 0.02f, 0.03f};
    const btScalar distance[] = {0.001f, -0.002f, 0.0005f, 0.003f};
    for (int k = 0; k < 4; ++k) {
      const btVector3 r(on_roller[k], 0, 0), o(on_other[k], 0, 0);
      f.m.addManifoldPoint(roller_is_body0 ? point(r, o, distance[k]) : point(o, r, distance[k]));
    }
    ASSERT_EQ(f.m.getNumContacts(), 4);
    trim_roller_manifold(f.m, kRollerWheel, roller_is_body0);
    ASSERT_EQ(f.m.getNumContacts(), 2) << roller_is_body0;
    std::vector<btScalar> kept;
    for (int k = 0; k < 2; ++k) kept.push_back(f.m.getContactPoint(k).getDistance());
    std::sort(kept.begin(), kept.end());
    EXPECT_EQ(kept, (std::vector<btScalar>{-0.002f, 0.001f})) << roller_is_body0;
  }
}

// A 0.2 m wheel (axis y) and a 0.05 m ball rolling along x at 0.5 m/s, and a box sliding, each on
// the floor plane, for one second at 240 Hz; the most points any of their floor manifolds held.
struct Rolled {
  int wheel = 0, ball = 0, box = 0;
};

Rolled roll(bool trim) {
  btDefaultCollisionConfiguration config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  RollerContactDispatcher* rollers = nullptr;
  if (trim) {
    auto d = std::make_unique<RollerContactDispatcher>(&config);
    rollers = d.get();
    dispatcher = std::move(d);
  } else {
    dispatcher = std::make_unique<btCollisionDispatcher>(&config);
  }
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(dispatcher.get(), &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81f));

  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  btCylinderShape wheel_shape(btVector3(0.1f, 0.02f, 0.1f));
  btSphereShape ball_shape(0.05f);
  btBoxShape box_shape(btVector3(0.1f, 0.1f, 0.1f));
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  const auto add = [&](btCollisionShape* shape, btScalar mass, const btVector3& at) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(at);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
    return bodies.back().get();
  };
  btRigidBody* floor = add(&plane, 0, btVector3(0, 0, 0));
  if (rollers) rollers->set_floor(floor);
  btRigidBody* wheel = add(&wheel_shape, 1, btVector3(0, 0, 0.1f));
  btRigidBody* ball = add(&ball_shape, 1, btVector3(0, 1, 0.05f));
  btRigidBody* box = add(&box_shape, 1, btVector3(0, 2, 0.1f));
  wheel->setUserIndex3(kRollerWheel);
  ball->setUserIndex3(kRollerCaster);
  wheel->setLinearVelocity(btVector3(0.5f, 0, 0));
  wheel->setAngularVelocity(btVector3(0, 0.5f / 0.1f, 0));
  ball->setLinearVelocity(btVector3(0.5f, 0, 0));
  ball->setAngularVelocity(btVector3(0, 0.5f / 0.05f, 0));
  box->setLinearVelocity(btVector3(0.5f, 0, 0));

  Rolled most;
  for (int step = 0; step < 240; ++step) {
    world.stepSimulation(1.0f / 240, 0, 1.0f / 240);
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher->getManifoldByIndexInternal(i);
      const btCollisionObject* o = m->getBody0() == floor ? m->getBody1() : m->getBody0();
      int& slot = o == wheel ? most.wheel : o == ball ? most.ball : most.box;
      slot = std::max(slot, m->getNumContacts());
    }
  }
  for (auto& b : bodies) world.removeRigidBody(b.get());
  return most;
}

TEST(RollerContacts, RollingWheelsAndBallsKeepFewPointsOtherBodiesAll) {
  const Rolled plain = roll(false);
  const Rolled trimmed = roll(true);
  // Without the trim the rolled-past points pile up; a box's face keeps its four corners.
  EXPECT_GE(plain.wheel, 3);
  EXPECT_GE(plain.ball, 3);
  EXPECT_EQ(plain.box, 4);
  EXPECT_EQ(trimmed.wheel, 2);
  EXPECT_EQ(trimmed.ball, 1);
  EXPECT_EQ(trimmed.box, 4);
}

// A chassis-like compound (a box, and a ball as child kCasterChild) pushed along x at 0.5 m/s on
// the floor plane (friction 1 x 1) for half a second, resting on `resting_on` (the other child
// held above the floor), tagged as a caster carrier or not: how far it slid.
double slid_m(bool carrier, int resting_on) {
  btDefaultCollisionConfiguration config;
  RollerContactDispatcher dispatcher(&config);
  dispatcher.set_lumped_casters(true);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(btVector3(0, 0, -9.81f));
  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  btBoxShape box(btVector3(0.1f, 0.1f, 0.05f));
  btSphereShape ball(0.03f);
  btCompoundShape chassis(false, 2);
  btTransform T;
  T.setIdentity();
  chassis.addChildShape(T, &box);
  // On the box's resting: the ball beside it, 2 cm up; on the ball's: the box 5 cm up.
  T.setOrigin(resting_on == kCasterChild ? btVector3(0, 0, -0.08f) : btVector3(0.2f, 0, 0.01f));
  chassis.addChildShape(T, &ball);
  btRigidBody::btRigidBodyConstructionInfo floor_info(0, nullptr, &plane);
  floor_info.m_friction = 1;
  btRigidBody floor(floor_info);
  btVector3 inertia;
  chassis.calculateLocalInertia(1, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(1, nullptr, &chassis, inertia);
  info.m_friction = 1;
  // Resting on the ball (its centre 3 cm up) or on the box (5 cm up).
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(btVector3(0, 0, resting_on == kCasterChild ? 0.11f : 0.05f));
  btRigidBody body(info);
  body.setActivationState(DISABLE_DEACTIVATION);
  body.setAngularFactor(0);  // no tipping: only the sliding is measured
  if (carrier) body.setUserIndex3(kCasterCarrier);
  world.addRigidBody(&floor);
  world.addRigidBody(&body);
  for (int step = 0; step < 24; ++step) world.stepSimulation(1.0f / 240, 0, 1.0f / 240);  // settle
  const btScalar x0 = body.getWorldTransform().getOrigin().x();
  body.setLinearVelocity(btVector3(0.5f, 0, 0));
  for (int step = 0; step < 120; ++step) world.stepSimulation(1.0f / 240, 0, 1.0f / 240);
  const double slid = static_cast<double>(body.getWorldTransform().getOrigin().x() - x0);
  world.removeRigidBody(&body);
  world.removeRigidBody(&floor);
  return slid;
}

TEST(RollerContacts, ACarriedCasterRollsOnTheRestKeepsItsFriction) {
  // On the caster: 0.5 m/s for 0.5 s against kLumpedCasterFriction's deceleration. With friction 1
  // a 0.5 m/s slide stops within 2.6 cm.
  const double mu_g = static_cast<double>(kLumpedCasterFriction) * 9.81;
  EXPECT_NEAR(slid_m(true, kCasterChild), 0.5 * 0.5 - 0.5 * mu_g * 0.5 * 0.5, 0.005);
  EXPECT_LT(slid_m(false, kCasterChild), 0.03);
  EXPECT_LT(slid_m(true, 0), 0.03);  // the box child keeps its friction
}

}  // namespace
}  // namespace formsim::sim
