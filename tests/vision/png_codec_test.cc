// PNG frames for recordings: RGBA bytes come back as they went in, and anything but a PNG of
// the stated size is refused before it is decoded.
#include "vision/png_codec.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace formsim::vision
