// The sensing side of PhysicsWorld: laser, sonar and line-of-sight rays, and the contact
// bookkeeping after each step.
#include <algorithm>
#include <cmath>

#include "sim/physics_world.h"
#include "sim/physics_world_impl.h"

namespace formsim::sim {
namespace {

// A closest-hit ray that passes through a given robot's own bodies (the laser sits inside the
// chassis box).
struct IgnoringRayCallback : btCollisionWorld::ClosestRayResultCallback {
  IgnoringRayCallback(const btVector3& from, const btVector3& to, const RobotBodies& ignore)
      : ClosestRayResultCallback(from, to), ignore_(ignore) {}
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    for (const auto* o : ignore_)
      if (o == obj) return false;
    return ClosestRayResultCallback::needsCollision(proxy);
  }
  RobotBodies ignore_;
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

bool contact_less(const PhysicsWorld::Contact& x, const PhysicsWorld::Contact& y) {
  if (x.a != y.a) return x.a < y.a;
  if (x.b != y.b) return x.b < y.b;
  return static_cast<int>(x.kind) < static_cast<int>(y.kind);
}

bool contact_equal(const PhysicsWorld::Contact& x, const PhysicsWorld::Contact& y) {
  return x.a == y.a && x.b == y.b && x.kind == y.kind;
}

}  // namespace

// One ray from a point of B along a unit direction of B (both taken through the current 3-D
// X_W_B), cast from backoff_m behind the point; out_m (the distance from the point, negative for
// a hit behind it) is left unchanged on a miss. With `subset` the filtered query (ray_filter.h)
// over those targets of ray_filter answers, else Bullet's rayTest over the whole world: the same
// number either way.
void PhysicsWorld::Impl::scan(const Robot& r, const Isometry3& X, const Vec3& from_B,
                              const Vec3& dir_B, double range_m, double backoff_m,
                              const std::vector<int>* subset, double& out_m) const {
  const Vec3 dir = X.linear() * dir_B;
  const Vec3 from = X * from_B - dir * backoff_m;
  const double length = range_m + backoff_m;
  const btVector3 from_b = to_bt(from);
  const btVector3 to_b = to_bt(Vec3(from + dir * length));
  double fraction = 1.0;
  bool hit = false;
  if (ray_query == RayQuery::exact) {
    hit = ray_filter.cast_exact(from_b, to_b, subset, fraction);
  } else if (ray_query == RayQuery::filtered) {
    btScalar f = 1;
    hit = ray_filter.cast(from_b, to_b, subset, f);
    fraction = static_cast<double>(f);
  } else {
    IgnoringRayCallback cb(from_b, to_b, r.bodies());
    dyn->rayTest(from_b, to_b, cb);
    hit = cb.hasHit();
    fraction = static_cast<double>(cb.m_closestHitFraction);
  }
  if (hit) out_m = fraction * length - backoff_m;
}

void PhysicsWorld::laser_scan(int robot, std::vector<double>& ranges_m) const {
  const Impl& I = *impl_;
  const Robot& r = I.robot(robot);
  const model::LaserSpec& L = I.world.laser;
  const int n = std::max(0, L.beams);
  ranges_m.assign(static_cast<std::size_t>(n), L.range_m);
  if (n == 0 || !r.in_world) return;
  const Isometry3 X = I.X_W_B(r);
  const bool filtered = I.ray_query != RayQuery::bullet;
  if (filtered) {
    I.ray_filter.collect(*I.dyn, r.bodies());
    I.ray_filter.fan_windows(X * I.world.robot.laser_mount_B_m, X.linear(), L.fov_rad, n,
                             L.range_m);
  }
  if (I.laser_dirs_B.size() != static_cast<std::size_t>(n)) {  // the fan is fixed per world
    I.laser_dirs_B.clear();
    for (int i = 0; i < n; ++i) {
      const double a = n == 1 ? 0.0 : -0.5 * L.fov_rad + L.fov_rad * i / (n - 1);
      I.laser_dirs_B.emplace_back(std::cos(a), std::sin(a), 0.0);
    }
  }
  for (int i = 0; i < n; ++i)
    I.scan(r, X, I.world.robot.laser_mount_B_m, I.laser_dirs_B[static_cast<std::size_t>(i)],
           L.range_m, 0.0, filtered ? &I.ray_filter.beam_targets(i) : nullptr,
           ranges_m[static_cast<std::size_t>(i)]);
}

void PhysicsWorld::sonar_scan(int robot, std::vector<double>& ranges_m) const {
  const Impl& I = *impl_;
  const Robot& r = I.robot(robot);
  const model::RobotModel& m = I.world.robot;
  const double lo = m.sonar_range_min_m, hi = m.sonar_range_max_m;
  ranges_m.assign(m.sonars.size(), hi);
  if (!r.in_world || m.sonars.empty()) return;
  const Isometry3 X = I.X_W_B(r);
  const std::vector<int>* reachable = nullptr;
  if (I.ray_query != RayQuery::bullet) {
    I.ray_filter.collect(*I.dyn, r.bodies());
    // Only what a ray from the ring can reach: in a crowd, most robots are out of sonar range.
    double ring_m = 0.0;
    for (const auto& s : m.sonars) ring_m = std::max(ring_m, s.position_B_m.norm());
    reachable = &I.ray_filter.within_reach(X.translation(), ring_m + kSonarRayBackoff_m, hi);
  }
  for (std::size_t i = 0; i < m.sonars.size(); ++i) {
    const auto& s = m.sonars[i];
    double d = hi;
    I.scan(r, X, s.position_B_m, Vec3(std::cos(s.yaw_rad), std::sin(s.yaw_rad), 0.0), hi,
           kSonarRayBackoff_m, reachable, d);
    ranges_m[i] = std::clamp(d, std::min(lo, hi), hi);
  }
}

void PhysicsWorld::set_ray_query(RayQuery query) { impl_->ray_query = query; }
PhysicsWorld::RayQuery PhysicsWorld::ray_query() const { return impl_->ray_query; }
long long PhysicsWorld::filtered_ray_tests() const { return impl_->ray_filter.tests_asked(); }

bool PhysicsWorld::segment_blocked(const Vec3& from_W, const Vec3& to_W,
                                   const std::vector<int>& ignore_robots) const {
  const btVector3 from = to_bt(from_W);
  const btVector3 to = to_bt(to_W);
  if (from == to) return false;
  AnyHitIgnoringRobotsCallback cb(ignore_robots);
  impl_->dyn->rayTest(from, to, cb);
  return cb.hasHit();
}

void PhysicsWorld::Impl::update_contacts() {
  using Kind = PhysicsWorld::Contact::Kind;
  // Candidate pairs with the closest point over all their manifolds (a robot pair may touch
  // through several body pairs, e.g. chassis-chassis and chassis-wheel).
  // The buffers are members, kept between steps: no allocation per step once they have grown.
  auto& cand = contact_candidates;
  cand.clear();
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
  auto& now = contacts_next;
  auto& now_touch = contact_last_touch_next;
  now.clear();
  now_touch.clear();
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
  contacts.swap(now);
  contact_last_touch.swap(now_touch);
}

const std::vector<PhysicsWorld::Contact>& PhysicsWorld::contacts() const { return impl_->contacts; }
int PhysicsWorld::robot_robot_contact_count() const { return impl_->robot_robot_onsets; }
int PhysicsWorld::robot_obstacle_contact_count() const { return impl_->robot_obstacle_onsets; }

}  // namespace formsim::sim
