#include "sim/ray_filter.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace formsim::sim {
namespace {

// Growth of the leaf boxes and of the plane's sides: float rounding of the ray's endpoints and of
// Bullet's own box test (coordinates 20 m from the origin resolve to ~2e-6 m), with a wide margin.
// Erring this way only asks Bullet about an object it would have skipped when the ray passes
// within this distance of the object's leaf box, which lies at least 2 cm (Bullet's contact
// threshold) outside the shape once the world has stepped.
constexpr double kBoxSlack_m = 1e-4;

// How far outside an object's leaf box Bullet may still report a hit: its convex cast's 1 cm
// reach (ray_filter.h) beyond a box that is tight before the first step, with room to spare.
constexpr double kEntrySlack_m = 0.02;

Vec3 widen(const btVector3& v) {
  return {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())};
}

// Whether the segment p + t u, t in [0, length] (u unit), meets the box [lo - pad, hi + pad];
// `entry` (when given) gets the t where it enters (0 from inside).
bool crosses_box(const Vec3& p, const Vec3& u, const Vec3& lo, const Vec3& hi, double length,
                 double pad, double* entry = nullptr) {
  double t0 = 0.0, t1 = length;
  for (int k = 0; k < 3; ++k) {
    const double a_k = lo[k] - pad, b_k = hi[k] + pad;
    if (u[k] == 0.0) {
      if (p[k] < a_k || p[k] > b_k) return false;
      continue;
    }
    double a = (a_k - p[k]) / u[k], b = (b_k - p[k]) / u[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  if (entry) *entry = t0;
  return true;
}

// The closest approach to the origin of the 2-D segment a + s b, s in [s0, s1], squared.
double closest_sq_2d(double ax, double ay, double bx, double by, double s0, double s1) {
  const double bb = bx * bx + by * by;
  const double s = bb > 0.0 ? std::clamp(-(ax * bx + ay * by) / bb, s0, s1) : s0;
  const double x = ax + s * bx, y = ay + s * by;
  return x * x + y * y;
}

// Whether the segment P + s D, s in [0, 1], comes within kClear_m of the solid (a conservative
// "maybe": true whenever the exact distance is below kClear_m).
bool maybe_hits(const RaySolid& g, const Vec3& P_W, const Vec3& D_W) {
  const Vec3 p = g.R_W_O.transpose() * (P_W - g.p_W_O);
  const Vec3 d = g.R_W_O.transpose() * D_W;
  switch (g.kind) {
    case RaySolid::Kind::box: {
      const double len = d.norm();
      return len > 0.0 && crosses_box(p, d / len, -g.half_m, g.half_m, len, kClear_m);
    }
    case RaySolid::Kind::sphere: {
      const double dd = d.squaredNorm();
      const double s = dd > 0.0 ? std::clamp(-p.dot(d) / dd, 0.0, 1.0) : 0.0;
      const double r = g.half_m.x() + kClear_m;
      return (p + s * d).squaredNorm() <= r * r;
    }
    case RaySolid::Kind::cylinder: {
      // Clip to the slab along the axis, then the closest approach to the axis in the other two.
      const int a = g.axis, i = (a + 1) % 3, j = (a + 2) % 3;
      const double h = g.half_m.y() + kClear_m;
      double s0 = 0.0, s1 = 1.0;
      if (d[a] == 0.0) {
        if (std::abs(p[a]) > h) return false;
      } else {
        double t0 = (-h - p[a]) / d[a], t1 = (h - p[a]) / d[a];
        if (t0 > t1) std::swap(t0, t1);
        s0 = std::max(s0, t0);
        s1 = std::min(s1, t1);
        if (s0 > s1) return false;
      }
      const double r = g.half_m.x() + kClear_m;
      return closest_sq_2d(p[i], p[j], d[i], d[j], s0, s1) <= r * r;
    }
  }
  return true;
}

// Whether the segment may come within kClear_m of the target's shape: always for a shape
// without solids.
bool maybe_hits(const RayTarget& g, const Vec3& P_W, const Vec3& D_W) {
  if (g.solid_count == 0) return true;
  for (int k = 0; k < g.solid_count; ++k)
    if (maybe_hits(g.solids[static_cast<std::size_t>(k)], P_W, D_W)) return true;
  return false;
}

// Where the segment P + s D, s in [0, 1], enters the solid (s = 0 from inside); false when it
// misses. Exact geometry in double precision: the box's faces, the sphere, the sharp cylinder
// (its side and its caps).
bool exact_entry(const RaySolid& g, const Vec3& P_W, const Vec3& D_W, double& s_out) {
  const Vec3 p = g.R_W_O.transpose() * (P_W - g.p_W_O);
  const Vec3 d = g.R_W_O.transpose() * D_W;
  double s0 = 0.0, s1 = 1.0;
  // Clips [s0, s1] to the slab |p_k + s d_k| <= h; false when nothing is left.
  const auto slab = [&](int k, double h) {
    if (d[k] == 0.0) return std::abs(p[k]) <= h;
    double a = (-h - p[k]) / d[k], b = (h - p[k]) / d[k];
    if (a > b) std::swap(a, b);
    s0 = std::max(s0, a);
    s1 = std::min(s1, b);
    return s0 <= s1;
  };
  // Clips [s0, s1] to where |q + s e| <= r for the quadratic A s^2 + 2 B s + C <= 0.
  const auto round = [&](double A, double B, double C) {
    if (A == 0.0) return C <= 0.0;
    const double disc = B * B - A * C;
    if (disc < 0.0) return false;
    const double root = std::sqrt(disc);
    s0 = std::max(s0, (-B - root) / A);
    s1 = std::min(s1, (-B + root) / A);
    return s0 <= s1;
  };
  switch (g.kind) {
    case RaySolid::Kind::box:
      if (!slab(0, g.half_m.x()) || !slab(1, g.half_m.y()) || !slab(2, g.half_m.z())) return false;
      break;
    case RaySolid::Kind::sphere: {
      const double r = g.half_m.x();
      if (!round(d.squaredNorm(), p.dot(d), p.squaredNorm() - r * r)) return false;
      break;
    }
    case RaySolid::Kind::cylinder: {
      const int a = g.axis, i = (a + 1) % 3, j = (a + 2) % 3;
      const double r = g.half_m.x();
      if (!slab(a, g.half_m.y())) return false;
      if (!round(d[i] * d[i] + d[j] * d[j], p[i] * d[i] + p[j] * d[j],
                 p[i] * p[i] + p[j] * p[j] - r * r))
        return false;
      break;
    }
  }
  s_out = s0;
  return true;
}

// The smallest entry over the target's solids; false when the segment misses them all.
bool exact_entry(const RayTarget& g, const Vec3& P_W, const Vec3& D_W, double& s_out) {
  bool hit = false;
  for (int k = 0; k < g.solid_count; ++k) {
    double s = 0.0;
    if (exact_entry(g.solids[static_cast<std::size_t>(k)], P_W, D_W, s) && (!hit || s < s_out)) {
      s_out = s;
      hit = true;
    }
  }
  return hit;
}

// A ray's segment from -> to in double precision: P + s D, s in [0, 1], or P + t U, t in
// [0, length].
struct Segment {
  Segment(const btVector3& from, const btVector3& to)
      : P(widen(from)), D(widen(to) - P), U(D), length(D.norm()) {
    if (length > 0.0) U = D / length;
  }
  Vec3 P, D, U;
  double length;
};

// Whether the segment P + t U, t in [0, length], meets the target's broadphase box (its bounding
// sphere first: most boxes are far from most rays); `entry` as crosses_box's.
bool reaches_box(const RayTarget& g, const Vec3& P, const Vec3& U, double length,
                 double* entry = nullptr) {
  const Vec3 c = g.centre_W - P;
  const double along = std::clamp(c.dot(U), 0.0, length);
  if ((c - along * U).squaredNorm() > g.radius_m * g.radius_m) return false;
  return crosses_box(P, U, g.box_min_W, g.box_max_W, length, kBoxSlack_m, entry);
}

// Bullet's own ray test of one object into cb (built on the first call). A compound's children
// are asked one by one, as Bullet asks them (it has no tree of children here:
// enableDynamicAabbTree is off), except those the ray passes clear of.
void bullet_ray_test(const RayTarget& g, const btVector3& from, const btVector3& to,
                     std::optional<btCollisionWorld::ClosestRayResultCallback>& cb) {
  if (!cb) cb.emplace(from, to);
  btTransform from_T, to_T;
  from_T.setIdentity();
  from_T.setOrigin(from);
  to_T.setIdentity();
  to_T.setOrigin(to);
  auto* o = const_cast<btCollisionObject*>(g.object);
  if (!g.compound) {
    btCollisionWorld::rayTestSingle(from_T, to_T, o, o->getCollisionShape(), o->getWorldTransform(),
                                    *cb);
    return;
  }
  const Segment seg(from, to);
  for (int k = 0; k < g.solid_count; ++k) {
    const RaySolid& c = g.solids[static_cast<std::size_t>(k)];
    if (maybe_hits(c, seg.P, seg.D))
      btCollisionWorld::rayTestSingle(from_T, to_T, o, c.shape, c.T_W_S, *cb);
  }
}

// The solid a convex shape is at most (its full extents, margin included), at T; false for a
// shape that is not an unscaled box, sphere or cylinder.
bool read_solid(const btCollisionShape* shape, const btTransform& T, RaySolid& g) {
  const btVector3 one(1, 1, 1);
  if (!(shape->getLocalScaling() == one)) return false;
  switch (shape->getShapeType()) {
    case BOX_SHAPE_PROXYTYPE: {
      // btBoxShape's support point is the corner at (implicit + margin): a sharp box.
      const auto* b = static_cast<const btBoxShape*>(shape);
      g.kind = RaySolid::Kind::box;
      g.half_m = widen(b->getHalfExtentsWithoutMargin()).cwiseAbs() +
                 Vec3::Constant(static_cast<double>(b->getMargin()));
      break;
    }
    case SPHERE_SHAPE_PROXYTYPE: {
      const auto* sp = static_cast<const btSphereShape*>(shape);
      g.kind = RaySolid::Kind::sphere;
      g.half_m.x() = std::max(std::abs(static_cast<double>(sp->getRadius())),
                              static_cast<double>(sp->getMargin()));
      break;
    }
    case CYLINDER_SHAPE_PROXYTYPE: {
      // Bullet's cylinder is its implicit one grown by the margin (rounded edges): inside the
      // sharp cylinder of radius and half height |implicit| + margin.
      const auto* c = static_cast<const btCylinderShape*>(shape);
      const int a = c->getUpAxis();
      const Vec3 implicit = widen(c->getHalfExtentsWithoutMargin()).cwiseAbs();
      const double m = static_cast<double>(c->getMargin());
      g.kind = RaySolid::Kind::cylinder;
      g.axis = a;
      g.half_m.x() = std::max(implicit[(a + 1) % 3], implicit[(a + 2) % 3]) + m;
      g.half_m.y() = implicit[a] + m;
      break;
    }
    default:
      return false;
  }
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.R_W_O(r, c) = static_cast<double>(B[r][c]);
  g.p_W_O = widen(T.getOrigin());
  return true;
}

// The target's solids: the shape's, or a compound's children's (none if any child has none).
void read_solids(const btCollisionShape* shape, const btTransform& T, RayTarget& g) {
  g.solid_count = 0;
  if (shape->getShapeType() != COMPOUND_SHAPE_PROXYTYPE) {
    if (read_solid(shape, T, g.solids[0])) g.solid_count = 1;
    return;
  }
  const auto* c = static_cast<const btCompoundShape*>(shape);
  const int n = c->getNumChildShapes();
  if (n > RayTarget::kMaxSolids || !(c->getLocalScaling() == btVector3(1, 1, 1))) return;
  for (int k = 0; k < n; ++k) {
    RaySolid& solid = g.solids[static_cast<std::size_t>(k)];
    // The child's pose as Bullet's compound ray test computes it.
    solid.T_W_S = T * c->getChildTransform(k);
    solid.shape = c->getChildShape(k);
    if (!read_solid(solid.shape, solid.T_W_S, solid)) return;
  }
  g.solid_count = n;
  g.compound = true;
}

}  // namespace

void RayFilter::collect(const btCollisionWorld& world, const RobotBodies& ignore) {
  targets_.clear();
  const btCollisionObjectArray& objects = world.getCollisionObjectArray();
  for (int k = 0; k < objects.size(); ++k) {
    const btCollisionObject* o = objects[k];
    if (std::find(ignore.begin(), ignore.end(), o) != ignore.end()) continue;
    // btDiscreteDynamicsWorld always uses a btDbvtBroadphase here (physics_world.cc).
    const auto* proxy = static_cast<const btDbvtProxy*>(o->getBroadphaseHandle());
    if (proxy == nullptr || proxy->leaf == nullptr) continue;
    RayTarget g;
    g.object = o;
    const btCollisionShape* shape = o->getCollisionShape();
    if (shape->getShapeType() == STATIC_PLANE_PROXYTYPE) {
      const auto* s = static_cast<const btStaticPlaneShape*>(shape);
      const btTransform& T = o->getWorldTransform();
      g.plane = true;
      g.plane_normal_W = widen(T.getBasis() * s->getPlaneNormal());
      g.plane_offset_m =
          static_cast<double>(s->getPlaneConstant()) + g.plane_normal_W.dot(widen(T.getOrigin()));
    } else {
      g.box_min_W = widen(proxy->leaf->volume.Mins());
      g.box_max_W = widen(proxy->leaf->volume.Maxs());
      g.centre_W = 0.5 * (g.box_min_W + g.box_max_W);
      g.radius_m = 0.5 * (g.box_max_W - g.box_min_W).norm() + kBoxSlack_m;
      read_solids(shape, o->getWorldTransform(), g);
    }
    targets_.push_back(g);
  }
}

bool RayFilter::cast_exact(const btVector3& from, const btVector3& to,
                           const std::vector<int>* subset, double& fraction) const {
  const Segment seg(from, to);
  if (!(seg.length > 0.0)) return false;
  const Vec3 &P = seg.P, &D = seg.D, &U = seg.U;
  const double length = seg.length;
  const int n = subset ? static_cast<int>(subset->size()) : static_cast<int>(targets_.size());
  double best = 2.0;  // the smallest entry fraction so far (> 1: none)
  std::optional<btCollisionWorld::ClosestRayResultCallback> cb;  // other shapes: Bullet's test
  for (int k = 0; k < n; ++k) {
    const RayTarget& g =
        targets_[static_cast<std::size_t>(subset ? (*subset)[static_cast<std::size_t>(k)] : k)];
    if (g.plane) {
      const double sa = g.plane_normal_W.dot(P) - g.plane_offset_m;
      const double sb = g.plane_normal_W.dot(P + D) - g.plane_offset_m;
      if ((sa > 0.0 && sb > 0.0) || (sa < 0.0 && sb < 0.0)) continue;
      const double s = sa == sb ? 0.0 : sa / (sa - sb);
      best = std::min(best, s);
      continue;
    }
    double entry_m = 0.0;
    if (!reaches_box(g, P, U, length, &entry_m)) continue;
    if (entry_m > best * length) continue;  // the shape lies inside its box: no nearer hit here
    if (g.solid_count > 0) {
      double s = 0.0;
      if (exact_entry(g, P, D, s)) best = std::min(best, s);
      continue;
    }
    ++tests_asked_;
    bullet_ray_test(g, from, to, cb);
    if (cb->hasHit()) best = std::min(best, static_cast<double>(cb->m_closestHitFraction));
  }
  if (best > 1.0) return false;
  fraction = best;
  return true;
}

bool RayFilter::cast(const btVector3& from, const btVector3& to, const std::vector<int>* subset,
                     btScalar& fraction) const {
  const Segment seg(from, to);
  if (!(seg.length > 0.0)) return false;
  const Vec3 &P = seg.P, &D = seg.D, &U = seg.U;
  const double length = seg.length;
  const int n = subset ? static_cast<int>(subset->size()) : static_cast<int>(targets_.size());

  // The objects to ask, nearest box first: once the closest hit so far lies before the next
  // object's box (grown by kEntrySlack_m), no object left can give a smaller fraction, and
  // Bullet's answer (the smallest over all) is already known.
  candidates_.clear();
  for (int k = 0; k < n; ++k) {
    const RayTarget& g =
        targets_[static_cast<std::size_t>(subset ? (*subset)[static_cast<std::size_t>(k)] : k)];
    double entry_m = 0.0;  // the plane: asked first (its test is cheap)
    if (g.plane) {
      // The plane's triangle test returns at once when both ends lie on one side.
      const double sa = g.plane_normal_W.dot(P) - g.plane_offset_m;
      const double sb = g.plane_normal_W.dot(P + D) - g.plane_offset_m;
      if ((sa > kBoxSlack_m && sb > kBoxSlack_m) || (sa < -kBoxSlack_m && sb < -kBoxSlack_m))
        continue;
    } else {
      if (!reaches_box(g, P, U, length)) continue;
      if (!maybe_hits(g, P, D)) {
        ++tests_spared_;
        continue;
      }
      crosses_box(P, U, g.box_min_W, g.box_max_W, length, kEntrySlack_m, &entry_m);
    }
    candidates_.push_back({entry_m, &g});
  }
  std::sort(candidates_.begin(), candidates_.end(),
            [](const Candidate& a, const Candidate& b) { return a.entry_m < b.entry_m; });

  // Built on the first object asked (most rays of a scan ask none).
  std::optional<btCollisionWorld::ClosestRayResultCallback> cb;
  for (const Candidate& c : candidates_) {
    if (cb && cb->hasHit() && c.entry_m > static_cast<double>(cb->m_closestHitFraction) * length) {
      tests_cut_ += static_cast<long long>(&candidates_.back() - &c) + 1;
      break;
    }
    ++tests_asked_;
    bullet_ray_test(*c.target, from, to, cb);
  }
  if (!cb || !cb->hasHit()) return false;
  fraction = cb->m_closestHitFraction;
  return true;
}

void RayFilter::fan_windows(const Vec3& origin_W, const Mat3& R_W_L, double fov_rad, int n,
                            double length_m) {
  windows_.clear();
  const double step = n > 1 ? fov_rad / (n - 1) : 1.0;
  // The beams' float endpoints stray from the plane z = 0 of L by ~1e-6 m per metre of range.
  const double off_plane_m = kBoxSlack_m + 1e-5 * length_m;
  for (int ti = 0; ti < static_cast<int>(targets_.size()); ++ti) {
    const RayTarget& g = targets_[static_cast<std::size_t>(ti)];
    Window w{ti, {0, 1}, {n - 1, 0}};  // all beams (the plane: each beam tests it cheaply)
    if (!g.plane) {
      const Vec3 c = R_W_L.transpose() * (g.centre_W - origin_W);
      const double rho = g.radius_m + off_plane_m;
      if (std::abs(c.z()) > rho) continue;
      const double rho_plane = std::sqrt(rho * rho - c.z() * c.z());
      const double d = std::hypot(c.x(), c.y());
      if (d - rho_plane > length_m) continue;
      if (d > rho_plane && n > 1) {
        const double phi = std::atan2(c.y(), c.x());
        const double alpha = std::asin(rho_plane / d);
        int m = 0;
        for (int k = -1; k <= 1 && m < 2; ++k) {
          const double lo = phi - alpha + 2.0 * kPi * k, hi = phi + alpha + 2.0 * kPi * k;
          if (hi < -0.5 * fov_rad || lo > 0.5 * fov_rad) continue;
          // One beam of slack either side for the rounding of the beam angles.
          w.lo[m] = std::max(0, static_cast<int>(std::floor((lo + 0.5 * fov_rad) / step)) - 1);
          w.hi[m] = std::min(n - 1, static_cast<int>(std::ceil((hi + 0.5 * fov_rad) / step)) + 1);
          ++m;
        }
        if (m == 0) continue;
        if (m == 1) w.lo[1] = 1, w.hi[1] = 0;
      }
    }
    windows_.push_back(w);
  }
}

const std::vector<int>& RayFilter::within_reach(const Vec3& origin_W, double origin_radius_m,
                                                double length_m) {
  beam_.clear();
  for (int ti = 0; ti < static_cast<int>(targets_.size()); ++ti) {
    const RayTarget& g = targets_[static_cast<std::size_t>(ti)];
    const double reach = origin_radius_m + length_m + g.radius_m + kBoxSlack_m;
    if (g.plane || (g.centre_W - origin_W).squaredNorm() <= reach * reach) beam_.push_back(ti);
  }
  return beam_;
}

const std::vector<int>& RayFilter::beam_targets(int i) {
  beam_.clear();
  for (const Window& w : windows_)
    if ((i >= w.lo[0] && i <= w.hi[0]) || (i >= w.lo[1] && i <= w.hi[1])) beam_.push_back(w.target);
  return beam_;
}

}  // namespace formsim::sim
