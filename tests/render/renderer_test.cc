// Pixels from the real renderer on EGL (llvmpipe here). Label: gl.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "model/marker_color.h"
#include "render/projection.h"
#include "render/shader_sources.h"
#include "test_support.h"

namespace formsim::render {
namespace {

using testing::PixelStats;
using testing::planar;

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = GlContext::create(EglPlatform::surfaceless).release(); }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  // Saves an image under $FORMSIM_TEST_IMAGES (if set) for a person to look at.
  static void dump(const ImageRgba& img, const std::string& name) {
    if (const char* dir = std::getenv("FORMSIM_TEST_IMAGES"))
      testing::write_ppm(img, std::string(dir) + "/" + name + ".ppm");
  }
  static GlContext* ctx_;
};
GlContext* RendererTest::ctx_ = nullptr;

constexpr double kMarkerZ = 0.44, kMarkerSide = 0.10;

// A robot whose whole visual is a 10 cm marker square at B's origin, facing -x_B.
model::World marker_square_world() {
  model::World w = testing::basic_world();
  w.robot.visual.parts = {
      testing::facing_square("marker", model::PartRole::marker, 0.0, kMarkerZ, kMarkerSide)};
  return w;
}

CameraView camera_at(const Isometry3& X_W_C) {
  CameraView v;
  v.X_W_C = X_W_C;
  return v;
}

bool is_marker_of(int id, int r, int g, int b) {
  if (!testing::saturated(r, g, b)) return false;
  const double d = std::abs(testing::hue_deg(r, g, b) - model::marker_hue_deg(id));
  return std::min(d, 360.0 - d) < 6.0;
}

PixelStats marker_pixels(const ImageRgba& img, int id) {
  return testing::select(img, [id](int r, int g, int b) { return is_marker_of(id, r, g, b); });
}

TEST(ShaderSources, AreEmbedded) {
  for (const char* name : {"scene.vert", "scene.frag", "shadow.vert", "shadow.frag"}) {
    EXPECT_NE(shader_source(name).find("#version 330 core"), std::string_view::npos) << name;
  }
  EXPECT_TRUE(shader_source("missing.frag").empty());
}

// The marker is a camera-facing square: a plane parallel to the image plane projects to a
// similar (scaled, undistorted) square, so the centroid of its silhouette is exactly the
// projection of its centre, and the pixel-centre centroid of the rasterised square is within
// half a pixel of it. The robot is yawed like the camera in every case so the square stays
// fronto-parallel; positions cover centre, left, right, above and below the optical axis.
TEST_F(RendererTest, MarkerCentroidMatchesProjectC) {
  const model::World world = marker_square_world();
  Renderer renderer(*ctx_, world);
  struct Case {
    const char* name;
    double cam_z, cam_yaw_deg;
    Vec3 p_C;  // where the marker centre should be, in C
  };
  const Case cases[] = {
      {"centre", kMarkerZ, 0.0, {1.0, 0.0, 0.0}}, {"centre-low", 0.36, 0.0, {1.2, 0.0, 0.08}},
      {"left", 0.36, 0.0, {1.5, 0.45, 0.08}},     {"right", 0.36, 0.0, {1.5, -0.5, 0.08}},
      {"up", 0.20, 0.0, {1.3, 0.1, 0.24}},        {"down", 0.60, 0.0, {0.9, -0.15, -0.16}},
      {"yawed", 0.36, 25.0, {1.1, 0.2, 0.08}},    {"far", 0.36, -40.0, {3.5, 0.6, 0.08}},
  };
  for (const Case& c : cases) {
    const Isometry3 X_W_C = planar(0.3, -0.2, deg_to_rad(c.cam_yaw_deg), c.cam_z);
    // Robot frame: same yaw as the camera; marker centre at (0, 0, kMarkerZ) in B.
    const Vec3 centre_W = X_W_C * c.p_C;
    const Isometry3 X_W_B =
        planar(centre_W.x(), centre_W.y(), deg_to_rad(c.cam_yaw_deg), centre_W.z() - kMarkerZ);
    SceneState scene;
    scene.robots = {{3, X_W_B, 0.0, true}};
    const CameraView view = camera_at(X_W_C);
    ImageRgba img;
    renderer.render_camera(scene, view, img);
    dump(img, std::string("marker_") + c.name);
    const Intrinsics k = intrinsics_of(view);
    const Vec2 expect = project_C(k, c.p_C);
    const PixelStats s = marker_pixels(img, 3);
    const double side_px = k.fx_px * kMarkerSide / c.p_C.x();
    ASSERT_GT(s.count, 0) << c.name;
    EXPECT_NEAR(s.centroid.x(), expect.x(), 0.5) << c.name;
    EXPECT_NEAR(s.centroid.y(), expect.y(), 0.5) << c.name;
    EXPECT_NEAR(s.count, side_px * side_px, 2.0 * side_px + 2.0) << c.name;
  }
}

