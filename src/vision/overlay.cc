#include "vision/overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace formsim::vision {
namespace {

constexpr double kFontScale = 0.4;  // draw_label's scale 1

cv::Mat wrap(ImageRgba& im) { return cv::Mat(im.height, im.width, CV_8UC4, im.pixels.data()); }
cv::Scalar color(const Vec3& rgb) { return cv::Scalar(rgb.x(), rgb.y(), rgb.z(), 255); }
// Sub-pixel points for OpenCV's shift: 4 fractional bits.
constexpr int kShift = 4;
cv::Point fixed(const Vec2& p) {
  return {static_cast<int>(std::lround(p.x() * (1 << kShift))),
          static_cast<int>(std::lround(p.y() * (1 << kShift)))};
}
int font_thickness(double scale) { return std::max(1, static_cast<int>(std::lround(scale))); }

// Runs draw(roi copy) on the pixels of `bounds` and blends the result back at opacity alpha;
// pixels draw() leaves alone stay as they are.
template <class Draw>
void blended(ImageRgba& image, cv::Rect bounds, double alpha, Draw draw) {
  cv::Mat m = wrap(image);
  bounds &= cv::Rect(0, 0, image.width, image.height);
  if (bounds.empty() || alpha <= 0.0) return;
  cv::Mat roi = m(bounds);
  if (alpha >= 1.0) {
    draw(roi, bounds.tl());
    return;
  }
  cv::Mat painted = roi.clone();
  draw(painted, bounds.tl());
  cv::addWeighted(roi, 1.0 - alpha, painted, alpha, 0.0, roi);
}

cv::Rect bounds_of(const std::vector<Vec2>& pts, int pad) {
  double x0 = pts.front().x(), x1 = x0, y0 = pts.front().y(), y1 = y0;
  for (const Vec2& p : pts) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  // Points far outside the frame must not make huge scratch images.
  const auto clampi = [](double v) { return static_cast<int>(std::clamp(v, -1e5, 1e5)); };
  const int l = clampi(std::floor(x0)) - pad, t = clampi(std::floor(y0)) - pad;
  return {l, t, clampi(std::ceil(x1)) + pad - l + 1, clampi(std::ceil(y1)) + pad - t + 1};
}

Vec2 shifted(const Vec2& p, cv::Point origin) { return p - Vec2(origin.x, origin.y); }

}  // namespace

void draw_blob(ImageRgba& image, const Blob& blob, const Vec3& rgb) {
  cv::Mat m = wrap(image);
  cv::rectangle(m, cv::Point(blob.left_px, blob.top_px),
                cv::Point(blob.right_px - 1, blob.bottom_px - 1), color(rgb), 1);
  cv::drawMarker(m, cv::Point(static_cast<int>(blob.cx_px), static_cast<int>(blob.cy_px)),
                 color(rgb), cv::MARKER_CROSS, 6, 1);
}

void draw_label(ImageRgba& image, int x_px, int y_px, const std::string& text, const Vec3& rgb,
                double scale) {
  cv::Mat m = wrap(image);
  cv::putText(m, text, cv::Point(x_px, y_px), cv::FONT_HERSHEY_SIMPLEX, kFontScale * scale,
              color(rgb), font_thickness(scale), cv::LINE_AA);
}

void draw_circle(ImageRgba& image, const Vec2& center_px, double radius_px, const Vec3& rgb,
                 bool filled) {
  cv::Mat m = wrap(image);
  cv::circle(m, cv::Point(static_cast<int>(center_px.x()), static_cast<int>(center_px.y())),
             static_cast<int>(radius_px), color(rgb), filled ? cv::FILLED : 1, cv::LINE_AA);
}

void draw_line(ImageRgba& image, const Vec2& a_px, const Vec2& b_px, const Vec3& rgb, double alpha,
               int thickness_px) {
  blended(image, bounds_of({a_px, b_px}, thickness_px + 1), alpha, [&](cv::Mat& m, cv::Point o) {
    cv::line(m, fixed(shifted(a_px, o)), fixed(shifted(b_px, o)), color(rgb), thickness_px,
             cv::LINE_AA, kShift);
  });
}

void draw_trail(ImageRgba& image, const std::vector<Vec2>& points_px, const Vec3& rgb,
                int thickness_px) {
  const std::size_t n = points_px.size();
  for (std::size_t i = 1; i < n; ++i)
    draw_line(image, points_px[i - 1], points_px[i], rgb,
              static_cast<double>(i) / static_cast<double>(n - 1), thickness_px);
}

