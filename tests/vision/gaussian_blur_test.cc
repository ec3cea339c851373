// The defocus blur against OpenCV's own cv::GaussianBlur (the operator it replaces) on random
// frames, at the camera's sizes and at ones smaller than the kernel, where every tap reaches past
// an edge.
#include "vision/gaussian_blur.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace formsim::vision {
namespace {

TEST(GaussianBlur3, MatchesOpenCvsGaussianBlurWithReplicatedBorders) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(0.f, 255.f);
  for (const double sigma : {0.3, 0.8, 1.5, 3.0, 7.5})
    for (const auto& [w, h] : {std::pair{160, 120}, {37, 23}, {1, 1}, {2, 5}, {9, 1}}) {
      SCOPED_TRACE("sigma " + std::to_string(sigma) + " " + std::to_string(w) + "x" +
                   std::to_string(h));
      cv::Mat in(h, w, CV_32FC3);
      for (int i = 0; i < 3 * w * h; ++i) in.ptr<float>()[i] = value(rng);
      cv::Mat expected;
      cv::GaussianBlur(in, expected, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
      GaussianBlur3 blur(sigma);
      EXPECT_EQ(2 * blur.radius_px() + 1, static_cast<int>(std::lround(sigma * 8.0 + 1.0)) | 1);
      std::vector<float> got(static_cast<std::size_t>(3 * w * h), -1.f);
      blur.apply(in.ptr<float>(), got.data(), w, h);
      double worst = 0.0;
      for (int i = 0; i < 3 * w * h; ++i)
        worst = std::max(worst, std::abs(double(got[static_cast<std::size_t>(i)]) -
                                         double(expected.ptr<float>()[i])));
      // The same taps summed in another order: float rounding only (2^-24 of 255 a term).
      EXPECT_LT(worst, 1e-3);
    }
}

TEST(GaussianBlur3, ReusedAcrossSizesGivesTheSameBitsAsAFreshOne) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> value(0.f, 255.f);
  GaussianBlur3 reused(1.2);
  for (const auto& [w, h] : {std::pair{160, 120}, {13, 7}, {160, 120}, {3, 40}}) {
    std::vector<float> in(static_cast<std::size_t>(3 * w * h));
    for (float& v : in) v = value(rng);
    std::vector<float> a(in.size()), b(in.size());
    reused.apply(in.data(), a.data(), w, h);
    GaussianBlur3(1.2).apply(in.data(), b.data(), w, h);
    EXPECT_EQ(a, b) << w << "x" << h;
  }
}

TEST(GaussianBlur3, BadArgumentsAreErrors) {
  EXPECT_THROW(GaussianBlur3(0.0), std::invalid_argument);
  EXPECT_THROW(GaussianBlur3(-1.0), std::invalid_argument);
  EXPECT_THROW(GaussianBlur3(std::nan("")), std::invalid_argument);
  GaussianBlur3 blur(1.0);
  std::vector<float> px(3);
  EXPECT_THROW(blur.apply(px.data(), px.data(), 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace formsim::vision
