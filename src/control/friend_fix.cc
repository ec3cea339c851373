#include "control/friend_fix.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace formsim::control {
namespace {

const Blob* largest_blob(const Observation& obs, int id) {
  const Blob* best = nullptr;
  for (const auto& b : obs.blobs)
    if (b.color_id == id && (!best || b.area_px > best->area_px)) best = &b;
  return best;
}

// The marker's height in the image at range t_m (camera to marker axis): its top and bottom
// rims, each at its nearest or farthest point, whichever is further from the horizon.
double marker_height_px(const BodyGeometry& body, double fy_px, double t_m) {
  const double r = body.marker_radius_m;
  const double near = std::max(t_m - r, 1e-3), far = t_m + r;
  const double top =
      std::max(body.marker_top_above_camera_m / near, body.marker_top_above_camera_m / far);
  const double bottom =
      std::min(body.marker_bottom_above_camera_m / near, body.marker_bottom_above_camera_m / far);
  return fy_px * (top - bottom);
}

// The range at which the marker is h_px tall (it shrinks with range): bisection between just
// beyond the marker's radius and 100 m.
double marker_range_for_height(const BodyGeometry& body, double fy_px, double h_px) {
  double lo = body.marker_radius_m + 1e-3, hi = 100.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (marker_height_px(body, fy_px, mid) > h_px ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::optional<FriendFix> locate_friend(const ControllerDef& def, const BodyGeometry& body,
                                       const Observation& obs, int friend_id) {
  const Blob* b = largest_blob(obs, friend_id);
  if (!b || obs.camera.fx_px <= 0.0) return std::nullopt;
  const double fx = obs.camera.fx_px;
  // Bearing of the marker axis from the camera's pan axis, in B (CCW positive: image x grows to
  // the right, so left of centre is a positive angle).
  const double bearing = obs.pan_rad + std::atan((obs.camera.cx_px - b->cx_px) / fx);
  const double half_width_rad = std::atan(0.5 * static_cast<double>(b->right_px - b->left_px) / fx);
  const Vec2& cam = body.camera_mount_B_m;
  const Vec2& las = body.laser_mount_B_m;

  // Range from the laser. The friend's marker axis lies on the camera ray; its chassis is a box
  // around it, with our heading (true once in formation). Find the distance along the ray at
  // which that box explains the laser ranges near the ray best: this accounts for the laser
  // sitting ahead of the camera and for beams grazing the box's corners, either of which biases
  // a single-beam reading by a few degrees at 45-90 deg.
  const Vec2 u = heading_vector(bearing);
  const Vec2 box_offset = body.chassis_center_B_m - body.marker_B_m;
  const Vec2 h = body.chassis_half_size_m;
  const double window = half_width_rad + def.friend_laser_window_margin_rad;
  const auto n = obs.laser_ranges_m.size();
  struct Beam {
    Vec2 dir;  // heading_vector(angle), once per beam, not per beam and scanned distance
    double range_m;
  };
  std::vector<Beam> beams;  // the hits near the ray
  if (n >= 2) {
    const double step = obs.laser_fov_rad / static_cast<double>(n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const double a = -obs.laser_fov_rad / 2 + step * static_cast<double>(i);
      if (std::abs(wrap_angle_rad(a - bearing)) <= window &&
          obs.laser_ranges_m[i] < obs.laser_range_max_m * 0.999)
        beams.push_back({heading_vector(a), obs.laser_ranges_m[i]});
    }
  }
  // Distance at which a beam from the laser along d enters the box centred at c (slab test).
  auto box_range = [&](const Vec2& c, const Vec2& d) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 2; ++k) {
      const double lo = c[k] - h[k] - las[k], hi = c[k] + h[k] - las[k];
      if (std::abs(d[k]) < 1e-12) {
        if (lo > 0.0 || hi < 0.0) return std::numeric_limits<double>::infinity();
        continue;
      }
      double a0 = lo / d[k], a1 = hi / d[k];
      if (a0 > a1) std::swap(a0, a1);
      t0 = std::max(t0, a0);
      t1 = std::min(t1, a1);
    }
    return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
  };
  auto cost = [&](double t) {
    const Vec2 c = cam + t * u + box_offset;
    double sum = 0.0;
    int used = 0;
    for (const auto& [d, r] : beams) {
      const double pred = box_range(c, d);
      if (!std::isfinite(pred)) continue;  // this beam misses the box: it saw something else
      const double e = std::min(std::abs(r - pred), def.friend_laser_residual_cap_m);
      sum += e * e;
      ++used;
    }
    return used > 0 ? sum / used : std::numeric_limits<double>::infinity();
  };
  Vec2 marker_B;
  bool from_laser = false;
  std::optional<double> occluder_t;  // the laser's range of a partly hidden friend's marker
  if (!beams.empty()) {
    // Coarse scan over the laser's reach, then refine around the best. The box at t lies at
    // least t - reach_m from the laser, so beyond r_max + cap + reach_m every beam near the ray
    // is capped and cost(t) is cap^2 (to rounding): once a fit clearly better than that is found,
    // the rest of the scan cannot replace it.
    double r_max = 0.0;
    for (const auto& beam : beams) r_max = std::max(r_max, beam.range_m);
    const double cap = def.friend_laser_residual_cap_m;
    const double reach_m = (cam + box_offset - las).norm() + h.norm();
    double best_t = -1.0, best_c = std::numeric_limits<double>::infinity();
    for (double t = def.friend_scan_min_m; t <= obs.laser_range_max_m;
         t += def.friend_scan_step_m) {
      if (t - reach_m > r_max + cap && best_c < (1.0 - 1e-9) * cap * cap) break;
      const double c = cost(t);
      if (c < best_c) best_c = c, best_t = t;
    }
    if (best_t > 0.0) {
      for (double t = best_t - def.friend_scan_step_m; t <= best_t + def.friend_scan_step_m;
           t += def.friend_refine_step_m) {
        const double c = cost(t);
        if (c < best_c) best_c = c, best_t = t;
      }
      marker_B = cam + best_t * u;
      from_laser = true;
      // A marker cut by the image border is narrower for that reason alone.
      const bool at_border = b->left_px <= 0 || b->right_px >= obs.camera.width_px;
      if (!at_border && best_t > body.marker_radius_m) {
        const double expected_px = 2.0 * fx * std::tan(std::asin(body.marker_radius_m / best_t));
        const double seen_px = static_cast<double>(b->right_px - b->left_px);
        if (seen_px + 1.0 < def.friend_occluded_width_frac * expected_px) {
          from_laser = false;
          occluder_t = best_t;
        }
      }
    }
  }
  if (!from_laser && half_width_rad <= 0.0) return std::nullopt;
  // Nothing in laser range along that bearing, or only what hides part of the friend: the range
  // from the marker's apparent width (too long by any hidden part).
  const double width_t = body.marker_radius_m / std::sin(half_width_rad);
  if (!from_laser) marker_B = cam + width_t * u;
  FriendFix fix{marker_B - body.marker_B_m, from_laser};
  if (occluder_t) {
    // The friend is beyond the occluder and no further than the width says. A part hidden at
    // the marker's side leaves its height whole: where the image shows that, within a pixel and
    // a half either way, narrows the interval.
    double near_t = *occluder_t, far_t = std::max(width_t, near_t);
    const bool height_whole = b->top_px > 0 && b->bottom_px < obs.camera.height_px;
    if (height_whole && obs.camera.fy_px > 0.0) {
      const double h_px = static_cast<double>(b->bottom_px - b->top_px);
      const double lo =
          std::max(near_t, marker_range_for_height(body, obs.camera.fy_px, h_px + 1.5));
      const double hi = std::min(
          far_t, marker_range_for_height(body, obs.camera.fy_px, std::max(h_px - 1.5, 0.5)));
      if (lo <= hi) near_t = lo, far_t = hi;
    }
    fix.p_B_m = cam + far_t * u - body.marker_B_m;
    fix.occluded = true;
    fix.near_p_B_m = cam + near_t * u - body.marker_B_m;
  }
  return fix;
}

}  // namespace formsim::control
