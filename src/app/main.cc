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
#include "app/run_command.h"
#include "app/worker_command.h"
#include "app/worker_server.h"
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

  app::RunArgs run;
  CLI::App* cmd = app::add_run_command(app, run);

  BatteryArgs battery;
  CLI::App* bat = app.add_subcommand(
      "battery",
      "Run every world x seed as `formsim run` would (in workers that each run one after "
      "another), then write runs.csv, "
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

  CLI::App* wrk = app.add_subcommand(app::kWorkerCommand,
                                     "The battery's and sweep's persistent worker (started by "
                                     "their pool, app/worker_server.h)");
  wrk->group("");  // not listed: users do not start it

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
    return report_after(app::run_command(run), run.report, run.out, run.quiet, "formsim run");
  if (bat->parsed())
    return report_after(battery_command(battery),
                        !battery.no_report && app::runs_whole_plan(battery.batch), battery.out,
                        battery.quiet, "formsim battery");
  if (swp->parsed())
    return report_after(sweep_command(sweep), !sweep.no_report && app::runs_whole_plan(sweep.batch),
                        sweep.out, sweep.quiet, "formsim sweep");
  if (tsk->parsed()) return app::run_task_command(task);
  if (wrk->parsed()) return app::worker_command();
  if (col->parsed()) return app::collect_command(collect);
  if (rpl->parsed()) return app::replay_command(replay);
  if (rep->parsed()) return formsim::app::make_report(report_dir, report_quiet, "formsim report");
  return 0;
}
