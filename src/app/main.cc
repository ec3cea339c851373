// The formsim command line.

#include <CLI/CLI.hpp>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/batch_flags.h"
#include "app/load_world.h"
#include "app/plugin_crash.h"
#include "app/plugin_flags.h"
#include "app/record_replay.h"
#include "app/report_command.h"
#include "app/worker_command.h"
#include "batch/paper_tables.h"
#include "batch/plan.h"
#include "batch/runner.h"
#include "batch/spec.h"
#include "core/diagnostics.h"
#include "eval/trial.h"
#include "io/atomic_file.h"
#include "io/input_limits.h"
#include "io/trial_record.h"
#include "io/world_json.h"
#include "io/yaml_schema.h"
#include "plugin/plugin_set.h"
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
  std::string record;  // --record FILE
  std::string video_layout = "both";
  std::string video_size = "default";
  std::string egl = "auto";
  std::string perception;  // empty: the world's
  bool quiet = false;
  bool no_limits = false;
  bool report = false;  // --report: report.html and figures/ at the end
  app::PluginFlags plugins;
};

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

int run_command(const RunArgs& a) {
  std::vector<std::string> sets;
  try {
    // First, so that a --set of the user's may add to a robot's plugin (its params).
    sets = app::plugin_overrides(a.plugins);
  } catch (const batch::ArgError& e) {
    std::cerr << "formsim: error: " << io::yaml::escape(e.what()) << '\n';
    return kExitBadInput;
  }
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  if (!a.perception.empty()) sets.push_back(std::string("perception=").append(a.perception));
  // Every plugin loaded and checked now: one that cannot be used is bad input, not a failed run.
  const auto loaded = app::load_world_and_plugins(
      a.world, sets, a.no_limits ? io::InputLimits::none() : io::InputLimits{});
  if (!loaded) return kExitBadInput;
  const model::World* const world = &loaded->world;
  const plugin::PluginSet& plugins = loaded->plugins;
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
  if (!plugins.empty()) {
    app::install_plugin_crash_handler(a.out, world->name, a.seed);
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
          a.record, app::recording_header(a.world, sets, a.seed));
      cfg.tap = app::recording_tap(*recording);
    }
    io::write_world_json(a.out, *world);  // before the run: summary.json still comes last
    eval::Trial trial(*world, cfg, *gl);
    io::TrialRecord record = trial.run();
    io::write_trial_outputs(a.out, record);
    app::keep_written_summary();         // a crash while exiting must not replace it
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

struct BatteryArgs {
  std::vector<std::string> paths;
  int seeds = 10;
  int jobs = 2;
  std::string out;
  std::vector<std::string> sets;
  std::string paper_tables;
  std::string perception;
  bool quiet = false;
  app::BatchFlags batch;
  bool no_report = false;
  app::PluginFlags plugins;
};

int battery_command(const BatteryArgs& a) {
  namespace fs = std::filesystem;
  auto bad = [](const std::string& message) {
    std::cerr << "formsim battery: error: " << message << '\n';
    return kExitBadInput;
  };
  std::vector<fs::path> worlds;
  try {
    worlds = batch::expand_world_paths(a.paths);
  } catch (const batch::ArgError& e) {
    return bad(e.what());
  }
  for (const auto& s : a.sets) {
    if (s.find('=') == std::string::npos || s.front() == '=') {
      std::string m = "--set '";
      m += s;
      m += "': expected dotted.key=value";
      return bad(m);
    }
  }
  fs::path tables = a.paper_tables;
  if (tables.empty()) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    std::vector<fs::path> searched;
    if (auto found = batch::find_paper_tables(worlds, exe, &searched)) {
      tables = *found;
    } else {
      std::string m = "cannot find the paper's tables (paper-tables.json); looked in";
      for (const auto& p : searched) {
        m += ' ';
        m += p.string();
      }
      m += "; pass --paper-tables FILE";
      return bad(m);
    }
  }
  batch::RunOptions o;
  try {
    o.paper = batch::load_paper_tables(tables);
  } catch (const std::exception& e) {
    return bad(e.what());
  }
  o.paper_tables = tables;
  std::vector<std::string> sets;
  try {
    sets = app::plugin_overrides(a.plugins);
  } catch (const batch::ArgError& e) {
    return bad(e.what());
  }
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  if (!a.perception.empty()) sets.push_back(std::string("perception=").append(a.perception));
  o.jobs = a.jobs;
  o.out = a.out;
  o.command = app::run_worker_command();
  o.quiet = a.quiet;
  try {
    return app::run_batch(batch::battery_plan(std::move(worlds), a.seeds, std::move(sets)), a.batch,
                          o);
  } catch (const batch::ArgError& e) {
    return bad(e.what());
  }
}

