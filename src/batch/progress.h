#pragma once
// The progress line of the battery and the sweep, whichever backend runs the workers:
// "[done/total] F failed, ETA ..." on stderr, one line per finished run, or redrawn in place on
// a terminal.
#include <chrono>
#include <string>

#include "batch/job.h"
#include "batch/summary_reader.h"

namespace formsim::batch {

class Progress {
 public:
  // `jobs`: workers at once, for the ETA.
  Progress(bool quiet, int total, int jobs, std::string tool);

  // A run finished after wall_s seconds; `run` is its row (nullptr: say nothing of it).
  void finished(int done, int failed, double wall_s, const Job& job, const RunRow* run);
  // Before the first run: how many were done already.
  void start(int done, int failed);
  // Redraws the line on a terminal (the ETA counts down).
  void tick();
  void end();
  void set_jobs(int jobs) { jobs_ = jobs; }

 private:
  std::string head() const;
  void redraw() const;

  bool quiet_, tty_;
  int total_, jobs_;
  std::string tool_;
  int done_ = 0, failed_ = 0, timed_ = 0;
  double wall_sum_ = 0, eta_at_finish_ = -1;
  std::chrono::steady_clock::time_point last_finish_;
};

}  // namespace formsim::batch
