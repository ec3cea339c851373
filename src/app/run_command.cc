#include "app/run_command.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/load_world.h"
#include "app/plugin_crash.h"
#include "app/record_replay.h"
#include "app/worker_command.h"
#include "core/diagnostics.h"
#include "eval/trial.h"
#include "io/atomic_file.h"
#include "io/input_limits.h"
#include "io/trial_record.h"
#include "io/world_json.h"
#include "io/yaml_schema.h"
#include "plugin/plugin_set.h"

namespace formsim::app {
namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

render::EglPlatform parse_platform(const std::string& s) {
  if (s == "surfaceless") return render::EglPlatform::surfaceless;
  if (s == "device") return render::EglPlatform::device;
  return render::EglPlatform::automatic;
}

// A video's or recording's target must be a file (or nothing yet) in a directory we can write:
// the writer renames its temporary onto it at the end, which would replace a device or fail on
// a directory. `what`: "the video", "the recording".
void check_file_target(const std::filesystem::path& path, const std::string& what) {
  namespace fs = std::filesystem;
  const std::string head = "cannot write " + what + " to '" + path.string() + "': ";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) throw Error(head + "it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st)) throw Error(head + "it is not a regular file");
  if (!path.has_filename()) throw Error(head + "the path names no file");
  try {
    io::prepare_output_dir(path.has_parent_path() ? path.parent_path() : fs::path("."));
  } catch (const Error& e) {
    throw Error(head + e.what());
  }
}

}  // namespace

CLI::App* add_run_command(CLI::App& app, RunArgs& run) {
  // The flags that batteries and sweeps pass to their workers are named in app/worker_command.h.
  namespace flags = run_flags;
  CLI::App* cmd =
      app.add_subcommand(flags::kCommand, "Run one trial of a world file and write its outputs.");
  cmd->add_option("world", run.world, "World file (YAML), see docs/world-format.md")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option(flags::kOut, run.out,
                  "Output directory: trajectory.csv, formation.csv, perception.csv, summary.json")
      ->required();
  // A seed is a decimal whole number that fits 64 bits; left to CLI11, "-1" wraps round and
  // 2^64 saturates, so two different arguments would give the same run.
  const CLI::Validator seed_check(
      [](std::string& text) -> std::string {
        std::uint64_t value = 0;
        const char* end = text.data() + text.size();
        const auto [at, ec] = std::from_chars(text.data(), end, value);
        if (text.empty() || ec != std::errc() || at != end)
          return "the seed must be a whole number from 0 to 18446744073709551615, not '" + text +
                 "'";
        return "";
      },
      "SEED");
  cmd->add_option(flags::kSeed, run.seed, "Master seed (start headings, noise streams)")
      ->default_val(1)
      ->check(seed_check);
  cmd->add_option(flags::kSet, run.sets,
                  "Override a scalar of the world: dotted.key=value (repeatable), e.g. "
                  "--set camera.width=320 --set formation.initial=line")
      ->allow_extra_args(false);  // one value per --set: a later positional is not swallowed
  CLI::Option* video_opt = cmd->add_option(
      "--video", run.video,
      "Write an H.264 MP4 at simulation time: overhead view (trails, friend links green in "
      "place / red out, the conductor's look-ahead, Definition 1's verdict and the events as "
      "captions) plus one tile per robot camera (detected blob, true centroid of the friend's "
      "marker)");
  cmd->add_option("--record", run.record,
                  "Record every robot's observations (camera frames as PNG) and its controller's "
                  "Commands and Telemetry at every control tick into this file, for formsim "
                  "replay (docs/record-format.md)");
  cmd->add_option("--video-layout", run.video_layout,
                  "What the video shows: both (overhead view and camera tiles), overhead, tiles")
      ->default_val("both")
      ->check(CLI::IsMember({"both", "overhead", "tiles"}))
      ->needs(video_opt);
  cmd->add_option("--video-size", run.video_size,
                  "The video's frame: default (a 480 px high overhead view, 160 x 120 tiles) or "
                  "1080p (1920 x 1080)")
      ->default_val("default")
      ->check(CLI::IsMember({"default", "1080p"}))
      ->needs(video_opt);
  cmd->add_option("--egl", run.egl,
                  "EGL platform: auto (FORMSIM_EGL_PLATFORM, else an NVIDIA device if present, "
                  "else Mesa surfaceless), surfaceless, device")
      ->default_val("auto")
      ->check(CLI::IsMember({"auto", "surfaceless", "device"}));
  cmd->add_option("--perception", run.perception,
                  "What drives the controllers: vision (pixels) or oracle (Stage's geometric "
                  "blobfinder); both are logged in perception.csv. Default: the world's")
      ->check(CLI::IsMember({"vision", "oracle"}));
  cmd->add_flag(std::string("--quiet,") + flags::kQuiet, run.quiet, "Print nothing but errors");
  cmd->add_flag("--no-limits", run.no_limits,
                "Lift the resource limits on inputs (file sizes, YAML nodes, mesh vertices and "
                "triangles, laser beams, solver iterations, physics steps; "
                "docs/world-format.md, Limits)");
  cmd->add_flag("--report", run.report,
                "Then write report.html and figures/ into the output directory (formsim report)");
  add_plugin_flags(cmd, run.plugins);
  return cmd;
}

