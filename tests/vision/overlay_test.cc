// The video's drawing on plain images: each primitive paints where it should, blends by its
// opacity, and leaves the rest of the image alone.
#include "vision/overlay.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace formsim::vision {
namespace {

ImageRgba grey(int w, int h, std::uint8_t v) {
  ImageRgba im;
  im.resize(w, h);
  for (std::size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = (i % 4 == 3) ? 255 : v;
  return im;
}

const std::uint8_t* px(const ImageRgba& im, int x, int y) { return im.row(y) + 4 * x; }
bool is_rgb(const ImageRgba& im, int x, int y, int r, int g, int b, int tol = 0) {
  const std::uint8_t* p = px(im, x, y);
  return std::abs(p[0] - r) <= tol && std::abs(p[1] - g) <= tol && std::abs(p[2] - b) <= tol;
}
// Pixels that differ from `v` anywhere in the image.
int changed(const ImageRgba& im, std::uint8_t v) {
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) n += !is_rgb(im, x, y, v, v, v);
  return n;
}

TEST(Overlay, OpaqueLinePaintsAlongItsLengthOnly) {
  ImageRgba im = grey(64, 32, 0);
  draw_line(im, {8, 16}, {56, 16}, {255, 0, 0}, 1.0, 3);
  for (int x : {10, 32, 54}) EXPECT_TRUE(is_rgb(im, x, 16, 255, 0, 0)) << x;
  EXPECT_TRUE(is_rgb(im, 32, 4, 0, 0, 0));   // far above
  EXPECT_TRUE(is_rgb(im, 62, 16, 0, 0, 0));  // past its end
}

TEST(Overlay, LineBlendsByItsOpacity) {
  ImageRgba im = grey(32, 32, 100);
  draw_line(im, {4, 16}, {28, 16}, {200, 200, 200}, 0.5, 3);
  EXPECT_TRUE(is_rgb(im, 16, 16, 150, 150, 150, 1));
  EXPECT_TRUE(is_rgb(im, 16, 2, 100, 100, 100));  // a blend leaves untouched pixels exact
  EXPECT_EQ(px(im, 16, 16)[3], 255);
}

TEST(Overlay, TrailFadesInFromItsOldestEnd) {
  ImageRgba im = grey(110, 20, 0);
  std::vector<Vec2> pts;
  for (int i = 0; i <= 10; ++i) pts.push_back({5.0 + 10.0 * i, 10.0});
  draw_trail(im, pts, {0, 0, 255}, 3);
  const int oldest = px(im, 8, 10)[2], middle = px(im, 55, 10)[2], newest = px(im, 102, 10)[2];
  EXPECT_LT(oldest, middle);
  EXPECT_LT(middle, newest);
  EXPECT_LT(oldest, 60);            // the oldest segment is nearly transparent
  EXPECT_GT(newest, 200);           // the newest nearly opaque
  EXPECT_EQ(px(im, 55, 10)[0], 0);  // in its own colour
}

TEST(Overlay, ArrowReachesItsHead) {
  ImageRgba im = grey(80, 40, 0);
  draw_arrow(im, {10, 20}, {70, 20}, {0, 255, 0}, 2);
  EXPECT_TRUE(is_rgb(im, 40, 20, 0, 255, 0, 40));
  EXPECT_GT(px(im, 66, 17)[1], 100);  // a barb of the head beside the tip
  EXPECT_TRUE(is_rgb(im, 40, 35, 0, 0, 0));
}

TEST(Overlay, PolygonHasAnOpaqueOutlineAndATranslucentFill) {
  ImageRgba im = grey(60, 60, 0);
  draw_polygon(im, {{10, 10}, {50, 10}, {50, 50}, {10, 50}}, {200, 100, 0}, 0.5);
  EXPECT_TRUE(is_rgb(im, 30, 30, 100, 50, 0, 1));  // inside: half
  EXPECT_GT(px(im, 30, 10)[0], 150);               // on the outline
  EXPECT_TRUE(is_rgb(im, 5, 30, 0, 0, 0));         // outside
  EXPECT_TRUE(is_rgb(im, 55, 55, 0, 0, 0));
}

TEST(Overlay, PointsFarOutsideTheImageDrawNothingAndDoNotThrow) {
  ImageRgba im = grey(20, 20, 7);
  draw_line(im, {-1e7, -1e7}, {-2e7, -1e7}, {255, 255, 255}, 0.5, 2);
  draw_polygon(im, {{1e8, 1e8}, {2e8, 1e8}, {2e8, 2e8}}, {255, 255, 255}, 0.3);
  EXPECT_EQ(changed(im, 7), 0);
}

TEST(Overlay, CaptionDarkensItsBandAndWritesInIt) {
  ImageRgba im = grey(200, 60, 200);
  const int h = draw_caption(im, 10, 10, "in formation", {0, 255, 0});
  EXPECT_GT(h, 8);
  EXPECT_LT(h, 30);
  EXPECT_LT(px(im, 11, 11)[0], 100);                // the band's corner: darkened
  EXPECT_TRUE(is_rgb(im, 150, 50, 200, 200, 200));  // beyond the text
  int green = 0;                                    // text pixels: green over the band
  for (int y = 10; y < 10 + h; ++y)
    for (int x = 10; x < 120; ++x) green += px(im, x, y)[1] > 150 && px(im, x, y)[0] < 100;
  EXPECT_GT(green, 20);
  // Twice the scale, a taller band.
  EXPECT_GT(draw_caption(im, 0, 0, "x", {255, 255, 255}, 2.0), h);
}

TEST(Overlay, ScaleBarSpansItsLength) {
  ImageRgba im = grey(200, 60, 0);
  draw_scale_bar(im, 20, 50, 100, "1 m");
  for (int x : {20, 70, 119}) EXPECT_TRUE(is_rgb(im, x, 50, 255, 255, 255)) << x;
  EXPECT_TRUE(is_rgb(im, 121, 50, 0, 0, 0));
  EXPECT_TRUE(is_rgb(im, 18, 50, 0, 0, 0));
  int label = 0;  // the label above the bar
  for (int y = 30; y < 47; ++y)
    for (int x = 22; x < 60; ++x) label += px(im, x, y)[0] > 128;
  EXPECT_GT(label, 5);
}

TEST(Overlay, CrossMarksItsCentreAndFrameOnlyTheBorder) {
  ImageRgba im = grey(40, 40, 0);
  draw_x(im, {20, 20}, 4, {255, 230, 0});
  EXPECT_TRUE(is_rgb(im, 20, 20, 255, 230, 0));
  EXPECT_TRUE(is_rgb(im, 18, 18, 255, 230, 0));
  EXPECT_TRUE(is_rgb(im, 20, 17, 0, 0, 0));  // an X, not a +
  ImageRgba f = grey(40, 30, 0);
  draw_frame(f, 5, 5, 30, 20, {255, 0, 0}, 2);
  for (auto [x, y] : {std::pair{5, 5}, {6, 15}, {34, 24}, {20, 23}})
    EXPECT_TRUE(is_rgb(f, x, y, 255, 0, 0)) << x << "," << y;
  EXPECT_TRUE(is_rgb(f, 20, 15, 0, 0, 0));  // inside
  EXPECT_TRUE(is_rgb(f, 4, 4, 0, 0, 0));    // outside
  EXPECT_EQ(changed(f, 0), 2 * 2 * (30 + 20) - 4 * 4);
}

}  // namespace
}  // namespace formsim::vision