// Robots are culled per view by a bounding sphere; one straddling the image border is still
// drawn (half of the marker square shows).
TEST_F(RendererTest, RobotsOnTheImageBorderAreDrawn) {
  model::World world = marker_square_world();
  world.floor.size_m = {0.01, 0.01};  // markers below floor level must not hide under it
  Renderer renderer(*ctx_, world);
  const CameraView view = camera_at(planar(0.0, 0.0, 0.0, 0.36));
  const Intrinsics k = intrinsics_of(view);
  for (const double depth : {0.6, 2.0, 8.0}) {
    const double half_w = depth * k.cx_px / k.fx_px, half_h = depth * k.cy_px / k.fy_px;
    const Vec3 borders[] = {
        {depth, half_w, 0.0}, {depth, -half_w, 0.0}, {depth, 0.0, half_h}, {depth, 0.0, -half_h}};
    for (const Vec3& p_C : borders) {
      SceneState scene;
      const Vec3 p_W = view.X_W_C * p_C;
      scene.robots = {{2, planar(p_W.x(), p_W.y(), 0.0, p_W.z() - kMarkerZ), 0.0, true}};
      ImageRgba img;
      renderer.render_camera(scene, view, img);
      const double side_px = k.fx_px * kMarkerSide / depth;
      EXPECT_NEAR(marker_pixels(img, 2).count, side_px * side_px / 2.0, side_px + 2.0)
          << depth << " " << p_C.transpose();
    }
  }
}

