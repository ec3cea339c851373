#pragma once
// The camera model's defocus: a separable Gaussian blur of an interleaved three-channel float
// image, edge pixels replicated (OpenCV's BORDER_REPLICATE). The taps are cv::GaussianBlur's for
// a float image (cv::getGaussianKernel, round(8 sigma + 1) of them, made odd); each output value is
// summed in one fixed order, with no fused multiply-add, so the AVX2 and the baseline build give
// the same bits. At the camera's 160 x 120 it is cheaper than cv::GaussianBlur, which spends much
// of a frame this small on set-up and borders: defocus alone (BM_CameraPart/1 in
// benchmarks/microbench.cc, with the frame's conversions) 61 -> 50 us at sigma 0.8.
#include <vector>

namespace formsim::vision {

class GaussianBlur3 {
 public:
  // sigma_px > 0, else std::invalid_argument.
  explicit GaussianBlur3(double sigma_px);

  // Taps on each side of the centre.
  int radius_px() const { return static_cast<int>(taps_.size()) - 1; }

  // in, out: height_px rows of 3 width_px floats, tightly packed, not overlapping (else
  // std::invalid_argument for an empty size). Reuses scratch buffers: one object per thread.
  void apply(const float* in, float* out, int width_px, int height_px);

 private:
  std::vector<float> taps_;         // taps_[t]: the weight of the samples t pixels from the centre
  std::vector<float> row_;          // one input row with radius_px replicated pixels on each side
  std::vector<float> mid_;          // the horizontal pass's result
  std::vector<const float*> rows_;  // the vertical pass's 2 radius_px + 1 rows of mid_
};

}  // namespace formsim::vision
