// The exact miss test of sim/ray_filter.h on one shape at a time, against an independent
// distance: random segments near boxes, spheres and cylinders (each axis, Bullet's default and a
// small margin, rotated): within kClear_m of the solid the filtered answer is Bullet's bit for
// bit, and the only hits it removes are Bullet's on segments that pass farther than kClear_m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/rng.h"
#include "sim/ray_filter.h"

namespace formsim::sim {
namespace {

struct Solid {
  enum Kind { box, sphere, cylinder } kind;
  Vec3 half;  // box: half extents; sphere: x radius; cylinder: x radius, y half height
  int axis;   // cylinder
};

// Distance from a point (in the shape's frame) to the solid; 0 inside.
double point_distance(const Solid& s, const Vec3& p) {
  switch (s.kind) {
    case Solid::box:
      return (p.cwiseAbs() - s.half).cwiseMax(0.0).norm();
    case Solid::sphere:
      return std::max(0.0, p.norm() - s.half.x());
    case Solid::cylinder: {
      const int a = s.axis;
      const double radial = std::hypot(p[(a + 1) % 3], p[(a + 2) % 3]) - s.half.x();
      const double along = std::abs(p[a]) - s.half.y();
      return std::hypot(std::max(radial, 0.0), std::max(along, 0.0));
    }
  }
  return 0.0;
}

// The distance from the segment to a convex solid is convex along the segment: golden-section
// search, then the ends.
double segment_distance(const Solid& s, const Vec3& p, const Vec3& q) {
  auto f = [&](double t) { return point_distance(s, p + t * (q - p)); };
  double lo = 0.0, hi = 1.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int i = 0; i < 200; ++i) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    (f(a) < f(b) ? hi : lo) = (f(a) < f(b) ? b : a);
  }
  return std::min({f(lo), f(0.0), f(1.0)});
}

struct Case {
  const char* name;
  std::unique_ptr<btCollisionShape> shape;
  Solid solid;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  auto box = [&](const char* n, Vec3 h, double margin) {
    auto s =
        std::make_unique<btBoxShape>(btVector3(btScalar(h.x()), btScalar(h.y()), btScalar(h.z())));
    if (margin > 0) s->setMargin(btScalar(margin));
    c.push_back({n, std::move(s), {Solid::box, h, 2}});
  };
  box("box 5 mm margin", {0.3, 0.1, 0.2}, 0.005);
  box("box default margin", {0.22, 0.19, 0.08}, 0.0);
  c.push_back({"sphere",
               std::make_unique<btSphereShape>(btScalar(0.05)),
               {Solid::sphere, {0.05, 0, 0}, 2}});
  // A wheel: Bullet's default margin (which it shrinks to 10 % of the thinnest side).
  c.push_back({"cylinder y",
               std::make_unique<btCylinderShape>(btVector3(0.095f, 0.025f, 0.095f)),
               {Solid::cylinder, {0.095, 0.025, 0}, 1}});
  auto cz = std::make_unique<btCylinderShapeZ>(btVector3(0.3f, 0.3f, 0.25f));
  cz->setMargin(0.005f);
  c.push_back({"cylinder z", std::move(cz), {Solid::cylinder, {0.3, 0.25, 0}, 2}});
  c.push_back({"cylinder x",
               std::make_unique<btCylinderShapeX>(btVector3(0.4f, 0.05f, 0.05f)),
               {Solid::cylinder, {0.05, 0.4, 0}, 0}});
  return c;
}

TEST(RayFilterSolid, BulletsAnswerWithinTheClearanceAndOnlyFarHitsRemoved) {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  long near = 0, near_hits = 0, removed = 0;
  for (auto& c : cases()) {
    SCOPED_TRACE(c.name);
    RngStream rng(
        hash_combine(0x501d, static_cast<std::uint64_t>(c.solid.kind * 10 + c.solid.axis)));
    for (int pose = 0; pose < 8; ++pose) {
      btCollisionWorld world(&dispatcher, &broadphase, &config);
      btCollisionObject object;
      object.setCollisionShape(c.shape.get());
      btTransform T;
      T.setIdentity();
      T.setOrigin(btVector3(btScalar(rng.uniform(-3, 3)), btScalar(rng.uniform(-3, 3)),
                            btScalar(rng.uniform(0, 1))));
      btQuaternion q(btScalar(rng.uniform(-1, 1)), btScalar(rng.uniform(-1, 1)),
                     btScalar(rng.uniform(-1, 1)), btScalar(rng.uniform(-1, 1)));
      T.setRotation(q.normalized());
      object.setWorldTransform(T);
      world.addCollisionObject(&object);
      world.updateAabbs();
      RayFilter filter;
      filter.collect(world, {nullptr, nullptr, nullptr, nullptr});
      ASSERT_EQ(filter.targets().size(), 1u);
      const double reach = c.solid.half.norm() + 0.05;
      for (int k = 0; k < 1500; ++k) {
        // A segment through a point near the solid, from a few metres away.
        const Vec3 aim_O(rng.uniform(-reach, reach), rng.uniform(-reach, reach),
                         rng.uniform(-reach, reach));
        Vec3 dir(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        dir.normalize();
        const double back = rng.uniform(0.5, 4.0), ahead = rng.uniform(-0.2, 4.0);
        const Vec3 p_O = aim_O - back * dir, q_O = aim_O + ahead * dir;
        const btVector3 from =
            T * btVector3(btScalar(p_O.x()), btScalar(p_O.y()), btScalar(p_O.z()));
        const btVector3 to = T * btVector3(btScalar(q_O.x()), btScalar(q_O.y()), btScalar(q_O.z()));

        btCollisionWorld::ClosestRayResultCallback cb(from, to);
        world.rayTest(from, to, cb);
        btScalar fraction = 1;
        const bool hit = filter.cast(from, to, nullptr, fraction);

        // The distance from the float segment, in the shape's float frame.
        const btTransform Ti = T.inverse();
        const btVector3 a = Ti * from, b = Ti * to;
        const double d = segment_distance(c.solid, {a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()});
        if (d < kClear_m - 1e-6) {
          ++near;
          near_hits += cb.hasHit();
          ASSERT_EQ(hit, cb.hasHit()) << "d " << d;
          if (hit) {
            ASSERT_EQ(fraction, cb.m_closestHitFraction);
          }
        } else if (hit != cb.hasHit() || (hit && fraction != cb.m_closestHitFraction)) {
          ASSERT_TRUE(cb.hasHit() && !hit) << "d " << d;  // a far hit removed, nothing else
          ++removed;
        }
      }
      world.removeCollisionObject(&object);
    }
  }
  EXPECT_GT(near, 20000);
  EXPECT_GT(near_hits, near / 2);
  std::printf("%ld segments within the clearance (%ld hits), %ld far hits removed\n", near,
              near_hits, removed);
}

}  // namespace
}  // namespace formsim::sim
