// Whole-trial benchmark: runs each world for a fixed simulated time and prints the real-time
// factor and milliseconds per control tick for each stage. Medians over --repeats runs.
//   formsim_trial_bench [--sim-s 20] [--repeats 3] [--csv FILE] [--set KEY=VALUE ...] [world.yaml
//   ...]
// --set applies to every world, as formsim run's does. The typical noisy camera of issue 14's goal
// (microbench's BM_CameraModel effects):
//   --set camera.effects.read_noise_dn=8 --set camera.effects.shot_noise_dn_per_dn=0.5
//   --set camera.effects.defocus_sigma_px=0.8 --set camera.effects.vignetting=0.3
//   --set camera.effects.jpeg_quality=80 --set camera.effects.distortion.k1=-0.1
// RTF is simulated over wall seconds; RTF/cpu is simulated over this process's CPU seconds (all
// threads, llvmpipe's included): what one core would give, and steadier than wall time on a
// shared machine. --csv writes one row per world, with the calibration workload
// (calibration.h) timed in this process, for scripts/bench-compare.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bench_world.h"
#include "calibration.h"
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
  std::string csv;
  std::vector<std::string> worlds, sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sim-s" && i + 1 < argc)
      sim_s = std::atof(argv[++i]);
    else if (a == "--repeats" && i + 1 < argc)
      repeats = std::atoi(argv[++i]);
    else if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else if (a == "--set" && i + 1 < argc)
      sets.emplace_back(argv[++i]);
    else
      worlds.push_back(a);
  }
  if (worlds.empty()) worlds = {"worlds/follow-n2.yaml", "worlds/demo-diamond-n4.yaml"};
  auto gl = render::GlContext::create(render::EglPlatform::automatic);
  std::printf("renderer: %s (%s)\n", gl->info().renderer.c_str(), gl->info().platform.c_str());
  std::printf("%-28s %6s %8s %8s %9s %9s %9s %9s %9s\n", "world", "robots", "RTF", "RTF/cpu",
              "physics", "render", "vision", "control", "record");
  std::ofstream out;
  if (!csv.empty()) {
    out.open(csv);
    out << "world,robots,sim_s,rtf_wall,rtf_cpu,physics_ms_per_tick,render_ms_per_tick,"
           "vision_ms_per_tick,control_ms_per_tick,record_ms_per_tick,cpu_ms_per_sim_s,"
           "calibration_ns\n";
  }
  for (const auto& rel : worlds) {
    std::vector<std::string> overrides = sets;
    overrides.push_back("duration.max_sim_s=" + std::to_string(sim_s));
    overrides.push_back("duration.conductor_travel_m=1000");
    const model::World world = bench::load(rel, overrides);
    std::vector<double> rtf, rtf_cpu, ph, re, vi, co, rc;
    for (int k = 0; k < repeats; ++k) {
      eval::TrialConfig cfg;
      cfg.seed = static_cast<std::uint64_t>(k + 1);
      eval::Trial trial(world, cfg, *gl);
      const double cpu0 = bench::process_cpu_s();
      const auto s = trial.run().summary;
      const double cpu_s = bench::process_cpu_s() - cpu0;
      const double ticks = std::max(1, s.control_ticks);
      rtf.push_back(s.sim_seconds / s.wall_seconds);
      rtf_cpu.push_back(s.sim_seconds / cpu_s);
      ph.push_back(1e3 * s.stage_times.physics_s / ticks);
      re.push_back(1e3 * s.stage_times.render_s / ticks);
      vi.push_back(1e3 * s.stage_times.vision_s / ticks);
      co.push_back(1e3 * s.stage_times.control_s / ticks);
      rc.push_back(1e3 * s.stage_times.record_s / ticks);
    }
    std::printf("%-28s %6zu %7.1fx %7.1fx %7.3fms %7.3fms %7.3fms %7.3fms %7.3fms\n",
                world.name.c_str(), world.robots.size(), median(rtf), median(rtf_cpu), median(ph),
                median(re), median(vi), median(co), median(rc));
    if (out) {
      char row[512];
      std::snprintf(row, sizeof row, "%s,%zu,%g,%.3f,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.0f\n",
                    world.name.c_str(), world.robots.size(), sim_s, median(rtf), median(rtf_cpu),
                    median(ph), median(re), median(vi), median(co), median(rc),
                    1e3 / median(rtf_cpu), bench::calibration_ns());
      out << row;
    }
  }
  return 0;
}
