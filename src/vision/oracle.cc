#include "vision/oracle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace formsim::vision {
namespace {

// Rays closer than this (cosine) to the camera's image plane are not projected: about 89.94 deg
// off the optical axis, far outside any field of view a pinhole can render.
constexpr double kMinForwardCos = 1e-3;

// Projects ray directions from the camera centre with the camera's lens.
class Projector {
 public:
  explicit Projector(const OracleCamera& cam)
      : k_(cam.k),
        distortion_(cam.distortion),
        distorted_(cam.distortion.any()),
        R_C_W_(cam.X_W_C.linear().transpose()) {
    if (distorted_) {
      // Brown-Conrady folds back on itself at some radius, and could bring a ray from far
      // outside the field of view into the image: rays beyond twice the image corner's radius
      // are not projected.
      double r2 = 0.0;
      for (const double u : {0.0, static_cast<double>(cam.width_px)})
        for (const double v : {0.0, static_cast<double>(cam.height_px)}) {
          const double x = (u - k_.cx_px) / k_.fx_px, y = (v - k_.cy_px) / k_.fy_px;
          r2 = std::max(r2, x * x + y * y);
        }
      r2_max_ = 4.0 * r2;
    }
  }

  // Pixel position of the ray along dir_W; false behind the camera (or too far out to project).
  bool project(const Vec3& dir_W, Vec2& px) const {
    const Vec3 d = R_C_W_ * dir_W;
    if (d.x() < kMinForwardCos * d.norm()) return false;
    Vec2 n(-d.y() / d.x(), -d.z() / d.x());  // normalised coordinates, as core/pinhole.h
    if (distorted_) {
      if (n.squaredNorm() > r2_max_) return false;
      n = distort_normalised(distortion_, n);
    }
    px = {k_.cx_px + k_.fx_px * n.x(), k_.cy_px + k_.fy_px * n.y()};
    return true;
  }

 private:
  Intrinsics k_;
  LensDistortion distortion_;
  bool distorted_;
  Mat3 R_C_W_;
  double r2_max_ = 0.0;
};

// A convex-or-not polygon of at most 8 vertices: a quad clipped by the four image sides.
struct Poly {
  std::array<Vec2, 8> v;
  int n = 0;
};

// Sutherland-Hodgman against one axis-aligned half-plane: keeps sign * (p[axis] - bound) >= 0.
Poly clip_half(const Poly& in, int axis, double bound, double sign) {
  Poly out;
  for (int i = 0; i < in.n; ++i) {
    const Vec2& a = in.v[static_cast<std::size_t>(i)];
    const Vec2& b = in.v[static_cast<std::size_t>((i + 1) % in.n)];
    const double da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da >= 0.0) out.v[static_cast<std::size_t>(out.n++)] = a;
    if ((da >= 0.0) != (db >= 0.0)) {
      const double s = da / (da - db);
      out.v[static_cast<std::size_t>(out.n++)] = a + s * (b - a);
    }
  }
  return out;
}

Poly clip_to_image(const Poly& p, int width_px, int height_px) {
  Poly q = clip_half(p, 0, 0.0, 1.0);
  q = clip_half(q, 0, width_px, -1.0);
  q = clip_half(q, 1, 0.0, 1.0);
  return clip_half(q, 1, height_px, -1.0);
}

// Unsigned area and centroid (shoelace); the vertex mean for a degenerate polygon.
double area_centroid(const Poly& p, Vec2& centroid) {
  double a2 = 0.0;
  Vec2 c = Vec2::Zero(), mean = Vec2::Zero();
  for (int i = 0; i < p.n; ++i) {
    const Vec2& a = p.v[static_cast<std::size_t>(i)];
    const Vec2& b = p.v[static_cast<std::size_t>((i + 1) % p.n)];
    const double cross = a.x() * b.y() - b.x() * a.y();
    a2 += cross;
    c += cross * (a + b);
    mean += a;
  }
  if (std::abs(a2) < 1e-12) {
    centroid = p.n > 0 ? Vec2(mean / p.n) : Vec2::Zero();
    return 0.0;
  }
  centroid = c / (3.0 * a2);
  return 0.5 * std::abs(a2);
}

struct AxisGeometry {
  double range_m, bearing_rad;
  bool in_front;
};

AxisGeometry axis_geometry(const OracleCamera& cam, const MarkerCylinder& m) {
  const Vec3 a_C = cam.X_W_C.inverse(Eigen::Isometry) * m.center_W;
  const Vec3 c_W = cam.X_W_C.translation();
  return {std::hypot(m.center_W.x() - c_W.x(), m.center_W.y() - c_W.y()),
          std::atan2(a_C.y(), a_C.x()), a_C.x() > 0.0};
}

// Accumulates pixel-area-weighted centroids.
struct Moments {
  double area = 0.0;
  Vec2 sum = Vec2::Zero();
  void add(double a, const Vec2& c) {
    area += a;
    sum += a * c;
  }
  Vec2 centroid() const { return sum / area; }
};

}  // namespace

