#pragma once
// The worker pool of the battery and the sweep: at most `jobs` worker processes at once, each in
// its own process group, progress with ETA, resume, failed rows and interrupts. A worker is
// either one process per job or a persistent worker that runs job after job, sent over a socket
// (batch/worker_protocol.h). Linux only (fork/execve/waitpid).
//
// The pool does not know what a worker is: the WorkerCommand of its options turns a job into
// the argv to execute, and `server` is the argv of a persistent worker (src/app defines both:
// `formsim run` and `formsim worker`).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "batch/arg_error.h"
#include "batch/job.h"
#include "batch/summary_reader.h"

namespace formsim::batch {

// A job -> the worker's argv; argv[0] is the program to execute (a path). It must make the
// worker write job.dir/summary.json.
using WorkerCommand = std::function<std::vector<std::string>(const Job&)>;

struct PoolOptions {
  int jobs = 2;
  WorkerCommand command;
  // The argv of a persistent worker; empty: one process per job. It is sent each job's
  // command(job) without argv[0], and answers with the exit status that command would have.
  // A worker that dies takes the job it was running with it (a failed row, as a crashed process
  // would give) and a new one starts for the next job; but a job whose worker had run others
  // before it and died by a signal runs once more, in a new worker (DIR/worker-crash.txt says
  // so): a reused worker carries the state of the runs before.
  std::vector<std::string> server;
  bool quiet = false;            // no progress lines
  std::string tool = "battery";  // messages read "formsim <tool>: ..."
};

struct PoolOutcome {
  std::vector<std::optional<RunRow>> runs;  // per job; nullopt: not done (interrupted)
  int done = 0;                             // jobs with a row (now or before)
  int failed = 0;                           // of those, unsuccessful
  int skipped = 0;                          // already had a summary.json
  bool interrupted = false;                 // SIGINT/SIGTERM stopped it before every job was done
};

// Runs the jobs whose dir/summary.json is missing or garbled, `jobs` at once, in workers of their
// own process groups with each job's stdout and stderr in dir/worker.log (kept when not empty),
// LP_NUM_THREADS=1 when jobs > 1 unless set, GLIBC_TUNABLES=glibc.malloc.hugetlb=1 unless set. A
// worker that crashes, exits non-zero or writes no readable summary.json gives a failed row with
// the reason, recorded in its directory (record_failure; a job that runs again loses its old record
// first). Progress goes to stderr: "[done/total] F failed, ETA ..." (one line per finished run, or
// redrawn on a terminal). The first SIGINT or SIGTERM stops launching and waits for the running
// workers; the second terminates them (their runs are not done, nor are those of workers killed by
// a signal after the first). A persistent worker with no job left is ended by closing its socket.
// Throws ArgError for jobs < 1, formsim::Error on I/O errors or without a command.
PoolOutcome run_pool(const std::vector<Job>& jobs, const PoolOptions& options);

}  // namespace formsim::batch
