// Roofline report: this machine's measured limits (llvmpipe triangle and fill rate, Bullet's cost
// per body-step and per ray test, memory bandwidth) and, for one 10 Hz control tick of a world,
// each stage's time against the time its work would take at those limits, as one table.
//   formsim_roofline [world.yaml]        (default worlds/paper/t2-circle-n6.yaml)
// "bound" is the stage's work at the limit; "fraction" is bound / measured (1 = at the limit).
// All times are wall-clock medians on this thread (llvmpipe's threads for the GL rows); run it
// on an otherwise idle machine, with LP_NUM_THREADS set as the trials run it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_world.h"
#include "model/marker_color.h"
#include "render/raster_probe.h"
#include "render/renderer.h"
#include "render/scene_geometry.h"
#include "sim/physics_world.h"
#include "sim/roofline_probe.h"
#include "vision/blob_detector.h"

namespace {

using namespace formsim;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class F>
double median_s(int rounds, int repeat, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const double t0 = now_s();
    for (int k = 0; k < repeat; ++k) f();
    t.push_back((now_s() - t0) / repeat);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Copy bandwidth over 64 MiB buffers (bytes read + written per second).
double memory_gb_per_s() {
  const std::size_t n = 64u << 20;
  std::vector<char> a(n, 1), b(n, 2);
  const double t = median_s(5, 2, [&] {
    std::memcpy(b.data(), a.data(), n);
    a[n / 2] = b[n / 3];
  });
  return 2.0 * static_cast<double>(n) / t * 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string rel = argc > 1 ? argv[1] : "worlds/paper/t2-circle-n6.yaml";
  const model::World world = bench::load(rel);
  auto gl = render::GlContext::create(render::EglPlatform::automatic);
  std::printf("roofline: %s on %s (%s)\n", world.name.c_str(), gl->info().renderer.c_str(),
              gl->info().platform.c_str());

  // ---- Limits -------------------------------------------------------------------------------
  const render::RasterLimits raster = render::measure_raster_limits(*gl);
  const sim::BulletLimits bullet = sim::measure_bullet_limits();
  const double mem_gb_s = memory_gb_per_s();

  // ---- The world after a settling second, driving a steady arc ------------------------------
  std::vector<sim::RobotInit> inits;
  for (const auto& r : world.robots) inits.push_back({r.id, r.pose_W});
  sim::PhysicsWorld physics(world, inits);
  const int n = physics.robot_count();
  for (int i = 0; i < n; ++i) physics.set_drive(i, 0.3, 0.05 * (i % 3));
  for (int k = 0; k < 240; ++k) physics.step();
  const int steps_per_tick =
      static_cast<int>(std::lround(world.physics.step_hz / world.controller.rate_hz));
  const int bodies = 4 * n;  // chassis, two wheels, caster

  const double step_s = median_s(5, 100, [&] { physics.step(); });

  std::vector<double> ranges;
  long rays_per_tick = 0;
  const long long tests0 = physics.filtered_ray_tests();
  const double scans_s = median_s(5, 10, [&] {
    rays_per_tick = 0;
    for (int i = 0; i < n; ++i) {
      physics.laser_scan(i, ranges);
      rays_per_tick += static_cast<long>(ranges.size());
      physics.sonar_scan(i, ranges);
      rays_per_tick += static_cast<long>(ranges.size());
    }
  });

  const double tests_per_tick = static_cast<double>(physics.filtered_ray_tests() - tests0) / 50.0;
  render::Renderer renderer(*gl, world);
  render::SceneState scene;
  std::vector<render::CameraView> views;
  for (int i = 0; i < n; ++i) {
    scene.robots.push_back(
        {world.robots[static_cast<std::size_t>(i)].id, physics.X_W_B(i), physics.pan_rad(i), true});
    render::CameraView v;
    v.X_W_C = physics.X_W_C(i);
    v.hfov_rad = world.camera.hfov_rad;
    v.width_px = world.camera.width_px;
    v.height_px = world.camera.height_px;
    views.push_back(v);
  }
  std::vector<ImageRgba> images;
  renderer.render_cameras(scene, views, images);
  const double render_s = median_s(5, 10, [&] { renderer.render_cameras(scene, views, images); });
  // Triangles submitted per view: the static soup and every robot's parts (before culling).
  const render::SceneGeometry g = render::build_scene_geometry(world, 0.0);
  const double tris_per_view =
      (g.obstacles_two_sided.count + g.obstacles_culled.count + g.floor.count +
       n * (g.robot_body.count + g.robot_ptz.count + g.robot_marker.count)) /
      3.0;
  const double pixels_per_view =
      static_cast<double>(world.camera.width_px) * world.camera.height_px;

  vision::BlobDetector det;
  std::vector<Blob> blobs;
  const double vision_s = median_s(5, 10, [&] {
    for (std::size_t i = 0; i < images.size(); ++i) {
      blobs.clear();
      const int friend_id = world.robots[(i + 1) % images.size()].id;
      det.detect(images[i], {{friend_id, model::marker_hue_deg(friend_id)}}, blobs);
    }
  });

  // ---- The table -----------------------------------------------------------------------------
  std::printf("\nlimits measured on this machine\n");
  std::printf("  llvmpipe triangles      %10.2f Mtri/s (tiny triangles, one draw)\n",
              raster.mtri_per_s);
  std::printf("  llvmpipe fill           %10.1f Mpix/s (flat, depth-tested)\n", raster.mpix_per_s);
  std::printf("  Bullet body-step        %10.3f us (resting box, 10 iterations)\n",
              bullet.us_per_body_step);
  std::printf("  Bullet ray test         %10.1f ns hit, %.1f ns miss (convex cast, one box)\n",
              bullet.ns_per_ray_box_hit, bullet.ns_per_ray_box_miss);
  std::printf("  memory copy             %10.2f GB/s (read + write)\n", mem_gb_s);

  struct Row {
    const char* stage;
    std::string work;
    const char* limit;
    double bound_ms, measured_ms;
  };
  char buf[160];
  std::vector<Row> rows;
  std::snprintf(buf, sizeof buf, "%d steps x %d bodies", steps_per_tick, bodies);
  rows.push_back({"physics step", buf, "Bullet body-step",
                  1e-3 * steps_per_tick * bodies * bullet.us_per_body_step,
                  1e3 * steps_per_tick * step_s});
  // The filtered query's floor: the Bullet ray tests it cannot skip (ray_filter.h), at the
  // one-box cost (the mean of hit and miss).
  std::snprintf(buf, sizeof buf, "%ld rays, %.0f Bullet tests", rays_per_tick, tests_per_tick);
  rows.push_back(
      {"laser + sonar", buf, "Bullet ray test",
       1e-6 * tests_per_tick * 0.5 * (bullet.ns_per_ray_box_hit + bullet.ns_per_ray_box_miss),
       1e3 * scans_s});
  std::snprintf(buf, sizeof buf, "%zu views, %.0f tri sent + %.0f px each", views.size(),
                tris_per_view, pixels_per_view);
  // Fill only: most submitted triangles lie outside a view and are clipped before setup, so
  // the triangle rate gives no bound on their own.
  rows.push_back(
      {"render views", buf, "fill rate",
       1e3 * static_cast<double>(views.size()) * pixels_per_view / (raster.mpix_per_s * 1e6),
       1e3 * render_s});
  std::snprintf(buf, sizeof buf, "%zu x %.0f kB read", views.size(), 4e-3 * pixels_per_view);
  rows.push_back(
      {"blob detection", buf, "memory bandwidth",
       1e3 * static_cast<double>(views.size()) * 4.0 * pixels_per_view / (mem_gb_s * 1e9 / 2.0),
       1e3 * vision_s});

  std::printf("\none %g Hz control tick of %s (%d robots)\n", world.controller.rate_hz,
              world.name.c_str(), n);
  std::printf("  %-15s %-42s %-17s %10s %11s %9s\n", "stage", "work per tick", "limit", "bound ms",
              "measured ms", "fraction");
  for (const Row& r : rows)
    std::printf("  %-15s %-42s %-17s %10.3f %11.3f %8.1f%%\n", r.stage, r.work.c_str(), r.limit,
                r.bound_ms, r.measured_ms, 100.0 * r.bound_ms / r.measured_ms);
  return 0;
}