// A robot with a far body is drawn with it where its bounding sphere is under far_visual_below_px
// in radius in the image, and in full nearer; its marker is drawn from the full mesh at both
// distances, and a robot nearer than that is drawn exactly as without a far body. The test's far
// body is green and its body red, so the pixels tell which was drawn.
TEST_F(RendererTest, AFarRobotIsDrawnWithItsFarBody) {
  model::World full = testing::basic_world();
  full.robot.visual.parts = {
      testing::box_part("body", model::PartRole::body, {-0.2, -0.2, 0.0}, {0.2, 0.2, 0.3},
                        {0.8, 0.05, 0.05}),
      testing::facing_square("marker", model::PartRole::marker, -0.05, kMarkerZ, kMarkerSide)};
  model::World with_far = full;
  with_far.robot.far_visual.parts = {testing::box_part(
      "body", model::PartRole::body, {-0.2, -0.2, 0.0}, {0.2, 0.2, 0.3}, {0.05, 0.8, 0.05})};
  with_far.robot.far_visual_below_px = 8.0;
  Renderer plain(*ctx_, full), lod(*ctx_, with_far);
  const CameraView view = camera_at(planar(0.0, 0.0, 0.0, 0.36));
  const Intrinsics k = intrinsics_of(view);
  auto red = [](int r, int g, int b) { return r > 2 * g + 20 && r > 2 * b + 20; };
  auto green = [](int r, int g, int b) {
    const double d = std::abs(testing::hue_deg(r, g, b) - 120.0);
    return testing::saturated(r, g, b) && d < 15.0;
  };
  // A robot whose marker hue is far from the far body's green.
  int id = 1;
  for (int i = 1; i <= 10; ++i)
    if (std::abs(model::marker_hue_deg(i) - 120.0) > std::abs(model::marker_hue_deg(id) - 120.0))
      id = i;
  // The robot's bounding sphere: radius (0.2 sqrt 2 about z, 0.24 m of half height) + 1 cm.
  const double radius_m = std::hypot(0.2 * std::sqrt(2.0), 0.24) + 0.01;
  const double far_from_m = std::max(k.fx_px, k.fy_px) * radius_m / 8.0;
  for (const double depth :
       {0.5 * far_from_m, 0.9 * far_from_m, 1.1 * far_from_m, 2.0 * far_from_m}) {
    SceneState scene;
    scene.robots = {{id, planar(depth, 0.0, 0.0), 0.0, true}};
    ImageRgba a, b;
    plain.render_camera(scene, view, a);
    lod.render_camera(scene, view, b);
    const bool far = depth > far_from_m;
    EXPECT_GT(testing::select(a, red).count, 0) << depth;
    EXPECT_EQ(testing::select(b, red).count > 0, !far) << depth;
    EXPECT_EQ(testing::select(b, green).count > 0, far) << depth;
    EXPECT_GT(marker_pixels(b, id).count, 0) << depth;
    EXPECT_EQ(marker_pixels(b, id).count, marker_pixels(a, id).count) << depth;
    if (!far) {
      EXPECT_EQ(a.pixels, b.pixels) << depth;
    }
  }
}

// The marker part takes the id colour, whatever the mesh's albedo.
TEST_F(RendererTest, MarkerAlbedoIsTheIdColour) {
  const model::World world = marker_square_world();
  Renderer renderer(*ctx_, world);
  const Isometry3 X_W_C = planar(0.0, 0.0, 0.0, kMarkerZ);
  for (int id = 1; id <= 10; ++id) {
    SceneState scene;
    scene.robots = {{id, planar(1.0, 0.0, 0.0), 0.0, true}};
    ImageRgba img;
    renderer.render_camera(scene, camera_at(X_W_C), img);
    const std::uint8_t* p = img.row(60) + 4 * 80;
    const Vec3 albedo = model::marker_albedo(id);
    const double expect_hue = testing::hue_deg(albedo.x(), albedo.y(), albedo.z());
    const double d = std::abs(testing::hue_deg(p[0], p[1], p[2]) - expect_hue);
    EXPECT_LT(std::min(d, 360.0 - d), 3.0) << "id " << id;
    EXPECT_TRUE(testing::saturated(p[0], p[1], p[2])) << "id " << id;
  }
}

// Two bands: the half above the marker centre takes the upper hue, the half below the lower one,
// and they meet on the centre's image row (the camera at the centre's height: row 60).
TEST_F(RendererTest, TwoBandMarkerPaintsItsHalvesAtTheCentre) {
  model::World world = marker_square_world();
  world.robot.marker_center_B_m = Vec3(0.0, 0.0, kMarkerZ);
  world.appearance.marker.bands = 2;
  Renderer renderer(*ctx_, world);
  const Isometry3 X_W_C = planar(0.0, 0.0, 0.0, kMarkerZ);
  for (int id = 1; id <= 110; id += 13) {
    SceneState scene;
    scene.robots = {{id, planar(1.0, 0.0, 0.0), 0.0, true}};
    ImageRgba img;
    renderer.render_camera(scene, camera_at(X_W_C), img);
    const ColorTarget t = model::marker_target(world.appearance.marker, id);
    const auto hue_at = [&](int row) {
      const std::uint8_t* p = img.row(row) + 4 * 80;
      EXPECT_TRUE(testing::saturated(p[0], p[1], p[2])) << "id " << id << " row " << row;
      return testing::hue_deg(p[0], p[1], p[2]);
    };
    const auto near = [](double a, double b) {
      const double d = std::abs(a - b);
      return std::min(d, 360.0 - d) < 3.0;
    };
    EXPECT_TRUE(near(hue_at(52), t.hue_deg)) << "id " << id;
    EXPECT_TRUE(near(hue_at(59), t.hue_deg)) << "id " << id;
    EXPECT_TRUE(near(hue_at(60), *t.lower_hue_deg)) << "id " << id;
    EXPECT_TRUE(near(hue_at(67), *t.lower_hue_deg)) << "id " << id;
  }
}

