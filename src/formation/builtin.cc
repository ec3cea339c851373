#include "formation/builtin.h"

#include <algorithm>

#include "core/math.h"

namespace formsim::formation {
namespace {

// Cadre lengths of a centred formation of n robots: the conductor has lessThanMe = floor(n/2),
// so floor(n/2) robots on the left and the remaining ceil(n/2) - 1 on the right.
int left_cadre_size(int n) { return std::max(n, 1) / 2; }
int right_cadre_size(int n) { return std::max(n, 1) - 1 - left_cadre_size(n); }

// Diamond. Lattice coordinates (a, b): the spot a * BL + b * BR, BL = d * (-1, 1) / sqrt 2 (back
// left), BR = d * (-1, -1) / sqrt 2 (back right); the conductor is (0, 0), the front vertex of
// a square lattice rotated 45 deg. A robot with camangle -45 deg sits BL of its friend (a + 1),
// one with +45 deg BR of it (b + 1); these are the only lattice neighbours not in front of the
// friend (the other two would need |camangle| = 135 deg). So the j-th robot of either cadre lies
// in lattice row a + b = j, and every row behind the conductor holds at most two robots. The full
// k x k square (k^2 spots, up to k per row) is therefore out of reach for k >= 3 (N = 9: row 2
// would need 3 robots); at most 4k - 4 robots fit inside a k x k square, as many as lie on its
// outline. Any choice of two spots per row reaches that count; the rule takes the outline, which
// keeps the square's full extent and puts every robot on the diamond's four edges (the line
// segments of the shape in the paper's Definition 1). Concretely, the robots lie on the outline
// of an A x B lattice rectangle (A spots along the front-left edge, B along the front-right
// edge), as square as the cadre lengths allow:
//   left cadre:  A - 1 steps BL, then BR steps up to the back vertex (A - 1, B - 1);
//   right cadre: B - 1 steps BR, then BL steps along the back-right edge towards it.
// Even N (left cadre one longer than the right): the outline closes, A + B = N/2 + 2.
// Odd N (equal cadres): the outline minus its back vertex, A + B = (N + 5) / 2.
// A = ceil((A + B) / 2), B = floor((A + B) / 2). Hence N = 4k - 4 is the outline of the k x k
// square (N = 4: the perfect diamond, 8: 3 x 3, 12: 4 x 4, 16: 5 x 5), N = 4k - 5 the same minus
// its back vertex, N = 4k - 2 the outline of a (k + 1) x k rectangle (N = 6: the full 3 x 2
// rectangle) and N = 4k - 3 that minus its back vertex (N = 5: the 4-diamond with a fifth robot
// back-left, N = 9: 4 x 3 minus the back vertex). The two paths share no spot, so all spots are
// distinct lattice points, at least d apart, each robot's friend a lattice neighbour at d.
FormationDef diamond(int n) {
  const double d45 = deg_to_rad(45.0);
  const int m = std::max(n, 2);
  const int sum = m % 2 == 0 ? m / 2 + 2 : (m + 5) / 2;  // A + B
  const int a_len = (sum + 1) / 2, b_len = sum / 2;
  FormationDef f{"diamond", true, {}, {}};
  for (int j = 1; j <= left_cadre_size(m); ++j)
    f.left_camangle_rad.push_back(j <= a_len - 1 ? -d45 : d45);
  for (int j = 1; j <= right_cadre_size(m); ++j)
    f.right_camangle_rad.push_back(j <= b_len - 1 ? d45 : -d45);
  // n <= 2 has no right cadre; keep the list non-empty (the entry is never used).
  if (f.right_camangle_rad.empty()) f.right_camangle_rad.push_back(d45);
  return f;
}

// Circle: a regular n-gon with the conductor at the front vertex. The j-th robot of a cadre sees
// its friend along the polygon edge, turned by (j - 1/2) exterior angles from abeam. n = 2 is the
// limit of the same rule (exterior angle 180 deg): the second robot straight behind the
// conductor, a column-like pair (camangle 0).
FormationDef circle(int n) {
  const int m = std::max(n, 2);
  const double ext = 2.0 * kPi / m;
  FormationDef f{"circle", true, {}, {}};
  for (int j = 1; j <= std::max(left_cadre_size(m), 1); ++j)
    f.left_camangle_rad.push_back(-kPi / 2 + (j - 0.5) * ext);
  for (int j = 1; j <= std::max(right_cadre_size(m), 1); ++j)
    f.right_camangle_rad.push_back(kPi / 2 - (j - 0.5) * ext);
  return f;
}

}  // namespace

std::optional<FormationDef> builtin_formation(const std::string& name, int n) {
  const double d90 = deg_to_rad(90.0), d45 = deg_to_rad(45.0);
  if (name == "line") return FormationDef{name, true, {-d90}, {d90}};
  if (name == "column") return FormationDef{name, false, {}, {0.0}};
  // A V opening backward; for even N the left side is one robot longer (incomplete wedge).
  if (name == "wedge") return FormationDef{name, true, {-d45}, {d45}};
  if (name == "diamond") return diamond(n);
  if (name == "circle") return circle(n);
  return std::nullopt;
}

const std::vector<std::string>& builtin_formation_names() {
  static const std::vector<std::string> names = {"line", "column", "diamond", "wedge", "circle"};
  return names;
}

}  // namespace formsim::formation
