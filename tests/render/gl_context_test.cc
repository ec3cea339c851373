#include <gtest/gtest.h>

#include <cstdlib>

#include "core/diagnostics.h"
#include "render/renderer.h"
#include "test_support.h"

namespace formsim::render {
namespace {

TEST(GlContext, SurfacelessGivesLlvmpipeCore33) {
  const auto ctx = GlContext::create(EglPlatform::surfaceless);
  const GlInfo& info = ctx->info();
  EXPECT_EQ(info.platform, "surfaceless");
  EXPECT_NE(info.renderer.find("llvmpipe"), std::string::npos) << info.renderer;
  EXPECT_GE(info.version_major * 10 + info.version_minor, 33) << info.version;
  EXPECT_FALSE(info.vendor.empty());
}

TEST(GlContext, AutomaticPicksAWorkingPlatform) {
  unsetenv("FORMSIM_EGL_PLATFORM");
  const auto ctx = GlContext::create(EglPlatform::automatic);
  EXPECT_TRUE(ctx->info().platform == "surfaceless" || ctx->info().platform == "device");
  EXPECT_FALSE(ctx->info().renderer.empty());
}

TEST(GlContext, EnvironmentChoosesThePlatform) {
  setenv("FORMSIM_EGL_PLATFORM", "surfaceless", 1);
  EXPECT_EQ(GlContext::create(EglPlatform::automatic)->info().platform, "surfaceless");
  setenv("FORMSIM_EGL_PLATFORM", "device", 1);
  try {
    EXPECT_EQ(GlContext::create(EglPlatform::automatic)->info().platform, "device");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("device"), std::string::npos) << e.what();
  }
  setenv("FORMSIM_EGL_PLATFORM", "vulkan", 1);
  EXPECT_THROW(GlContext::create(EglPlatform::automatic), Error);
  unsetenv("FORMSIM_EGL_PLATFORM");
}

// On this machine the only EGL device may be Mesa's software one; either the device platform
// works or it says why in a formsim::Error.
// Mesa exposes its software renderer as an EGL device too, so here the device path is exercised
// end to end: a marker in front of the camera shows up.
TEST(GlContext, DevicePlatformWorksOrExplains) {
  try {
    const auto ctx = GlContext::create(EglPlatform::device);
    EXPECT_EQ(ctx->info().platform, "device");
    EXPECT_GE(ctx->info().version_major * 10 + ctx->info().version_minor, 33);
    model::World world = testing::basic_world();
    world.robot.visual.parts = {
        testing::facing_square("marker", model::PartRole::marker, 0.0, 0.44, 0.1)};
    Renderer renderer(*ctx, world);
    SceneState scene;
    scene.robots = {{1, testing::planar(1.0, 0.0, 0.0), 0.0, true}};
    CameraView view;
    view.X_W_C = testing::planar(0.0, 0.0, 0.0, 0.44);
    ImageRgba img;
    renderer.render_camera(scene, view, img);
    EXPECT_GT(testing::select(img, testing::saturated).count, 200);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("device"), std::string::npos) << e.what();
  }
}

// Two contexts share one EGL display; dropping the first must leave the second usable.
TEST(GlContext, TwoContextsShareTheDisplaySafely) {
  auto a = GlContext::create(EglPlatform::surfaceless);
  auto b = GlContext::create(EglPlatform::surfaceless);
  a.reset();
  b->make_current();
  const model::World world = testing::basic_world();
  Renderer renderer(*b, world);
  ImageRgba img;
  renderer.render_camera({}, CameraView{}, img);
  EXPECT_EQ(img.width, 160);
  EXPECT_EQ(img.height, 120);
}

}  // namespace
}  // namespace formsim::render