int run_command(const RunArgs& a, RunHost* host) {
  std::vector<std::string> sets;
  try {
    // First, so that a --set of the user's may add to a robot's plugin (its params).
    sets = plugin_overrides(a.plugins);
  } catch (const batch::ArgError& e) {
    std::cerr << "formsim: error: " << io::yaml::escape(e.what()) << '\n';
    return kExitBadInput;
  }
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  if (!a.perception.empty()) sets.push_back(std::string("perception=").append(a.perception));
  // Every plugin loaded and checked now: one that cannot be used is bad input, not a failed run.
  const auto loaded = load_world_and_plugins(
      a.world, sets, a.no_limits ? io::InputLimits::none() : io::InputLimits{});
  if (!loaded) return kExitBadInput;
  const model::World* const world = &loaded->world;
  const plugin::PluginSet& plugins = loaded->plugins;
  if (host) host->plugins_loaded = !plugins.empty();
  // Where the outputs go is checked before the trial, so that a bad --out or --video costs no
  // simulation and exits as bad input.
  try {
    io::prepare_output_dir(a.out);
    if (!a.video.empty()) check_file_target(a.video, "the video");
    if (!a.record.empty()) check_file_target(a.record, "the recording");
  } catch (const Error& e) {
    std::cerr << "formsim: error: " << io::yaml::escape(e.what()) << '\n';
    return kExitBadInput;
  }
  std::unique_ptr<render::GlContext> own_gl;
  std::unique_ptr<render::GlContext>& gl = host ? host->gl : own_gl;
  if (gl && host->gl_platform != a.egl) gl.reset();  // made for another --egl
  try {
    if (!gl) gl = render::GlContext::create(parse_platform(a.egl));
    if (host) host->gl_platform = a.egl;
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
  if (!plugins.empty()) {
    install_plugin_crash_handler(a.out, world->name, a.seed);
    cfg.make_controller = [&plugins](int id) { return plugins.make_controller(id); };
    cfg.make_detector = [&plugins](int id) { return plugins.make_detector(id); };
  }
  if (!a.video.empty()) cfg.video_path = a.video;
  // The flags' values were checked when parsed.
  cfg.video_layout.panes = eval::parse_video_panes(a.video_layout).value_or(eval::VideoPanes::both);
  if (a.video_size == "1080p") {
    cfg.video_layout.frame_width_px = eval::kVideo1080pWidthPx;
    cfg.video_layout.frame_height_px = eval::kVideo1080pHeightPx;
  }
  try {
    std::unique_ptr<record::RecordingWriter> recording;
    if (!a.record.empty()) {
      recording = std::make_unique<record::RecordingWriter>(
          a.record, recording_header(a.world, sets, a.seed));
      cfg.tap = recording_tap(*recording);
    }
    io::write_world_json(a.out, *world);  // before the run: summary.json still comes last
    eval::Trial trial(*world, cfg, *gl);
    io::TrialRecord record = trial.run();
    io::write_trial_outputs(a.out, record);
    keep_written_summary();              // a crash while exiting must not replace it
    if (recording) recording->finish();  // also of a failed trial: it replays up to the failure
    if (!record.video_error.empty()) {
      // The outputs record the failed trial; the missing video makes the command fail.
      std::cerr << "formsim: error: " << record.video_error << '\n';
      return kExitFailure;
    }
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

}  // namespace formsim::app
