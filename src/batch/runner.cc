#include "batch/runner.h"

#include <cctype>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "batch/aggregate.h"
#include "batch/report_text.h"
#include "batch/reports.h"
#include "core/diagnostics.h"

namespace formsim::batch {

namespace fs = std::filesystem;

void prepare_out_dir(const fs::path& out, const std::string& tool, const char* section,
                     const char* key, const std::vector<std::string>& sets, bool quiet) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("cannot create '" + out.string() + "': " + ec.message());
  if (quiet || !fs::exists(out / "report.json", ec)) return;
  try {
    const auto previous = nlohmann::ordered_json::parse(read_text(out / "report.json"));
    if (previous.at(section).at(key).get<std::vector<std::string>>() != sets)
      std::fprintf(stderr,
                   "formsim %s: warning: %s was made with other fixed overrides; its finished "
                   "runs are kept as they are\n",
                   tool.c_str(), out.string().c_str());
  } catch (const std::exception&) {
  }
}

namespace {

PoolOptions pool_options(const RunOptions& o, const std::string& tool) {
  PoolOptions po;
  po.jobs = o.jobs;
  po.command = o.command;
  po.server = o.server;
  po.quiet = o.quiet;
  po.tool = tool;
  return po;
}

}  // namespace

int run_tasks(const std::vector<Job>& jobs, TaskRange range, const PoolOptions& po) {
  const std::vector<Job> chunk(jobs.begin() + static_cast<std::ptrdiff_t>(range.first),
                               jobs.begin() + static_cast<std::ptrdiff_t>(range.last + 1));
  const PoolOutcome pool = run_pool(chunk, po);
  if (!po.quiet)
    std::fprintf(stderr, "formsim %s: tasks %zu-%zu: %d of %zu done (%d done before), %d failed\n",
                 po.tool.c_str(), range.first, range.last, pool.done, chunk.size(), pool.skipped,
                 pool.failed);
  return pool.interrupted ? 130 : 0;
}

int run_plan(const Plan& plan, const RunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string tool = tool_name(plan);
  if (o.jobs < 1) throw ArgError("-j must be at least 1");
  if (plan.worlds.empty() || plan.seeds.empty()) throw ArgError("the " + tool + " has no runs");

  // A Slurm array's tasks run anywhere: every path they get is absolute.
  const fs::path out = o.backend == Backend::slurm ? fs::absolute(o.out) : o.out;
  const std::vector<Job> jobs = jobs_of(plan, out);
  // Resumed with other fixed overrides, the finished runs (whose directories name only the
  // factors) would mix both: prepare_out_dir says so.
  if (plan.is_battery())
    prepare_out_dir(out, tool, "battery", "sets", plan.sets, o.quiet || o.tasks.has_value());
  else
    prepare_out_dir(out, tool, "sweep", "set", plan.sets, o.quiet || o.tasks.has_value());
  PlanFile pf;
  pf.plan = plan;
  pf.cwd = fs::current_path();
  if (!o.paper_tables.empty()) pf.paper_tables = fs::absolute(o.paper_tables);
  std::error_code ec;
  if (o.tasks) {
    // Task runs may be many at once on a shared DIR: the first writes the plan, the others
    // leave it (it is the same text).
    if (!fs::exists(plan_file_path(out), ec)) write_plan_file(out, pf);
    return run_tasks(jobs, *o.tasks, pool_options(o, tool));
  }
  write_plan_file(out, pf);

  PoolOutcome outcome;
  StoredInvocation stored;
  stored.inv.jobs = o.jobs;
  if (o.backend == Backend::slurm) {
    stored.backend = "slurm";
    SlurmRun run;
    run.tool = tool;
    run.quiet = o.quiet;
    // The job's name in squeue: the sweep's name, with what sbatch or a shell could misread
    // replaced.
    run.job_name = "formsim-" + (plan.is_battery() ? std::string("battery") : plan.name);
    for (char& ch : run.job_name)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.')
        ch = '_';
    outcome = run_slurm(absolute_jobs(pf, out), out, o.slurm, run, &stored.inv.jobs);
  } else {
    outcome = run_pool(jobs, pool_options(o, tool));
  }

  stored.inv.skipped = outcome.skipped;
  stored.inv.interrupted = outcome.interrupted;
  stored.inv.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_invocation_file(out, stored);
  const Collected c = write_reports(plan, out, stored.inv, o.paper);

  if (!o.quiet) {
    const Totals& t = c.totals;
    const Times times = plan.is_battery() ? times_of(aggregate(c.rows)) : times_of(c.rows);
    const double rtf = times.wall_s > 0 ? times.sim_s / times.wall_s : 0.0;
    const std::string report = (out / "report.md").string();
    if (plan.is_battery())
      std::fprintf(stderr,
                   "formsim battery: %d of %d runs done, %d failed, in %s (real-time factor "
                   "%.2f); %s\n",
                   t.done, t.planned, t.failed, duration_text(t.wall_s).c_str(), rtf,
                   report.c_str());
    else
      std::fprintf(stderr,
                   "formsim sweep: %d of %d runs done (%d skipped: done before), %d failed, in %s "
                   "(real-time factor %.2f); %s\n",
                   t.done, t.planned, t.skipped, t.failed, duration_text(t.wall_s).c_str(), rtf,
                   report.c_str());
  }
  return c.totals.interrupted ? 130 : 0;
}

Collected collect(const fs::path& out, bool quiet) {
  const PlanFile pf = read_plan_file(out);
  PaperTables paper;
  if (pf.plan.is_battery() && !pf.paper_tables.empty()) paper = load_paper_tables(pf.paper_tables);
  const Invocation inv = read_invocation_file(out).value_or(StoredInvocation{}).inv;
  const Collected c = write_reports(pf.plan, out, inv, paper);
  // The tasks without a row, and the failed ones, by index (for --task / a resubmission).
  const std::vector<Job> jobs = jobs_of(pf.plan, out);
  int missing = 0;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const auto r = read_run(jobs[k]);
    if (r && r->success) continue;
    std::printf("%s\t%s\n", r ? "failed" : "missing", task_line(k, jobs[k]).c_str());
    if (r) std::printf("\t%s\n", r->failure_reason.c_str());
    missing += r ? 0 : 1;
  }
  if (!quiet)
    std::fprintf(stderr, "formsim collect: %d of %d runs done, %d failed, %d missing; %s\n",
                 c.totals.done, c.totals.planned, c.totals.failed, missing,
                 (out / "report.md").string().c_str());
  return c;
}

}  // namespace formsim::batch
