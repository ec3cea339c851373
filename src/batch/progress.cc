#include "batch/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "batch/report_text.h"

namespace formsim::batch {

Progress::Progress(bool quiet, int total, int jobs, std::string tool)
    : quiet_(quiet), tty_(::isatty(2) == 1), total_(total), jobs_(jobs), tool_(std::move(tool)) {}

void Progress::finished(int done, int failed, double wall_s, const Job& job, const RunRow* run) {
  wall_sum_ += wall_s;
  ++timed_;
  last_finish_ = std::chrono::steady_clock::now();
  eta_at_finish_ = timed_ > 0 ? wall_sum_ / timed_ * (total_ - done) / std::max(1, jobs_) : -1;
  done_ = done;
  failed_ = failed;
  if (quiet_) return;
  if (tty_) {
    redraw();
    return;
  }
  std::string line = head();
  if (run) {
    line += "  ";
    line += run->world;
    if (!job.label.empty()) {
      line += ' ';
      line += job.label;
    }
    line += " seed ";
    line += std::to_string(run->seed);
    line += run->success ? ": success" : ": failed (" + run->failure_reason + ")";
  }
  std::fprintf(stderr, "%s\n", line.c_str());
}

void Progress::start(int done, int failed) {
  done_ = done;
  failed_ = failed;
  if (quiet_) return;
  if (done > 0)
    std::fprintf(stderr, "formsim %s: %d of %d runs already done (summary.json present)\n",
                 tool_.c_str(), done, total_);
  if (tty_) redraw();
}

void Progress::tick() {
  if (!quiet_ && tty_) redraw();
}

void Progress::end() {
  if (!quiet_ && tty_) std::fprintf(stderr, "\n");
}

std::string Progress::head() const {
  // Appended piece by piece: GCC 12's -Wrestrict trips over the chained operator+ here.
  std::string s = "[";
  s += std::to_string(done_);
  s += '/';
  s += std::to_string(total_);
  s += "] ";
  s += std::to_string(failed_);
  s += " failed, ETA ";
  if (done_ >= total_) {
    s += "0s";
  } else if (eta_at_finish_ < 0) {
    s += "?";
  } else {
    const double since =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_finish_).count();
    s += duration_text(std::max(0.0, eta_at_finish_ - since));
  }
  return s;
}
void Progress::redraw() const { std::fprintf(stderr, "\r%s\033[K", head().c_str()); }

}  // namespace formsim::batch
