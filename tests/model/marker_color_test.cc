#include "model/marker_color.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

namespace formsim::model {
namespace {

double hue_gap_deg(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

TEST(MarkerColor, OneBandIsTheBuiltInPaletteAndHuesDegAsBefore) {
  MarkerAppearance a;
  EXPECT_EQ(marker_code_count(a), 10);
  for (int id = 0; id <= 25; ++id) {
    const ColorTarget t = marker_target(a, id);
    EXPECT_EQ(t.id, id);
    EXPECT_EQ(t.hue_deg, marker_hue_deg(id));
    EXPECT_FALSE(t.lower_hue_deg.has_value());
    EXPECT_EQ(marker_albedo(a, id), marker_lower_albedo(a, id));
  }
  a.hues_deg = {100, 200, 300};
  EXPECT_EQ(marker_code_count(a), 3);
  EXPECT_EQ(marker_target(a, 4).hue_deg, 200);  // hues_deg[4 % 3]
}

// The built-in two-band palette gives 110 ids markers of their own: ordered pairs of distinct
// hues, each at least 27 degrees from every other and 45 from red (the Pioneer's body).
TEST(MarkerColor, TwoBandsGiveEveryIdUpTo110ItsOwnPair) {
  MarkerAppearance a;
  a.bands = 2;
  ASSERT_EQ(marker_code_count(a), 110);
  std::set<std::pair<double, double>> pairs;
  std::set<double> hues;
  for (int id = 1; id <= 110; ++id) {
    const ColorTarget t = marker_target(a, id);
    ASSERT_TRUE(t.lower_hue_deg.has_value());
    EXPECT_NE(t.hue_deg, *t.lower_hue_deg) << id;
    pairs.insert({t.hue_deg, *t.lower_hue_deg});
    hues.insert(t.hue_deg);
    hues.insert(*t.lower_hue_deg);
    // Consecutive ids (friends in a chain) differ in both bands, by far.
    const ColorTarget next = marker_target(a, id + 1);
    EXPECT_GE(hue_gap_deg(t.hue_deg, next.hue_deg), 54.0) << id;
    EXPECT_GE(hue_gap_deg(*t.lower_hue_deg, *next.lower_hue_deg), 54.0) << id;
    // The albedos are the two hues.
    EXPECT_NE(marker_albedo(a, id), marker_lower_albedo(a, id));
  }
  EXPECT_EQ(pairs.size(), 110u);
  ASSERT_EQ(hues.size(), 11u);
  for (double h : hues) {
    EXPECT_GE(hue_gap_deg(h, 0.0), 45.0);
    for (double g : hues) {
      if (g != h) {
        EXPECT_GE(hue_gap_deg(g, h), 27.0);
      }
    }
  }
  // Then they repeat.
  EXPECT_EQ(marker_target(a, 111).hue_deg, marker_target(a, 1).hue_deg);
  EXPECT_EQ(marker_target(a, 111).lower_hue_deg, marker_target(a, 1).lower_hue_deg);
}

TEST(MarkerColor, TwoBandsOfAGivenPalette) {
  MarkerAppearance a;
  a.bands = 2;
  a.hues_deg = {60, 120, 180, 240};
  ASSERT_EQ(marker_code_count(a), 12);
  std::set<std::pair<double, double>> pairs;
  for (int id = 0; id < 12; ++id) {
    const ColorTarget t = marker_target(a, id);
    EXPECT_NE(t.hue_deg, *t.lower_hue_deg);
    pairs.insert({t.hue_deg, *t.lower_hue_deg});
  }
  EXPECT_EQ(pairs.size(), 12u);
  // Id k's upper hue is hues_deg[k % 4], as with one band.
  EXPECT_EQ(marker_target(a, 5).hue_deg, 120);
  // One hue cannot make a pair (io's loader refuses it): one band, not a modulo by zero.
  model::MarkerAppearance one = a;
  one.hues_deg = {100};
  EXPECT_EQ(marker_code_count(one), 1);
  EXPECT_EQ(marker_target(one, 7).hue_deg, 100);
  EXPECT_FALSE(marker_target(one, 7).lower_hue_deg.has_value());
  // The offset moves the painted colours only.
  a.hue_offset_deg = 30;
  EXPECT_EQ(marker_albedo(a, 0), hsv_to_rgb(90, a.saturation, a.value));
  EXPECT_EQ(marker_lower_albedo(a, 0),
            hsv_to_rgb(*marker_target(a, 0).lower_hue_deg + 30, a.saturation, a.value));
}

}  // namespace
}  // namespace formsim::model
