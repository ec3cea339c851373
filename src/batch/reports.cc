#include "batch/reports.h"

#include "io/atomic_file.h"

namespace formsim::batch {

Reports render_reports(const Plan& plan, const std::vector<RunRow>& rows, const Totals& totals,
                       const PaperTables& paper) {
  if (plan.is_battery())
    return {battery_runs_csv(rows), battery_report_json(plan, rows, paper, totals),
            battery_report_md(plan, rows, paper, totals)};
  return {sweep_runs_csv(plan, rows), sweep_report_json(plan, rows, totals),
          sweep_report_md(plan, rows, totals)};
}

Collected write_reports(const Plan& plan, const std::filesystem::path& out, const Invocation& inv,
                        const PaperTables& paper) {
  Collected c;
  const std::vector<Job> jobs = jobs_of(plan, out);
  for (const auto& job : jobs)
    if (auto r = read_run(job)) {
      c.totals.failed += r->success ? 0 : 1;
      c.rows.push_back(std::move(*r));
    }
  static_cast<Invocation&>(c.totals) = inv;
  c.totals.planned = static_cast<int>(jobs.size());
  c.totals.done = static_cast<int>(c.rows.size());
  const Reports r = render_reports(plan, c.rows, c.totals, paper);
  io::write_file_atomic(out / "runs.csv", r.runs_csv);
  io::write_file_atomic(out / "report.json", r.report_json);
  io::write_file_atomic(out / "report.md", r.report_md);
  return c;
}

}  // namespace formsim::batch
