#include "app/batch_flags.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/worker_command.h"
#include "app/worker_server.h"
#include "batch/plan_file.h"
#include "batch/tasks.h"
#include "core/diagnostics.h"

namespace formsim::app {

namespace fs = std::filesystem;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

int bad(const std::string& tool, const std::string& message) {
  std::cerr << "formsim " << tool << ": error: " << message << '\n';
  return kExitBadInput;
}

// The tasks that --task, --task-range or --task-from-env select (at most one of them), or none.
std::optional<batch::TaskRange> selected_tasks(const BatchFlags& f, std::size_t n) {
  const bool from_env = f.task_from_env_opt && f.task_from_env_opt->count() > 0;
  const int given = (f.task.empty() ? 0 : 1) + (f.task_range.empty() ? 0 : 1) + (from_env ? 1 : 0);
  if (given > 1) throw batch::ArgError("give one of --task, --task-range and --task-from-env");
  if (!f.task.empty()) {
    if (f.task.find('-') != std::string::npos)
      throw batch::ArgError("--task '" + f.task + "': expected one task index (--task-range A-B)");
    return batch::parse_task_range(f.task, n, "--task");
  }
  if (!f.task_range.empty()) return batch::parse_task_range(f.task_range, n, "--task-range");
  if (from_env)
    return batch::task_range_from_env([](const char* v) { return std::getenv(v); }, f.task_from_env,
                                      f.chunk, n);
  return std::nullopt;
}

}  // namespace

bool runs_whole_plan(const BatchFlags& f) {
  const bool from_env = f.task_from_env_opt && f.task_from_env_opt->count() > 0;
  return !f.list_tasks && f.task.empty() && f.task_range.empty() && !from_env;
}

namespace {

fs::path self_exe() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec);
}

}  // namespace

void add_task_flags(CLI::App* cmd, BatchFlags& f) {
  cmd->add_option("--task", f.task,
                  "Run task K of the plan only (see --list-tasks; skipped when done), no reports "
                  "(formsim collect DIR writes them)");
  cmd->add_option("--task-range", f.task_range,
                  "Run tasks A-B (both included) only, one after another (-j at once)");
  f.task_from_env_opt =
      cmd->add_option("--task-from-env", f.task_from_env,
                      "Run the chunk of the array index in VAR (default: the first set of "
                      "SLURM_ARRAY_TASK_ID, JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX): "
                      "tasks I*chunk .. I*chunk+chunk-1")
          ->expected(0, 1)
          ->type_name("[VAR]");
  cmd->add_option("--chunk", f.chunk,
                  "Tasks per array index (--task-from-env, --backend slurm): amortises the "
                  "task's start-up for short runs")
      ->default_val(1)
      ->check(CLI::Range(1, 1000000));
  cmd->add_flag("--process-per-run", f.process_per_run,
                "Start a `formsim run` process for every run, rather than workers that run one "
                "after another in the process and EGL context they keep (a run writes the same "
                "bytes either way; a run with plugins always ends its worker)");
}

void add_batch_flags(CLI::App* cmd, BatchFlags& f) {
  cmd->add_flag("--list-tasks", f.list_tasks,
                "Print the plan's tasks, one a line: index, world, overrides, seed, run "
                "directory (tab-separated), and exit");
  add_task_flags(cmd, f);
  cmd->add_option("--backend", f.backend,
                  "local: the worker pool on this machine; slurm: one Slurm array job (see "
                  "docs/cluster.md)")
      ->default_val("local")
      ->check(CLI::IsMember({"local", "slurm"}));
  cmd->add_option("--slurm-partition", f.slurm.partition, "sbatch --partition");
  cmd->add_option("--slurm-time", f.slurm.time_limit, "sbatch --time per array task, e.g. 0:30:00");
  cmd->add_option("--slurm-cpus-per-task", f.slurm.cpus_per_task,
                  "sbatch --cpus-per-task (also LP_NUM_THREADS of the task's runs)")
      ->default_val(1)
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--slurm-mem", f.slurm.mem, "sbatch --mem, e.g. 2G");
  cmd->add_option("--slurm-account", f.slurm.account, "sbatch --account");
  cmd->add_option("--slurm-arg", f.slurm.extra_args,
                  "An extra sbatch option, written as an #SBATCH line (repeatable), e.g. "
                  "--slurm-arg=--gres=gpu:1")
      ->allow_extra_args(false);
  cmd->add_option("--slurm-max-running", f.slurm.max_running,
                  "Array tasks running at once (--array=...%M); 0: no limit")
      ->default_val(0)
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--formsim-bin", f.formsim_bin,
                  "The formsim binary that the nodes run (a shared path; default: this one)");
}

int run_batch(const batch::Plan& plan, const BatchFlags& f, batch::RunOptions o) {
  const std::string tool = batch::tool_name(plan);
  try {
    const std::size_t n = batch::expand_plan(plan).size();
    if (f.list_tasks) {
      const std::vector<batch::Job> jobs = batch::jobs_of(plan, o.out);
      for (std::size_t k = 0; k < jobs.size(); ++k)
        std::cout << batch::task_line(k, jobs[k]) << '\n';
      return 0;
    }
    if (o.out.empty()) return bad(tool, "--out is required (but for --list-tasks)");
    if (!f.process_per_run) o.server = worker_server_argv();
    o.tasks = selected_tasks(f, n);
    if (f.backend == "slurm") {
      if (o.tasks) return bad(tool, "--task, --task-range and --task-from-env run locally");
      o.backend = batch::Backend::slurm;
      o.slurm = f.slurm;
      o.slurm.chunk = f.chunk;
      o.slurm.process_per_run = f.process_per_run;
      o.slurm.formsim_bin = f.formsim_bin.empty() ? self_exe() : fs::absolute(f.formsim_bin);
    }
    return batch::run_plan(plan, o);
  } catch (const batch::ArgError& e) {
    return bad(tool, e.what());
  } catch (const std::exception& e) {
    std::cerr << "formsim " << tool << ": error: " << e.what() << '\n';
    return kExitFailure;
  }
}

int run_task_command(const RunTaskArgs& a) {
  batch::PlanFile pf;
  try {
    pf = batch::read_plan_file(a.out);
  } catch (const std::exception& e) {
    return bad("run-task", e.what());  // not the --out of a battery or sweep: bad input
  }
  try {
    const std::vector<batch::Job> jobs = batch::absolute_jobs(pf, a.out);
    const auto range = selected_tasks(a.tasks, jobs.size());
    if (!range) return bad("run-task", "give --task, --task-range or --task-from-env");
    batch::PoolOptions po;
    po.jobs = a.jobs;
    po.command = run_worker_command();
    if (!a.tasks.process_per_run) po.server = worker_server_argv();
    po.quiet = a.quiet;
    po.tool = batch::tool_name(pf.plan);
    return batch::run_tasks(jobs, *range, po);
  } catch (const batch::ArgError& e) {
    return bad("run-task", e.what());
  } catch (const std::exception& e) {
    std::cerr << "formsim run-task: error: " << e.what() << '\n';
    return kExitFailure;
  }
}

int collect_command(const CollectArgs& a) {
  try {
    batch::collect(a.out, a.quiet);
    return 0;
  } catch (const std::exception& e) {
    return bad("collect", e.what());
  }
}

}  // namespace formsim::app
