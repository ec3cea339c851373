#include "model/marker_color.h"

#include <cmath>

namespace formsim::model {

double marker_hue_deg(int robot_id) {
  // Ten hues 30 degrees apart in [45, 315]; stepping by 3 slots makes neighbours 90 degrees apart.
  constexpr int kSlots = 10;
  const int k = ((robot_id - 1) % kSlots + kSlots) % kSlots;
  const int slot = (3 * k) % kSlots;
  return 45.0 + 30.0 * slot;
}

Vec3 hsv_to_rgb(double hue_deg, double saturation, double value) {
  double h = std::fmod(hue_deg, 360.0);
  if (h < 0.0) h += 360.0;
  h /= 60.0;
  const double c = value * saturation;
  const double x = c * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0));
  const double m = value - c;
  Vec3 rgb;
  switch (static_cast<int>(h)) {
    case 0:
      rgb = {c, x, 0};
      break;
    case 1:
      rgb = {x, c, 0};
      break;
    case 2:
      rgb = {0, c, x};
      break;
    case 3:
      rgb = {0, x, c};
      break;
    case 4:
      rgb = {x, 0, c};
      break;
    default:
      rgb = {c, 0, x};
      break;
  }
  return rgb + Vec3::Constant(m);
}

Vec3 marker_albedo(int robot_id) { return hsv_to_rgb(marker_hue_deg(robot_id), 1.0, 0.9); }

double marker_hue_deg(const MarkerAppearance& a, int robot_id) {
  if (a.hues_deg.empty()) return marker_hue_deg(robot_id);
  const int n = static_cast<int>(a.hues_deg.size());
  return a.hues_deg[static_cast<std::size_t>((robot_id % n + n) % n)];
}

Vec3 marker_albedo(const MarkerAppearance& a, int robot_id) {
  return hsv_to_rgb(marker_hue_deg(a, robot_id) + a.hue_offset_deg, a.saturation, a.value);
}

}  // namespace formsim::model
