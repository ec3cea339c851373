// Blob detection on frames rendered by the real EGL renderer of the real robot mesh: the friend's
// marker is found, its bearing matches the true bearing, and no other robot's colour is confused
// with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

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

// Two-band markers (appearance.marker.bands: 2), every one of the 110 codes: robot c 1.2 m ahead,
// its chain neighbours c - 1 and c + 1 beside it, and behind it, touching its marker's edges in
// the image, a robot with c's upper hue and one with c's lower hue (so that c's bands join
// regions of another robot). Each of the five is found at its own column; no code made of the
// hues in view but carried by none of them is reported.
TEST(RenderedBlob, TwoBandMarkersOfEveryCodeAmongNeighbours) {
  model::World world = two_robot_world();
  world.appearance.marker.bands = 2;
  const model::MarkerAppearance& look = world.appearance.marker;
  const int codes = model::marker_code_count(look);
  ASSERT_EQ(codes, 110);
  auto gl = render::GlContext::create(render::EglPlatform::surfaceless);
  render::Renderer renderer(*gl, world);
  vision::BlobDetector detector;
  const double z_cam = world.robot.camera_mount_B_m.z();
  const render::CameraView view = render::camera_view(
      world.camera, Isometry3(Eigen::Translation3d(0.0, 0.0, z_cam)));  // looking along +x
  const auto k = world.camera.intrinsics();
  const Vec3 marker_B = world.robot.marker_center_B_m;
  const auto wrap = [&](int id) { return (id - 1 + codes) % codes + 1; };
  const auto id_with = [&](auto&& wanted) {
    for (int id = 1; id <= codes; ++id)
      if (wanted(model::marker_target(look, id))) return id;
    return -1;
  };
  int reported_absent = 0;
  for (int c = 1; c <= codes; ++c) {
    const ColorTarget tc = model::marker_target(look, c);
    const int same_upper = id_with([&](const ColorTarget& t) {
      return t.id != c && t.hue_deg == tc.hue_deg;
    });
    const int same_lower = id_with([&](const ColorTarget& t) {
      return t.id != c && t.lower_hue_deg == tc.lower_hue_deg;
    });
    ASSERT_GT(same_upper, 0);
    ASSERT_GT(same_lower, 0);
    struct Placed {
      int id;
      Vec2 marker_W;
    };
    const Placed placed[] = {{c, {1.2, 0.0}},
                             {wrap(c - 1), {1.2, 0.45}},
                             {wrap(c + 1), {1.2, -0.45}},
                             {same_upper, {1.6, 0.11}},
                             {same_lower, {1.6, -0.11}}};
    render::SceneState scene;
    for (const Placed& p : placed) {
      // Facing the camera (yaw pi), the marker axis at marker_W.
      Isometry3 X = Isometry3::Identity();
      X.translate(Vec3(p.marker_W.x() + marker_B.x(), p.marker_W.y() + marker_B.y(), 0.0));
      X.rotate(Eigen::AngleAxisd(kPi, Vec3::UnitZ()));
      scene.robots.push_back({p.id, X, 0.0, true});
    }
    ImageRgba image;
    renderer.render_camera(scene, view, image);
    if (const char* dump = std::getenv("FORMSIM_TEST_DUMP")) write_ppm(dump, image);

    std::vector<ColorTarget> present;
    std::set<double> hues;
    for (const Placed& p : placed) {
      present.push_back(model::marker_target(look, p.id));
      hues.insert(present.back().hue_deg);
      hues.insert(*present.back().lower_hue_deg);
    }
    for (const Placed& p : placed) {
      std::vector<Blob> blobs;
      detector.detect(image, {model::marker_target(look, p.id)}, blobs);
      ASSERT_EQ(blobs.size(), 1u) << "code " << c << ": robot " << p.id << " not found";
      const double column = k.cx_px - k.fx_px * p.marker_W.y() / p.marker_W.x();
      EXPECT_NEAR(blobs[0].cx_px, column, 1.5) << "code " << c << ": robot " << p.id;
    }
    // Every other code made of the hues in view.
    for (int id = 1; id <= codes; ++id) {
      const ColorTarget t = model::marker_target(look, id);
      if (!hues.count(t.hue_deg) || !hues.count(*t.lower_hue_deg)) continue;
      if (std::any_of(placed, placed + 5, [&](const Placed& p) { return p.id == id; })) continue;
      std::vector<Blob> blobs;
      detector.detect(image, {t}, blobs);
      EXPECT_TRUE(blobs.empty()) << "code " << c << ": absent " << id << " reported at column "
                                 << blobs[0].cx_px;
      ++reported_absent;
    }
  }
  EXPECT_GT(reported_absent, 110 * 10);  // the absent codes looked for
}

}  // namespace
}  // namespace formsim