MarkerTruth marker_truth(const OracleCamera& cam, const MarkerCylinder& m,
                         const SegmentBlocked& blocked, int samples) {
  MarkerTruth t;
  t.id = m.id;
  t.box.color_id = m.id;
  const AxisGeometry g = axis_geometry(cam, m);
  t.range_m = g.range_m;
  t.bearing_rad = g.bearing_rad;
  t.in_front = g.in_front;
  t.centroid_px = {cam.k.cx_px, cam.k.cy_px};
  t.box.cx_px = t.centroid_px.x();
  t.box.cy_px = t.centroid_px.y();

  const Vec3 c_W = cam.X_W_C.translation();
  const double d = g.range_m, r = m.radius_m, cz = c_W.z();
  const double zb = m.center_W.z() - 0.5 * m.height_m, zt = m.center_W.z() + 0.5 * m.height_m;
  const bool outside_circle = d > r;
  // A camera inside the cylinder sees no silhouette.
  if (!(r > 0.0) || !(m.height_m > 0.0) || (!outside_circle && cz >= zb && cz <= zt)) return t;

  // Columns: horizontal view angle phi about the direction psi to the axis, between the tangent
  // lines, or all around when the camera is above or below the cap. Columns outnumber rows
  // 2:1 because bearings, image sides and other robots cut the silhouette vertically.
  const double psi = d > 0.0 ? std::atan2(m.center_W.y() - c_W.y(), m.center_W.x() - c_W.x()) : 0.0;
  const double phi_half = outside_circle ? std::asin(r / d) : kPi;
  const int n = std::max(1, samples);
  const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(n / 2.0))));
  const int cols = std::max(1, n / rows);
  const double dphi = 2.0 * phi_half / cols;

  // Horizontal distances at which the column's vertical plane enters and leaves the cylinder.
  auto chord = [&](double phi, double& t_near, double& t_far) {
    const double s = d * std::sin(phi), mid = d * std::cos(phi);
    const double q = std::sqrt(std::max(0.0, r * r - s * s));
    t_near = outside_circle ? std::max(0.0, mid - q) : 0.0;
    t_far = std::max(t_near, mid + q);
  };
  // Lowest and highest elevation of a ray that meets the column's cross-section rectangle.
  auto elevations = [&](double phi, double& lo, double& hi) {
    double tn = 0.0, tf = 0.0;
    chord(phi, tn, tf);
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const double tt : {tn, tf})
      for (const double z : {zb, zt}) {
        const double e = std::atan2(z - cz, tt);
        lo = std::min(lo, e);
        hi = std::max(hi, e);
      }
  };
  auto direction_W = [&](double phi, double e) {
    const double az = psi + phi;
    return Vec3(std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e));
  };

  // Corner rays of the grid, projected once.
  const Projector proj(cam);
  const int cw = cols + 1, ch = rows + 1;
  std::vector<double> corner_e(static_cast<std::size_t>(cw * ch));
  std::vector<Vec2> corner_px(corner_e.size());
  std::vector<char> corner_ok(corner_e.size());
  for (int j = 0; j < cw; ++j) {
    const double phi = -phi_half + j * dphi;
    double lo = 0.0, hi = 0.0;
    elevations(phi, lo, hi);
    for (int i = 0; i < ch; ++i) {
      const auto at = static_cast<std::size_t>(j * ch + i);
      corner_e[at] = lo + (hi - lo) * i / rows;
      corner_ok[at] = proj.project(direction_W(phi, corner_e[at]), corner_px[at]);
    }
  }

  double omega_total = 0.0, omega_visible = 0.0;
  Moments all, unoccluded, visible;
  Vec2 all_min = Vec2::Constant(std::numeric_limits<double>::infinity()), all_max = -all_min;
  Vec2 vis_min = all_min, vis_max = all_max;
  for (int j = 0; j < cols; ++j) {
    const double phi_c = -phi_half + (j + 0.5) * dphi;
    double lo_c = 0.0, hi_c = 0.0, tn = 0.0, tf = 0.0;
    elevations(phi_c, lo_c, hi_c);
    chord(phi_c, tn, tf);
    for (int i = 0; i < rows; ++i) {
      const std::array<std::size_t, 4> corner = {
          static_cast<std::size_t>(j * ch + i), static_cast<std::size_t>((j + 1) * ch + i),
          static_cast<std::size_t>((j + 1) * ch + i + 1), static_cast<std::size_t>(j * ch + i + 1)};
      // Solid angle of the cell: dphi times the mean of its two edges' d(sin e).
      const double omega = dphi * 0.5 *
                           ((std::sin(corner_e[corner[3]]) - std::sin(corner_e[corner[0]])) +
                            (std::sin(corner_e[corner[2]]) - std::sin(corner_e[corner[1]])));
      omega_total += omega;
      bool projected = true;
      Poly quad;
      for (const std::size_t c : corner) {
        projected = projected && corner_ok[c] != 0;
        quad.v[static_cast<std::size_t>(quad.n++)] = corner_px[c];
      }
      if (!projected) continue;
      Vec2 c_full;
      const double a_full = area_centroid(quad, c_full);
      all.add(a_full, c_full);
      for (int k = 0; k < quad.n; ++k) {
        all_min = all_min.cwiseMin(quad.v[static_cast<std::size_t>(k)]);
        all_max = all_max.cwiseMax(quad.v[static_cast<std::size_t>(k)]);
      }

      // The surface point seen through the cell's centre: on the near side, or on the cap.
      const double e_c = lo_c + (hi_c - lo_c) * (i + 0.5) / rows;
      const double tan_e = std::tan(e_c);
      const double z_near = cz + tn * tan_e;
      double tt = tn;
      if ((z_near < zb || z_near > zt) && tan_e != 0.0)
        tt = std::clamp(((z_near < zb ? zb : zt) - cz) / tan_e, tn, tf);
      const double az = psi + phi_c;
      const Vec3 p_W(c_W.x() + tt * std::cos(az), c_W.y() + tt * std::sin(az),
                     std::clamp(cz + tt * tan_e, zb, zt));
      if (blocked && blocked(c_W, p_W)) continue;
      unoccluded.add(a_full, c_full);

      const Poly clipped = clip_to_image(quad, cam.width_px, cam.height_px);
      Vec2 c_clip;
      const double a_clip = area_centroid(clipped, c_clip);
      const double inside =
          a_full > 1e-12 ? std::min(1.0, a_clip / a_full) : (clipped.n > 0 ? 1.0 : 0.0);
      omega_visible += omega * inside;
      if (a_clip <= 0.0) continue;
      visible.add(a_clip, c_clip);
      for (int k = 0; k < clipped.n; ++k) {
        vis_min = vis_min.cwiseMin(clipped.v[static_cast<std::size_t>(k)]);
        vis_max = vis_max.cwiseMax(clipped.v[static_cast<std::size_t>(k)]);
      }
    }
  }

  if (unoccluded.area > 0.0)
    t.centroid_px = unoccluded.centroid();
  else if (all.area > 0.0)
    t.centroid_px = all.centroid();
  if (all.area > 0.0) t.size_px = all_max - all_min;
  t.visible_fraction = omega_total > 0.0 ? std::clamp(omega_visible / omega_total, 0.0, 1.0) : 0.0;
  if (visible.area <= 0.0) {
    t.box.cx_px = t.centroid_px.x();
    t.box.cy_px = t.centroid_px.y();
    t.visible_fraction = 0.0;
    return t;
  }
  const Vec2 c = visible.centroid();
  t.box.cx_px = c.x();
  t.box.cy_px = c.y();
  t.box.area_px = visible.area;
  // Whole pixels whose centres the visible part covers (as a rasteriser fills them); at least
  // the pixel under its middle.
  auto span = [](double lo, double hi, int size, int& first, int& end) {
    first = static_cast<int>(std::ceil(lo - 0.5));
    end = static_cast<int>(std::ceil(hi - 0.5));
    if (end <= first) {
      first = static_cast<int>(std::floor(0.5 * (lo + hi)));
      end = first + 1;
    }
    first = std::clamp(first, 0, std::max(0, size - 1));
    end = std::clamp(end, first + 1, std::max(first + 1, size));
  };
  span(vis_min.x(), vis_max.x(), cam.width_px, t.box.left_px, t.box.right_px);
  span(vis_min.y(), vis_max.y(), cam.height_px, t.box.top_px, t.box.bottom_px);
  return t;
}

