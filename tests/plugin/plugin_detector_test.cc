// PluginDetector: a camera frame and targets through the C ABI to a real plugin and back.
#include "plugin/plugin_detector.h"

#include <gtest/gtest.h>

#include <string>

#include "formsim/error.h"
#include "plugin/error_of.h"

namespace formsim::plugin {
namespace {

std::shared_ptr<const PluginLibrary> library() {
  static const auto lib = PluginLibrary::open(TEST_PLUGIN, {false, true});
  return lib;
}

std::string prefix(int id) {
  return "detector plugin " + library()->path().string() + " (robot " + std::to_string(id) + "): ";
}

ImageView image() {
  static const std::uint8_t pixels[4 * 8 * 6] = {};
  return {pixels, 8, 6, 32, nullptr};
}

TEST(PluginDetector, OneBlobPerTargetAppended) {
  PluginDetector d(library(), 2, {});
  std::vector<Blob> out = {Blob{}};  // appended to, not replaced
  d.detect(image(), {{1, 10.0}, {3, 200.0}}, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].color_id, 1);
  EXPECT_EQ(out[1].cx_px, 4.0);
  EXPECT_EQ(out[1].cy_px, 3.0);
  EXPECT_EQ(out[1].area_px, 10.0);
  EXPECT_EQ(out[2].color_id, 3);
  EXPECT_EQ(out[2].area_px, 200.0);
  EXPECT_EQ(out[2].left_px, 1);
  EXPECT_EQ(out[2].bottom_px, 4);
}

TEST(PluginDetector, NoTargetsNoBlobs) {
  PluginDetector d(library(), 2, {});
  std::vector<Blob> out;
  d.detect(image(), {}, out);
  EXPECT_TRUE(out.empty());
}

TEST(PluginDetector, TooManyBlobsIsAnError) {
  PluginDetector d(library(), 2, {{"blobs", "3"}});
  std::vector<Blob> out;
  EXPECT_EQ(error_of([&] {
              d.detect(image(), {{1, 10.0}}, out);
            }),
            prefix(2) +
                "formsim_detector_detect reported 3 blobs, capacity 1 (one per target at "
                "most)");
}

TEST(PluginDetector, NegativeBlobCountIsAnError) {
  PluginDetector d(library(), 2, {{"blobs", "-2"}});
  std::vector<Blob> out;
  EXPECT_NE(error_of([&] {
              d.detect(image(), {{1, 10.0}}, out);
            }).find("reported -2 blobs"),
            std::string::npos);
}

TEST(PluginDetector, BlobOfAColourNotAskedForIsAnError) {
  PluginDetector d(library(), 4, {{"wrong_id", "1"}});
  std::vector<Blob> out;
  EXPECT_EQ(error_of([&] {
              d.detect(image(), {{1, 10.0}}, out);
            }),
            prefix(4) +
                "formsim_detector_detect reported a blob of color_id 999, which is none "
                "of the targets");
}

TEST(PluginDetector, DetectErrorThrowsItsMessage) {
  PluginDetector d(library(), 2, {{"fail_step", "no light"}});
  std::vector<Blob> out;
  EXPECT_EQ(error_of([&] { d.detect(image(), {{1, 10.0}}, out); }), prefix(2) + "no light");
}

TEST(PluginDetector, CreateReturningNullThrowsItsMessage) {
  EXPECT_EQ(error_of([] {
              PluginDetector d(library(), 6, {{"fail_create", "bad hue"}});
            }),
            prefix(6) + "bad hue");
}

}  // namespace
}  // namespace formsim::plugin