// X_W_C = X_W_B * T(camera_mount) * Rz(pan), as sim::PhysicsWorld::X_W_C: a target at bearing
// +30 degrees from the camera is centred when the camera pans to +30 degrees.
TEST_F(RendererTest, PanCentresTargetAtItsBearing) {
  const model::World world = marker_square_world();
  Renderer renderer(*ctx_, world);
  const Vec3 mount = world.robot.camera_mount_B_m;
  const Isometry3 X_W_A = planar(1.0, 2.0, deg_to_rad(70.0));
  const double bearing = deg_to_rad(30.0), range = 1.2;
  // Target marker centre at the camera's height + 8 cm, facing the camera.
  const Vec3 target_B_A = mount + Vec3(range * std::cos(bearing), range * std::sin(bearing), 0.08);
  const Vec3 target_W = X_W_A * target_B_A;
  const Isometry3 X_W_T =
      planar(target_W.x(), target_W.y(), deg_to_rad(70.0) + bearing, target_W.z() - kMarkerZ);
  SceneState scene;
  scene.robots = {{1, X_W_A, 0.0, true}, {2, X_W_T, 0.0, true}};
  for (const double pan_deg : {30.0, 15.0, 0.0}) {
    const double pan = deg_to_rad(pan_deg);
    scene.robots[0].pan_rad = pan;
    const Isometry3 X_W_C =
        X_W_A * Eigen::Translation3d(mount) * Eigen::AngleAxisd(pan, Vec3::UnitZ());
    const CameraView view = camera_at(X_W_C);
    ImageRgba img;
    renderer.render_camera(scene, view, img);
    dump(img, "pan_" + std::to_string(static_cast<int>(pan_deg)));
    const PixelStats s = marker_pixels(img, 2);
    const Vec2 expect = project_C(intrinsics_of(view), X_W_C.inverse() * target_W);
    if (pan_deg == 0.0) {
      EXPECT_EQ(s.count, 0) << "30 degrees is outside a 48.8 degree field of view";
      continue;
    }
    ASSERT_GT(s.count, 0) << pan_deg;
    EXPECT_NEAR(s.centroid.x(), expect.x(), 1.0) << pan_deg;
    EXPECT_NEAR(s.centroid.y(), expect.y(), 1.0) << pan_deg;
    if (pan_deg == 30.0) {
      EXPECT_NEAR(s.centroid.x(), 80.0, 1.0);
    }
  }
}

