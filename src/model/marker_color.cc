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

Vec3 marker_albedo(int robot_id) {
  const double h = marker_hue_deg(robot_id) / 60.0;  // HSV -> RGB with S = 1, V = 0.9
  const double v = 0.9;
  const double x = v * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0));
  switch (static_cast<int>(h)) {
    case 0:
      return {v, x, 0};
    case 1:
      return {x, v, 0};
    case 2:
      return {0, v, x};
    case 3:
      return {0, x, v};
    case 4:
      return {x, 0, v};
    default:
      return {v, 0, x};
  }
}

}  // namespace formsim::model
