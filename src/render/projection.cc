#include "render/projection.h"

#include <cmath>

namespace formsim::render {

Intrinsics intrinsics_of(const CameraView& v) {
  return v.intrinsics ? *v.intrinsics : Intrinsics::from_hfov(v.width_px, v.height_px, v.hfov_rad);
}

Mat4 camera_clip_from_C(const Intrinsics& k, int width_px, int height_px, double near_m,
                        double far_m) {
  // With X = p_C.x as clip w: u = cx - fx Y / X, so NDC x = 2u/w - 1 = (2cx/w - 1) - (2fx/w) Y/X,
  // and likewise NDC y = 2v/h - 1 = (2cy/h - 1) - (2fy/h) Z/X.
  const double w = width_px, h = height_px, n = near_m, f = far_m;
  Mat4 P = Mat4::Zero();
  P(0, 0) = 2.0 * k.cx_px / w - 1.0;
  P(0, 1) = -2.0 * k.fx_px / w;
  P(1, 0) = 2.0 * k.cy_px / h - 1.0;
  P(1, 2) = -2.0 * k.fy_px / h;
  P(2, 0) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 0) = 1.0;
  return P;
}

namespace {
constexpr double kOverheadZMin = -1.0, kOverheadZMax = 50.0;
}

Mat4 overhead_clip_from_W(const Vec2& center_W, double width_m, int width_px, int height_px) {
  const double height_m = width_m * height_px / width_px;
  // u = (x - cx) w / width_m + w/2  ->  NDC x = 2 (x - cx) / width_m
  // v = h/2 - (y - cy) h / height_m ->  NDC y = -2 (y - cy) / height_m
  Mat4 P = Mat4::Zero();
  P(0, 0) = 2.0 / width_m;
  P(0, 3) = -2.0 * center_W.x() / width_m;
  P(1, 1) = -2.0 / height_m;
  P(1, 3) = 2.0 * center_W.y() / height_m;
  // NDC z = -1 at the top (z max, nearest the viewer), +1 at z min.
  P(2, 2) = -2.0 / (kOverheadZMax - kOverheadZMin);
  P(2, 3) = (kOverheadZMax + kOverheadZMin) / (kOverheadZMax - kOverheadZMin);
  P(3, 3) = 1.0;
  return P;
}

Vec2 project_overhead(const Vec2& center_W, double width_m, int width_px, int height_px,
                      const Vec3& p_W) {
  const double height_m = width_m * height_px / width_px;
  return {(p_W.x() - center_W.x()) * width_px / width_m + width_px / 2.0,
          height_px / 2.0 - (p_W.y() - center_W.y()) * height_px / height_m};
}

}  // namespace formsim::render
