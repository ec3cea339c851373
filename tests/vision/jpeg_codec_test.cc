// The camera model's JPEG stage gives the bytes OpenCV's imencode / imdecode give with the same
// libjpeg-turbo (the implementation it replaced), and fails with an error rather than exit().
#include "vision/jpeg_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "formsim/error.h"

namespace formsim::vision {
namespace {

// A smooth gradient with a few sharp edges and some noise: something like a rendered frame.
std::vector<std::uint8_t> scene(int w, int h, unsigned seed) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 4);
  std::mt19937 rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = px.data() + (static_cast<std::size_t>(y) * w + x) * 4;
      const bool marker = (x / 9 + y / 7) % 5 == 0;
      p[0] = static_cast<std::uint8_t>(marker ? 230 : 40 + x * 150 / w + rng() % 9);
      p[1] = static_cast<std::uint8_t>(marker ? 30 : 60 + y * 120 / h + rng() % 9);
      p[2] = static_cast<std::uint8_t>(marker ? 40 : 90 + rng() % 9);
      p[3] = static_cast<std::uint8_t>(rng());  // ignored
    }
  return px;
}

std::vector<std::uint8_t> through_opencv(const std::vector<std::uint8_t>& rgba, int w, int h,
                                         int quality, std::vector<std::uint8_t>* jpeg) {
  cv::Mat m(h, w, CV_8UC4, const_cast<std::uint8_t*>(rgba.data())), bgr, out;
  cv::cvtColor(m, bgr, cv::COLOR_RGBA2BGR);
  EXPECT_TRUE(cv::imencode(".jpg", bgr, *jpeg, {cv::IMWRITE_JPEG_QUALITY, quality}));
  cv::cvtColor(cv::imdecode(*jpeg, cv::IMREAD_COLOR), out, cv::COLOR_BGR2RGBA);
  return {out.data, out.data + out.total() * 4};
}

TEST(JpegRoundTrip, SameBytesAsOpenCvAtEveryQualityAndOddSizes) {
  JpegRoundTrip jpeg;
  for (const auto& [w, h] : {std::pair{160, 120}, {33, 17}, {1, 1}, {320, 240}})
    for (const int quality : {1, 10, 35, 75, 90, 100}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " q" + std::to_string(quality));
      auto px = scene(w, h, static_cast<unsigned>(w * 1000 + quality));
      std::vector<std::uint8_t> cv_jpeg;
      const auto expected = through_opencv(px, w, h, quality, &cv_jpeg);
      jpeg.apply(px.data(), w, h, quality);
      EXPECT_EQ(jpeg.last_jpeg(), cv_jpeg);
      EXPECT_EQ(px, expected);
    }
}

TEST(JpegRoundTrip, ItChangesTheFrameAndSetsAlpha) {
  JpegRoundTrip jpeg;
  auto px = scene(64, 48, 3);
  const auto before = px;
  jpeg.apply(px.data(), 64, 48, 20);
  EXPECT_NE(px, before);
  long err = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (i % 4 == 3) {
      EXPECT_EQ(px[i], 255);
    } else {
      err += std::abs(int(px[i]) - int(before[i]));
    }
  }
  EXPECT_LT(static_cast<double>(err) / (64 * 48 * 3), 20.0);  // lossy, not garbage
}

TEST(JpegRoundTrip, BadArgumentsAreErrorsNotExits) {
  JpegRoundTrip jpeg;
  std::vector<std::uint8_t> px(16, 0);
  EXPECT_THROW(jpeg.apply(px.data(), 2, 2, 0), Error);
  EXPECT_THROW(jpeg.apply(px.data(), 2, 2, 101), Error);
  EXPECT_THROW(jpeg.apply(px.data(), 0, 2, 50), Error);
  // Beyond JPEG's 65500-pixel side limit: libjpeg's own error, caught.
  std::vector<std::uint8_t> wide(70000 * 4, 0);
  EXPECT_THROW(jpeg.apply(wide.data(), 70000, 1, 50), Error);
}

}  // namespace
}  // namespace formsim::vision