// Parts with PartRole::ptz turn by the pan angle about the vertical through the camera mount;
// body parts do not.
TEST_F(RendererTest, PtzPartsTurnAboutTheCameraMount) {
  model::World world = testing::basic_world();
  const Vec3 m = world.robot.camera_mount_B_m;
  // A 30 cm green arm pointing forward from the mount, a blue body plate behind it.
  world.robot.visual.parts = {
      testing::box_part("ptz_arm", model::PartRole::ptz, m + Vec3(0.0, -0.02, -0.02),
                        m + Vec3(0.30, 0.02, 0.02), {0.05, 0.8, 0.05}),
      testing::box_part("plate", model::PartRole::body, Vec3(-0.3, -0.05, 0.0),
                        Vec3(-0.2, 0.05, 0.1), {0.05, 0.05, 0.8})};
  Renderer renderer(*ctx_, world);
  const Isometry3 X_W_B = planar(0.5, -0.3, deg_to_rad(20.0));
  const Vec2 centre(0.5, -0.3);
  const double width_m = 1.6;
  const int w = 320, h = 320;
  auto green = [](int r, int g, int b) { return g > 100 && r < 60 && b < 60; };
  auto blue = [](int r, int g, int b) { return b > 100 && r < 60 && g < 60; };
  for (const double pan_deg : {0.0, 90.0, -60.0}) {
    SceneState scene;
    scene.robots = {{1, X_W_B, deg_to_rad(pan_deg), true}};
    ImageRgba img;
    renderer.render_overhead(scene, centre, width_m, w, h, img);
    dump(img, "ptz_" + std::to_string(static_cast<int>(pan_deg)));
    const double pan = deg_to_rad(pan_deg);
    const Vec3 arm_mid_B = m + Vec3(0.15 * std::cos(pan), 0.15 * std::sin(pan), 0.02);
    const Vec2 expect = project_overhead(centre, width_m, w, h, X_W_B * arm_mid_B);
    const PixelStats arm = testing::select(img, green);
    ASSERT_GT(arm.count, 100) << pan_deg;
    EXPECT_NEAR(arm.centroid.x(), expect.x(), 1.0) << pan_deg;
    EXPECT_NEAR(arm.centroid.y(), expect.y(), 1.0) << pan_deg;
    const Vec2 plate = project_overhead(centre, width_m, w, h, X_W_B * Vec3(-0.25, 0, 0.1));
    const PixelStats p = testing::select(img, blue);
    EXPECT_NEAR(p.centroid.x(), plate.x(), 1.0) << pan_deg;
    EXPECT_NEAR(p.centroid.y(), plate.y(), 1.0) << pan_deg;
  }
}

// A scene with everything in it: the real Pioneer mesh on four robots, every obstacle shape, a
// shadowed light.
model::World full_world() {
  model::World w = testing::basic_world();
  w.lights.directional = {{{-0.3, 0.2, -1.0}, {1.0, 0.97, 0.9}, 0.9, true},
                          {{0.5, 0.5, -0.4}, {0.5, 0.6, 0.7}, 0.3, false}};
  const auto mesh = testing::read_simple_obj(std::string(FORMSIM_SOURCE_DIR) +
                                             "/models/pioneer2dx/pioneer2dx.obj");
  if (mesh) w.robot.visual = *mesh;
  model::Obstacle box;
  box.shape = model::ObstacleShape::box;
  box.box_size_m = {0.6, 0.3, 0.5};
  box.pose_W = {2.5, 0.8, 0.4};
  box.albedo = {0.7, 0.6, 0.3};
  model::Obstacle cyl;
  cyl.shape = model::ObstacleShape::cylinder;
  cyl.pose_W = {2.0, -0.9, 0.0};
  model::Obstacle mesh_obstacle;
  mesh_obstacle.shape = model::ObstacleShape::mesh;
  mesh_obstacle.pose_W = {3.2, -0.2, 0.3};
  mesh_obstacle.mesh.parts = {testing::box_part("crate", model::PartRole::body, Vec3(-0.2, -0.2, 0),
                                                Vec3(0.2, 0.2, 0.4), {0.3, 0.5, 0.6})};
  w.obstacles = {box, cyl, mesh_obstacle};
  return w;
}

SceneState four_robots(const model::World& w, double t) {
  SceneState s;
  const Vec2 xy[] = {{0.0, 0.0}, {0.8, 0.5}, {1.4, -0.4}, {1.1, -0.55}};
  for (int i = 0; i < 4; ++i)
    s.robots.push_back({i + 1, planar(xy[i].x(), xy[i].y(), 0.4 * i + t), 0.3 * (i - 1.5), true});
  (void)w;
  return s;
}