void oracle_detect(const OracleCamera& cam, const std::vector<MarkerCylinder>& markers,
                   const std::vector<int>& wanted_ids, const SegmentBlocked& blocked,
                   const OracleParams& p, std::vector<Blob>& out,
                   std::vector<MarkerTruth>* truths) {
  for (std::size_t w = 0; w < wanted_ids.size(); ++w) {
    const int id = wanted_ids[w];
    if (std::find(wanted_ids.begin(), wanted_ids.begin() + static_cast<std::ptrdiff_t>(w), id) !=
        wanted_ids.begin() + static_cast<std::ptrdiff_t>(w))
      continue;  // at most one blob per id
    const auto m = std::find_if(markers.begin(), markers.end(),
                                [id](const MarkerCylinder& c) { return c.id == id; });
    if (m == markers.end()) continue;
    if (!truths) {
      // Without truths to log, markers that cannot give a blob cost no rays.
      const AxisGeometry g = axis_geometry(cam, *m);
      if (!g.in_front || g.range_m > p.range_max_m) continue;
    }
    const MarkerTruth t = marker_truth(cam, *m, blocked, p.occlusion_samples);
    if (t.in_front && t.range_m <= p.range_max_m && t.box.area_px > 0.0 &&
        t.visible_fraction >= p.min_visible_fraction)
      out.push_back(t.box);
    if (truths) truths->push_back(t);
  }
}

}  // namespace formsim::vision
