#include "batch/slurm_backend.h"

#include "batch/blocked_signals.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>

#include "batch/arg_error.h"
#include "batch/process.h"
#include "batch/progress.h"
#include "batch/tasks.h"
#include "core/diagnostics.h"
#include "io/atomic_file.h"

namespace formsim::batch {

namespace fs = std::filesystem;

namespace {

constexpr const char* kScriptName = "formsim.sbatch";
constexpr const char* kLogDir = "slurm-logs";
// How long Slurm may fail to answer before formsim gives up following the array (the array
// itself goes on; running formsim again with the same --out collects or resubmits).
constexpr double kMaxSilence_s = 300;

void check_line(const std::string& what, const std::string& text) {
  if (text.find_first_of("\r\n") != std::string::npos)
    throw ArgError(what + " holds a line break: it cannot go into the sbatch script");
}

// An #SBATCH value: plain, or in double quotes (sbatch strips them) when it holds blanks.
std::string sbatch_value(const std::string& v) {
  return v.find_first_of(" \t") == std::string::npos ? v : "\"" + v + "\"";
}

std::string last_line(const std::string& text) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  const std::size_t nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

}  // namespace

std::string sbatch_script(const SbatchScript& s) {
  const SlurmOptions& o = s.options;
  const std::string out = s.out.string();
  check_line("--out", out);
  if (out.find_first_of("\"\\%") != std::string::npos)
    throw ArgError("--out '" + out + "' holds '\"', '\\' or '%', which sbatch's --output reads");
  check_line("--formsim-bin", o.formsim_bin.string());
  for (const auto& [what, v] :
       {std::pair<const char*, const std::string&>{"--slurm-partition", o.partition},
        {"--slurm-time", o.time_limit},
        {"--slurm-mem", o.mem},
        {"--slurm-account", o.account},
        {"the job name", s.name}})
    check_line(what, v);
  for (const auto& a : o.extra_args) check_line("--slurm-arg", a);
  if (o.cpus_per_task < 1) throw ArgError("--slurm-cpus-per-task must be at least 1");
  if (o.chunk < 1) throw ArgError("--chunk must be at least 1");

  const std::size_t runs_per_chunk = o.chunk;
  std::string t = "#!/bin/bash\n";
  t += "# formsim " + s.tool + " '" + s.name + "': " + std::to_string(s.tasks) + " tasks (runs), " +
       std::to_string(runs_per_chunk) + " per array task; this submission runs array tasks " +
       array_spec(s.array, 0) + ".\n";
  t += "# Written by `formsim " + s.tool +
       " --backend slurm`, which submits it and follows it. To resubmit it by hand:\n";
  t += "#   sbatch " + shell_quote((s.out / kScriptName).string()) + "\n";
  t += "# then `formsim collect " + shell_quote(out) +
       "` writes runs.csv, report.json and report.md.\n";
  t += "# Array task I runs tasks I*" + std::to_string(runs_per_chunk) + " .. I*" +
       std::to_string(runs_per_chunk) + "+" + std::to_string(runs_per_chunk - 1) +
       " of plan.json (list them: `formsim " + s.tool + " ... --list-tasks`).\n";
  t += "#SBATCH --job-name=" + sbatch_value(s.name) + "\n";
  t += "#SBATCH --array=" + array_spec(s.array, o.max_running) + "\n";
  t += "#SBATCH --output=" + sbatch_value(out + "/" + kLogDir + "/%A_%a.out") + "\n";
  t += "#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.partition.empty()) t += "#SBATCH --partition=" + sbatch_value(o.partition) + "\n";
  if (!o.time_limit.empty()) t += "#SBATCH --time=" + sbatch_value(o.time_limit) + "\n";
  if (!o.mem.empty()) t += "#SBATCH --mem=" + sbatch_value(o.mem) + "\n";
  if (!o.account.empty()) t += "#SBATCH --account=" + sbatch_value(o.account) + "\n";
  for (const auto& a : o.extra_args) t += "#SBATCH " + a + "\n";
  t += "\n# llvmpipe renders with the task's CPUs (a run's outputs do not depend on the count).\n";
  t += "export LP_NUM_THREADS=\"${LP_NUM_THREADS:-${SLURM_CPUS_PER_TASK:-1}}\"\n";
  t += "exec " + shell_quote(o.formsim_bin.string()) + " run-task " + shell_quote(out) +
       " --chunk " + std::to_string(runs_per_chunk) + " --task-from-env SLURM_ARRAY_TASK_ID" +
       (o.process_per_run ? " --process-per-run" : "") + "\n";
  return t;
}

std::map<std::size_t, std::string> parse_array_states(const std::string& scontrol_output) {
  std::map<std::size_t, std::string> states;
  std::stringstream lines(scontrol_output);
  for (std::string line; std::getline(lines, line);) {
    std::string task, state;
    std::stringstream words(line);
    for (std::string w; words >> w;) {
      if (w.rfind("ArrayTaskId=", 0) == 0) task = w.substr(12);
      if (w.rfind("JobState=", 0) == 0) state = w.substr(9);
    }
    if (task.empty() || state.empty() || task.find_first_not_of("0123456789") != std::string::npos)
      continue;
    states[std::stoul(task)] = state;
  }
  return states;
}

std::string parse_job_id(const std::string& sbatch_output) {
  std::string id = last_line(sbatch_output);
  if (const std::size_t semi = id.find(';'); semi != std::string::npos) id.resize(semi);
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) return {};
  return id;
}

