// Golden images of fixed scenes, and properties of lighting, marker appearance and intrinsics
// that hold whatever the goldens say. Real renderer on EGL (llvmpipe here). Label: gl.
//
// Goldens: tests/render/golden/<scene>.png (RGB, 160x120, from a robot camera). To (re)write
// them after an intended change of the picture, run the test with FORMSIM_UPDATE_GOLDEN=1 and
// look at the PNGs before committing; golden/renderer.txt records the GL_RENDERER and
// GL_VERSION that wrote them (see kSameDriver / kOtherDriver for how that is used).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "io/world_loader.h"
#include "model/marker_color.h"
#include "render/projection.h"
#include "render/renderer.h"
#include "test_support.h"

namespace formsim::render {
namespace {

using testing::planar;

// ---------------------------------------------------------------------------------------------
// Comparison against goldens.
//
// A pixel "differs" when any of its R, G, B channels is off by more than channel_tol (8-bit
// levels); the image fails when more than max_fraction of its pixels differ.
//
// Same driver (GL_RENDERER and GL_VERSION equal to golden/renderer.txt, e.g. "llvmpipe (LLVM
// 15.0.6, 256 bits)" / "4.5 (Core Profile) Mesa 22.3.6"): llvmpipe's output is a deterministic
// function of its inputs (no dithering, no multisampling, fixed state; renderer_test checks
// run-to-run and batch-vs-single identity), so anything but an exact match is a change of the
// renderer or the scene: tolerance 0, fraction 0.
//
// Another driver or Mesa version: a GPU or a different llvmpipe computes the same maths in a
// different order and precision, and the differences have two forms:
//  - shading rounding: float evaluation order, pow/inversesqrt accuracy and the float -> unorm8
//    conversion move a channel by a level or two. The output is linear (no sRGB curve that
//    would amplify dark-level errors), so 3 levels (~1.2 % of full scale) absorbs them, while a
//    wrong light colour or intensity moves whole regions by far more;
//  - whole pixels flipping along silhouettes and shadow edges (sub-pixel precision of the
//    rasteriser, polygon-offset units and PCF weight precision are implementation-defined).
//    Those can differ by anything, but only on edges: the scenes' silhouettes and shadow
//    boundaries are a few hundred pixels long, and a driver flips a small part of them. 2 % of
//    the 19200 pixels (384) allows that, whereas a moved robot, a misplaced shadow or a wrong
//    projection changes thousands.
// So a real change of lighting, geometry or projection fails either way.
struct Tolerance {
  int channel_tol;
  double max_fraction;
};
constexpr Tolerance kSameDriver{0, 0.0};
constexpr Tolerance kOtherDriver{3, 0.02};

std::string golden_dir() { return std::string(FORMSIM_SOURCE_DIR) + "/tests/render/golden"; }

bool updating() {
  const char* e = std::getenv("FORMSIM_UPDATE_GOLDEN");
  return e && std::string(e) == "1";
}

// Where failing images go: $FORMSIM_TEST_IMAGES, else gtest's temporary directory.
std::string image_dir() {
  if (const char* dir = std::getenv("FORMSIM_TEST_IMAGES")) return dir;
  return ::testing::TempDir();
}

cv::Mat to_bgr(const ImageRgba& img) {
  cv::Mat m(img.height, img.width, CV_8UC3);
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* src = img.row(y);
    auto* dst = m.ptr<std::uint8_t>(y);
    for (int x = 0; x < img.width; ++x) {
      dst[3 * x + 0] = src[4 * x + 2];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 0];
    }
  }
  return m;
}

std::string driver_line(const GlInfo& info) { return info.renderer + "\n" + info.version + "\n"; }

