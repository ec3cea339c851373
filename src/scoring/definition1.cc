#include "scoring/definition1.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "formation/shape.h"

namespace formsim::scoring {
namespace {

// A margin this close to zero is on the boundary (e.g. scaling by exactly 1 + 2 eps_d1 / d).
bool positive(double margin) { return margin_passes(margin); }

__attribute__((format(printf, 1, 2))) std::string printf_string(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

Vec2 to_vec(const formation::Spot& s) { return {s.x_m, s.y_m}; }
double angle_of(const Vec2& v) { return std::atan2(v.y(), v.x()); }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Weighted mean of signed angles: the arithmetic mean of their offsets from the circular mean
// (the "mean signed angle", free of the wrap at +-pi); 0 for no weight.
double mean_angle(const std::vector<double>& a_rad, const std::vector<double>& w) {
  double s = 0.0, c = 0.0, total = 0.0;
  for (std::size_t i = 0; i < a_rad.size(); ++i) {
    s += w[i] * std::sin(a_rad[i]);
    c += w[i] * std::cos(a_rad[i]);
    total += w[i];
  }
  if (!(total > 0.0)) return 0.0;
  const double ref = (s == 0.0 && c == 0.0) ? 0.0 : std::atan2(s, c);
  double offset = 0.0;
  for (std::size_t i = 0; i < a_rad.size(); ++i) offset += w[i] * wrap_angle_rad(a_rad[i] - ref);
  return wrap_angle_rad(ref + offset / total);
}

struct UnionFind {
  std::vector<std::size_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
};

// Total least squares line through `p`, pointing from p.front() towards p.back().
struct Line {
  Vec2 centroid = Vec2::Zero();
  Vec2 dir = Vec2::UnitX();
  double distance(const Vec2& q) const { return std::abs(cross(dir, q - centroid)); }
};
Line fit_line(const std::vector<Vec2>& p) {
  Line l;
  for (const Vec2& q : p) l.centroid += q;
  l.centroid /= static_cast<double>(p.size());
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (const Vec2& q : p) {
    const Vec2 r = q - l.centroid;
    sxx += r.x() * r.x();
    syy += r.y() * r.y();
    sxy += r.x() * r.y();
  }
  // Principal axis of the scatter: the direction minimising the sum of squared perpendicular
  // distances.
  const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  l.dir = {std::cos(theta), std::sin(theta)};
  if (l.dir.dot(p.back() - p.front()) < 0.0) l.dir = -l.dir;
  return l;
}

struct Circle {
  Vec2 centre = Vec2::Zero();
  double radius = 0.0;
  bool ok = false;  // false when the points are (nearly) collinear
};
// Geometric least squares circle (sum of squared radial residuals), started from the algebraic
// (Kasa) fit; both are exact for points on a circle, the geometric one is unbiased with noise.
Circle fit_circle(const std::vector<Vec2>& p) {
  Circle c;
  const std::size_t n = p.size();
  Vec2 mean = Vec2::Zero();
  for (const Vec2& q : p) mean += q;
  mean /= static_cast<double>(n);
  double scale = 0.0;
  for (const Vec2& q : p) scale = std::max(scale, (q - mean).norm());
  if (n < 3 || !(scale > 0.0)) return c;
  // Kasa: x^2 + y^2 + D x + E y + F = 0, linear least squares (centred, scaled for conditioning).
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 q = (p[i] - mean) / scale;
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = q.x();
    a(r, 1) = q.y();
    a(r, 2) = 1.0;
    b(r) = -q.squaredNorm();
  }
  const auto qr = a.colPivHouseholderQr();
  if (qr.rank() < 3) return c;
  const Eigen::Vector3d def = qr.solve(b);
  Vec2 centre(-0.5 * def(0), -0.5 * def(1));
  const double r2 = centre.squaredNorm() - def(2);
  if (!(r2 > 0.0)) return c;
  double radius = std::sqrt(r2);
  // A nearly straight set fits a huge circle; it is no circle formation.
  if (!(radius < 1e3)) return c;
  // Gauss-Newton on the radial residuals |q - centre| - radius.
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jte = Eigen::Vector3d::Zero();
    for (const Vec2& pi : p) {
      const Vec2 q = (pi - mean) / scale;
      const Vec2 v = q - centre;
      const double len = v.norm();
      if (!(len > 0.0)) continue;
      const Eigen::Vector3d j(-v.x() / len, -v.y() / len, -1.0);
      jtj += j * j.transpose();
      jte += j * (len - radius);
    }
    const Eigen::Vector3d step = jtj.ldlt().solve(-jte);
    if (!step.allFinite()) break;
    centre += step.head<2>();
    radius += step(2);
    if (step.norm() < 1e-14) break;
  }
  c.centre = mean + scale * centre;
  c.radius = scale * radius;
  c.ok = std::isfinite(c.radius) && c.radius > 0.0;
  return c;
}

std::string join(const std::vector<std::string>& parts) {
  std::string out;
  for (const auto& s : parts) {
    if (!out.empty()) out += "; ";
    out += s;
  }
  return out;
}

DispersionCheck check_dispersion(const std::vector<formation::ChainSlot>& slots,
                                 const std::map<int, Vec2>& p_W, double d_desired_m,
                                 double eps_d1_m) {
  DispersionCheck c;
  c.min_distance_m = std::numeric_limits<double>::infinity();
  c.max_distance_m = -std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : formation::shape_neighbours(slots, d_desired_m)) {
    const double dist = (p_W.at(a) - p_W.at(b)).norm();
    if (dist < c.min_distance_m) {
      c.min_distance_m = dist;
      c.closest = {a, b};
    }
    if (dist > c.max_distance_m) {
      c.max_distance_m = dist;
      c.farthest = {a, b};
    }
  }
  if (c.closest.first < 0) c.min_distance_m = c.max_distance_m = d_desired_m;
  // Every |d - x| < eps for x in X = {distances} u {d_desired}: the open intervals (x - eps,
  // x + eps) intersect iff max X - min X < 2 eps. The best d (minimax) is midway between the
  // extremes of X, i.e. the midpoint of the distances pulled toward d_desired when it lies
  // outside their range.
  const double lo = std::min(c.min_distance_m, d_desired_m);
  const double hi = std::max(c.max_distance_m, d_desired_m);
  c.d_m = 0.5 * (lo + hi);
  c.margin_m = eps_d1_m - 0.5 * (hi - lo);
  c.passed = positive(c.margin_m);
  return c;
}

