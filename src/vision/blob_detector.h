#pragma once
// Colour-marker detection on rendered pixels (OpenCV inside the .cc only): HSV threshold around
// each requested marker hue, external contours, the largest blob per colour; for a two-band
// marker, the largest upper-hue region above a lower-hue one.
#include <memory>
#include <vector>

#include "core/blob.h"
#include "core/blob_detector_params.h"
#include "core/image.h"
#include "formsim/detector.h"

namespace formsim::vision {

// Makes OpenCV run single-threaded in this process: trials parallelise by processes (one per
// battery worker), so OpenCV's own thread pool would only contend with them.
void use_single_threaded_opencv();

using formsim::BlobDetectorParams;

using formsim::ColorTarget;

// The built-in formsim::Detector.
class BlobDetector final : public formsim::Detector {
 public:
  explicit BlobDetector(BlobDetectorParams params = {});
  ~BlobDetector();
  BlobDetector(const BlobDetector&) = delete;
  BlobDetector& operator=(const BlobDetector&) = delete;

  // Appends to `out` at most one blob (the largest) per target, in target order; buffers are
  // reused between calls.
  void detect(const ImageView& image, const std::vector<ColorTarget>& targets,
              std::vector<Blob>& out) override;
  void detect(const ImageRgba& image, const std::vector<ColorTarget>& targets,
              std::vector<Blob>& out) {
    detect(view_of(image), targets, out);
  }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim::vision
