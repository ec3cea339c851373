#include "scoring/perception_metrics.h"

#include <algorithm>
#include <cmath>

namespace formsim::scoring {

io::DetectionStats detection_stats(const std::vector<io::PerceptionRow>& rows,
                                   PerceptionPath path) {
  io::DetectionStats d;
  std::vector<double> abs_errors;
  double sum = 0.0, sum2 = 0.0, centroid2 = 0.0;
  long centroid_n = 0;
  for (const auto& r : rows) {
    ++d.frames;
    if (r.truly_visible) ++d.truly_visible;
    const bool seen = path == PerceptionPath::vision ? r.seen_vision : r.seen_oracle;
    const bool correct = path == PerceptionPath::vision ? r.vision_correct : r.oracle_correct;
    if (seen) ++d.detections;
    if (!correct) continue;
    ++d.true_positives;
    const auto& err =
        path == PerceptionPath::vision ? r.bearing_error_rad : r.oracle_bearing_error_rad;
    if (err) {
      sum += *err;
      sum2 += *err * *err;
      abs_errors.push_back(std::abs(*err));
    }
    if (path == PerceptionPath::vision && r.centroid_error_px) {
      centroid2 += *r.centroid_error_px * *r.centroid_error_px;
      ++centroid_n;
    }
  }
  if (d.detections > 0) d.precision = double(d.true_positives) / double(d.detections);
  if (d.truly_visible > 0) d.recall = double(d.true_positives) / double(d.truly_visible);
  if (!abs_errors.empty()) {
    const double n = double(abs_errors.size());
    d.bearing_error_rad_rms = std::sqrt(sum2 / n);
    d.bearing_error_rad_mean = sum / n;
    // Nearest-rank 95th percentile.
    const auto k = static_cast<std::size_t>(std::ceil(0.95 * n)) - 1;
    std::nth_element(abs_errors.begin(), abs_errors.begin() + static_cast<long>(k),
                     abs_errors.end());
    d.bearing_error_rad_p95 = abs_errors[k];
  }
  if (centroid_n > 0) d.centroid_error_px_rms = std::sqrt(centroid2 / double(centroid_n));
  return d;
}

}  // namespace formsim::scoring