std::vector<CameraView> robot_cameras(const model::World& w, const SceneState& s) {
  std::vector<CameraView> views;
  for (const RobotDrawState& r : s.robots) {
    CameraView v;
    v.X_W_C = r.X_W_B * Eigen::Translation3d(w.robot.camera_mount_B_m) *
              Eigen::AngleAxisd(r.pan_rad, Vec3::UnitZ());
    views.push_back(v);
  }
  // Aim the first camera at the others so that every view shows robots.
  views[0].X_W_C = planar(-0.6, 0.0, 0.0, 0.36);
  return views;
}

TEST_F(RendererTest, BatchEqualsSingleViews) {
  const model::World world = full_world();
  ASSERT_FALSE(world.robot.visual.parts.empty());
  Renderer renderer(*ctx_, world);
  const SceneState scene = four_robots(world, 0.0);
  std::vector<CameraView> views = robot_cameras(world, scene);
  views[2].width_px = 80;  // sizes may differ within a batch
  views[2].height_px = 60;
  std::vector<ImageRgba> batch;
  renderer.render_cameras(scene, views, batch);
  ASSERT_EQ(batch.size(), 4u);
  for (std::size_t i = 0; i < views.size(); ++i) {
    dump(batch[i], "batch_" + std::to_string(i));
    ImageRgba single;
    renderer.render_camera(scene, views[i], single);
    EXPECT_EQ(single.width, views[i].width_px);
    EXPECT_EQ(single.height, views[i].height_px);
    EXPECT_TRUE(single.pixels == batch[i].pixels) << "view " << i;
  }
  // The first view sees the other robots' markers.
  for (int id = 2; id <= 4; ++id) EXPECT_GT(marker_pixels(batch[0], id).count, 10) << id;
}

TEST_F(RendererTest, SameSceneTwiceIsByteIdentical) {
  const model::World world = full_world();
  const SceneState scene = four_robots(world, 0.2);
  const std::vector<CameraView> views = robot_cameras(world, scene);
  std::vector<ImageRgba> a, b, c;
  {
    Renderer renderer(*ctx_, world);
    renderer.render_cameras(scene, views, a);
    // A different frame in between must not leave anything behind.
    renderer.render_cameras(four_robots(world, 1.0), views, b);
    renderer.render_cameras(scene, views, b);
  }
  Renderer fresh(*ctx_, world);
  fresh.render_cameras(scene, views, c);
  for (std::size_t i = 0; i < views.size(); ++i) {
    EXPECT_TRUE(a[i].pixels == b[i].pixels) << i;
    EXPECT_TRUE(a[i].pixels == c[i].pixels) << i;
  }
  ImageRgba o1, o2;
  fresh.render_overhead(scene, {0.8, 0.0}, 5.0, 200, 150, o1);
  fresh.render_overhead(scene, {0.8, 0.0}, 5.0, 200, 150, o2);
  EXPECT_TRUE(o1.pixels == o2.pixels);
  dump(o1, "overhead_full");
}

TEST_F(RendererTest, InvisibleRobotsAreNotDrawn) {
  const model::World world = marker_square_world();
  Renderer renderer(*ctx_, world);
  SceneState scene;
  scene.robots = {{1, planar(1.0, 0.0, 0.0), 0.0, false}};
  ImageRgba with, without;
  renderer.render_camera(scene, camera_at(planar(0, 0, 0, kMarkerZ)), with);
  renderer.render_camera({}, camera_at(planar(0, 0, 0, kMarkerZ)), without);
  EXPECT_TRUE(with.pixels == without.pixels);
}

// A robot's own camera sits inside its PTZ head; back-face culling and the mesh's layout keep
// the robot out of its own images at any pan.
TEST_F(RendererTest, OwnRobotIsNotInItsOwnView) {
  model::World world = full_world();
  world.obstacles.clear();
  for (auto& l : world.lights.directional) l.shadows = false;  // its shadow may be seen, fine
  Renderer renderer(*ctx_, world);
  for (const double pan_deg : {-100.0, -50.0, 0.0, 50.0, 100.0}) {
    SceneState scene;
    scene.robots = {{1, planar(0.2, 0.1, 0.5), deg_to_rad(pan_deg), true}};
    CameraView v;
    v.X_W_C = scene.robots[0].X_W_B * Eigen::Translation3d(world.robot.camera_mount_B_m) *
              Eigen::AngleAxisd(deg_to_rad(pan_deg), Vec3::UnitZ());
    ImageRgba with, without;
    renderer.render_camera(scene, v, with);
    scene.robots[0].visible = false;
    renderer.render_camera(scene, v, without);
    EXPECT_TRUE(with.pixels == without.pixels) << "pan " << pan_deg;
  }
}

