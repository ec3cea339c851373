// PNG frames for recordings: RGBA bytes come back as they went in, and anything but a PNG of
// the stated size is refused before it is decoded.
#include "vision/png_codec.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

namespace formsim::vision {
namespace {

std::vector<std::uint8_t> noise(int w, int h) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h * 4));
  std::mt19937 rng(7);
  for (auto& b : px) b = static_cast<std::uint8_t>(rng() >> 24);
  return px;
}

TEST(PngCodec, RgbaRoundTripsByteForByte) {
  const auto px = noise(33, 17);
  const std::string png = encode_png_rgba(px.data(), 33, 17);
  const auto back = decode_png_rgba(png.data(), png.size(), 33, 17);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(*back == px);
}

TEST(PngCodec, OtherSizesAndJunkAreRefused) {
  const auto px = noise(8, 8);
  const std::string png = encode_png_rgba(px.data(), 8, 8);
  EXPECT_FALSE(decode_png_rgba(png.data(), png.size(), 8, 9).has_value());
  EXPECT_FALSE(decode_png_rgba(png.data(), png.size() / 2, 8, 8).has_value());
  EXPECT_FALSE(decode_png_rgba("junk", 4, 8, 8).has_value());
  // A header that claims a huge image is refused from its header alone.
  std::string big = png;
  big[16] = 0x7f;
  EXPECT_FALSE(decode_png_rgba(big.data(), big.size(), 8, 8).has_value());
}

// Recordings written before the codec moved from OpenCV to libpng still replay, and other PNG
// readers read ours. OpenCV keeps RGBA as BGRA in memory: channels 0 and 2 swap.
TEST(PngCodec, OpenCvReadsOursAndWeReadOpenCvs) {
  const auto px = noise(21, 13);
  const std::string png = encode_png_rgba(px.data(), 21, 13);
  const cv::Mat ours =
      cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1, const_cast<char*>(png.data())),
                   cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ours.type(), CV_8UC4);
  cv::Mat bgra(13, 21, CV_8UC4);
  for (int i = 0; i < 21 * 13; ++i) {
    const std::uint8_t* p = px.data() + 4 * i;
    std::uint8_t* q = bgra.data + 4 * i;
    q[0] = p[2], q[1] = p[1], q[2] = p[0], q[3] = p[3];
  }
  EXPECT_EQ(cv::norm(ours, bgra, cv::NORM_INF), 0.0);

  std::vector<std::uint8_t> theirs;
  ASSERT_TRUE(cv::imencode(".png", bgra, theirs, {cv::IMWRITE_PNG_COMPRESSION, 3}));
  // The same bytes as OpenCV's encoder at the level it was used with: recordings did not change.
  EXPECT_EQ(png, std::string(theirs.begin(), theirs.end()));
  const auto back =
      decode_png_rgba(reinterpret_cast<const char*>(theirs.data()), theirs.size(), 21, 13);
  ASSERT_TRUE(back.has_value());
  EXPECT_TRUE(*back == px);
}

// Only 8-bit RGBA of the stated size: a grey PNG of the right size is refused, not converted.
TEST(PngCodec, OtherPixelFormatsAreRefused) {
  const cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(7));
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", grey, png));
  EXPECT_FALSE(
      decode_png_rgba(reinterpret_cast<const char*>(png.data()), png.size(), 8, 8).has_value());
}

}  // namespace
}  // namespace formsim::vision
