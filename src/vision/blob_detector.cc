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

  // The pixels within hue_tol_deg of hue_deg at the given floors, into `dst`; a range crossing 0
  // is split in two.
  void hue_mask(double hue_deg, double hue_tol_deg, int s_min, int v_min, cv::Mat& dst);
  // Morphological opening by open_kernel, in place. Erode, then dilate with the reflected
  // anchor: cv::morphologyEx(MORPH_OPEN) uses one anchor for both, which moves the mask by a
  // pixel right and down for an even kernel.
  void open(cv::Mat& bits);
  // Hysteresis: keeps the 8-connected regions of the weak `mask` that hold a pixel of `seeds`.
  void keep_seeded_regions();
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat upper, upper_labels, upper_stats, lower_stats, centroids;
  // Where an upper-hue region (label in upper_labels) meets a lower-hue one (in labels): in how
  // many columns.
  struct Boundary {
    int upper = 0, lower = 0, columns = 0, last_column = -1;
  };
  std::vector<Boundary> boundaries;

  // The mask of one hue into `mask`, with the hysteresis and the opening the params ask for.
  void band_mask(double hue_deg);
  // The largest blob of the hue in `mask`, or false.
  bool largest_blob(int id, Blob& out);
  // The largest pair of an upper-hue region (in `upper`) above a lower-hue one (in `mask`), as
  // one blob, or false.
  bool largest_pair(int id, Blob& out);
};

