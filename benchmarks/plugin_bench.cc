// The cost of a controller plugin per robot per control tick: formsim::Observation -> the C
// observation -> the plugin's step -> formsim::Command + Telemetry (plugin::PluginController),
// with a follow-n2-sized observation. The aim is <= 2 us.
#include <benchmark/benchmark.h>

#include "plugin/plugin_controller.h"

namespace formsim {
namespace {

Observation typical_observation() {
  Observation o;
  o.t_s = 12.5;
  o.robot_id = 2;
  o.camera_fresh = true;
  o.blobs = {{1, 160.0, 120.0, 900.0, 140, 100, 180, 140}};
  o.camera = {300.0, 160.0, 320, 300.0, 120.0, 240};
  o.pan_rad = 0.05;
  o.laser_ranges_m.assign(181, 4.0);  // the world's default laser
  o.laser_ranges_m[90] = 0.3;
  o.laser_fov_rad = 3.14159;
  o.laser_range_max_m = 8.0;
  o.sonar_ranges_m.assign(8, 5.0);
  o.inbox.heartbeats = {{1}, {2}};
  o.inbox.conductor = {{1, "pair"}};
  return o;
}

void BM_PluginControllerStep(benchmark::State& state) {
  const auto lib = plugin::PluginLibrary::open(BENCH_PLUGIN, {true, false});
  plugin::PluginController c(lib, 2, {});
  const Observation o = typical_observation();
  for (auto _ : state) {
    Telemetry tel;
    Command cmd = c.step(o, tel);
    benchmark::DoNotOptimize(cmd);
    benchmark::DoNotOptimize(tel);
  }
}
BENCHMARK(BM_PluginControllerStep);

}  // namespace
}  // namespace formsim

BENCHMARK_MAIN();