std::string dispersion_failure(const DispersionCheck& c, double d_desired_m, double eps_d1_m) {
  std::string s = "dispersion: ";
  if (c.closest.first >= 0) {
    s +=
        printf_string("neighbour distances run from %.3f m (robots %d-%d) to %.3f m (robots %d-%d)",
                      c.min_distance_m, c.closest.first, c.closest.second, c.max_distance_m,
                      c.farthest.first, c.farthest.second);
  }
  s += printf_string(
      " with d_desired %.3f m; the best d %.3f m is %.3f m from the extremes (eps_d1 "
      "%.3f, over by %.3f m)",
      d_desired_m, c.d_m, eps_d1_m - c.margin_m, eps_d1_m, -c.margin_m);
  return s;
}

struct ShapeOutcome {
  ShapeCheck check;
  OrientationCheck orientation;
  std::vector<std::string> shape_failures;
};

void check_runs(const std::vector<formation::ChainSlot>& slots, const std::map<int, Vec2>& p_W,
                double d_desired_m, double heading_W_rad, const Definition1Tolerances& tol,
                ShapeOutcome& out) {
  ShapeCheck& s = out.check;
  s.distance_margin_m = tol.eps_d2_m;
  s.angle_margin_rad = tol.eps_a_rad;
  double worst_distance_m = 0.0, worst_stretch_rad = 0.0;
  std::vector<double> turn_rad, weight;  // per run: fitted minus desired direction at heading h
  for (const ShapeRun& run : shape_runs(slots, d_desired_m)) {
    std::vector<Vec2> pts;
    for (int id : run.ids) pts.push_back(p_W.at(id));
    const Line line = fit_line(pts);
    FittedRun f{run, angle_of(line.dir), 0.0};
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double dist = line.distance(pts[i]);
      f.max_residual_m = std::max(f.max_residual_m, dist);
      if (dist > worst_distance_m || s.farthest_robot < 0) {
        worst_distance_m = dist;
        s.farthest_robot = run.ids[i];
      }
    }
    turn_rad.push_back(
        wrap_angle_rad(f.direction_W_rad - run.desired_direction_rad - heading_W_rad));
    weight.push_back(run.edges());
    s.runs.push_back(std::move(f));
  }
  s.distance_margin_m = tol.eps_d2_m - worst_distance_m;
  // Angles of the shape: between every two runs that meet at a robot. Their stretch is the
  // difference of the two runs' turns (directed runs, so a wing folded over is caught).
  for (std::size_t a = 0; a < s.runs.size(); ++a) {
    for (std::size_t b = a + 1; b < s.runs.size(); ++b) {
      const auto& ia = s.runs[a].run.ids;
      const auto& ib = s.runs[b].run.ids;
      const auto shared = std::find_first_of(ia.begin(), ia.end(), ib.begin(), ib.end());
      if (shared == ia.end()) continue;
      const double stretch = std::abs(wrap_angle_rad(turn_rad[b] - turn_rad[a]));
      if (stretch > worst_stretch_rad || s.worst_joint_robot < 0) {
        worst_stretch_rad = stretch;
        s.worst_joint_robot = *shared;
      }
    }
  }
  s.angle_margin_rad = tol.eps_a_rad - worst_stretch_rad;
  s.passed = positive(s.distance_margin_m) && positive(s.angle_margin_rad);
  if (!positive(s.distance_margin_m)) {
    out.shape_failures.push_back(
        printf_string("shape: robot %d is %.3f m from its fitted run (eps_d2 "
                      "%.3f)",
                      s.farthest_robot, worst_distance_m, tol.eps_d2_m));
  }
  if (!positive(s.angle_margin_rad)) {
    out.shape_failures.push_back(printf_string(
        "shape: the angle at robot %d is stretched %.2f deg "
        "(eps_a %.2f)",
        s.worst_joint_robot, rad_to_deg(worst_stretch_rad), rad_to_deg(tol.eps_a_rad)));
  }

  OrientationCheck& o = out.orientation;
  if (s.runs.size() == 1) {
    // One straight run (line, column): the same line whichever way round, so modulo pi.
    o.error_rad = 0.5 * wrap_angle_rad(2.0 * turn_rad[0]);
  } else {
    o.error_rad = mean_angle(turn_rad, weight);
  }
}