// Compares a rendered image with a golden (both BGR) and says where and by how much they differ.
::testing::AssertionResult matches_golden(const std::string& name, const cv::Mat& golden,
                                          const cv::Mat& actual, const Tolerance& tol) {
  if (golden.rows != actual.rows || golden.cols != actual.cols)
    return ::testing::AssertionFailure()
           << name << ": golden is " << golden.cols << "x" << golden.rows << ", rendered "
           << actual.cols << "x" << actual.rows;
  int differing = 0, max_abs = 0, max_x = -1, max_y = -1, max_c = 0;
  int x0 = actual.cols, y0 = actual.rows, x1 = -1, y1 = -1;
  double sum_abs = 0.0;
  cv::Mat diff(actual.rows, actual.cols, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < actual.rows; ++y) {
    const auto* g = golden.ptr<std::uint8_t>(y);
    const auto* a = actual.ptr<std::uint8_t>(y);
    auto* d = diff.ptr<std::uint8_t>(y);
    for (int x = 0; x < actual.cols; ++x) {
      int worst = 0, worst_c = 0;
      for (int c = 0; c < 3; ++c) {
        const int e = std::abs(int{g[3 * x + c]} - int{a[3 * x + c]});
        sum_abs += e;
        d[3 * x + c] = static_cast<std::uint8_t>(std::min(255, 8 * e));  // amplified, to see
        if (e > worst) worst = e, worst_c = c;
      }
      if (worst > max_abs) max_abs = worst, max_x = x, max_y = y, max_c = worst_c;
      if (worst > tol.channel_tol) {
        ++differing;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
      }
    }
  }
  const int total = actual.rows * actual.cols;
  const double fraction = static_cast<double>(differing) / total;
  if (fraction <= tol.max_fraction) return ::testing::AssertionSuccess();
  const std::string base = image_dir() + "/golden_" + name;
  cv::imwrite(base + "_rendered.png", actual);
  cv::imwrite(base + "_diff8x.png", diff);
  const char* channel[] = {"B", "G", "R"};
  auto failure = ::testing::AssertionFailure();
  failure << name << ": " << differing << " of " << total << " pixels (" << 100.0 * fraction
          << " %) differ by more than " << tol.channel_tol << " levels (allowed "
          << 100.0 * tol.max_fraction << " %); they lie in x [" << x0 << ", " << x1 << "], y ["
          << y0 << ", " << y1 << "]; mean |difference| " << sum_abs / (3.0 * total)
          << " levels; largest " << max_abs << " at (x " << max_x << ", y " << max_y << ") in "
          << channel[max_c];
  if (max_x >= 0)
    failure << " (golden " << int{golden.ptr<std::uint8_t>(max_y)[3 * max_x + max_c]}
            << ", rendered " << int{actual.ptr<std::uint8_t>(max_y)[3 * max_x + max_c]} << ")";
  failure << ". Wrote " << base << "_rendered.png and " << base << "_diff8x.png.";
  return failure;
}

class GoldenTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = GlContext::create(EglPlatform::automatic).release(); }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  static GlContext* ctx_;
};
GlContext* GoldenTest::ctx_ = nullptr;

// The golden scenes: the real Pioneer model on a grey floor with a wall, a box and a pillar,
// seen by robot 1's camera (at the origin, panned 10 degrees left). Everything but the robot
// model is set here, so the world files can change without touching the goldens.
model::World golden_world() {
  model::World w;
  w.name = "golden";
  Diagnostics d;
  auto robot = io::load_robot_model(
      std::string(FORMSIM_SOURCE_DIR) + "/models/pioneer2dx/pioneer2dx.yaml", d);
  EXPECT_TRUE(robot.has_value()) << d.format_all();
  if (robot) w.robot = *robot;
  w.floor.size_m = {12.0, 8.0};
  w.floor.albedo = {0.55, 0.55, 0.55};
  w.lights.ambient = {{1.0, 1.0, 1.0}, 0.35};
  w.lights.directional = {model::DirectionalLight{}};  // the model's default sun
  model::Obstacle wall;
  wall.box_size_m = {0.2, 5.0, 0.6};
  wall.pose_W = {3.6, 0.0, 0.0};
  wall.albedo = {0.75, 0.72, 0.65};
  model::Obstacle box;
  box.box_size_m = {0.4, 0.4, 0.5};
  box.pose_W = {2.0, 1.0, 0.4};
  box.albedo = {0.7, 0.6, 0.3};
  model::Obstacle pillar;
  pillar.shape = model::ObstacleShape::cylinder;
  pillar.cylinder_radius_m = 0.12;
  pillar.cylinder_height_m = 0.7;
  pillar.pose_W = {2.7, -0.65, 0.0};
  pillar.albedo = {0.35, 0.45, 0.7};
  w.obstacles = {wall, box, pillar};
  return w;
}

SceneState golden_scene() {
  SceneState s;
  s.robots = {{1, planar(0.0, 0.0, 0.0), deg_to_rad(10.0), true},
              {2, planar(1.6, 0.5, 2.0), 0.3, true},
              {3, planar(2.0, -0.3, -1.0), -0.2, true},
              {4, planar(2.9, 0.25, 0.6), 0.0, true}};
  return s;
}

CameraView robot_camera(const model::World& w, const RobotDrawState& r) {
  return camera_view(w.camera, r.X_W_B * Eigen::Translation3d(w.robot.camera_mount_B_m) *
                                   Eigen::AngleAxisd(r.pan_rad, Vec3::UnitZ()));
}

