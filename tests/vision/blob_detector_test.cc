#include "vision/blob_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/marker_color.h"

namespace formsim::vision {
namespace {

void fill(ImageRgba& im, const Vec3& rgb01) {
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      std::uint8_t* p = im.row(y) + 4 * x;
      p[0] = static_cast<std::uint8_t>(255 * rgb01.x());
      p[1] = static_cast<std::uint8_t>(255 * rgb01.y());
      p[2] = static_cast<std::uint8_t>(255 * rgb01.z());
      p[3] = 255;
    }
}

// A w x h rectangle of colour rgb01 scaled by `shade` with its top-left at (x0, y0).
void rect(ImageRgba& im, int x0, int y0, int w, int h, const Vec3& rgb01, double shade) {
  for (int y = y0; y < y0 + h; ++y)
    for (int x = x0; x < x0 + w; ++x) {
      std::uint8_t* p = im.row(y) + 4 * x;
      p[0] = static_cast<std::uint8_t>(255 * rgb01.x() * shade);
      p[1] = static_cast<std::uint8_t>(255 * rgb01.y() * shade);
      p[2] = static_cast<std::uint8_t>(255 * rgb01.z() * shade);
    }
}

TEST(BlobDetector, FindsCentroidAreaAndBox) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 30, 40, 10, 20, model::marker_albedo(2), 0.8);
  BlobDetector det;
  std::vector<Blob> blobs;
  det.detect(im, {{2, model::marker_hue_deg(2)}}, blobs);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].color_id, 2);
  EXPECT_DOUBLE_EQ(blobs[0].cx_px, 35.0);  // pixels 30..39, centres at +0.5
  EXPECT_DOUBLE_EQ(blobs[0].cy_px, 50.0);
  EXPECT_DOUBLE_EQ(blobs[0].area_px, 200.0);
  EXPECT_EQ(blobs[0].left_px, 30);
  EXPECT_EQ(blobs[0].right_px, 40);
  EXPECT_EQ(blobs[0].top_px, 40);
  EXPECT_EQ(blobs[0].bottom_px, 60);
}

TEST(BlobDetector, SeparatesNeighbourIdsAndPicksLargest) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 10, 10, 6, 6, model::marker_albedo(1), 1.0);
  rect(im, 100, 10, 12, 12, model::marker_albedo(1), 0.6);  // larger, darker
  rect(im, 60, 60, 8, 8, model::marker_albedo(2), 1.0);
  BlobDetector det;
  std::vector<Blob> blobs;
  det.detect(im, {{1, model::marker_hue_deg(1)}, {2, model::marker_hue_deg(2)}}, blobs);
  ASSERT_EQ(blobs.size(), 2u);
  EXPECT_EQ(blobs[0].color_id, 1);
  EXPECT_DOUBLE_EQ(blobs[0].cx_px, 106.0);
  EXPECT_EQ(blobs[1].color_id, 2);
  EXPECT_DOUBLE_EQ(blobs[1].area_px, 64.0);
}

TEST(BlobDetector, IgnoresOtherHuesGreyAndRed) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 0, 80, 160, 40, {0.7, 0.1, 0.1}, 1.0);  // a Pioneer's red body
  for (int id = 2; id <= 10; ++id) rect(im, 10 * id, 10, 5, 5, model::marker_albedo(id), 1.0);
  BlobDetector det;
  std::vector<Blob> blobs;
  det.detect(im, {{1, model::marker_hue_deg(1)}}, blobs);
  EXPECT_TRUE(blobs.empty());
}