void check_circle(const std::vector<formation::ChainSlot>& slots,
                  const std::vector<formation::Spot>& spots, const std::map<int, Vec2>& p_W,
                  double heading_W_rad, const Definition1Tolerances& tol, ShapeOutcome& out) {
  ShapeCheck& s = out.check;
  const std::size_t n = slots.size();
  std::vector<Vec2> pts, want;
  for (std::size_t i = 0; i < n; ++i) {
    pts.push_back(p_W.at(slots[i].id));
    want.push_back(to_vec(spots[i]));
  }
  const Circle fit = fit_circle(pts);
  const Circle desired = fit_circle(want);
  if (!fit.ok || !desired.ok) {
    s.distance_margin_m = -std::numeric_limits<double>::infinity();
    s.angle_margin_rad = -std::numeric_limits<double>::infinity();
    out.shape_failures.push_back("shape: the robots lie on no circle (nearly collinear)");
    out.orientation.error_rad = kPi;
    return;
  }
  s.circle_centre_W = fit.centre;
  s.circle_radius_m = fit.radius;
  double worst_distance_m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dist = std::abs((pts[i] - fit.centre).norm() - fit.radius);
    if (dist > worst_distance_m || s.farthest_robot < 0) {
      worst_distance_m = dist;
      s.farthest_robot = slots[i].id;
    }
  }
  s.distance_margin_m = tol.eps_d2_m - worst_distance_m;

  // Chain order around the circle: the robots sorted by their desired bearing from the desired
  // centre (counter-clockwise). Each actual gap must match the desired gap (2 pi / N).
  std::vector<double> psi(n), phi(n), turn(n);
  for (std::size_t i = 0; i < n; ++i) {
    psi[i] = angle_of(want[i] - desired.centre);
    phi[i] = angle_of(pts[i] - fit.centre);
    turn[i] = wrap_angle_rad(phi[i] - psi[i] - heading_W_rad);
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return psi[a] < psi[b]; });
  double worst_gap_rad = 0.0;
  double worst_gap_actual_rad = 0.0, worst_gap_desired_rad = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k], j = order[(k + 1) % n];
    double gap_desired = psi[j] - psi[i];
    if (gap_desired <= 0.0) gap_desired += 2.0 * kPi;
    const double err = std::abs(wrap_angle_rad(phi[j] - phi[i] - gap_desired));
    if (err > worst_gap_rad || s.worst_joint_robot < 0) {
      worst_gap_rad = err;
      worst_gap_desired_rad = gap_desired;
      worst_gap_actual_rad = gap_desired + wrap_angle_rad(phi[j] - phi[i] - gap_desired);
      s.worst_joint_robot = slots[i].id;
      s.worst_joint_other = slots[j].id;
    }
  }
  const double gap_limit_rad = kCircleGapFactor * tol.eps_a_rad;
  s.angle_margin_rad = gap_limit_rad - worst_gap_rad;
  s.passed = positive(s.distance_margin_m) && positive(s.angle_margin_rad);
  if (!positive(s.distance_margin_m)) {
    out.shape_failures.push_back(
        printf_string("shape: robot %d is %.3f m from the fitted circle (eps_d2 "
                      "%.3f)",
                      s.farthest_robot, worst_distance_m, tol.eps_d2_m));
  }
  if (!positive(s.angle_margin_rad)) {
    out.shape_failures.push_back(printf_string(
        "shape: the gap from robot %d to robot %d around the circle is %.2f deg, %.2f deg "
        "off %.2f (limit %.1f eps_a = %.2f deg)",
        s.worst_joint_robot, s.worst_joint_other, rad_to_deg(worst_gap_actual_rad),
        rad_to_deg(worst_gap_rad), rad_to_deg(worst_gap_desired_rad), kCircleGapFactor,
        rad_to_deg(gap_limit_rad)));
  }
  // The fitted regular polygon's rotation: all robots' bearings, not the conductor's alone, so
  // that one robot's tangential slip (which the gap test tolerates) does not turn the formation.
  out.orientation.error_rad = mean_angle(turn, std::vector<double>(n, 1.0));
}

}  // namespace