void check_golden(GlContext& ctx, const std::string& name, const model::World& world,
                  const RendererOptions& options) {
  Renderer renderer(ctx, world, options);
  const SceneState scene = golden_scene();
  ImageRgba img;
  renderer.render_camera(scene, robot_camera(world, scene.robots[0]), img);
  ASSERT_EQ(img.width, 160);
  ASSERT_EQ(img.height, 120);
  const cv::Mat actual = to_bgr(img);
  const std::string path = golden_dir() + "/" + name + ".png";
  const std::string driver_file = golden_dir() + "/renderer.txt";
  if (updating()) {
    std::filesystem::create_directories(golden_dir());
    ASSERT_TRUE(cv::imwrite(path, actual)) << path;
    std::ofstream(driver_file) << driver_line(ctx.info());
    std::cout << "wrote " << path << "\n";
  }
  const cv::Mat golden = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(golden.empty()) << "no golden " << path << " (FORMSIM_UPDATE_GOLDEN=1 writes it)";
  std::ifstream f(driver_file);
  std::stringstream recorded;
  recorded << f.rdbuf();
  const bool same_driver = recorded.str() == driver_line(ctx.info());
  EXPECT_TRUE(matches_golden(name, golden, actual, same_driver ? kSameDriver : kOtherDriver))
      << (same_driver ? "same driver as the goldens: exact match expected"
                      : "other driver than the goldens (" + ctx.info().renderer + ", " +
                            ctx.info().version + "): tolerant match");
}

// (a) Three robots in view under the default light (ambient + the model's default sun).
TEST_F(GoldenTest, ThreeRobotsDefaultLight) {
  check_golden(*ctx_, "a_default_light", golden_world(), RendererOptions{});
}

// (b) A single warm point light above the robots, dim ambient, no sun, shadows off.
TEST_F(GoldenTest, PointLightOnly) {
  model::World w = golden_world();
  w.lights.ambient = {{1.0, 1.0, 1.0}, 0.05};
  w.lights.directional.clear();
  w.lights.point = {{{1.3, 0.0, 1.3}, {1.0, 0.85, 0.7}, 1.6, 1.2}};
  RendererOptions opt;
  opt.shadows = false;
  check_golden(*ctx_, "b_point_light", w, opt);
}

// (c) Dim bluish ambient and a strong orange low sun with shadows on.
TEST_F(GoldenTest, DimAmbientColouredSunShadows) {
  model::World w = golden_world();
  w.lights.ambient = {{0.6, 0.7, 1.0}, 0.12};
  w.lights.directional = {{{-0.5, 0.8, -0.6}, {1.0, 0.7, 0.4}, 1.3, true}};
  check_golden(*ctx_, "c_coloured_sun_shadows", w, RendererOptions{});
}

// (d) Markers 1.5x larger, desaturated, hue-shifted and glossy.
TEST_F(GoldenTest, ScaledDesaturatedMarkers) {
  model::World w = golden_world();
  model::MarkerAppearance& m = w.appearance.marker;
  m.hue_offset_deg = 40.0;
  m.saturation = 0.45;
  m.value = 0.8;
  m.scale = 1.5;
  m.specular = 0.5;
  m.shininess = 32.0;
  check_golden(*ctx_, "d_marker_appearance", w, RendererOptions{});
}