// The real mesh's marker is seen from every side, above the robot's body, by a camera at the
// same height (0.7 m is the paper's spacing).
TEST_F(RendererTest, RealMarkerVisibleFromEverySide) {
  model::World world = full_world();
  world.obstacles.clear();
  Renderer renderer(*ctx_, world);
  const Isometry3 X_W_C = planar(0.0, 0.0, 0.0, world.robot.camera_mount_B_m.z());
  const double marker_x_B = -0.04;
  for (const double yaw_deg : {0.0, 45.0, 90.0, 180.0, 270.0}) {
    const double yaw = deg_to_rad(yaw_deg);
    // Place the target so that its marker axis is 0.7 m ahead of the camera.
    const Vec2 xy = Vec2(0.7, 0.0) - marker_x_B * Vec2(std::cos(yaw), std::sin(yaw));
    SceneState scene;
    scene.robots = {{4, planar(xy.x(), xy.y(), yaw), 0.0, true}};
    ImageRgba img;
    renderer.render_camera(scene, camera_at(X_W_C), img);
    dump(img, "real_marker_" + std::to_string(static_cast<int>(yaw_deg)));
    const PixelStats s = marker_pixels(img, 4);
    EXPECT_GT(s.count, 150) << yaw_deg;
    EXPECT_NEAR(s.centroid.x(), 80.0, 1.0) << yaw_deg;
    EXPECT_LT(s.centroid.y(), 60.0) << yaw_deg;  // above the camera's horizon
  }
}

TEST_F(RendererTest, OverheadShowsABoxWhereItIs) {
  model::World world = testing::basic_world();
  model::Obstacle box;
  box.box_size_m = {0.4, 0.4, 0.3};
  box.pose_W = {2.0, 1.0, 0.0};
  box.albedo = {0.8, 0.05, 0.05};
  world.obstacles = {box};
  Renderer renderer(*ctx_, world);
  const Vec2 centre(1.0, 0.0);
  const double width_m = 6.0;
  const int w = 300, h = 200;
  ImageRgba img;
  renderer.render_overhead({}, centre, width_m, w, h, img);
  dump(img, "overhead_box");
  const PixelStats red =
      testing::select(img, [](int r, int g, int b) { return r > 100 && g < 50 && b < 50; });
  const Vec2 expect = project_overhead(centre, width_m, w, h, Vec3(2.0, 1.0, 0.3));
  EXPECT_NEAR(expect.x(), 200.0, 1e-9);
  EXPECT_NEAR(expect.y(), 50.0, 1e-9);
  EXPECT_NEAR(red.centroid.x(), expect.x(), 0.5);
  EXPECT_NEAR(red.centroid.y(), expect.y(), 0.5);
  EXPECT_NEAR(red.count, 400.0, 45.0);  // (0.4 m / 0.02 m per px)^2
}

int brightness(const ImageRgba& img, int x, int y) {
  const std::uint8_t* p = img.row(y) + 4 * x;
  return p[0] + p[1] + p[2];
}

