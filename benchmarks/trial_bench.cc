// Whole-trial benchmark: runs each world for a fixed simulated time and prints the real-time
// factor and milliseconds per control tick for each stage. Medians over --repeats runs.
//   formsim_trial_bench [--sim-s 20] [--repeats 3] [world.yaml ...]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_world.h"
#include "eval/trial.h"
#include "render/renderer.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace formsim;
  double sim_s = 20.0;
  int repeats = 3;
  std::vector<std::string> worlds;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sim-s" && i + 1 < argc)
      sim_s = std::atof(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::atoi(argv[++i]);
    else
      worlds.push_back(a);
  }
  if (worlds.empty()) worlds = {"worlds/follow-n2.yaml", "worlds/demo-diamond-n4.yaml"};
  auto gl = render::GlContext::create(render::EglPlatform::automatic);
  std::printf("renderer: %s (%s)\n", gl->info().renderer.c_str(), gl->info().platform.c_str());
  std::printf("%-28s %6s %8s %9s %9s %9s %9s %9s\n", "world", "robots", "RTF", "physics", "render",
              "vision", "control", "record");
  for (const auto& rel : worlds) {
    const model::World world = bench::load(
        rel, {"duration.max_sim_s=" + std::to_string(sim_s), "duration.conductor_travel_m=1000"});
    std::vector<double> rtf, ph, re, vi, co, rc;
    for (int k = 0; k < repeats; ++k) {
      eval::TrialConfig cfg;
      cfg.seed = static_cast<std::uint64_t>(k + 1);
      eval::Trial trial(world, cfg, *gl);
      const auto s = trial.run().summary;
      const double ticks = std::max(1, s.control_ticks);
      rtf.push_back(s.sim_seconds / s.wall_seconds);
      ph.push_back(1e3 * s.stage_times.physics_s / ticks);
      re.push_back(1e3 * s.stage_times.render_s / ticks);
      vi.push_back(1e3 * s.stage_times.vision_s / ticks);
      co.push_back(1e3 * s.stage_times.control_s / ticks);
      rc.push_back(1e3 * s.stage_times.record_s / ticks);
    }
    std::printf("%-28s %6zu %7.1fx %7.3fms %7.3fms %7.3fms %7.3fms %7.3fms\n", world.name.c_str(),
                world.robots.size(), median(rtf), median(ph), median(re), median(vi), median(co),
                median(rc));
  }
  return 0;
}
