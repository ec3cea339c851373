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

namespace {

int positive_mod(int a, int n) { return (a % n + n) % n; }

// The built-in two-band palette: eleven hues 27 degrees apart in [45, 315], in an order that puts
// consecutive entries 81 degrees (three slots) apart.
constexpr int kTwoBandHues = 11;
double two_band_hue_deg(int entry) { return 45.0 + 27.0 * ((3 * entry) % kTwoBandHues); }

int palette_size(const MarkerAppearance& a) {
  if (!a.hues_deg.empty()) return static_cast<int>(a.hues_deg.size());
  return a.bands == 2 ? kTwoBandHues : 10;
}

double palette_hue_deg(const MarkerAppearance& a, int entry) {
  if (!a.hues_deg.empty()) return a.hues_deg[static_cast<std::size_t>(entry)];
  return a.bands == 2 ? two_band_hue_deg(entry) : marker_hue_deg(entry + 1);
}

// Two bands need two hues (io's loader says so); with fewer an id shows its one hue.
bool two_bands(const MarkerAppearance& a) { return a.bands == 2 && palette_size(a) >= 2; }

}  // namespace

int marker_code_count(const MarkerAppearance& a) {
  const int n = palette_size(a);
  return two_bands(a) ? n * (n - 1) : n;
}

ColorTarget marker_target(const MarkerAppearance& a, int robot_id) {
  const int n = palette_size(a);
  const int k = positive_mod(a.hues_deg.empty() ? robot_id - 1 : robot_id, marker_code_count(a));
  if (!two_bands(a)) return {robot_id, palette_hue_deg(a, k), std::nullopt};
  // The k-th ordered pair: upper entry u, lower entry u + 1 + j (never u), so that consecutive
  // ids step both bands by one palette entry.
  const int u = k % n, j = k / n;
  return {robot_id, palette_hue_deg(a, u), palette_hue_deg(a, (u + 1 + j) % n)};
}

Vec3 marker_albedo(const MarkerAppearance& a, int robot_id) {
  return hsv_to_rgb(marker_target(a, robot_id).hue_deg + a.hue_offset_deg, a.saturation, a.value);
}

Vec3 marker_lower_albedo(const MarkerAppearance& a, int robot_id) {
  const ColorTarget t = marker_target(a, robot_id);
  return hsv_to_rgb(t.lower_hue_deg.value_or(t.hue_deg) + a.hue_offset_deg, a.saturation, a.value);
}

}  // namespace formsim::model
