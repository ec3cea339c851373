#pragma once
// The Slurm backend of the battery and the sweep: the plan's missing and failed tasks as one
// array job. formsim writes DIR/formsim.sbatch (readable, resubmittable by hand: `sbatch
// DIR/formsim.sbatch`), submits it with `sbatch --parsable`, and follows the array from the run
// directories (what is done) and `squeue` (whether anything is still queued or running). Each
// array task is `formsim run-task DIR --chunk C --task-from-env SLURM_ARRAY_TASK_ID`, which runs
// its chunk of DIR/plan.json through the worker pool with the same `formsim run` command line as
// the local backend, so a run's outputs do not depend on the backend.
//
// An array task that ends without its runs' summary.json (time limit, node failure, scancel)
// gives them failed rows with Slurm's state as the reason ("slurm: CANCELLED"), read from
// `scontrol show job -o`. ^C (SIGINT, SIGTERM) cancels the array with `scancel`; its runs that
// were not done stay not done.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "batch/job.h"
#include "batch/pool.h"

namespace formsim::batch {

struct SlurmOptions {
  std::string partition, time_limit, mem, account;  // empty: the cluster's default
  int cpus_per_task = 1;
  std::vector<std::string> extra_args;  // each an #SBATCH line, e.g. "--gres=gpu:1"
  int max_running = 0;                  // the array's %M; 0: no limit
  std::filesystem::path formsim_bin;    // the binary on the nodes (a shared path)
  std::size_t chunk = 1;                // runs per array task
  bool process_per_run = false;         // run-task --process-per-run
  double poll_s = 2;                    // between looks at the run directories and squeue
};

// What the sbatch script is made of.
struct SbatchScript {
  std::string tool;                // "battery" or "sweep"
  std::string name;                // the job's name
  std::filesystem::path out;       // absolute
  std::size_t tasks = 0;           // the plan's
  std::vector<std::size_t> array;  // the array indices (chunks) to run
  SlurmOptions options;
};

// The script's text. Throws ArgError for paths or options that cannot be written into it
// (line breaks, '"', '\\' or '%' in a path).
std::string sbatch_script(const SbatchScript& s);

// `scontrol show job -o ID` -> per array task index, its JobState ("COMPLETED", "CANCELLED",
// "TIMEOUT", ...). Records of pending ranges ("ArrayTaskId=3-7%2") are left out.
std::map<std::size_t, std::string> parse_array_states(const std::string& scontrol_output);

// "123" or "123;cluster" (sbatch --parsable) -> "123"; empty when it is not a job id.
std::string parse_job_id(const std::string& sbatch_output);

struct SlurmRun {
  std::string tool = "sweep";  // messages read "formsim <tool>: ..."
  bool quiet = false;
  std::string job_name;
};

// Submits the jobs that are not done (each of `jobs` is task K = its index; their dirs absolute,
// under `out`) and follows the array to its end. outcome.runs has a row per job that is done.
// `jobs_at_once` gets the most array tasks seen running at once. Throws ArgError when sbatch is
// missing or refuses the job, formsim::Error when Slurm cannot be asked for minutes.
PoolOutcome run_slurm(const std::vector<Job>& jobs, const std::filesystem::path& out,
                      const SlurmOptions& options, const SlurmRun& run, int* jobs_at_once);

}  // namespace formsim::batch
