#include "sim/roofline_probe.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

namespace formsim::sim {
namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

BulletLimits measure_bullet_limits(int bodies) {
  BulletLimits out;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld dyn(&dispatcher, &broadphase, &solver, &config);
  dyn.setGravity(btVector3(0, 0, -9.81f));
  dyn.getSolverInfo().m_numIterations = 10;
  btStaticPlaneShape plane(btVector3(0, 0, 1), 0);
  btRigidBody floor(btRigidBody::btRigidBodyConstructionInfo(0, nullptr, &plane));
  dyn.addRigidBody(&floor);
  btBoxShape box(btVector3(0.2f, 0.2f, 0.2f));
  box.setMargin(0.005f);
  btVector3 inertia;
  box.calculateLocalInertia(10, inertia);
  std::vector<std::unique_ptr<btRigidBody>> boxes;
  for (int i = 0; i < bodies; ++i) {
    btRigidBody::btRigidBodyConstructionInfo info(10, nullptr, &box, inertia);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(
        btVector3(static_cast<float>(i % 8), static_cast<float>(i / 8), 0.2f));
    boxes.push_back(std::make_unique<btRigidBody>(info));
    boxes.back()->setActivationState(DISABLE_DEACTIVATION);  // as formsim's robots
    dyn.addRigidBody(boxes.back().get());
  }
  const float dt = 1.0f / 240.0f;
  for (int k = 0; k < 240; ++k) dyn.stepSimulation(dt, 0, dt);
  std::vector<double> t;
  for (int round = 0; round < 5; ++round) {
    const int steps = 400;
    const double t0 = now_s();
    for (int k = 0; k < steps; ++k) dyn.stepSimulation(dt, 0, dt);
    t.push_back(1e6 * (now_s() - t0) / (steps * bodies));
  }
  out.us_per_body_step = median(t);

  btCollisionObject target;
  target.setCollisionShape(&box);
  const auto ray_ns = [&](float y) {
    std::vector<double> r;
    btTransform from, to;
    from.setIdentity();
    to.setIdentity();
    from.setOrigin(btVector3(-2.0f, y, 0.1f));
    to.setOrigin(btVector3(6.0f, y, 0.1f));
    for (int round = 0; round < 5; ++round) {
      const int n = 20000;
      double sink = 0.0;
      const double t0 = now_s();
      for (int k = 0; k < n; ++k) {
        btCollisionWorld::ClosestRayResultCallback cb(from.getOrigin(), to.getOrigin());
        btCollisionWorld::rayTestSingle(from, to, &target, &box, target.getWorldTransform(), cb);
        sink += cb.m_closestHitFraction;
      }
      r.push_back(1e9 * (now_s() - t0) / n + 0.0 * sink);
    }
    return median(r);
  };
  out.ns_per_ray_box_hit = ray_ns(0.05f);
  out.ns_per_ray_box_miss = ray_ns(0.3f);
  for (auto& b : boxes) dyn.removeRigidBody(b.get());
  dyn.removeRigidBody(&floor);
  return out;
}

}  // namespace formsim::sim