// The comparison itself: it passes identical images, and reports a changed patch with its place
// and size (so a failing golden says where to look).
TEST(GoldenCompare, ReportsWhereAndHowMuch) {
  cv::Mat g(120, 160, CV_8UC3, cv::Scalar(100, 110, 120));
  cv::Mat a = g.clone();
  EXPECT_TRUE(matches_golden("same", g, a, kSameDriver));
  a(cv::Rect(10, 20, 30, 10)).setTo(cv::Scalar(100, 110, 150));  // 300 px, R +30
  a.at<cv::Vec3b>(5, 150) = cv::Vec3b(102, 110, 120);            // 1 px, B +2: within 3
  const auto same = matches_golden("patch", g, a, kSameDriver);
  EXPECT_FALSE(same);
  const std::string msg = same.message();
  EXPECT_NE(msg.find("301 of 19200 pixels"), std::string::npos) << msg;
  EXPECT_NE(msg.find("x [10, 150], y [5, 29]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("largest 30 at (x 10, y 20) in R (golden 120, rendered 150)"),
            std::string::npos)
      << msg;
  const auto other = matches_golden("patch", g, a, kOtherDriver);  // 300 px = 1.6 % < 2 %
  EXPECT_TRUE(other) << other.message();
  a(cv::Rect(60, 60, 40, 20)).setTo(cv::Scalar(0, 0, 0));  // +800 px: 5.7 %
  EXPECT_FALSE(matches_golden("bigger", g, a, kOtherDriver));
}

// ---------------------------------------------------------------------------------------------
// Properties that do not depend on the goldens. Linear output, checker off, so a floor pixel is
// exactly albedo * irradiance (rounded to 8 bits).

constexpr double kFloorAlbedo = 0.5;

model::World lit_floor_world() {
  model::World w;
  w.floor.size_m = {20.0, 20.0};
  w.floor.albedo = Vec3::Constant(kFloorAlbedo);
  w.lights.ambient = {{1.0, 1.0, 1.0}, 0.0};
  w.lights.directional.clear();
  return w;
}

RendererOptions no_checker() {
  RendererOptions o;
  o.floor_checker_m = 0.0;
  return o;
}

// The camera of a robot at the origin facing +x (camera at the mount, 0.36 m up).
CameraView floor_camera(const model::World& w) {
  return camera_view(w.camera, planar(0.0, 0.0, 0.0) * Eigen::Translation3d(Vec3(0.13, 0, 0.36)));
}

// Where the ray through the centre of pixel (x, y) meets the floor z = 0.
Vec3 floor_point(const CameraView& v, int x, int y) {
  const Intrinsics k = intrinsics_of(v);
  const Vec3 d_C(1.0, -(x + 0.5 - k.cx_px) / k.fx_px, -(y + 0.5 - k.cy_px) / k.fy_px);
  const Vec3 o = v.X_W_C.translation();
  const Vec3 d = v.X_W_C.linear() * d_C;
  return o + d * (-o.z() / d.z());
}

struct Patch {
  int x0, y0, x1, y1;  // inclusive
};

Vec3 patch_mean(const ImageRgba& img, const Patch& p) {
  Vec3 s = Vec3::Zero();
  int n = 0;
  for (int y = p.y0; y <= p.y1; ++y)
    for (int x = p.x0; x <= p.x1; ++x, ++n)
      for (int c = 0; c < 3; ++c) s[c] += img.row(y)[4 * x + c];
  return s / n;
}

// The irradiance a point light gives a floor point (normal +z), per the renderer's contract.
Vec3 point_irradiance(const model::PointLight& l, const Vec3& p_W) {
  const Vec3 d = l.position_W - p_W;
  const double cos_in = std::max(0.0, d.z() / d.norm());
  return l.color * l.intensity * cos_in / (1.0 + d.squaredNorm() / (l.falloff_m * l.falloff_m));
}

// Every pixel of the patch is albedo * expected irradiance to within rounding (+1 %), per
// channel; returns the patch's mean expected value (8-bit levels).
Vec3 expect_floor_patch(const ImageRgba& img, const CameraView& view, const Patch& p,
                        const std::function<Vec3(const Vec3&)>& irradiance, const char* what) {
  Vec3 sum = Vec3::Zero();
  int n = 0, bad = 0;
  for (int y = p.y0; y <= p.y1; ++y)
    for (int x = p.x0; x <= p.x1; ++x, ++n) {
      const Vec3 e = 255.0 * kFloorAlbedo * irradiance(floor_point(view, x, y));
      sum += e;
      for (int c = 0; c < 3; ++c) {
        const double got = img.row(y)[4 * x + c];
        if (std::abs(got - e[c]) > 0.75 + 0.01 * e[c] && bad++ < 5)
          ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") channel " << c << " is "
                        << got << ", expected " << e[c];
      }
    }
  EXPECT_EQ(bad, 0) << what << ": pixels off the lighting law";
  return sum / n;
}

constexpr Patch kNearFloor{70, 96, 90, 110};  // the floor about 1.3 to 1.7 m ahead

TEST_F(GoldenTest, PointLightColourIntensityAndDoubling) {
  model::World w = lit_floor_world();
  const model::PointLight light{{1.5, 0.3, 1.2}, {1.0, 0.6, 0.3}, 1.4, 1.5};
  auto render_with = [&](double intensity) {
    w.lights.point = {light};
    w.lights.point[0].intensity = intensity;
    Renderer r(*ctx_, w, no_checker());
    ImageRgba img;
    r.render_camera({}, floor_camera(w), img);
    return img;
  };
  const CameraView view = floor_camera(w);
  const ImageRgba one = render_with(light.intensity), two = render_with(2.0 * light.intensity);
  model::PointLight doubled = light;
  doubled.intensity *= 2.0;
  const Vec3 e1 = expect_floor_patch(
      one, view, kNearFloor, [&](const Vec3& p) { return point_irradiance(light, p); }, "x1");
  expect_floor_patch(
      two, view, kNearFloor, [&](const Vec3& p) { return point_irradiance(doubled, p); }, "x2");
  EXPECT_GT(e1.z(), 25.0);         // the test is meaningful: well above rounding in every channel
  EXPECT_LT(2.0 * e1.x(), 250.0);  // and the doubled one does not clip
  const Vec3 m1 = patch_mean(one, kNearFloor), m2 = patch_mean(two, kNearFloor);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m2[c] / m1[c], 2.0, 0.06) << "channel " << c;
}

