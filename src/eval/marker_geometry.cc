#include "eval/marker_geometry.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace formsim::eval {

bool segment_hits_marker(const Vec3& from, const Vec3& to, const vision::MarkerCylinder& m) {
  const Vec3 d = to - from;
  const double z_lo = m.center_W.z() - 0.5 * m.height_m, z_hi = m.center_W.z() + 0.5 * m.height_m;
  // Parameter interval where the segment is within the cylinder's height...
  double t0 = 0.0, t1 = 1.0;
  if (std::abs(d.z()) < 1e-12) {
    if (from.z() < z_lo || from.z() > z_hi) return false;
  } else {
    double a = (z_lo - from.z()) / d.z(), b = (z_hi - from.z()) / d.z();
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  // ... intersected with where it is inside the circle.
  const Vec2 o = from.head<2>() - m.center_W.head<2>(), v = d.head<2>();
  const double A = v.squaredNorm(), B = 2.0 * o.dot(v),
               C = o.squaredNorm() - m.radius_m * m.radius_m;
  if (A < 1e-18) return C <= 0.0;
  const double disc = B * B - 4.0 * A * C;
  if (disc < 0.0) return false;
  const double r = std::sqrt(disc);
  const double c0 = (-B - r) / (2.0 * A), c1 = (-B + r) / (2.0 * A);
  return std::max(t0, c0) <= std::min(t1, c1);
}

std::vector<vision::MarkerCylinder> markers_in_world(const model::World& world,
                                                     const sim::PhysicsWorld& physics,
                                                     const std::vector<int>& ids) {
  std::vector<vision::MarkerCylinder> markers;
  const auto& rm = world.robot;
  const double scale = world.appearance.marker.scale;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const int k = static_cast<int>(i);
    if (!physics.robot_in_world(k)) continue;
    markers.push_back({ids[i], physics.X_W_B(k) * rm.marker_center_B_m, rm.marker_radius_m * scale,
                       rm.marker_height_m * scale});
  }
  return markers;
}

}  // namespace formsim::eval
