#include "vision/blob_detector.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace formsim::vision {

void use_single_threaded_opencv() { cv::setNumThreads(1); }

struct BlobDetector::Impl {
  BlobDetectorParams params;
  cv::Mat rgb, hsv, mask, mask_part, open_kernel;
  std::vector<std::vector<cv::Point>> contours;
};

BlobDetector::BlobDetector(BlobDetectorParams params) : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  if (params.open_px >= 2)
    impl_->open_kernel =
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(params.open_px, params.open_px));
}
BlobDetector::~BlobDetector() = default;

void BlobDetector::detect(const ImageView& image, const std::vector<ColorTarget>& targets,
                          std::vector<Blob>& out) {
  if (targets.empty() || image.empty()) return;
  Impl& m = *impl_;
  const cv::Mat rgba(image.height_px, image.width_px, CV_8UC4,
                     const_cast<std::uint8_t*>(image.rgba), static_cast<std::size_t>(image.stride_bytes));
  cv::cvtColor(rgba, m.rgb, cv::COLOR_RGBA2RGB);
  if (m.params.median_px >= 3) cv::medianBlur(m.rgb, m.rgb, m.params.median_px | 1);
  cv::cvtColor(m.rgb, m.hsv, cv::COLOR_RGB2HSV);  // H in [0, 180)

  for (const ColorTarget& t : targets) {
    // OpenCV hue is degrees / 2; a range crossing 0 is split in two.
    const double lo = (t.hue_deg - m.params.hue_tolerance_deg) / 2.0;
    const double hi = (t.hue_deg + m.params.hue_tolerance_deg) / 2.0;
    const cv::Scalar smin(0, m.params.saturation_min, m.params.value_min);
    auto in_range = [&](double a, double b, cv::Mat& dst) {
      cv::inRange(m.hsv, cv::Scalar(a, smin[1], smin[2]), cv::Scalar(b, 255, 255), dst);
    };
    if (lo < 0) {
      in_range(0, hi, m.mask);
      in_range(180 + lo, 180, m.mask_part);
      m.mask |= m.mask_part;
    } else if (hi >= 180) {
      in_range(lo, 180, m.mask);
      in_range(0, hi - 180, m.mask_part);
      m.mask |= m.mask_part;
    } else {
      in_range(lo, hi, m.mask);
    }

    if (!m.open_kernel.empty()) cv::morphologyEx(m.mask, m.mask, cv::MORPH_OPEN, m.open_kernel);

    // findContours edits its input; the mask is still needed for pixel moments, so copy.
    m.mask.copyTo(m.mask_part);
    m.contours.clear();
    cv::findContours(m.mask_part, m.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    int best = -1;
    double best_area = 0.0;
    cv::Rect best_box;
    for (int i = 0; i < static_cast<int>(m.contours.size()); ++i) {
      const cv::Rect box = cv::boundingRect(m.contours[static_cast<std::size_t>(i)]);
      // Pixel count inside the box: exact for one blob per box, and robust for tiny blobs whose
      // polygon area is zero.
      const double area = cv::countNonZero(m.mask(box));
      if (area > best_area) {
        best_area = area;
        best = i;
        best_box = box;
      }
    }
    if (best < 0 || best_area < m.params.area_min_px) continue;
    const cv::Moments mo = cv::moments(m.mask(best_box), /*binaryImage=*/true);
    Blob b;
    b.color_id = t.id;
    b.area_px = mo.m00;
    b.cx_px = best_box.x + mo.m10 / mo.m00 + 0.5;  // pixel centres sit at +0.5
    b.cy_px = best_box.y + mo.m01 / mo.m00 + 0.5;
    b.left_px = best_box.x;
    b.top_px = best_box.y;
    b.right_px = best_box.x + best_box.width;
    b.bottom_px = best_box.y + best_box.height;
    out.push_back(b);
  }
}

}  // namespace formsim::vision