// Directly above a floor point at heights h the light gives I / (1 + (h / falloff)^2): the
// measured ratios follow that law within 3 % (and not, say, 1 / h^2).
TEST_F(GoldenTest, PointLightFallsOffWithDistance) {
  model::World w = lit_floor_world();
  const CameraView view = floor_camera(w);
  const Patch centre{78, 102, 82, 106};
  const Vec3 p = floor_point(view, 80, 104);
  const double falloff = 1.2, intensity = 2.4;
  std::vector<double> measured, expected;
  for (const double h : {1.0, 2.0, 3.5}) {
    const model::PointLight l{p + Vec3(0, 0, h), {1, 1, 1}, intensity, falloff};
    w.lights.point = {l};
    Renderer r(*ctx_, w, no_checker());
    ImageRgba img;
    r.render_camera({}, view, img);
    const Vec3 e = expect_floor_patch(
        img, view, centre, [&](const Vec3& q) { return point_irradiance(l, q); }, "height");
    measured.push_back(patch_mean(img, centre).x());
    expected.push_back(255.0 * kFloorAlbedo * intensity / (1.0 + h * h / (falloff * falloff)));
    EXPECT_NEAR(measured.back(), expected.back(), 0.03 * expected.back() + 0.5) << h;
    EXPECT_NEAR(e.x(), expected.back(), 0.01 * expected.back()) << h;
  }
  EXPECT_NEAR(measured[1] / measured[0], expected[1] / expected[0], 0.03);
  EXPECT_NEAR(measured[2] / measured[0], expected[2] / expected[0], 0.03);
  EXPECT_GT(measured[2] / measured[0], 2.0 / 3.5 / 3.5);  // not inverse-square
}

// Eight point lights of intensity I / 8 light like one of intensity I (every array slot works),
// and more than kMaxPointLights are refused.
TEST_F(GoldenTest, EightPointLightsAddUp) {
  model::World w = lit_floor_world();
  const model::PointLight l{{1.5, -0.2, 1.0}, {0.8, 1.0, 0.9}, 1.6, 1.5};
  w.lights.point = {l};
  ImageRgba one, eight;
  Renderer(*ctx_, w, no_checker()).render_camera({}, floor_camera(w), one);
  model::PointLight part = l;
  part.intensity /= 8.0;
  w.lights.point.assign(static_cast<std::size_t>(Renderer::kMaxPointLights), part);
  Renderer(*ctx_, w, no_checker()).render_camera({}, floor_camera(w), eight);
  int worst = 0;
  for (std::size_t i = 0; i < one.pixels.size(); ++i)
    worst = std::max(worst, std::abs(int{one.pixels[i]} - int{eight.pixels[i]}));
  EXPECT_LE(worst, 1);
  EXPECT_GT(patch_mean(one, kNearFloor).x(), 40.0);
  w.lights.point.push_back(part);
  EXPECT_THROW(Renderer(*ctx_, w, no_checker()), Error);
}

// A point light of zero intensity adds exactly nothing: the per-fragment path leaves the rest
// of the shading as it is.
TEST_F(GoldenTest, ZeroPointLightChangesNothing) {
  model::World w = golden_world();
  ImageRgba without, with;
  const SceneState scene = golden_scene();
  const CameraView view = robot_camera(w, scene.robots[0]);
  Renderer(*ctx_, w).render_camera(scene, view, without);
  w.lights.point = {{{1.0, 0.0, 1.0}, {1, 1, 1}, 0.0, 1.0}};
  Renderer(*ctx_, w).render_camera(scene, view, with);
  int worst = 0;
  for (std::size_t i = 0; i < with.pixels.size(); ++i)
    worst = std::max(worst, std::abs(int{with.pixels[i]} - int{without.pixels[i]}));
  EXPECT_LE(worst, 1);
}