Definition1Tolerances paper_tolerances(double d_desired_m) {
  return {0.1 * d_desired_m, 0.1 * d_desired_m, deg_to_rad(3.6)};
}

std::vector<ShapeRun> shape_runs(const std::vector<formation::ChainSlot>& slots, double d_m) {
  const auto spots = formation::desired_spots(slots, d_m);
  std::map<int, Vec2> spot;
  for (std::size_t i = 0; i < slots.size(); ++i) spot[slots[i].id] = to_vec(spots[i]);
  const auto edges = formation::shape_neighbours(slots, d_m);
  std::vector<Vec2> dir;  // unit, undirected
  for (const auto& [a, b] : edges) dir.push_back((spot.at(b) - spot.at(a)).normalized());
  // Two edges that share a robot and are parallel lie on one straight segment of the shape.
  UnionFind uf(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const bool share = edges[i].first == edges[j].first || edges[i].first == edges[j].second ||
                         edges[i].second == edges[j].first || edges[i].second == edges[j].second;
      if (share && std::abs(cross(dir[i], dir[j])) < 1e-6) uf.unite(i, j);
    }
  }
  std::map<std::size_t, std::set<int>> groups;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    groups[uf.find(i)].insert(edges[i].first);
    groups[uf.find(i)].insert(edges[i].second);
  }
  std::vector<ShapeRun> runs;
  for (const auto& [root, members] : groups) {
    const Vec2 u = dir[root];
    std::vector<int> ids(members.begin(), members.end());
    std::sort(ids.begin(), ids.end(),
              [&](int a, int b) { return spot.at(a).dot(u) < spot.at(b).dot(u); });
    if (ids.back() < ids.front()) std::reverse(ids.begin(), ids.end());  // lower id end first
    runs.push_back({ids, angle_of(spot.at(ids.back()) - spot.at(ids.front()))});
  }
  std::sort(runs.begin(), runs.end(), [](const ShapeRun& a, const ShapeRun& b) {
    return std::pair(a.ids.front(), a.ids.back()) < std::pair(b.ids.front(), b.ids.back());
  });
  return runs;
}