PoolOutcome run_slurm(const std::vector<Job>& jobs, const fs::path& out, const SlurmOptions& o,
                      const SlurmRun& run, int* jobs_at_once) {
  const std::string tool = "formsim " + run.tool;
  PoolOutcome outcome;
  outcome.runs.resize(jobs.size());
  // As the pool does: done runs are kept; the others run again and lose their old failures.
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::optional<RunRow> r;
    if (!has_failure(jobs[i])) r = read_summary(jobs[i]);
    if (r) {
      ++outcome.done;
      ++outcome.skipped;
      outcome.failed += r->success ? 0 : 1;
      outcome.runs[i] = std::move(r);
    } else {
      pending.push_back(i);
    }
  }
  if (jobs_at_once) *jobs_at_once = 0;
  Progress progress(run.quiet, static_cast<int>(jobs.size()), 1, run.tool);
  progress.start(outcome.done, outcome.failed);
  if (pending.empty()) return outcome;

  if (!program_exists("sbatch") || !program_exists("squeue") || !program_exists("scontrol") ||
      !program_exists("scancel"))
    throw ArgError(
        "--backend slurm needs sbatch, squeue, scontrol and scancel in PATH (run it on a Slurm "
        "login node; --backend local runs here)");
  SbatchScript script;
  script.tool = run.tool;
  script.name = run.job_name;
  script.out = out;
  script.tasks = jobs.size();
  script.array = chunks_of(pending, o.chunk);
  script.options = o;
  const std::string text = sbatch_script(script);
  for (std::size_t i : pending) clear_failure(jobs[i]);
  std::error_code ec;
  fs::create_directories(out / kLogDir, ec);
  if (ec) throw Error("cannot create '" + (out / kLogDir).string() + "': " + ec.message());
  const fs::path script_path = out / kScriptName;
  io::write_file_atomic(script_path, text);

  // From here a ^C waits for the loop below, which cancels what was submitted (a ^C that killed
  // formsim during sbatch would leave the array running unseen).
  // Blocked while the array is followed, taken with sigtimedwait (the poll sleep).
  std::optional<BlockedSignals> signals;
  signals.emplace(std::initializer_list<int>{SIGINT, SIGTERM});
  const ProcessResult sub = run_process({"sbatch", "--parsable", script_path.string()});
  if (!sub.started) throw ArgError(sub.error);
  const std::string id = parse_job_id(sub.out);
  if (sub.status != 0 || id.empty())
    throw ArgError("sbatch " + script_path.string() +
                   " failed: " + last_line(sub.err.empty() ? sub.out : sub.err));
  if (!run.quiet)
    std::fprintf(stderr,
                 "%s: submitted Slurm job %s: %zu runs in %zu array tasks (--array=%s); "
                 "script %s, logs %s/\n",
                 tool.c_str(), id.c_str(), pending.size(), script.array.size(),
                 array_spec(script.array, o.max_running).c_str(), script_path.c_str(),
                 (out / kLogDir).c_str());

  // Follows the array: finished runs from their directories, the end from squeue.
  std::vector<bool> seen(jobs.size(), false);
  auto scan = [&] {
    for (std::size_t i : pending) {
      if (seen[i]) continue;
      if (!has_failure(jobs[i]) && !fs::exists(jobs[i].dir / "summary.json", ec)) continue;
      std::optional<RunRow> r = read_run(jobs[i]);
      if (!r) continue;  // a summary.json being replaced; the next look reads it
      seen[i] = true;
      ++outcome.done;
      outcome.failed += r->success ? 0 : 1;
      outcome.runs[i] = std::move(r);
      progress.finished(outcome.done, outcome.failed, outcome.runs[i]->wall_s.value_or(0), jobs[i],
                        &*outcome.runs[i]);
    }
  };
  int interrupts = 0;
  int most_running = 0;
  {
    auto last_answer = std::chrono::steady_clock::now();
    for (;;) {
      if (signals->wait(o.poll_s) > 0) {
        ++interrupts;
        break;
      }
      scan();
      const ProcessResult q = run_process({"squeue", "-h", "-r", "-j", id, "-o", "%T"});
      if (q.started && q.status == 0) {
        last_answer = std::chrono::steady_clock::now();
        int running = 0, lines = 0;
        std::stringstream states(q.out);
        for (std::string st; std::getline(states, st);) {
          ++lines;
          running += st == "RUNNING" ? 1 : 0;
        }
        most_running = std::max(most_running, running);
        progress.set_jobs(std::max(1, running));
        if (lines == 0) break;  // the array is over
      } else if (q.started && q.err.find("Invalid job id") != std::string::npos) {
        break;  // over, and already purged from slurmctld's memory
      } else if (std::chrono::duration<double>(std::chrono::steady_clock::now() - last_answer)
                     .count() > kMaxSilence_s) {
        throw Error("squeue has not answered for " + std::to_string(int(kMaxSilence_s)) + " s (" +
                    last_line(q.started ? q.err : q.error) + "); Slurm job " + id +
                    " may still run: run the same command again to follow it");
      }
      progress.tick();
    }
    if (interrupts > 0) {
      const ProcessResult c = run_process({"scancel", id});
      std::size_t not_done = 0;
      for (std::size_t i : pending) not_done += seen[i] ? 0 : 1;
      if (!run.quiet)
        std::fprintf(stderr, "\n%s: interrupted; %s Slurm job %s (%zu runs not done)\n",
                     tool.c_str(), c.started && c.status == 0 ? "cancelled" : "could not cancel",
                     id.c_str(), not_done);
      // Give the cancelled tasks a moment to stop, so that no run finishes after the reports;
      // a second ^C stops waiting.
      for (int k = 0; k < 15; ++k) {
        const ProcessResult q = run_process({"squeue", "-h", "-r", "-j", id, "-o", "%T"});
        if (!q.started || q.status != 0 || q.out.empty()) break;
        if (signals->wait(1) > 0) break;
      }
    }
  }
  signals.reset();
  scan();
  progress.end();
  if (jobs_at_once) *jobs_at_once = std::max(1, most_running);
  if (interrupts > 0) {
    outcome.interrupted = outcome.done < static_cast<int>(jobs.size());
    return outcome;
  }

  // What Slurm says of the array tasks that left runs without a row.
  const ProcessResult show = run_process({"scontrol", "show", "job", "-o", id});
  const auto states = show.started && show.status == 0 ? parse_array_states(show.out)
                                                       : std::map<std::size_t, std::string>{};
  for (std::size_t i : pending) {
    const auto st = states.find(i / o.chunk);
    // A worker that Slurm's signal reached before its pool: the pool recorded the signal, but
    // the cause is Slurm's.
    if (outcome.runs[i] && !outcome.runs[i]->success && st != states.end() &&
        st->second != "COMPLETED" &&
        outcome.runs[i]->failure_reason.rfind("worker exited with signal", 0) == 0) {
      const std::string reason =
          "slurm: " + st->second + " (" + outcome.runs[i]->failure_reason + ")";
      record_failure(jobs[i], reason);
      outcome.runs[i]->failure_reason = reason;
      continue;
    }
    if (outcome.runs[i]) continue;
    std::string reason = "slurm: ";
    if (st == states.end())
      reason += "its array task ended without summary.json (state unknown)";
    else if (st->second == "COMPLETED")
      reason += "COMPLETED without summary.json";
    else
      reason += st->second;
    fs::create_directories(jobs[i].dir, ec);  // a task cancelled before it started has none
    record_failure(jobs[i], reason);
    outcome.runs[i] = failed_row(jobs[i], reason);
    ++outcome.done;
    ++outcome.failed;
    progress.finished(outcome.done, outcome.failed, 0, jobs[i], &*outcome.runs[i]);
  }
  return outcome;
}

}  // namespace formsim::batch