struct SweepArgs {
  std::string spec;
  int jobs = 2;
  std::string out;
  bool quiet = false;
  app::BatchFlags batch;
  bool no_report = false;
  app::PluginFlags plugins;
};

int sweep_command(const SweepArgs& a) {
  Diagnostics diags;
  auto plan = batch::load_sweep_spec(a.spec, diags, /*check_overrides=*/true);
  if (!plan) {
    std::cerr << diags.format_all();
    return kExitBadInput;
  }
  try {
    const std::vector<std::string> plugin_sets = app::plugin_overrides(a.plugins);
    // set_locs runs beside sets (where the spec gave each): these come from no spec line.
    if (plan->set_locs.size() == plan->sets.size())
      plan->set_locs.insert(plan->set_locs.begin(), plugin_sets.size(), SourceLocation{});
    plan->sets.insert(plan->sets.begin(), plugin_sets.begin(), plugin_sets.end());
  } catch (const batch::ArgError& e) {
    std::cerr << "formsim sweep: error: " << e.what() << '\n';
    return kExitBadInput;
  }
  batch::RunOptions o;
  o.jobs = a.jobs;
  o.out = a.out;
  o.command = app::run_worker_command();
  o.quiet = a.quiet;
  return app::run_batch(*plan, a.batch, o);
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file size limit (ulimit -f) a write fails with EFBIG, which the writers report, rather
  // than killing the process mid-file.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "formsim: multi-robot formation control (Fredslund & Mataric) with Bullet physics, EGL "
      "camera rendering and OpenCV blob detection in the loop."};
  app.set_version_flag("--version", "formsim 0.1.0");
  app.require_subcommand(1);

  RunArgs run;
  // The flags that batteries and sweeps pass to their workers are named in app/worker_command.h.
  namespace flags = formsim::app::run_flags;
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
  app::add_plugin_flags(cmd, run.plugins);

  BatteryArgs battery;
  CLI::App* bat = app.add_subcommand(
      "battery",
      "Run every world x seed as a separate `formsim run` worker, then write runs.csv, "
      "report.json and report.md (beside the paper's Tables 1-5). Runs that already have a "
      "summary.json are not run again; ^C stops launching and waits for the running workers.");
  bat->add_option("paths", battery.paths,
                  "World files, or directories whose *.yaml are taken (not recursively)")
      ->required();
  bat->add_option("--seeds", battery.seeds, "Seeds 1..N per world")
      ->default_val(10)
      ->check(CLI::Range(1, 1000000));
  bat->add_option("-j,--jobs", battery.jobs,
                  "Workers at once (each with its own EGL context; LP_NUM_THREADS=1 is set for "
                  "them when above 1, unless set already)")
      ->default_val(2)
      ->check(CLI::Range(1, 1024));
  bat->add_option("--out", battery.out,
                  "Output directory: runs/<world>/seed-<s>/, runs.csv, report.json, report.md "
                  "(required but for --list-tasks)");
  bat->add_option("--set", battery.sets,
                  "Override a scalar of every world: dotted.key=value (repeatable), passed to "
                  "each run")
      ->allow_extra_args(false);  // one value per --set, so that world paths may follow
  bat->add_option("--paper-tables", battery.paper_tables,
                  "The paper's tables (default: data/paper-tables.json found beside the worlds "
                  "or the binary)")
      ->check(CLI::ExistingFile);
  bat->add_option("--perception", battery.perception,
                  "What drives the controllers in every run: vision or oracle (default: each "
                  "world's)")
      ->check(CLI::IsMember({"vision", "oracle"}));
  bat->add_flag("--quiet,-q", battery.quiet, "Print nothing but errors (no progress)");
  app::add_batch_flags(bat, battery.batch);
  app::add_plugin_flags(bat, battery.plugins);
  bat->add_flag("--no-report", battery.no_report,
                "Do not write report.html and figures/ at the end (formsim report)");

  SweepArgs sweep;
  CLI::App* swp = app.add_subcommand(
      "sweep",
      "Run a grid of world overrides (the spec's factors) x worlds x seeds as `formsim run` "
      "workers, then write runs.csv, report.json and report.md (per-level tables with 95 % "
      "intervals). Every override is checked against its worlds before anything runs; runs "
      "that already have a summary.json are not run again. See sweeps/README.md.");
  swp->add_option("spec", sweep.spec, "Sweep spec (YAML), e.g. sweeps/noise.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  swp->add_option("-j,--jobs", sweep.jobs,
                  "Workers at once (each with its own EGL context; LP_NUM_THREADS=1 is set for "
                  "them when above 1, unless set already)")
      ->default_val(2)
      ->check(CLI::Range(1, 1024));
  swp->add_option("--out", sweep.out,
                  "Output directory: runs/<world>/<key=level,...>/seed-<s>/, runs.csv, "
                  "report.json, report.md (required but for --list-tasks)");
  swp->add_flag("--quiet,-q", sweep.quiet, "Print nothing but errors (no progress)");
  swp->add_flag("--no-report", sweep.no_report,
                "Do not write report.html and figures/ at the end (formsim report)");
  app::add_batch_flags(swp, sweep.batch);
  app::add_plugin_flags(swp, sweep.plugins);

  app::RunTaskArgs task;
  CLI::App* tsk = app.add_subcommand(
      "run-task",
      "Run some tasks of the battery or sweep whose --out is DIR (its plan.json), as `formsim "
      "run` workers, without reports: what each array task of --backend slurm runs.");
  tsk->add_option("dir", task.out, "The battery's or sweep's output directory")->required();
  tsk->add_option("-j,--jobs", task.jobs, "Workers at once")
      ->default_val(1)
      ->check(CLI::Range(1, 1024));
  tsk->add_flag("--quiet,-q", task.quiet, "Print nothing but errors (no progress)");
  app::add_task_flags(tsk, task.tasks);

  app::CollectArgs collect;
  CLI::App* col = app.add_subcommand(
      "collect",
      "Rebuild runs.csv, report.json and report.md of a battery's or sweep's output directory "
      "from whatever runs/ holds (the same bytes as the battery or sweep writes), and list the "
      "missing and failed tasks on stdout.");
  col->add_option("dir", collect.out, "The battery's or sweep's output directory")->required();
  col->add_flag("--quiet,-q", collect.quiet, "No summary line");

  app::ReplayArgs replay;
  CLI::App* rpl = app::add_replay_command(app, replay);

  std::string report_dir;
  bool report_quiet = false;
  CLI::App* rep = app.add_subcommand(
      "report",
      "Write DIR/report.html (self-contained, opens offline) and its figures in DIR/figures/ "
      "(SVG, PNG, PDF) for a run, battery or sweep output directory, from its output files "
      "alone. Needs python3 with matplotlib (./scripts/setup installs it).");
  rep->add_option("dir", report_dir, "A formsim run, battery or sweep output directory")
      ->required();
  rep->add_flag("--quiet,-q", report_quiet, "Print nothing but errors");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    // Bad arguments exit with 2, as bad input does elsewhere (--help and --version with 0).
    return rc != 0 ? kExitBadInput : rc;
  }
  using formsim::app::report_after;
  // Task runs and task lists write no reports, so no report.html either.
  if (cmd->parsed())
    return report_after(run_command(run), run.report, run.out, run.quiet, "formsim run");
  if (bat->parsed())
    return report_after(battery_command(battery),
                        !battery.no_report && app::runs_whole_plan(battery.batch), battery.out,
                        battery.quiet, "formsim battery");
  if (swp->parsed())
    return report_after(sweep_command(sweep), !sweep.no_report && app::runs_whole_plan(sweep.batch),
                        sweep.out, sweep.quiet, "formsim sweep");
  if (tsk->parsed()) return app::run_task_command(task);
  if (col->parsed()) return app::collect_command(collect);
  if (rpl->parsed()) return app::replay_command(replay);
  if (rep->parsed()) return formsim::app::make_report(report_dir, report_quiet, "formsim report");
  return 0;
}
