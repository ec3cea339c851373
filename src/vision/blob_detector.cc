#include "vision/blob_detector.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace formsim::vision {

void use_single_threaded_opencv() { cv::setNumThreads(1); }

struct BlobDetector::Impl {
  BlobDetectorParams params;
  cv::Mat rgb, hsv, mask, mask_part, seeds, open_kernel, labels;
  std::vector<std::uint8_t> keep;

  // The pixels within hue_tol_deg of `t` at the given floors, into `dst`; a range crossing 0 is
  // split in two.
  void hue_mask(const ColorTarget& t, double hue_tol_deg, int s_min, int v_min, cv::Mat& dst);
  // Morphological opening by open_kernel, in place. Erode, then dilate with the reflected
  // anchor: cv::morphologyEx(MORPH_OPEN) uses one anchor for both, which moves the mask by a
  // pixel right and down for an even kernel.
  void open(cv::Mat& bits);
  // Hysteresis: keeps the 8-connected regions of the weak `mask` that hold a pixel of `seeds`.
  void keep_seeded_regions();
  std::vector<std::vector<cv::Point>> contours;
};

void BlobDetector::Impl::hue_mask(const ColorTarget& t, double hue_tol_deg, int s_min, int v_min,
                                  cv::Mat& dst) {
  // OpenCV hue is degrees / 2.
  const double lo = (t.hue_deg - hue_tol_deg) / 2.0;
  const double hi = (t.hue_deg + hue_tol_deg) / 2.0;
  auto in_range = [&](double a, double b, cv::Mat& out) {
    cv::inRange(hsv, cv::Scalar(a, double(s_min), double(v_min)), cv::Scalar(b, 255, 255), out);
  };
  if (lo < 0) {
    in_range(0, hi, dst);
    in_range(180 + lo, 180, mask_part);
    dst |= mask_part;
  } else if (hi >= 180) {
    in_range(lo, 180, dst);
    in_range(0, hi - 180, mask_part);
    dst |= mask_part;
  } else {
    in_range(lo, hi, dst);
  }
}

void BlobDetector::Impl::open(cv::Mat& bits) {
  const int k = params.open_px, a = k / 2;
  cv::erode(bits, mask_part, open_kernel, cv::Point(a, a));
  cv::dilate(mask_part, bits, open_kernel, cv::Point(k - 1 - a, k - 1 - a));
}

void BlobDetector::Impl::keep_seeded_regions() {
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  keep.assign(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < mask.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    const std::uint8_t* seed = seeds.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (l[x] > 0 && seed[x]) keep[static_cast<std::size_t>(l[x])] = 1;
  }
  for (int y = 0; y < mask.rows; ++y) {
    const int* l = labels.ptr<int>(y);
    std::uint8_t* o = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x)
      if (!keep[static_cast<std::size_t>(l[x])]) o[x] = 0;
  }
}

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
                     const_cast<std::uint8_t*>(image.rgba),
                     static_cast<std::size_t>(image.stride_bytes));
  cv::cvtColor(rgba, m.rgb, cv::COLOR_RGBA2RGB);
  if (m.params.median_px >= 3) cv::medianBlur(m.rgb, m.rgb, m.params.median_px | 1);
  cv::cvtColor(m.rgb, m.hsv, cv::COLOR_RGB2HSV);  // H in [0, 180)

  const bool hysteresis = m.params.mask == BlobMask::hysteresis;
  for (const ColorTarget& t : targets) {
    const BlobDetectorParams& p = m.params;
    if (hysteresis) {
      m.hue_mask(t, p.hue_tolerance_deg, p.saturation_min, p.value_min, m.seeds);
      m.hue_mask(t, std::max(p.weak_hue_tolerance_deg, p.hue_tolerance_deg),
                 std::min(p.weak_saturation_min, p.saturation_min),
                 std::min(p.weak_value_min, p.value_min), m.mask);
    } else {
      m.hue_mask(t, p.hue_tolerance_deg, p.saturation_min, p.value_min, m.mask);
    }
    if (!m.open_kernel.empty()) {
      m.open(m.mask);
      if (hysteresis) m.open(m.seeds);  // a lone noise pixel seeds nothing
    }
    if (hysteresis) m.keep_seeded_regions();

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