// A box under a sun travelling toward -y and down: the floor patch in its shadow is lit by the
// ambient light alone (so it takes the ambient colour), a patch past it by ambient + sun; each
// channel as colour * intensity says. With shadows off, the shadow patch is as bright as lit.
TEST_F(GoldenTest, AmbientTintsShadowAndSunColourReachesTheFloor) {
  model::World w = lit_floor_world();
  const Vec3 ambient_color(0.9, 0.6, 0.3);
  const double ambient_i = 0.5;
  w.lights.ambient = {ambient_color, ambient_i};
  const model::DirectionalLight sun{{0.0, -1.0, -1.0}, {1.0, 0.85, 0.6}, 0.9, true};
  w.lights.directional = {sun};
  model::Obstacle box;
  box.box_size_m = {0.4, 0.3, 0.8};
  box.pose_W = {1.4, 0.5, 0.0};  // x [1.2, 1.6], y [0.35, 0.65]: shadow y [-0.45, 0.65]
  w.obstacles = {box};
  const CameraView view = floor_camera(w);
  auto in_shadow = [](const Vec3& p) {
    return p.x() > 1.25 && p.x() < 1.55 && p.y() > -0.35 && p.y() < 0.3;
  };
  auto lit = [](const Vec3& p) { return p.x() > 1.8 || p.x() < 1.0; };
  // Pick the patches from the floor points of the pixels.
  Patch shadow_patch{-1, -1, -1, -1}, lit_patch{-1, -1, -1, -1};
  for (int y = 119; y >= 60 && shadow_patch.x0 < 0; --y)
    if (in_shadow(floor_point(view, 76, y)) && in_shadow(floor_point(view, 84, y - 4)))
      shadow_patch = {76, y - 4, 84, y};
  for (int y = 70; y < 120 && lit_patch.x0 < 0; ++y)
    if (lit(floor_point(view, 76, y)) && lit(floor_point(view, 84, y + 4)) &&
        floor_point(view, 76, y).x() > 1.8)
      lit_patch = {76, y, 84, y + 4};
  ASSERT_GE(shadow_patch.x0, 0);
  ASSERT_GE(lit_patch.x0, 0);

  const Vec3 to_sun = -sun.direction_W.normalized();
  const Vec3 ambient = ambient_color * ambient_i;
  const Vec3 lit_irradiance = ambient + sun.color * sun.intensity * to_sun.z();
  ImageRgba on, off;
  Renderer(*ctx_, w, no_checker()).render_camera({}, view, on);
  RendererOptions no_shadows = no_checker();
  no_shadows.shadows = false;
  Renderer(*ctx_, w, no_shadows).render_camera({}, view, off);

  const Vec3 s = expect_floor_patch(
      on, view, shadow_patch, [&](const Vec3&) { return ambient; }, "shadow, ambient only");
  expect_floor_patch(
      on, view, lit_patch, [&](const Vec3&) { return lit_irradiance; }, "lit");
  expect_floor_patch(
      off, view, shadow_patch, [&](const Vec3&) { return lit_irradiance; }, "shadows off");
  // The tint: the shadowed floor's channels stand as the ambient colour's.
  const Vec3 m = patch_mean(on, shadow_patch);
  EXPECT_NEAR(m.y() / m.x(), ambient_color.y() / ambient_color.x(), 0.03);
  EXPECT_NEAR(m.z() / m.x(), ambient_color.z() / ambient_color.x(), 0.03);
  EXPECT_GT(s.z(), 15.0);
  // Shadows on darken it by the sun's share, which off does not.
  const Vec3 m_off = patch_mean(off, shadow_patch);
  for (int c = 0; c < 3; ++c)
    EXPECT_LT(m[c],
              m_off[c] - 0.8 * 255.0 * kFloorAlbedo * sun.color[c] * sun.intensity * to_sun.z())
        << c;
}

// ---------------------------------------------------------------------------------------------
// Markers: a 10 cm camera-facing square whose centre is the robot's marker centre, 1 m ahead,
// lit head-on by white light (the hue of the image is the hue of the albedo).

constexpr double kMarkerZ = 0.44, kMarkerSide = 0.10;

model::World marker_world() {
  model::World w;
  w.floor.size_m = {20.0, 20.0};
  w.lights.ambient = {{1, 1, 1}, 0.3};
  w.lights.directional = {{{1.0, 0.0, -0.2}, {1, 1, 1}, 0.6, false}};
  w.robot.visual.parts = {
      testing::facing_square("marker", model::PartRole::marker, 0.0, kMarkerZ, kMarkerSide)};
  w.robot.marker_center_B_m = {0.0, 0.0, kMarkerZ};
  return w;
}

const CameraView& marker_camera() {
  static const CameraView v = [] {
    CameraView c;
    c.X_W_C = planar(0.0, 0.0, 0.0, kMarkerZ);
    return c;
  }();
  return v;
}

ImageRgba render_marker(GlContext& ctx, const model::World& w, int id,
                        const CameraView& view = marker_camera(),
                        const Isometry3& X_W_B = planar(1.0, 0.0, 0.0)) {
  Renderer r(ctx, w);
  SceneState s;
  s.robots = {{id, X_W_B, 0.0, true}};
  ImageRgba img;
  r.render_camera(s, view, img);
  return img;
}

struct Hsv {
  double hue_deg, saturation, value;
};

Hsv centre_hsv(const ImageRgba& img) {
  const Vec3 m = patch_mean(img, {76, 56, 83, 63});
  const double mx = m.maxCoeff(), mn = m.minCoeff();
  return {testing::hue_deg(m.x(), m.y(), m.z()), mx > 0 ? (mx - mn) / mx : 0.0, mx / 255.0};
}

double hue_diff_deg(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d < -180.0) d += 360.0;
  return d;
}

