// The camera model's JPEG stage without the entropy coding gives the bytes of the real libjpeg
// encode + decode (JpegRoundTrip), on smooth and on noisy frames, at every quality and at sizes
// that exercise each padding case of 4:2:0.
#include "vision/jpeg_artifacts.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <utility>
#include <vector>

#include "formsim/error.h"
#include "vision/jpeg_codec.h"

namespace formsim::vision {
namespace {

enum class Content { smooth, noisy, extremes };

std::vector<std::uint8_t> scene(int w, int h, Content content, unsigned seed) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h * 4);
  std::mt19937 rng(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = px.data() + (static_cast<std::size_t>(y) * w + x) * 4;
      const bool marker = (x / 9 + y / 7) % 5 == 0;
      switch (content) {
        case Content::smooth:
          p[0] = static_cast<std::uint8_t>(marker ? 230 : 40 + x * 150 / w + rng() % 9);
          p[1] = static_cast<std::uint8_t>(marker ? 30 : 60 + y * 120 / h + rng() % 9);
          p[2] = static_cast<std::uint8_t>(marker ? 40 : 90 + rng() % 9);
          break;
        case Content::noisy:  // every byte at random: the largest coefficients
          p[0] = static_cast<std::uint8_t>(rng());
          p[1] = static_cast<std::uint8_t>(rng());
          p[2] = static_cast<std::uint8_t>(rng());
          break;
        case Content::extremes:  // saturated colours on a checkerboard: clipping everywhere
          p[0] = ((x + y) & 1) ? 255 : 0;
          p[1] = marker ? 255 : 0;
          p[2] = (x & 2) ? 255 : 0;
          break;
      }
      p[3] = static_cast<std::uint8_t>(rng());  // ignored
    }
  return px;
}

TEST(JpegArtifacts, SameBytesAsLibjpegsRoundTrip) {
  JpegRoundTrip codec;
  int frames = 0;
  for (const auto& [w, h] : {std::pair{160, 120},
                             {320, 240},
                             {33, 17},
                             {5, 3},
                             {6, 1},
                             {7, 9},
                             {17, 31},
                             {161, 121},
                             {64, 48},
                             {1, 1},
                             {4, 4},
                             {24, 40}})
    for (const int quality : {1, 10, 35, 50, 75, 80, 90, 95, 100})
      for (const Content content : {Content::smooth, Content::noisy, Content::extremes}) {
        SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " q" + std::to_string(quality) +
                     " content " + std::to_string(int(content)));
        const auto px = scene(w, h, content, static_cast<unsigned>(w * 1000 + quality));
        auto expected = px;
        codec.apply(expected.data(), w, h, quality);
        auto got = px;
        JpegArtifacts artifacts(quality);
        artifacts.apply(got.data(), w, h);
        ASSERT_EQ(got, expected);
        ++frames;
      }
  EXPECT_EQ(frames, 12 * 9 * 3);
}

TEST(JpegArtifacts, ReusedAcrossSizesAndFrames) {
  JpegRoundTrip codec;
  JpegArtifacts artifacts(80);
  for (int k = 0; k < 6; ++k) {
    const int w = k % 2 ? 160 : 41, h = k % 2 ? 120 : 29;
    const auto px = scene(w, h, k % 3 ? Content::noisy : Content::smooth, 7u + k);
    auto expected = px;
    codec.apply(expected.data(), w, h, 80);
    auto got = px;
    artifacts.apply(got.data(), w, h);
    EXPECT_EQ(got, expected) << "frame " << k;
  }
}

TEST(JpegArtifacts, BadArgumentsAreErrors) {
  EXPECT_THROW(JpegArtifacts(0), Error);
  EXPECT_THROW(JpegArtifacts(101), Error);
  JpegArtifacts artifacts(50);
  std::vector<std::uint8_t> px(16, 0);
  EXPECT_THROW(artifacts.apply(px.data(), 0, 2), Error);
  EXPECT_THROW(artifacts.apply(px.data(), 2, -1), Error);
  std::vector<std::uint8_t> wide(70000 * 4, 0);
  EXPECT_THROW(artifacts.apply(wide.data(), 70000, 1), Error);
}

}  // namespace
}  // namespace formsim::vision
