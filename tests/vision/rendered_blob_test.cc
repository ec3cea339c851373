// Blob detection on frames rendered by the real EGL renderer of the real robot mesh: the friend's
// marker is found, its bearing matches the true bearing, and no other robot's colour is confused
// with it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/diagnostics.h"
#include "io/world_loader.h"
#include "model/marker_color.h"
#include "render/renderer.h"
#include "sim/physics_world.h"
#include "vision/blob_detector.h"

namespace formsim {
namespace {

model::World two_robot_world() {
  Diagnostics d;
  auto w = io::load_world(std::string(FORMSIM_SOURCE_DIR) + "/worlds/follow-n2.yaml", {}, d);
  EXPECT_TRUE(w.has_value()) << d.format_all();
  return *w;
}

// Debug aid: FORMSIM_TEST_DUMP=file.ppm writes the last rendered frame.
void write_ppm(const char* path, const ImageRgba& im) {
  std::FILE* f = std::fopen(path, "wb");
  if (!f) return;
  std::fprintf(f, "P6\n%d %d\n255\n", im.width, im.height);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) std::fwrite(im.row(y) + 4 * x, 1, 3, f);
  std::fclose(f);
}

struct Rig {
  model::World world = two_robot_world();
  std::unique_ptr<render::GlContext> gl =
      render::GlContext::create(render::EglPlatform::surfaceless);
  render::Renderer renderer{*gl, world};
  vision::BlobDetector detector;

  // Robot 2 at the origin looking along +x with the camera panned by pan; robot 1 at friend_W.
  std::vector<Blob> look(const Pose2& friend_W, double pan_rad, double* true_bearing_rad,
                         double* encoder_pan_rad = nullptr) {
    sim::PhysicsWorld phys(world, {{1, friend_W}, {2, Pose2{0, 0, 0}}});
    phys.set_pan_target(1, pan_rad);
    for (int i = 0; i < 480; ++i) phys.step();  // settle on the floor, slew the PTZ
    render::SceneState scene;
    for (int i = 0; i < 2; ++i)
      scene.robots.push_back({i + 1, phys.X_W_B(i), phys.pan_rad(i), true});
    render::CameraView view;
    view.X_W_C = phys.X_W_C(1);
    view.hfov_rad = world.camera.hfov_rad;
    view.width_px = world.camera.width_px;
    view.height_px = world.camera.height_px;
    ImageRgba image;
    renderer.render_camera(scene, view, image);
    if (const char* dump = std::getenv("FORMSIM_TEST_DUMP")) write_ppm(dump, image);
    std::vector<Blob> blobs;
    detector.detect(image, {{1, model::marker_hue_deg(1)}, {3, model::marker_hue_deg(3)}}, blobs);
    // True bearing of the friend's marker axis from the camera's pan axis.
    const Vec3 marker_W = phys.X_W_B(0) * world.robot.marker_center_B_m;
    const Vec3 cam_W = phys.X_W_C(1).translation();
    const double yaw = phys.robot_pose_W(1).yaw_rad;
    if (encoder_pan_rad) *encoder_pan_rad = phys.pan_rad(1);
    *true_bearing_rad =
        wrap_angle_rad(std::atan2(marker_W.y() - cam_W.y(), marker_W.x() - cam_W.x()) - yaw);
    return blobs;
  }
};

TEST(RenderedBlob, BearingOfFriendMatchesTruth) {
  Rig rig;
  const auto k = rig.world.camera.intrinsics();
  struct Case {
    Pose2 friend_W;
    double pan_deg;
  };
  for (const Case& c :
       {Case{{0.9, 0.0, 0.0}, 0.0}, Case{{0.8, 0.25, 0.3}, 0.0}, Case{{0.6, 0.6, 0.0}, 45.0},
        Case{{0.1, 0.8, 0.0}, 90.0}, Case{{2.0, -0.4, 1.0}, 0.0}}) {
    double truth = 0, pan = 0;
    const auto blobs = rig.look(c.friend_W, deg_to_rad(c.pan_deg), &truth, &pan);
    ASSERT_EQ(blobs.size(), 1u) << "friend at " << c.friend_W.x_m << "," << c.friend_W.y_m;
    EXPECT_EQ(blobs[0].color_id, 1);
    EXPECT_GT(blobs[0].area_px, 20.0);
    EXPECT_NEAR(pan, deg_to_rad(c.pan_deg), 1e-9);  // the PTZ reached its target
    const double bearing = pan + std::atan((k.cx_px - blobs[0].cx_px) / k.fx_px);
    EXPECT_NEAR(rad_to_deg(bearing), rad_to_deg(truth), 0.5);
  }
}

TEST(RenderedBlob, FriendOutsideTheFieldOfViewIsNotSeen) {
  Rig rig;
  double truth = 0;
  EXPECT_TRUE(rig.look({0.0, 1.0, 0.0}, 0.0, &truth).empty());  // 90 degrees left, camera ahead
}

}  // namespace
}  // namespace formsim
