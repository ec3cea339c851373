#include "batch/runner.h"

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

int run_plan(const Plan& plan, const RunOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const std::string tool = tool_name(plan);
  if (o.jobs < 1) throw ArgError("-j must be at least 1");
  if (plan.worlds.empty() || plan.seeds.empty()) throw ArgError("the " + tool + " has no runs");

  const std::vector<Job> jobs = jobs_of(plan, o.out);
  // Resumed with other fixed overrides, the finished runs (whose directories name only the
  // factors) would mix both: prepare_out_dir says so.
  if (plan.is_battery())
    prepare_out_dir(o.out, tool, "battery", "sets", plan.sets, o.quiet);
  else
    prepare_out_dir(o.out, tool, "sweep", "set", plan.sets, o.quiet);

  PoolOptions po;
  po.jobs = o.jobs;
  po.command = o.command;
  po.quiet = o.quiet;
  po.tool = tool;
  const PoolOutcome pool = run_pool(jobs, po);

  Invocation inv;
  inv.jobs = o.jobs;
  inv.skipped = pool.skipped;
  inv.interrupted = pool.interrupted;
  inv.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const Collected c = write_reports(plan, o.out, inv, o.paper);

  if (!o.quiet) {
    const Totals& t = c.totals;
    const Times times = plan.is_battery() ? times_of(aggregate(c.rows)) : times_of(c.rows);
    const double rtf = times.wall_s > 0 ? times.sim_s / times.wall_s : 0.0;
    const std::string report = (o.out / "report.md").string();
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

}  // namespace formsim::batch