Definition1Result evaluate_definition1(const std::vector<RobotPosition>& robots_W,
                                       const formation::FormationDef& formation,
                                       const std::vector<int>& live_ids, double d_desired_m,
                                       double heading_W_rad,
                                       const Definition1Tolerances& tolerances) {
  Definition1Result r;
  auto reject = [&r](std::string why) {
    std::string text = "input: ";
    text += why;
    r.input_problem = text;
    r.failed = *r.input_problem;
    return r;
  };
  if (!(d_desired_m > 0.0)) return reject("d_desired must be positive");
  if (!(tolerances.eps_d1_m > 0.0) || !(tolerances.eps_d2_m > 0.0) || !(tolerances.eps_a_rad > 0.0))
    return reject("every tolerance must be positive");
  if (!std::isfinite(heading_W_rad)) return reject("the heading is not finite");
  std::vector<int> ids = live_ids;
  std::sort(ids.begin(), ids.end());
  if (ids.empty()) return reject("no live robots");
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    return reject("live id " + std::to_string(*std::adjacent_find(ids.begin(), ids.end())) +
                  " is listed twice");
  std::map<int, Vec2> p_W;
  for (const RobotPosition& rp : robots_W) {
    if (!std::binary_search(ids.begin(), ids.end(), rp.id)) continue;
    if (!std::isfinite(rp.x_m) || !std::isfinite(rp.y_m))
      return reject("robot " + std::to_string(rp.id) + " has a non-finite position");
    if (!p_W.emplace(rp.id, Vec2(rp.x_m, rp.y_m)).second)
      return reject("robot " + std::to_string(rp.id) + " has two positions");
  }
  for (int id : ids)
    if (!p_W.count(id)) return reject("live robot " + std::to_string(id) + " has no position");
  if (auto problem =
          formation::formation_problem(formation, static_cast<int>(ids.size()), d_desired_m))
    return reject(*problem);

  const auto slots = formation::assign_chain(formation, ids);
  const auto spots = formation::desired_spots(slots, d_desired_m);
  std::vector<std::string> failures;

  r.dispersion = check_dispersion(slots, p_W, d_desired_m, tolerances.eps_d1_m);
  if (!r.dispersion.passed)
    failures.push_back(dispersion_failure(r.dispersion, d_desired_m, tolerances.eps_d1_m));

  ShapeOutcome shape;
  // The circle's own test needs three robots; two are a column-like pair, judged as a run.
  if (formation.name == "circle" && slots.size() >= 3)
    check_circle(slots, spots, p_W, heading_W_rad, tolerances, shape);
  else
    check_runs(slots, p_W, d_desired_m, heading_W_rad, tolerances, shape);
  r.shape = std::move(shape.check);
  failures.insert(failures.end(), shape.shape_failures.begin(), shape.shape_failures.end());

  r.orientation = shape.orientation;
  r.orientation.margin_rad = tolerances.eps_a_rad - std::abs(r.orientation.error_rad);
  r.orientation.passed = positive(r.orientation.margin_rad);
  if (!r.orientation.passed) {
    failures.push_back(
        printf_string("orientation: the fitted shape is turned %+.2f deg from the "
                      "heading (eps_a %.2f, over by %.2f deg)",
                      rad_to_deg(r.orientation.error_rad), rad_to_deg(tolerances.eps_a_rad),
                      rad_to_deg(-r.orientation.margin_rad)));
  }

  r.in_formation = r.dispersion.passed && r.shape.passed && r.orientation.passed;
  r.failed = join(failures);
  return r;
}

}  // namespace formsim::scoring
