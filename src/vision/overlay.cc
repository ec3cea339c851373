#include "vision/overlay.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace formsim::vision {
namespace {

cv::Mat wrap(ImageRgba& im) { return cv::Mat(im.height, im.width, CV_8UC4, im.pixels.data()); }
cv::Scalar color(const Vec3& rgb) { return cv::Scalar(rgb.x(), rgb.y(), rgb.z(), 255); }

}  // namespace

void draw_blob(ImageRgba& image, const Blob& blob, const Vec3& rgb) {
  cv::Mat m = wrap(image);
  cv::rectangle(m, cv::Point(blob.left_px, blob.top_px),
                cv::Point(blob.right_px - 1, blob.bottom_px - 1), color(rgb), 1);
  cv::drawMarker(m, cv::Point(static_cast<int>(blob.cx_px), static_cast<int>(blob.cy_px)),
                 color(rgb), cv::MARKER_CROSS, 6, 1);
}

void draw_label(ImageRgba& image, int x_px, int y_px, const std::string& text, const Vec3& rgb) {
  cv::Mat m = wrap(image);
  cv::putText(m, text, cv::Point(x_px, y_px), cv::FONT_HERSHEY_SIMPLEX, 0.4, color(rgb), 1,
              cv::LINE_AA);
}

void draw_circle(ImageRgba& image, const Vec2& center_px, double radius_px, const Vec3& rgb,
                 bool filled) {
  cv::Mat m = wrap(image);
  cv::circle(m, cv::Point(static_cast<int>(center_px.x()), static_cast<int>(center_px.y())),
             static_cast<int>(radius_px), color(rgb), filled ? cv::FILLED : 1, cv::LINE_AA);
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
