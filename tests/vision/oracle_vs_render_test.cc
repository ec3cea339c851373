// The oracle against real pixels: the friend's marker rendered by the real EGL renderer and found
// by the real BlobDetector lands where oracle_detect puts it, with about the same area.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/diagnostics.h"
#include "io/world_loader.h"
#include "model/marker_color.h"
#include "render/renderer.h"
#include "sim/physics_world.h"
#include "vision/blob_detector.h"
#include "vision/oracle.h"

namespace formsim {
namespace {

model::World two_robot_world() {
  Diagnostics d;
  auto w = io::load_world(std::string(FORMSIM_SOURCE_DIR) + "/worlds/follow-n2.yaml", {}, d);
  EXPECT_TRUE(w.has_value()) << d.format_all();
  return *w;
}

struct Rig {
  model::World world = two_robot_world();
  std::unique_ptr<render::GlContext> gl =
      render::GlContext::create(render::EglPlatform::surfaceless);
  render::Renderer renderer{*gl, world};
  vision::BlobDetector detector;

  // Robot 2 at the origin looking along +x; robot 1 at friend_W. Fills the detector's and the
  // oracle's blobs for id 1, seen by robot 2's camera.
  void look(const Pose2& friend_W, std::vector<Blob>& pixel_blobs, std::vector<Blob>& oracle_blobs,
            std::vector<vision::MarkerTruth>& truths) {
    sim::PhysicsWorld phys(world, {{1, friend_W}, {2, Pose2{0, 0, 0}}});
    for (int i = 0; i < 240; ++i) phys.step();  // settle on the floor
    render::SceneState scene;
    std::vector<vision::MarkerCylinder> markers;
    const double scale = world.appearance.marker.scale;
    for (int i = 0; i < 2; ++i) {
      scene.robots.push_back({i + 1, phys.X_W_B(i), phys.pan_rad(i), true});
      markers.push_back({i + 1, phys.X_W_B(i) * world.robot.marker_center_B_m,
                         scale * world.robot.marker_radius_m, scale * world.robot.marker_height_m});
    }
    const render::CameraView view = render::camera_view(world.camera, phys.X_W_C(1));
    ImageRgba image;
    renderer.render_camera(scene, view, image);
    detector.detect(image, {{1, model::marker_hue_deg(1)}}, pixel_blobs);

    vision::OracleCamera cam;
    cam.X_W_C = phys.X_W_C(1);
    cam.k = world.camera.intrinsics();
    cam.width_px = world.camera.width_px;
    cam.height_px = world.camera.height_px;
    vision::oracle_detect(cam, markers, {1}, {}, {}, oracle_blobs, &truths);
  }
};

TEST(OracleVsRender, CentroidAndAreaMatchTheDetectedBlob) {
  Rig rig;
  // Seen from behind or the side, so that the friend's own PTZ head (which the oracle's caller
  // ignores) does not hide the bottom of its marker.
  for (const Pose2& friend_W : {Pose2{1.0, 0.0, 0.0}, Pose2{1.5, 0.3, 0.2}, Pose2{0.9, -0.25, -1.5},
                                Pose2{2.5, -0.6, 0.0}, Pose2{0.7, 0.2, 1.2}}) {
    std::vector<Blob> pixels, oracle;
    std::vector<vision::MarkerTruth> truths;
    rig.look(friend_W, pixels, oracle, truths);
    ASSERT_EQ(pixels.size(), 1u) << friend_W.x_m << "," << friend_W.y_m;
    ASSERT_EQ(oracle.size(), 1u) << friend_W.x_m << "," << friend_W.y_m;
    ASSERT_EQ(truths.size(), 1u);
    const double dc =
        std::hypot(pixels[0].cx_px - oracle[0].cx_px, pixels[0].cy_px - oracle[0].cy_px);
    const double area_ratio = oracle[0].area_px / pixels[0].area_px;
    std::printf(
        "friend (%.2f, %.2f, %.2f): range %.3f m, pixels c=(%.2f, %.2f) area %.0f box "
        "[%d,%d)x[%d,%d)"
        " | oracle c=(%.2f, %.2f) area %.1f box [%d,%d)x[%d,%d) | dc %.2f px, area ratio %.3f\n",
        friend_W.x_m, friend_W.y_m, friend_W.yaw_rad, truths[0].range_m, pixels[0].cx_px,
        pixels[0].cy_px, pixels[0].area_px, pixels[0].left_px, pixels[0].right_px, pixels[0].top_px,
        pixels[0].bottom_px, oracle[0].cx_px, oracle[0].cy_px, oracle[0].area_px, oracle[0].left_px,
        oracle[0].right_px, oracle[0].top_px, oracle[0].bottom_px, dc, area_ratio);
    EXPECT_LT(dc, 1.5) << friend_W.x_m << "," << friend_W.y_m;
    EXPECT_GT(area_ratio, 0.7) << friend_W.x_m << "," << friend_W.y_m;
    EXPECT_LT(area_ratio, 1.3) << friend_W.x_m << "," << friend_W.y_m;
    EXPECT_NEAR(truths[0].visible_fraction, 1.0, 1e-9);
    EXPECT_LE(std::abs(pixels[0].left_px - oracle[0].left_px), 1);
    EXPECT_LE(std::abs(pixels[0].right_px - oracle[0].right_px), 1);
  }
}

}  // namespace
}  // namespace formsim