TEST_F(GoldenTest, HueOffsetMovesTheMeasuredHue) {
  model::World w = marker_world();
  for (const int id : {1, 3, 6}) {
    const Hsv base = centre_hsv(render_marker(*ctx_, w, id));
    EXPECT_NEAR(hue_diff_deg(base.hue_deg, model::marker_hue_deg(id)), 0.0, 3.0) << id;
    for (const double offset : {25.0, -40.0}) {
      w.appearance.marker.hue_offset_deg = offset;
      const Hsv moved = centre_hsv(render_marker(*ctx_, w, id));
      w.appearance.marker.hue_offset_deg = 0.0;
      EXPECT_NEAR(hue_diff_deg(moved.hue_deg, base.hue_deg), offset, 3.0)
          << "id " << id << " offset " << offset;
    }
  }
}

TEST_F(GoldenTest, SaturationScalesTheMeasuredSaturation) {
  model::World w = marker_world();
  const Hsv full = centre_hsv(render_marker(*ctx_, w, 2));
  w.appearance.marker.saturation = 0.5;
  const Hsv half = centre_hsv(render_marker(*ctx_, w, 2));
  EXPECT_GT(full.saturation, 0.95);
  EXPECT_NEAR(half.saturation, 0.5 * full.saturation, 0.05);
  EXPECT_NEAR(hue_diff_deg(half.hue_deg, full.hue_deg), 0.0, 3.0);
  // value scales the brightness.
  w.appearance.marker.saturation = 1.0;
  w.appearance.marker.value = 0.45;
  EXPECT_NEAR(centre_hsv(render_marker(*ctx_, w, 2)).value, 0.5 * full.value, 0.02);
}

// The specular override: a light reflected straight back at the camera adds a white highlight
// of strength * radiance to the (otherwise matt) square.
TEST_F(GoldenTest, MarkerSpecularOverride) {
  model::World w = marker_world();
  w.lights.directional = {{{1.0, 0.0, 0.0}, {1, 1, 1}, 0.4, false}};  // toward the square
  const Vec3 matt = patch_mean(render_marker(*ctx_, w, 4), {76, 56, 83, 63});
  w.appearance.marker.specular = 0.3;
  w.appearance.marker.shininess = 50.0;
  const Vec3 glossy = patch_mean(render_marker(*ctx_, w, 4), {76, 56, 83, 63});
  // n.h = 1 on the axis; 50-power falls off within the patch only a little.
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(glossy[c] - matt[c], 0.8 * 255.0 * 0.3 * 0.4) << c;
    EXPECT_LT(glossy[c] - matt[c], 1.02 * 255.0 * 0.3 * 0.4) << c;
  }
}

int count_marker_pixels(const ImageRgba& img, double hue_deg) {
  return testing::select(img,
                         [hue_deg](int r, int g, int b) {
                           return testing::saturated(r, g, b) &&
                                  std::abs(hue_diff_deg(testing::hue_deg(r, g, b), hue_deg)) < 8.0;
                         })
      .count;
}

TEST_F(GoldenTest, MarkerScaleGrowsTheBlobAboutItsCentre) {
  model::World w = marker_world();
  const ImageRgba small = render_marker(*ctx_, w, 3);
  w.appearance.marker.scale = 1.5;
  const ImageRgba large = render_marker(*ctx_, w, 3);
  auto keep = [](int r, int g, int b) {
    return testing::saturated(r, g, b) &&
           std::abs(hue_diff_deg(testing::hue_deg(r, g, b), model::marker_hue_deg(3))) < 8.0;
  };
  const auto s = testing::select(small, keep), l = testing::select(large, keep);
  ASSERT_GT(s.count, 200);
  EXPECT_NEAR(static_cast<double>(l.count) / s.count, 2.25, 0.15 * 2.25);
  EXPECT_NEAR(l.centroid.x(), s.centroid.x(), 0.5);  // about the centre: it stays put
  EXPECT_NEAR(l.centroid.y(), s.centroid.y(), 0.5);

  // The real Pioneer's marker cylinder, seen from the side at its own height.
  model::World real = golden_world();
  real.obstacles.clear();
  const Vec3 c = real.robot.marker_center_B_m;
  ASSERT_GT(real.robot.marker_height_m, 0.0);
  CameraView side;
  side.X_W_C = planar(0.0, 0.0, 0.0, c.z());
  // Robot yawed 90 degrees, its marker axis 0.8 m ahead of the camera.
  const Isometry3 X_W_B = planar(0.8 + c.y(), -c.x(), kPi / 2.0);
  const double hue = model::marker_hue_deg(5);
  const int a1 = count_marker_pixels(render_marker(*ctx_, real, 5, side, X_W_B), hue);
  real.appearance.marker.scale = 1.5;
  const int a15 = count_marker_pixels(render_marker(*ctx_, real, 5, side, X_W_B), hue);
  ASSERT_GT(a1, 150);
  EXPECT_NEAR(static_cast<double>(a15) / a1, 2.25, 0.15 * 2.25);
}