void BlobDetector::Impl::hue_mask(double hue_deg, double hue_tol_deg, int s_min, int v_min,
                                  cv::Mat& dst) {
  // OpenCV hue is degrees / 2.
  const double lo = (hue_deg - hue_tol_deg) / 2.0;
  const double hi = (hue_deg + hue_tol_deg) / 2.0;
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

void BlobDetector::Impl::band_mask(double hue_deg) {
  const BlobDetectorParams& p = params;
  const bool hysteresis = p.mask == BlobMask::hysteresis;
  if (hysteresis) {
    hue_mask(hue_deg, p.hue_tolerance_deg, p.saturation_min, p.value_min, seeds);
    hue_mask(hue_deg, std::max(p.weak_hue_tolerance_deg, p.hue_tolerance_deg),
             std::min(p.weak_saturation_min, p.saturation_min),
             std::min(p.weak_value_min, p.value_min), mask);
  } else {
    hue_mask(hue_deg, p.hue_tolerance_deg, p.saturation_min, p.value_min, mask);
  }
  if (!open_kernel.empty()) {
    open(mask);
    if (hysteresis) open(seeds);  // a lone noise pixel seeds nothing
  }
  if (hysteresis) keep_seeded_regions();
}

bool BlobDetector::Impl::largest_blob(int id, Blob& b) {
  // findContours edits its input; the mask is still needed for pixel moments, so copy.
  mask.copyTo(mask_part);
  contours.clear();
  cv::findContours(mask_part, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  int best = -1;
  double best_area = 0.0;
  cv::Rect best_box;
  for (int i = 0; i < static_cast<int>(contours.size()); ++i) {
    const cv::Rect box = cv::boundingRect(contours[static_cast<std::size_t>(i)]);
    // Pixel count inside the box: exact for one blob per box, and robust for tiny blobs whose
    // polygon area is zero.
    const double area = cv::countNonZero(mask(box));
    if (area > best_area) {
      best_area = area;
      best = i;
      best_box = box;
    }
  }
  if (best < 0 || best_area < params.area_min_px) return false;
  const cv::Moments mo = cv::moments(mask(best_box), /*binaryImage=*/true);
  b.color_id = id;
  b.area_px = mo.m00;
  b.cx_px = best_box.x + mo.m10 / mo.m00 + 0.5;  // pixel centres sit at +0.5
  b.cy_px = best_box.y + mo.m01 / mo.m00 + 0.5;
  b.left_px = best_box.x;
  b.top_px = best_box.y;
  b.right_px = best_box.x + best_box.width;
  b.bottom_px = best_box.y + best_box.height;
  return true;
}

bool BlobDetector::Impl::largest_pair(int id, Blob& b) {
  // Only the rectangle that holds the pixels of both hues is labelled: labelling is most of the
  // cost, and markers are small. Label coordinates below are relative to it.
  const cv::Rect upper_box = cv::boundingRect(upper), lower_box = cv::boundingRect(mask);
  if (upper_box.empty() || lower_box.empty()) return false;
  const cv::Rect roi = upper_box | lower_box;
  const int n_upper =
      cv::connectedComponentsWithStats(upper(roi), upper_labels, upper_stats, centroids, 8, CV_32S);
  const int n_lower =
      cv::connectedComponentsWithStats(mask(roi), labels, lower_stats, centroids, 8, CV_32S);
  if (n_upper < 2 || n_lower < 2) return false;
  // The boundary of each (upper region, lower region) pair: the columns where a pixel of the
  // upper one has one of the lower one at most kGapRows rows below it (a camera model's blur or
  // JPEG leaves boundary pixels of neither hue).
  constexpr int kGapRows = 2;
  boundaries.clear();
  for (int x = 0; x < roi.width; ++x) {
    for (int y = 0; y + 1 < roi.height; ++y) {
      const int u = upper_labels.at<int>(y, x);
      if (u == 0) continue;
      for (int dy = 1; dy <= kGapRows + 1 && y + dy < roi.height; ++dy) {
        const int l = labels.at<int>(y + dy, x);
        if (l == 0) continue;
        auto it = std::find_if(boundaries.begin(), boundaries.end(),
                               [&](const Boundary& e) { return e.upper == u && e.lower == l; });
        if (it == boundaries.end()) {
          boundaries.push_back({u, l, 0, -1});
          it = boundaries.end() - 1;
        }
        if (it->last_column != x) {
          ++it->columns;
          it->last_column = x;
        }
        break;
      }
    }
  }
  // A pair is one marker when its boundary runs along at least half the narrower region (two
  // robots side by side touch at a corner at most). Its blob is the two regions' pixels, each
  // kept to the other's columns (the two bands of one marker share theirs), so that a region of
  // the same hue joined to one band (another robot beside or behind it) does not move the
  // centroid; but not to the columns of a band cut by the image border, which shows less of the
  // marker than the other band does (a friend close by, its upper band above the picture).
  struct Box {
    int left, top, right, bottom;  // [left, right) x [top, bottom), in the rectangle
    bool cut;                      // touches the image border
  };
  const auto box_of = [&](const cv::Mat& stats, int i) {
    const int l = stats.at<int>(i, cv::CC_STAT_LEFT), t = stats.at<int>(i, cv::CC_STAT_TOP);
    const int r = l + stats.at<int>(i, cv::CC_STAT_WIDTH);
    const int btm = t + stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const bool cut =
        roi.x + l == 0 || roi.y + t == 0 || roi.x + r == mask.cols || roi.y + btm == mask.rows;
    return Box{l, t, r, btm, cut};
  };
  const double band_min = std::max(1.0, params.area_min_px / 2.0);
  double best_area = 0.0;
  for (const Boundary& e : boundaries) {
    const Box up = box_of(upper_stats, e.upper), lo = box_of(lower_stats, e.lower);
    if (2 * e.columns < std::min(up.right - up.left, lo.right - lo.left)) continue;
    if (upper_stats.at<int>(e.upper, cv::CC_STAT_AREA) < band_min ||
        lower_stats.at<int>(e.lower, cv::CC_STAT_AREA) < band_min)
      continue;
    const int up_left = lo.cut ? up.left : std::max(up.left, lo.left);
    const int up_right = lo.cut ? up.right : std::min(up.right, lo.right);
    const int lo_left = up.cut ? lo.left : std::max(lo.left, up.left);
    const int lo_right = up.cut ? lo.right : std::min(lo.right, up.right);
    double n = 0.0, sx = 0.0, sy = 0.0;
    int left = roi.width, right = 0, first_row = roi.height, last_row = 0;
    const auto add = [&](int x, int y) {
      n += 1.0;
      sx += x;
      sy += y;
      left = std::min(left, x);
      right = std::max(right, x + 1);
      first_row = std::min(first_row, y);
      last_row = std::max(last_row, y + 1);
    };
    for (int y = up.top; y < up.bottom; ++y) {
      const int* ul = upper_labels.ptr<int>(y);
      for (int x = up_left; x < up_right; ++x)
        if (ul[x] == e.upper) add(x, y);
    }
    for (int y = lo.top; y < lo.bottom; ++y) {
      const int* ll = labels.ptr<int>(y);
      for (int x = lo_left; x < lo_right; ++x)
        if (ll[x] == e.lower) add(x, y);
    }
    if (n < params.area_min_px || n <= best_area) continue;
    best_area = n;
    b.color_id = id;
    b.area_px = n;
    b.cx_px = roi.x + sx / n + 0.5;  // pixel centres sit at +0.5
    b.cy_px = roi.y + sy / n + 0.5;
    b.left_px = roi.x + left;
    b.top_px = roi.y + first_row;
    b.right_px = roi.x + right;
    b.bottom_px = roi.y + last_row;
  }
  return best_area > 0.0;
}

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

  for (const ColorTarget& t : targets) {
    Blob b;
    m.band_mask(t.hue_deg);
    if (t.lower_hue_deg) {
      std::swap(m.mask, m.upper);
      m.band_mask(*t.lower_hue_deg);
      if (m.largest_pair(t.id, b)) out.push_back(b);
    } else if (m.largest_blob(t.id, b)) {
      out.push_back(b);
    }
  }
}

}  // namespace formsim::vision