// A two-band target is an upper-hue region standing on a lower-hue one; either band alone, the
// two side by side, the wrong way up or too far apart is not the marker.
TEST(BlobDetector, TwoBandTargetIsAnUpperRegionOnALowerOne) {
  model::MarkerAppearance look;
  look.bands = 2;
  const ColorTarget target = model::marker_target(look, 7);
  const Vec3 up = model::marker_albedo(look, 7), lo = model::marker_lower_albedo(look, 7);
  BlobDetector det;
  const auto detect = [&](const ImageRgba& im) {
    std::vector<Blob> blobs;
    det.detect(im, {target}, blobs);
    return blobs;
  };
  ImageRgba im;
  im.resize(160, 120);
  // Stacked: found, as one blob over both bands.
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  rect(im, 40, 28, 10, 8, lo, 0.7);
  auto blobs = detect(im);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_EQ(blobs[0].color_id, 7);
  EXPECT_DOUBLE_EQ(blobs[0].area_px, 160.0);
  EXPECT_DOUBLE_EQ(blobs[0].cx_px, 45.0);
  EXPECT_DOUBLE_EQ(blobs[0].cy_px, 28.0);
  EXPECT_EQ(blobs[0].left_px, 40);
  EXPECT_EQ(blobs[0].top_px, 20);
  EXPECT_EQ(blobs[0].right_px, 50);
  EXPECT_EQ(blobs[0].bottom_px, 36);
  // Two rows of neither hue between the bands (blur, JPEG): still the marker.
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  rect(im, 40, 30, 10, 8, lo, 1.0);
  EXPECT_EQ(detect(im).size(), 1u);
  // Five rows apart, one band alone, side by side, upside down: not the marker.
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  rect(im, 40, 33, 10, 8, lo, 1.0);
  EXPECT_TRUE(detect(im).empty());
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  EXPECT_TRUE(detect(im).empty());
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  rect(im, 50, 28, 10, 8, lo, 1.0);
  EXPECT_TRUE(detect(im).empty());
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, lo, 1.0);
  rect(im, 40, 28, 10, 8, up, 1.0);
  EXPECT_TRUE(detect(im).empty());
  // A lower-hue region under only a corner of the upper one (another robot's band peeking out)
  // is not enough; the real pair elsewhere wins.
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  rect(im, 48, 28, 12, 8, lo, 1.0);
  rect(im, 100, 50, 6, 5, up, 1.0);
  rect(im, 100, 55, 6, 5, lo, 1.0);
  blobs = detect(im);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_DOUBLE_EQ(blobs[0].cx_px, 103.0);
  // A region of the upper hue joined to the marker's side (a robot behind it) is cut off at the
  // columns where the bands meet.
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 20, 10, 8, up, 1.0);
  rect(im, 40, 28, 10, 8, lo, 1.0);
  rect(im, 30, 22, 10, 5, up, 1.0);
  blobs = detect(im);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_DOUBLE_EQ(blobs[0].cx_px, 45.0);
  EXPECT_EQ(blobs[0].left_px, 40);
  // But a band cut by the image border shows less of the marker than the other: a friend close
  // by, its upper band mostly above the picture. The lower band then counts whole.
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 40, 0, 5, 2, up, 1.0);
  rect(im, 40, 2, 12, 18, lo, 1.0);
  blobs = detect(im);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_DOUBLE_EQ(blobs[0].area_px, 10.0 + 216.0);
  EXPECT_NEAR(blobs[0].cx_px, (10 * 42.5 + 216 * 46.0) / 226.0, 1e-9);
  EXPECT_EQ(blobs[0].right_px, 52);
}

TEST(MarkerColor, HuesDistinctAndNeighboursFarApart) {
  for (int a = 1; a <= 10; ++a) {
    for (int b = a + 1; b <= 10; ++b) EXPECT_NE(model::marker_hue_deg(a), model::marker_hue_deg(b));
    const double d = std::abs(model::marker_hue_deg(a) - model::marker_hue_deg(a + 1));
    EXPECT_GE(std::min(d, 360 - d), 60.0);
    EXPECT_GE(model::marker_hue_deg(a), 40.0);  // red stays the body's colour
    EXPECT_LE(model::marker_hue_deg(a), 320.0);
  }
}

// Isolated pixels of the marker's colour next to the marker (what heavy sensor noise produces)
// inside the blob's box pull its centroid; the opening removes them, the marker survives it.
TEST(BlobDetector, OpeningRemovesIsolatedNoisePixels) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.5, 0.5, 0.5});
  const Vec3 c = model::marker_albedo(2);
  rect(im, 60, 40, 12, 20, c, 0.9);  // the marker: centroid (66, 50)
  // Specks to its right, touching its box's right edge row by row: part of the same contour.
  for (int y = 40; y < 60; y += 2) rect(im, 72, y, 1, 1, c, 0.9);
  for (int y = 41; y < 60; y += 4) rect(im, 73, y, 1, 1, c, 0.9);
  std::vector<Blob> plain, opened;
  BlobDetector{}.detect(im, {{2, model::marker_hue_deg(2)}}, plain);
  BlobDetectorParams p;
  p.open_px = 3;
  BlobDetector{p}.detect(im, {{2, model::marker_hue_deg(2)}}, opened);
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(opened.size(), 1u);
  EXPECT_GT(plain[0].cx_px - 66.0, 0.1);  // pulled right by the specks
  EXPECT_NEAR(opened[0].cx_px, 66.0, 0.05);
  EXPECT_NEAR(opened[0].cy_px, 50.0, 0.05);
  EXPECT_DOUBLE_EQ(opened[0].area_px, 12.0 * 20.0);
}

