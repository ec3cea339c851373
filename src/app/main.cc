// The formsim command line.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "eval/trial.h"
#include "io/trial_record.h"
#include "io/world_loader.h"
#include "render/renderer.h"

namespace {

using namespace formsim;

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

struct RunArgs {
  std::string world;
  std::string out;
  std::uint64_t seed = 1;
  std::vector<std::string> sets;
  std::string video;
  std::string egl = "auto";
  bool quiet = false;
};

render::EglPlatform parse_platform(const std::string& s) {
  if (s == "surfaceless") return render::EglPlatform::surfaceless;
  if (s == "device") return render::EglPlatform::device;
  return render::EglPlatform::automatic;
}

int run_command(const RunArgs& a) {
  Diagnostics diags;
  auto world = io::load_world(a.world, a.sets, diags);
  if (!world) {
    std::cerr << diags.format_all();
    return kExitBadInput;
  }
  std::unique_ptr<render::GlContext> gl;
  try {
    gl = render::GlContext::create(parse_platform(a.egl));
  } catch (const std::exception& e) {
    std::cerr << "formsim: error: " << e.what() << '\n';
    return kExitFailure;
  }
  if (!a.quiet) {
    std::cerr << "formsim: EGL " << gl->info().platform << ", " << gl->info().renderer << ", GL "
              << gl->info().version << '\n';
  }
  eval::TrialConfig cfg;
  cfg.seed = a.seed;
  if (!a.video.empty()) cfg.video_path = a.video;
  try {
    std::filesystem::create_directories(a.out);
    if (!a.video.empty() && std::filesystem::path(a.video).has_parent_path())
      std::filesystem::create_directories(std::filesystem::path(a.video).parent_path());
    eval::Trial trial(*world, cfg, *gl);
    io::TrialRecord record = trial.run();
    io::write_trial_outputs(a.out, record);
    const auto& s = record.summary;
    if (!a.quiet) {
      std::fprintf(
          stderr,
          "formsim: %s seed %llu: %s; %.1f s simulated in %.1f s (%.2fx real time); "
          "ft2 %s m; in formation after ft2 %s%%\n",
          s.world.c_str(), static_cast<unsigned long long>(s.seed),
          s.success ? "success" : ("failed (" + s.failure_reason + ")").c_str(), s.sim_seconds,
          s.wall_seconds, s.wall_seconds > 0 ? s.sim_seconds / s.wall_seconds : 0.0,
          s.ft2_m[0] ? std::to_string(*s.ft2_m[0]).c_str() : "-",
          s.pct_in_formation_after_ft2 ? std::to_string(*s.pct_in_formation_after_ft2).c_str()
                                       : "-");
    }
  } catch (const std::exception& e) {
    std::cerr << "formsim: error: " << e.what() << '\n';
    return kExitFailure;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "formsim: multi-robot formation control (Fredslund & Mataric) with Bullet physics, EGL "
      "camera rendering and OpenCV blob detection in the loop."};
  app.set_version_flag("--version", "formsim 0.1.0");
  app.require_subcommand(1);

  RunArgs run;
  CLI::App* cmd = app.add_subcommand("run", "Run one trial of a world file and write its outputs.");
  cmd->add_option("world", run.world, "World file (YAML), see docs/world-format.md")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", run.out, "Output directory: trajectory.csv, formation.csv, summary.json")
      ->required();
  cmd->add_option("--seed", run.seed, "Master seed (start headings, noise streams)")
      ->default_val(1);
  cmd->add_option("--set", run.sets,
                  "Override a scalar of the world: dotted.key=value (repeatable), e.g. "
                  "--set camera.width=320 --set formation.initial=line");
  cmd->add_option("--video", run.video,
                  "Write an H.264 MP4 at simulation time: overhead view plus one tile per robot "
                  "camera with the detected blob drawn");
  cmd->add_option("--egl", run.egl,
                  "EGL platform: auto (FORMSIM_EGL_PLATFORM, else an NVIDIA device if present, "
                  "else Mesa surfaceless), surfaceless, device")
      ->default_val("auto")
      ->check(CLI::IsMember({"auto", "surfaceless", "device"}));
  cmd->add_flag("--quiet,-q", run.quiet, "Print nothing but errors");

  CLI11_PARSE(app, argc, argv);
  if (cmd->parsed()) return run_command(run);
  return 0;
}