// ---------------------------------------------------------------------------------------------
// Intrinsics: CameraView::intrinsics drives the projection and the per-view culling.

TEST_F(GoldenTest, OffCentrePrincipalPointShiftsTheImage) {
  const model::World w = marker_world();
  const Vec3 p_C(1.3, 0.12, -0.05);  // the marker centre, in C
  const Vec3 p_W = marker_camera().X_W_C * p_C;
  const Isometry3 X_W_B = planar(p_W.x(), p_W.y(), 0.0, p_W.z() - kMarkerZ);
  auto centroid = [&](const CameraView& v) {
    const auto s = testing::select(render_marker(*ctx_, w, 2, v, X_W_B), [](int r, int g, int b) {
      return testing::saturated(r, g, b) &&
             std::abs(hue_diff_deg(testing::hue_deg(r, g, b), model::marker_hue_deg(2))) < 8.0;
    });
    EXPECT_GT(s.count, 100);
    return s.centroid;
  };
  const CameraView centred = marker_camera();
  const Vec2 c0 = centroid(centred);
  EXPECT_NEAR((c0 - project_C(intrinsics_of(centred), p_C)).norm(), 0.0, 0.5);

  CameraView shifted = centred;
  Intrinsics k = intrinsics_of(centred);
  const Vec2 offset(9.5, -6.25);
  k.cx_px += offset.x();
  k.cy_px += offset.y();
  shifted.intrinsics = k;
  const Vec2 c1 = centroid(shifted);
  EXPECT_NEAR(c1.x() - c0.x(), offset.x(), 0.5);
  EXPECT_NEAR(c1.y() - c0.y(), offset.y(), 0.5);

  // fx != fy as well, through camera_view() of a CameraSpec with overrides.
  model::CameraSpec spec;
  spec.fx_px = 190.0;
  spec.fy_px = 160.0;
  spec.principal_point_px = Vec2(75.0, 66.0);
  const CameraView from_spec = camera_view(spec, centred.X_W_C);
  ASSERT_TRUE(from_spec.intrinsics.has_value());
  EXPECT_EQ(from_spec.intrinsics->fx_px, 190.0);
  EXPECT_EQ(from_spec.intrinsics->cy_px, 66.0);
  EXPECT_EQ(from_spec.width_px, spec.width_px);
  EXPECT_EQ(from_spec.far_m, spec.far_m);
  const Vec2 c2 = centroid(from_spec);
  const Vec2 e2 = project_C(spec.intrinsics(), p_C);
  EXPECT_NEAR(c2.x(), e2.x(), 0.5);
  EXPECT_NEAR(c2.y(), e2.y(), 0.5);
}

// With the principal point near the left border the image reaches far to the right: a robot
// there (outside the field of view a centred camera would have) is drawn, so culling uses the
// view's intrinsics; one left of the narrowed left border is not.
TEST_F(GoldenTest, CullingFollowsTheIntrinsics) {
  model::World w = marker_world();
  w.floor.size_m = {0.01, 0.01};
  CameraView v = marker_camera();
  Intrinsics k = intrinsics_of(v);
  k.cx_px = 20.0;
  v.intrinsics = k;
  const double depth = 2.0;
  auto pixels_at = [&](const Vec3& p_C) {
    const Vec3 p_W = v.X_W_C * p_C;
    return count_marker_pixels(
        render_marker(*ctx_, w, 1, v, planar(p_W.x(), p_W.y(), 0.0, p_W.z() - kMarkerZ)),
        model::marker_hue_deg(1));
  };
  const double side_px = k.fx_px * kMarkerSide / depth;
  // y/x = -0.7: 35 degrees right, past a centred camera's 24.4 degree half-angle (plus the
  // bounding sphere), at u = 20 + 0.7 fx, inside this image.
  const Vec3 right(depth, -0.7 * depth, 0.0);
  EXPECT_LT(project_C(k, right).x(), 150.0);
  EXPECT_NEAR(pixels_at(right), side_px * side_px, 2.0 * side_px + 2.0);
  // Straddling the left border (u = 0 at y/x = cx / fx): half of it shows.
  const Vec3 left_border(depth, depth * k.cx_px / k.fx_px, 0.0);
  EXPECT_NEAR(pixels_at(left_border), side_px * side_px / 2.0, side_px + 2.0);
  // Well past it: nothing.
  EXPECT_EQ(pixels_at(Vec3(depth, 0.4 * depth, 0.0)), 0);
}

}  // namespace
}  // namespace formsim::render