TEST_F(RendererTest, FloorBrightensWithAmbientAndSunIntensity) {
  const CameraView view = camera_at(planar(0.0, 0.0, 0.0, 0.36));
  auto floor_pixel = [&](double ambient, double sun, bool srgb) {
    model::World w = testing::basic_world();
    w.lights.ambient.intensity = ambient;
    w.lights.directional[0].intensity = sun;
    RendererOptions opt;
    opt.srgb_output = srgb;
    Renderer renderer(*ctx_, w, opt);
    ImageRgba img;
    renderer.render_camera({}, view, img);
    return brightness(img, 80, 110);  // near the bottom: floor ~1 m ahead
  };
  const int dim = floor_pixel(0.2, 0.5, false);
  const int bright = floor_pixel(0.5, 0.5, false);
  EXPECT_GT(bright, dim + 30);
  EXPECT_GT(floor_pixel(0.2, 0.9, false), dim + 30);
  EXPECT_GT(floor_pixel(0.2, 0.5, true), dim + 30);  // sRGB lifts the mid-tones
  // Linear output: albedo 0.55 * (0.2 + 0.5 * cos) with the sun 0.3/1.06 off vertical.
  const double cos_sun = 1.0 / std::sqrt(1.0 + 0.09 + 0.04);
  const double expect = 3 * 255.0 * 0.55 * (0.2 + 0.5 * cos_sun);
  EXPECT_NEAR(dim, expect, 3 * 255.0 * 0.55 * 0.05);  // checker: +-4 %

  // Ambient only (a shader variant without directional lights): exactly albedo * ambient.
  model::World w = testing::basic_world();
  w.lights.directional.clear();
  w.lights.ambient = {{1.0, 0.5, 0.25}, 0.4};
  Renderer renderer(*ctx_, w);
  ImageRgba img;
  renderer.render_camera({}, view, img);
  const std::uint8_t* p = img.row(110) + 4 * 80;
  const double checker = p[0] > 0.55 * 0.4 * 255.0 ? 1.04 : 0.96;
  EXPECT_NEAR(p[0], 255.0 * 0.55 * 0.4 * 1.0 * checker, 1.0);
  EXPECT_NEAR(p[1], 255.0 * 0.55 * 0.4 * 0.5 * checker, 1.0);
  EXPECT_NEAR(p[2], 255.0 * 0.55 * 0.4 * 0.25 * checker, 1.0);
  EXPECT_EQ(p[3], 255);
}

// A tall box under a slanted sun darkens the floor on the far side when shadows are on.
TEST_F(RendererTest, ShadowsDarkenTheFloorBehindAnObstacle) {
  model::World world = testing::basic_world();
  world.lights.directional = {{{-1.0, 0.0, -1.0}, {1, 1, 1}, 0.8, true}};
  model::Obstacle box;
  box.box_size_m = {0.5, 0.5, 1.0};
  box.pose_W = {0.0, 0.0, 0.0};
  world.obstacles = {box};
  auto overhead = [&](bool shadows) {
    RendererOptions opt;
    opt.shadows = shadows;
    Renderer renderer(*ctx_, world, opt);
    ImageRgba img;
    renderer.render_overhead({}, {0.0, 0.0}, 4.0, 200, 200, img);
    dump(img, shadows ? "shadow_on" : "shadow_off");
    return img;
  };
  const ImageRgba on = overhead(true), off = overhead(false);
  auto px = [](double x_m, double y_m) {
    const Vec2 p = project_overhead({0.0, 0.0}, 4.0, 200, 200, Vec3(x_m, y_m, 0.0));
    return std::pair<int, int>(static_cast<int>(p.x()), static_cast<int>(p.y()));
  };
  // The light travels toward -x, the shadow of the 1 m box reaches x = -0.25 - 1.0.
  const auto [sx, sy] = px(-0.8, 0.05);
  EXPECT_LT(brightness(on, sx, sy), brightness(off, sx, sy) - 60);
  const auto [lx, ly] = px(0.8, 0.05);
  EXPECT_EQ(brightness(on, lx, ly), brightness(off, lx, ly));
  const auto [fx, fy] = px(-1.6, 0.05);  // past the shadow's end
  EXPECT_EQ(brightness(on, fx, fy), brightness(off, fx, fy));
}

}  // namespace
}  // namespace formsim::render
