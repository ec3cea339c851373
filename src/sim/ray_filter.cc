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

Vec3 widen(const btVector3& v) {
  return {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())};
}

// Whether the segment p + t u, t in [0, length] (u unit), meets the box [lo - pad, hi + pad].
bool crosses_box(const Vec3& p, const Vec3& u, const Vec3& lo, const Vec3& hi, double length,
                 double pad) {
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
  return true;
}

}  // namespace

void RayFilter::collect(const btCollisionWorld& world,
                        const std::array<const btCollisionObject*, 4>& ignore) {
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
    }
    targets_.push_back(g);
  }
}

bool RayFilter::cast(const btVector3& from, const btVector3& to, const std::vector<int>* subset,
                     btScalar& fraction) const {
  const Vec3 P = widen(from);
  const Vec3 D = widen(to) - P;
  const double length = D.norm();
  if (!(length > 0.0)) return false;
  const Vec3 U = D / length;
  const int n = subset ? static_cast<int>(subset->size()) : static_cast<int>(targets_.size());

  // Built on the first object asked (most rays of a scan ask none).
  std::optional<btCollisionWorld::ClosestRayResultCallback> cb;
  btTransform from_T, to_T;
  for (int k = 0; k < n; ++k) {
    const RayTarget& g =
        targets_[static_cast<std::size_t>(subset ? (*subset)[static_cast<std::size_t>(k)] : k)];
    if (g.plane) {
      // The plane's triangle test returns at once when both ends lie on one side.
      const double sa = g.plane_normal_W.dot(P) - g.plane_offset_m;
      const double sb = g.plane_normal_W.dot(P + D) - g.plane_offset_m;
      if ((sa > kBoxSlack_m && sb > kBoxSlack_m) || (sa < -kBoxSlack_m && sb < -kBoxSlack_m))
        continue;
    } else {
      // Sphere around the box first: most boxes are far from most rays.
      const Vec3 c = g.centre_W - P;
      const double along = std::clamp(c.dot(U), 0.0, length);
      if ((c - along * U).squaredNorm() > g.radius_m * g.radius_m) continue;
      if (!crosses_box(P, U, g.box_min_W, g.box_max_W, length, kBoxSlack_m)) continue;
    }
    if (!cb) {
      cb.emplace(from, to);
      from_T.setIdentity();
      from_T.setOrigin(from);
      to_T.setIdentity();
      to_T.setOrigin(to);
    }
    auto* o = const_cast<btCollisionObject*>(g.object);
    ++tests_asked_;
    btCollisionWorld::rayTestSingle(from_T, to_T, o, o->getCollisionShape(), o->getWorldTransform(),
                                    *cb);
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

const std::vector<int>& RayFilter::beam_targets(int i) {
  beam_.clear();
  for (const Window& w : windows_)
    if ((i >= w.lo[0] && i <= w.hi[0]) || (i >= w.lo[1] && i <= w.hi[1])) beam_.push_back(w.target);
  return beam_;
}

}  // namespace formsim::sim