void draw_arrow(ImageRgba& image, const Vec2& from_px, const Vec2& to_px, const Vec3& rgb,
                int thickness_px) {
  const double length_px = (to_px - from_px).norm();
  if (length_px < 1.0) return;
  cv::Mat m = wrap(image);
  // A head of about 10 px whatever the length.
  cv::arrowedLine(m, fixed(from_px), fixed(to_px), color(rgb), thickness_px, cv::LINE_AA, kShift,
                  std::min(0.5, 10.0 * thickness_px / 2.0 / length_px));
}

void draw_polygon(ImageRgba& image, const std::vector<Vec2>& points_px, const Vec3& rgb,
                  double fill_alpha) {
  if (points_px.size() < 2) return;
  const cv::Rect bounds = bounds_of(points_px, 2);
  const auto pts_in = [&](cv::Point o) {
    std::vector<cv::Point> pts;
    for (const Vec2& p : points_px) pts.push_back(fixed(shifted(p, o)));
    return pts;
  };
  blended(image, bounds, fill_alpha, [&](cv::Mat& m, cv::Point o) {
    cv::fillPoly(m, std::vector<std::vector<cv::Point>>{pts_in(o)}, color(rgb), cv::LINE_AA,
                 kShift);
  });
  blended(image, bounds, 1.0, [&](cv::Mat& m, cv::Point o) {
    cv::polylines(m, std::vector<std::vector<cv::Point>>{pts_in(o)}, true, color(rgb), 1,
                  cv::LINE_AA, kShift);
  });
}

void draw_x(ImageRgba& image, const Vec2& p_px, double half_px, const Vec3& rgb) {
  cv::Mat m = wrap(image);
  cv::drawMarker(
      m,
      cv::Point(static_cast<int>(std::lround(p_px.x())), static_cast<int>(std::lround(p_px.y()))),
      color(rgb), cv::MARKER_TILTED_CROSS, static_cast<int>(2 * half_px), 1);
}

void draw_frame(ImageRgba& image, int x_px, int y_px, int w_px, int h_px, const Vec3& rgb,
                int thickness_px) {
  cv::Mat m = wrap(image);
  const int t = thickness_px;
  const cv::Rect outer(x_px, y_px, w_px, h_px);
  for (const cv::Rect& r :
       {cv::Rect(x_px, y_px, w_px, t), cv::Rect(x_px, y_px + h_px - t, w_px, t),
        cv::Rect(x_px, y_px, t, h_px), cv::Rect(x_px + w_px - t, y_px, t, h_px)})
    m(r & outer & cv::Rect(0, 0, image.width, image.height)).setTo(color(rgb));
}

int draw_caption(ImageRgba& image, int x_px, int y_px, const std::string& text, const Vec3& rgb,
                 double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, kFontScale * scale,
                                        font_thickness(scale), &baseline);
  const int pad = static_cast<int>(std::lround(3 * scale));
  const int h = size.height + baseline + 2 * pad;
  const cv::Rect band(x_px, y_px, size.width + 2 * pad, h);
  blended(image, band, 0.6, [](cv::Mat& m, cv::Point) { m.setTo(cv::Scalar(0, 0, 0, 255)); });
  draw_label(image, x_px + pad, y_px + pad + size.height, text, rgb, scale);
  return h;
}

void draw_scale_bar(ImageRgba& image, int x_px, int y_px, int length_px, const std::string& label,
                    double scale) {
  cv::Mat m = wrap(image);
  const int t = font_thickness(scale) + 1;
  const cv::Scalar white(255, 255, 255, 255);
  cv::rectangle(m, cv::Rect(x_px, y_px, length_px, t) & cv::Rect(0, 0, image.width, image.height),
                white, cv::FILLED);
  for (int x : {x_px, x_px + length_px - t})  // end ticks
    cv::rectangle(m,
                  cv::Rect(x, y_px - 3 * t, t, 3 * t) & cv::Rect(0, 0, image.width, image.height),
                  white, cv::FILLED);
  draw_label(image, x_px + t + 2, y_px - t - 2, label, {255, 255, 255}, scale);
}

void blit_scaled(const ImageRgba& src, ImageRgba& dst, int x_px, int y_px, int w_px, int h_px) {
  cv::Mat s(src.height, src.width, CV_8UC4, const_cast<std::uint8_t*>(src.pixels.data()));
  cv::Mat d = wrap(dst);
  const cv::Rect roi = cv::Rect(x_px, y_px, w_px, h_px) & cv::Rect(0, 0, dst.width, dst.height);
  if (roi.width != w_px || roi.height != h_px) return;  // does not fit: draw nothing
  cv::resize(s, d(roi), cv::Size(w_px, h_px), 0, 0,
             w_px >= src.width ? cv::INTER_NEAREST : cv::INTER_AREA);
}

}  // namespace formsim::vision
