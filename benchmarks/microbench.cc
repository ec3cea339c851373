// Per-stage microbenchmarks on the demo world: one camera frame (render + readback + detection),
// the renderer alone, blob detection alone, one physics step, one laser scan.
#include <benchmark/benchmark.h>

#include "bench_world.h"
#include "calibration.h"
#include "eval/camera_pipeline.h"
#include "model/marker_color.h"
#include "render/renderer.h"
#include "sim/physics_world.h"
#include "vision/blob_detector.h"
#include "vision/camera_model.h"
#include "vision/jpeg_artifacts.h"
#include "vision/jpeg_codec.h"

namespace formsim {
namespace {

model::World demo_world(int marker_bands) {
  model::World w = bench::load("worlds/demo-diamond-n4.yaml");
  w.appearance.marker.bands = marker_bands;
  return w;
}

struct Scene {
  model::World world;
  std::unique_ptr<render::GlContext> gl = render::GlContext::create(render::EglPlatform::automatic);
  render::Renderer renderer{*gl, world};
  std::unique_ptr<sim::PhysicsWorld> physics;
  render::SceneState scene;
  std::vector<render::CameraView> views;

  explicit Scene(int marker_bands = 1) : Scene(demo_world(marker_bands)) {}
  explicit Scene(model::World w) : world(std::move(w)) {
    std::vector<sim::RobotInit> inits;
    for (const auto& r : world.robots) inits.push_back({r.id, r.pose_W});
    physics = std::make_unique<sim::PhysicsWorld>(world, inits);
    for (int s = 0; s < 240; ++s) physics->step();
    for (int i = 0; i < physics->robot_count(); ++i) {
      scene.robots.push_back({world.robots[static_cast<std::size_t>(i)].id, physics->X_W_B(i),
                              physics->pan_rad(i), true});
      render::CameraView v;
      v.X_W_C = physics->X_W_C(i);
      v.hfov_rad = world.camera.hfov_rad;
      v.width_px = world.camera.width_px;
      v.height_px = world.camera.height_px;
      views.push_back(v);
    }
  }
  static Scene& get() {
    static Scene s;
    return s;
  }
  static Scene& two_band() {
    static Scene s(2);
    return s;
  }
  // The 32-robot column as it starts (about half of the robots in a view are past the far
  // body's distance), with the far body and with every robot drawn in full.
  static Scene& column32() {
    static Scene s(bench::load("worlds/scale/column-n32.yaml"));
    return s;
  }
  static Scene& column32_full() {
    static Scene s([] {
      model::World w = bench::load("worlds/scale/column-n32.yaml");
      w.robot.far_visual = {};
      return w;
    }());
    return s;
  }
};

// Physics alone on a paper world and on the 32-robot scale world: the robots start where the
// world puts them and drive a steady arc (the first second settles them on the floor), so the
// step holds what a trial's step holds: wheel and caster contacts, hinges, motors, neighbours.
struct PhysicsScene {
  model::World world;
  std::unique_ptr<sim::PhysicsWorld> physics;
  explicit PhysicsScene(const std::string& rel, const std::vector<std::string>& sets = {})
      : world(bench::load(rel, sets)) {
    std::vector<sim::RobotInit> inits;
    for (const auto& r : world.robots) inits.push_back({r.id, r.pose_W});
    physics = std::make_unique<sim::PhysicsWorld>(world, inits);
    for (int i = 0; i < physics->robot_count(); ++i) physics->set_drive(i, 0.3, 0.05 * (i % 3));
    for (int k = 0; k < 240; ++k) physics->step();
  }
  // Stepped by the step benchmarks (their scene drifts with the iteration count).
  static PhysicsScene& circle6() {
    static PhysicsScene s("worlds/paper/t2-circle-n6.yaml");
    return s;
  }
  static PhysicsScene& column32() {
    static PhysicsScene s("worlds/scale/column-n32.yaml");
    return s;
  }
  // The same with physics.trim_roller_contacts.
  static PhysicsScene& circle6_trimmed() {
    static PhysicsScene s("worlds/paper/t2-circle-n6.yaml", {"physics.trim_roller_contacts=true"});
    return s;
  }
  static PhysicsScene& column32_trimmed() {
    static PhysicsScene s("worlds/scale/column-n32.yaml", {"physics.trim_roller_contacts=true"});
    return s;
  }
  // The same with physics.lumped_caster.
  static PhysicsScene& circle6_lumped() {
    static PhysicsScene s("worlds/paper/t2-circle-n6.yaml", {"physics.lumped_caster=true"});
    return s;
  }
  static PhysicsScene& column32_lumped() {
    static PhysicsScene s("worlds/scale/column-n32.yaml", {"physics.lumped_caster=true"});
    return s;
  }
  // Never stepped after the settling second: the scan benchmarks see the same scene every run.
  static PhysicsScene& circle6_frozen() {
    static PhysicsScene s("worlds/paper/t2-circle-n6.yaml");
    return s;
  }
  static PhysicsScene& column32_frozen() {
    static PhysicsScene s("worlds/scale/column-n32.yaml");
    return s;
  }
  static PhysicsScene& demo_frozen() {
    static PhysicsScene s("worlds/demo-diamond-n4.yaml");
    return s;
  }
};

void BM_CameraFrame(benchmark::State& state) {
  Scene& s = Scene::get();
  vision::BlobDetector det;
  std::vector<ImageRgba> images;
  std::vector<Blob> blobs;
  for (auto _ : state) {
    s.renderer.render_cameras(s.scene, s.views, images);
    for (std::size_t i = 0; i < images.size(); ++i) {
      blobs.clear();
      const int friend_id = s.world.robots[(i + 1) % images.size()].id;
      det.detect(images[i], {{friend_id, model::marker_hue_deg(friend_id)}}, blobs);
    }
    benchmark::DoNotOptimize(blobs.data());
  }
  state.counters["views"] = static_cast<double>(s.views.size());
  state.counters["ms_per_view"] = benchmark::Counter(
      static_cast<double>(s.views.size()) * 1e-3,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
// llvmpipe renders on its own threads: wall time is the cost that matters.
BENCHMARK(BM_CameraFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderCameras(benchmark::State& state) {
  Scene& s = Scene::get();
  std::vector<ImageRgba> images;
  for (auto _ : state) s.renderer.render_cameras(s.scene, s.views, images);
}
BENCHMARK(BM_RenderCameras)->Unit(benchmark::kMillisecond)->UseRealTime();

void render_all(benchmark::State& state, Scene& s) {
  std::vector<ImageRgba> images;
  for (auto _ : state) s.renderer.render_cameras(s.scene, s.views, images);
  state.counters["ms_per_view"] = benchmark::Counter(
      static_cast<double>(s.views.size()) * 1e-3,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_RenderCamerasColumn32(benchmark::State& state) { render_all(state, Scene::column32()); }
BENCHMARK(BM_RenderCamerasColumn32)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_RenderCamerasColumn32Full(benchmark::State& state) {
  render_all(state, Scene::column32_full());
}
BENCHMARK(BM_RenderCamerasColumn32Full)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BlobDetect(benchmark::State& state) {
  Scene& s = Scene::get();
  std::vector<ImageRgba> images;
  s.renderer.render_cameras(s.scene, s.views, images);
  vision::BlobDetector det;
  std::vector<Blob> blobs;
  const int id = s.world.robots[1].id;
  for (auto _ : state) {
    blobs.clear();
    det.detect(images[0], {{id, model::marker_hue_deg(id)}}, blobs);
    benchmark::DoNotOptimize(blobs.data());
  }
}
BENCHMARK(BM_BlobDetect)->Unit(benchmark::kMicrosecond);

// Robot 1's marker seen by robot 0's camera turned towards it, with two-band markers
// (appearance.marker.bands: 2): two hue masks, and the upper band's regions paired with the lower
// band's. BM_BlobDetectOneBandInView is the same view with one band.
ImageRgba view_of_robot_1(Scene& s) {
  const Vec3 from = s.physics->X_W_C(0).translation();
  const Vec3 to = s.physics->X_W_B(1) * s.world.robot.marker_center_B_m;
  Isometry3 X_W_C = Isometry3::Identity();
  X_W_C.translate(from);
  X_W_C.rotate(Eigen::AngleAxisd(std::atan2(to.y() - from.y(), to.x() - from.x()), Vec3::UnitZ()));
  ImageRgba image;
  s.renderer.render_camera(s.scene, render::camera_view(s.world.camera, X_W_C), image);
  return image;
}

void detect_robot_1(benchmark::State& state, Scene& s) {
  const ImageRgba image = view_of_robot_1(s);
  const ColorTarget target = model::marker_target(s.world.appearance.marker, s.world.robots[1].id);
  vision::BlobDetector det;
  std::vector<Blob> blobs;
  for (auto _ : state) {
    blobs.clear();
    det.detect(image, {target}, blobs);
    benchmark::DoNotOptimize(blobs.data());
  }
  if (blobs.size() != 1) state.SkipWithError("robot 1's marker was not found");
}

void BM_BlobDetectTwoBand(benchmark::State& state) { detect_robot_1(state, Scene::two_band()); }
void BM_BlobDetectOneBandInView(benchmark::State& state) { detect_robot_1(state, Scene::get()); }
BENCHMARK(BM_BlobDetectOneBandInView)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_BlobDetectTwoBand)->Unit(benchmark::kMicrosecond);

void BM_PhysicsStep(benchmark::State& state) {
  Scene& s = Scene::get();
  for (int i = 0; i < s.physics->robot_count(); ++i) s.physics->set_drive(i, 0.3, 0.1);
  for (auto _ : state) s.physics->step();
}
BENCHMARK(BM_PhysicsStep)->Unit(benchmark::kMicrosecond);

// Robot 0 of the demo world, in a scene that nothing steps (BM_PhysicsStep moves Scene's robots
// by however many iterations it ran), with each ray query.
void laser_scan(benchmark::State& state, sim::PhysicsWorld::RayQuery q) {
  PhysicsScene& s = PhysicsScene::demo_frozen();
  std::vector<double> ranges;
  s.physics->set_ray_query(q);
  for (auto _ : state) {
    s.physics->laser_scan(0, ranges);
    benchmark::DoNotOptimize(ranges.data());
  }
  s.physics->set_ray_query(sim::PhysicsWorld::RayQuery::filtered);
}
void BM_LaserScan(benchmark::State& state) {
  laser_scan(state, sim::PhysicsWorld::RayQuery::filtered);
}
BENCHMARK(BM_LaserScan)->Unit(benchmark::kMicrosecond);
// Bullet's rayTest over the whole world (the reference the filtered query matches bit for bit).
void BM_LaserScanBullet(benchmark::State& state) {
  laser_scan(state, sim::PhysicsWorld::RayQuery::bullet);
}
BENCHMARK(BM_LaserScanBullet)->Unit(benchmark::kMicrosecond);
// physics.exact_rays: the shapes' geometry, no convex cast.
void BM_LaserScanExact(benchmark::State& state) {
  laser_scan(state, sim::PhysicsWorld::RayQuery::exact);
}
BENCHMARK(BM_LaserScanExact)->Unit(benchmark::kMicrosecond);

void physics_step(benchmark::State& state, PhysicsScene& s) {
  for (auto _ : state) s.physics->step();
  state.counters["us_per_robot_step"] = benchmark::Counter(
      static_cast<double>(s.physics->robot_count()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_PhysicsStepCircle6(benchmark::State& state) {
  physics_step(state, PhysicsScene::circle6());
}
BENCHMARK(BM_PhysicsStepCircle6)->Unit(benchmark::kMicrosecond);
void BM_PhysicsStepColumn32(benchmark::State& state) {
  physics_step(state, PhysicsScene::column32());
}
BENCHMARK(BM_PhysicsStepColumn32)->Unit(benchmark::kMicrosecond);
void BM_PhysicsStepCircle6Trimmed(benchmark::State& state) {
  physics_step(state, PhysicsScene::circle6_trimmed());
}
BENCHMARK(BM_PhysicsStepCircle6Trimmed)->Unit(benchmark::kMicrosecond);
void BM_PhysicsStepColumn32Trimmed(benchmark::State& state) {
  physics_step(state, PhysicsScene::column32_trimmed());
}
BENCHMARK(BM_PhysicsStepColumn32Trimmed)->Unit(benchmark::kMicrosecond);
void BM_PhysicsStepCircle6Lumped(benchmark::State& state) {
  physics_step(state, PhysicsScene::circle6_lumped());
}
BENCHMARK(BM_PhysicsStepCircle6Lumped)->Unit(benchmark::kMicrosecond);
void BM_PhysicsStepColumn32Lumped(benchmark::State& state) {
  physics_step(state, PhysicsScene::column32_lumped());
}
BENCHMARK(BM_PhysicsStepColumn32Lumped)->Unit(benchmark::kMicrosecond);

// Every robot's laser and sonar once (what one 10 Hz sensor tick costs), filtered or Bullet's.
void range_scans(benchmark::State& state, PhysicsScene& s, sim::PhysicsWorld::RayQuery q) {
  s.physics->set_ray_query(q);
  std::vector<double> ranges;
  for (auto _ : state) {
    for (int i = 0; i < s.physics->robot_count(); ++i) {
      s.physics->laser_scan(i, ranges);
      benchmark::DoNotOptimize(ranges.data());
      s.physics->sonar_scan(i, ranges);
      benchmark::DoNotOptimize(ranges.data());
    }
  }
  s.physics->set_ray_query(sim::PhysicsWorld::RayQuery::filtered);
  state.counters["us_per_robot"] = benchmark::Counter(
      static_cast<double>(s.physics->robot_count()) * 1e-6,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_RangeScansCircle6(benchmark::State& state) {
  range_scans(state, PhysicsScene::circle6_frozen(), sim::PhysicsWorld::RayQuery::filtered);
}
BENCHMARK(BM_RangeScansCircle6)->Unit(benchmark::kMicrosecond);
void BM_RangeScansCircle6Bullet(benchmark::State& state) {
  range_scans(state, PhysicsScene::circle6_frozen(), sim::PhysicsWorld::RayQuery::bullet);
}
BENCHMARK(BM_RangeScansCircle6Bullet)->Unit(benchmark::kMicrosecond);
void BM_RangeScansCircle6Exact(benchmark::State& state) {
  range_scans(state, PhysicsScene::circle6_frozen(), sim::PhysicsWorld::RayQuery::exact);
}
BENCHMARK(BM_RangeScansCircle6Exact)->Unit(benchmark::kMicrosecond);
// The dense case: 32 robots 0.9 m apart, each scan crossing many robots' boxes.
void BM_RangeScansColumn32(benchmark::State& state) {
  range_scans(state, PhysicsScene::column32_frozen(), sim::PhysicsWorld::RayQuery::filtered);
}
BENCHMARK(BM_RangeScansColumn32)->Unit(benchmark::kMicrosecond);
void BM_RangeScansColumn32Bullet(benchmark::State& state) {
  range_scans(state, PhysicsScene::column32_frozen(), sim::PhysicsWorld::RayQuery::bullet);
}
BENCHMARK(BM_RangeScansColumn32Bullet)->Unit(benchmark::kMicrosecond);
void BM_RangeScansColumn32Exact(benchmark::State& state) {
  range_scans(state, PhysicsScene::column32_frozen(), sim::PhysicsWorld::RayQuery::exact);
}
BENCHMARK(BM_RangeScansColumn32Exact)->Unit(benchmark::kMicrosecond);

// A synthetic camera frame: a lit gradient with one red marker disc (no GL needed).
ImageRgba synthetic_frame(int w, int h) {
  ImageRgba scene;
  scene.resize(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      std::uint8_t* px = scene.row(v) + 4 * u;
      const bool marker = (u - 90) * (u - 90) + (v - 50) * (v - 50) < 100;
      px[0] = static_cast<std::uint8_t>(marker ? 230 : 60 + v);
      px[1] = static_cast<std::uint8_t>(marker ? 40 : 60 + v);
      px[2] = static_cast<std::uint8_t>(marker ? 40 : 70 + u / 2);
      px[3] = 255;
    }
  return scene;
}

// The CPU camera corruption model with `e` on one 160 x 120 frame (the Pioneer camera of the demo
// world). The frame is synthetic (floor-like gradient, a coloured marker) so the case needs no GL.
void run_camera_model(benchmark::State& state, const CameraEffects& e) {
  constexpr int w = 160, h = 120;
  const vision::CameraModel model(e, Intrinsics::from_hfov(w, h, deg_to_rad(48.8)), w, h);
  const ImageRgba scene = synthetic_frame(w, h);
  ImageRgba im;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    im = scene;
    RngStream rng(hash_combine(0x5eed, tick++));  // per tick, as the trial seeds it
    model.apply(im, 0.0, rng);
    benchmark::DoNotOptimize(im.pixels.data());
  }
}

// The typical noisy camera (issue 14's goal).
void BM_CameraModel(benchmark::State& state) {
  CameraEffects e;
  e.read_noise_dn = 8.0;
  e.shot_noise_dn_per_dn = 0.5;
  e.defocus_sigma_px = 0.8;
  e.vignetting = 0.3;
  e.jpeg_quality = 80;
  e.distortion.k1 = -0.1;
  run_camera_model(state, e);
}
BENCHMARK(BM_CameraModel)->Unit(benchmark::kMicrosecond);

// The calibration workload (calibration.h), for scripts/bench-compare's ratios.
void BM_Calibration(benchmark::State& state) {
  std::vector<double> buffer(1 << 20, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(bench::calibration_round(buffer));
}
BENCHMARK(BM_Calibration)->Unit(benchmark::kMillisecond);

// Each new camera effect alone on the same synthetic 160 x 120 frame (cost per frame): 0 auto
// exposure, 1 Bayer RGGB + bilinear demosaic, 2 Bayer + VNG, 3 Bayer + edge-aware, 4 chromatic
// aberration, 5 Bayer + read noise 8 DN per photosite.
void BM_CameraEffect(benchmark::State& state) {
  constexpr int w = 160, h = 120;
  CameraEffects e;
  switch (state.range(0)) {
    case 0:
      e.auto_exposure.enabled = true;
      break;
    case 1:
      e.bayer = BayerPattern::rggb;
      break;
    case 2:
      e.bayer = BayerPattern::rggb;
      e.demosaic = Demosaic::vng;
      break;
    case 3:
      e.bayer = BayerPattern::rggb;
      e.demosaic = Demosaic::edge_aware;
      break;
    case 4:
      e.chromatic_scale = {1.004, 1.0, 0.996};
      break;
    default:
      e.bayer = BayerPattern::rggb;
      e.read_noise_dn = 8.0;
      break;
  }
  const vision::CameraModel model(e, Intrinsics::from_hfov(w, h, deg_to_rad(48.8)), w, h);
  const ImageRgba scene = synthetic_frame(w, h);
  ImageRgba im;
  vision::CameraState camera;
  std::uint64_t tick = 0;
  for (auto _ : state) {
    im = scene;
    RngStream rng(hash_combine(0x5eed, tick++));
    model.apply(im, 0.0, rng, camera, 0.1);
    benchmark::DoNotOptimize(im.pixels.data());
  }
}
BENCHMARK(BM_CameraEffect)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

// BM_CameraModel's typical camera, one part at a time on the same frame: 0 read + shot noise,
// 1 defocus, 2 distortion, 3 JPEG, 4 vignetting, 5 noise + vignetting.
void BM_CameraPart(benchmark::State& state) {
  CameraEffects e;
  const int k = static_cast<int>(state.range(0));
  if (k == 0 || k == 5) {
    e.read_noise_dn = 8.0;
    e.shot_noise_dn_per_dn = 0.5;
  }
  if (k == 1) e.defocus_sigma_px = 0.8;
  if (k == 2) e.distortion.k1 = -0.1;
  if (k == 3) e.jpeg_quality = 80;
  if (k == 4 || k == 5) e.vignetting = 0.3;
  run_camera_model(state, e);
}
BENCHMARK(BM_CameraPart)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

// The JPEG stage alone at quality 80 on a frame the typical camera has made noisy (read noise
// 8 DN): 0 libjpeg's encode + decode, 1 the same bytes without the entropy coding (the camera
// model's).
void BM_JpegStage(benchmark::State& state) {
  constexpr int w = 160, h = 120;
  CameraEffects e;
  e.read_noise_dn = 8.0;
  const vision::CameraModel noise(e, Intrinsics::from_hfov(w, h, deg_to_rad(48.8)), w, h);
  ImageRgba noisy = synthetic_frame(w, h);
  RngStream rng(0x5eed);
  noise.apply(noisy, 0.0, rng);
  vision::JpegRoundTrip codec;
  vision::JpegArtifacts artifacts(80);
  ImageRgba im;
  for (auto _ : state) {
    im = noisy;
    if (state.range(0) == 0)
      codec.apply(im.pixels.data(), w, h, 80);
    else
      artifacts.apply(im.pixels.data(), w, h);
    benchmark::DoNotOptimize(im.pixels.data());
  }
}
BENCHMARK(BM_JpegStage)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);

// The rolling shutter's cost: the demo world's four cameras rendered as `bands` bands (one
// render each) and composited, against 1 band (a global shutter's single render).
void BM_RollingShutter(benchmark::State& state) {
  Scene& s = Scene::get();
  model::World world = s.world;
  world.camera.effects.rolling_shutter.readout_s = 0.03;
  world.camera.effects.rolling_shutter.bands = static_cast<int>(state.range(0));
  std::vector<int> view_robot;
  for (int i = 0; i < s.physics->robot_count(); ++i) view_robot.push_back(i);
  std::vector<render::CameraView> views;
  std::vector<ImageRgba> scratch, out;
  for (auto _ : state) {
    eval::render_rolling_shutter(s.renderer, world, *s.physics, s.scene, view_robot, views, scratch,
                                 out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_RollingShutter)->Arg(1)->Arg(8)->Arg(24)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