// A median blur removes salt noise of the marker's colour: here a diagonal chain of single
// pixels (one 8-connected blob larger than a small, distant marker) that the plain detector takes.
TEST(BlobDetector, MedianRemovesSaltOfTheMarkerColour) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.5, 0.5, 0.5});
  const Vec3 c = model::marker_albedo(2);
  rect(im, 100, 80, 5, 5, c, 0.9);  // the marker: centroid (102.5, 82.5)
  for (int i = 0; i < 40; ++i) rect(im, 10 + i, 10 + i, 1, 1, c, 0.9);  // the chain
  std::vector<Blob> plain, median;
  BlobDetector{}.detect(im, {{2, model::marker_hue_deg(2)}}, plain);
  BlobDetectorParams p;
  p.median_px = 3;
  BlobDetector{p}.detect(im, {{2, model::marker_hue_deg(2)}}, median);
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_LT(plain[0].cx_px, 60.0);  // the chain won
  ASSERT_EQ(median.size(), 1u);
  EXPECT_NEAR(median[0].cx_px, 102.5, 0.05);
  EXPECT_NEAR(median[0].cy_px, 82.5, 0.05);
}

// An even opening kernel leaves a rectangle where it was (cv::morphologyEx's MORPH_OPEN would move
// it by a pixel right and down), for either mask.
TEST(BlobDetector, EvenOpeningDoesNotMoveTheBlob) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.5, 0.5, 0.5});
  rect(im, 60, 40, 10, 20, model::marker_albedo(2), 0.9);
  for (const BlobMask mask : {BlobMask::threshold, BlobMask::hysteresis})
    for (const int k : {2, 3, 4}) {
      BlobDetectorParams p;
      p.open_px = k;
      p.mask = mask;
      std::vector<Blob> blobs;
      BlobDetector{p}.detect(im, {{2, model::marker_hue_deg(2)}}, blobs);
      ASSERT_EQ(blobs.size(), 1u);
      EXPECT_DOUBLE_EQ(blobs[0].cx_px, 65.0) << "open " << k;
      EXPECT_DOUBLE_EQ(blobs[0].cy_px, 50.0) << "open " << k;
      EXPECT_DOUBLE_EQ(blobs[0].area_px, 200.0) << "open " << k;
    }
}

// A marker lit from one side: its lit half is bright, its unlit half under value_min. The
// threshold mask keeps only the lit half (the centroid moves into it); hysteresis grows the lit
// seeds into the dark half and finds the whole marker, while a dark region of the same hue that
// touches no seed stays out.
TEST(BlobDetector, HysteresisKeepsTheUnlitSideOfAMarker) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.3, 0.3, 0.3});
  const Vec3 c = model::marker_albedo(2);
  rect(im, 60, 40, 10, 20, c, 0.9);    // lit half: columns 60..69
  rect(im, 70, 40, 10, 20, c, 0.15);   // unlit half (V ~ 34 < 50): columns 70..79
  rect(im, 120, 40, 30, 30, c, 0.15);  // a larger dark patch of the same hue, not seeded
  const std::vector<ColorTarget> want{{2, model::marker_hue_deg(2)}};
  std::vector<Blob> plain, hyst;
  BlobDetector{}.detect(im, want, plain);
  BlobDetectorParams p;
  p.mask = BlobMask::hysteresis;
  BlobDetector{p}.detect(im, want, hyst);
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_DOUBLE_EQ(plain[0].cx_px, 65.0);
  ASSERT_EQ(hyst.size(), 1u);
  EXPECT_DOUBLE_EQ(hyst[0].cx_px, 70.0);
  EXPECT_DOUBLE_EQ(hyst[0].cy_px, 50.0);
  EXPECT_DOUBLE_EQ(hyst[0].area_px, 400.0);
  EXPECT_EQ(hyst[0].right_px, 80);
  // Below the weak floor the dark half is lost again.
  p.weak_value_min = 40;
  std::vector<Blob> high;
  BlobDetector{p}.detect(im, want, high);
  ASSERT_EQ(high.size(), 1u);
  EXPECT_DOUBLE_EQ(high[0].cx_px, 65.0);
}

// With no seed in the picture, hysteresis finds nothing (the dark patch alone is not a marker).
TEST(BlobDetector, HysteresisNeedsASeed) {
  ImageRgba im;
  im.resize(160, 120);
  fill(im, {0.3, 0.3, 0.3});
  rect(im, 120, 40, 30, 30, model::marker_albedo(2), 0.15);
  BlobDetectorParams p;
  p.mask = BlobMask::hysteresis;
  std::vector<Blob> blobs;
  BlobDetector{p}.detect(im, {{2, model::marker_hue_deg(2)}}, blobs);
  EXPECT_TRUE(blobs.empty());
}

}  // namespace
}  // namespace formsim::vision
