// The Python bridge's cost per robot per control tick: one formsim_controller_step of
// libformsim_python_bridge.so on a follow-n2-sized observation (160x120 frame, 181 laser beams,
// 8 sonars, one blob), through dlopen as the plugin loader does. Not run by ctest; see README.
#include <benchmark/benchmark.h>
#include <dlfcn.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "formsim/plugin.h"

namespace {

struct Bridge {
  using Create = decltype(&formsim_controller_create);
  using Step = decltype(&formsim_controller_step);
  using Destroy = decltype(&formsim_controller_destroy);
  Create create = nullptr;
  Step step = nullptr;
  Destroy destroy = nullptr;

  Bridge() {
    void* lib = dlopen(FORMSIM_PYTHON_BRIDGE, RTLD_NOW | RTLD_GLOBAL);
    if (lib == nullptr) {
      std::fprintf(stderr, "dlopen: %s\n", dlerror());
      std::exit(1);
    }
    create = reinterpret_cast<Create>(dlsym(lib, "formsim_controller_create"));
    step = reinterpret_cast<Step>(dlsym(lib, "formsim_controller_step"));
    destroy = reinterpret_cast<Destroy>(dlsym(lib, "formsim_controller_destroy"));
  }
  static Bridge& get() {
    static Bridge b;
    return b;
  }
};

void run(benchmark::State& state, const char* class_name) {
  Bridge& b = Bridge::get();
  char error[512] = {};
  const std::string file = FORMSIM_SOURCE_DIR "/benchmarks/python_bridge_controller.py";
  const formsim_param params[] = {{"file", file.c_str()}, {"class", class_name}};
  void* controller = b.create(2, params, 2, error, sizeof error);
  if (controller == nullptr) {
    state.SkipWithError(error);
    return;
  }
  constexpr int kWidth = 160, kHeight = 120;
  std::vector<std::uint8_t> rgba(kWidth * kHeight * 4, 128);
  std::vector<double> laser(181, 2.0), sonar(8, 1.5);
  const formsim_blob blob{1, 80.5, 60.5, 120.0, 70, 50, 91, 71};
  const std::int32_t heartbeats[] = {1};
  formsim_observation obs{};
  obs.t_s = 1.0;
  obs.robot_id = 2;
  obs.camera_fresh = 1;
  obs.blobs = &blob;
  obs.n_blobs = 1;
  obs.fx_px = obs.fy_px = 176.0;
  obs.cx_px = 80.0;
  obs.cy_px = 60.0;
  obs.image = {rgba.data(), kWidth, kHeight, kWidth * 4};
  obs.laser_ranges_m = laser.data();
  obs.n_laser = static_cast<std::int32_t>(laser.size());
  obs.laser_fov_rad = 3.14159;
  obs.laser_range_max_m = 8.0;
  obs.sonar_ranges_m = sonar.data();
  obs.n_sonar = static_cast<std::int32_t>(sonar.size());
  obs.heartbeat_ids = heartbeats;
  obs.n_heartbeats = 1;
  for (auto _ : state) {
    formsim_command cmd{};
    cmd.friend_id = -1;
    if (b.step(controller, &obs, &cmd, error, sizeof error) != 0) {
      state.SkipWithError(error);
      break;
    }
    benchmark::DoNotOptimize(cmd);
  }
  b.destroy(controller);
}

void BM_PythonBridgeIdle(benchmark::State& state) { run(state, "Idle"); }
void BM_PythonBridgeReader(benchmark::State& state) { run(state, "Reader"); }
BENCHMARK(BM_PythonBridgeIdle)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PythonBridgeReader)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
