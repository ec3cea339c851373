#include "batch/pool.h"

#include "batch/blocked_signals.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "batch/arg_error.h"
#include "batch/progress.h"
#include "batch/report_text.h"
#include "core/diagnostics.h"

extern char** environ;

namespace formsim::batch {
namespace {

namespace fs = std::filesystem;

struct Worker {
  pid_t pid = -1;
  std::size_t job = 0;
  std::chrono::steady_clock::time_point start;
  bool terminated = false;  // by the pool, after a second interrupt
};

std::string last_line(const std::string& text) {
  std::size_t end = text.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return {};
  const std::size_t begin = text.rfind('\n', end);
  std::string line = text.substr(begin == std::string::npos ? 0 : begin + 1,
                                 end - (begin == std::string::npos ? 0 : begin + 1) + 1);
  if (line.size() > 300) line = line.substr(0, 300) + "...";
  return line;
}

// Starts the worker of a job; stdout and stderr go to DIR/worker.log.
pid_t launch(const PoolOptions& o, const Job& job, const std::vector<std::string>& env,
             const sigset_t& child_mask) {
  std::error_code ec;
  fs::create_directories(job.dir, ec);
  if (ec) throw Error("cannot create '" + job.dir.string() + "': " + ec.message());

  std::vector<std::string> args = o.command(job);
  if (args.empty()) throw Error("the worker command of '" + job.dir.string() + "' is empty");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_copy = env;
  std::vector<char*> envp;
  for (auto& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string log = (job.dir / "worker.log").string();
  const std::string exe = args.front();
  std::string exec_error = "formsim " + o.tool;
  exec_error += ": cannot execute ";
  exec_error += exe;
  exec_error += ": ";
  const pid_t parent = ::getpid();

  const pid_t pid = ::fork();
  if (pid < 0) throw Error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // The worker: its own process group (a terminal's ^C goes to the pool, which lets the
    // running workers finish), killed if the pool dies, the signal mask of before.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    pthread_sigmask(SIG_SETMASK, &child_mask, nullptr);
    // O_CLOEXEC: the worker gets 0, 1 and 2 (dup2 clears the flag there), not these two as well.
    const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (in >= 0) ::dup2(in, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execve(exe.c_str(), argv.data(), envp.data());
    const char* why = std::strerror(errno);
    [[maybe_unused]] ssize_t w = ::write(2, exec_error.data(), exec_error.size());
    w = ::write(2, why, std::strlen(why));
    w = ::write(2, "\n", 1);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that it holds before the parent signals the group
  return pid;
}

std::string exit_reason(int status, const Job& job) {
  std::string reason;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    reason = "worker exited with signal " + std::to_string(sig);
    if (const char* name = ::strsignal(sig)) {
      reason += " (";
      reason += name;
      reason += ")";
    }
    return reason;
  }
  reason = "exit status " + std::to_string(WEXITSTATUS(status));
  const std::string line = last_line(read_text(job.dir / "worker.log"));
  if (!line.empty()) {
    reason += ": ";
    reason += line;
  }
  return reason;
}

}  // namespace

PoolOutcome run_pool(const std::vector<Job>& jobs, const PoolOptions& o) {
  if (o.jobs < 1) throw ArgError("-j must be at least 1");
  if (!o.command) throw Error("formsim " + o.tool + ": no worker command");
  const std::string tool = "formsim " + o.tool;

  // Which runs are done already. The others run again, so their old failures no longer hold.
  PoolOutcome out;
  out.runs.resize(jobs.size());
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::optional<RunRow> r;
    if (!has_failure(jobs[i])) r = read_summary(jobs[i]);
    if (r) {
      out.runs[i] = std::move(r);
      ++out.done;
      ++out.skipped;
      out.failed += out.runs[i]->success ? 0 : 1;
    } else {
      clear_failure(jobs[i]);
      pending.push_back(i);
    }
  }

  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) env.emplace_back(*e);
  if (o.jobs > 1 && std::getenv("LP_NUM_THREADS") == nullptr) env.emplace_back("LP_NUM_THREADS=1");
  // Each worker is a new process whose set-up (Mesa's LLVM, assimp's 16 MB OBJ read buffer)
  // touches tens of MB of fresh memory. Transparent huge pages for malloc's blocks take a run's
  // page faults from about 13 000 to 5 000 (0.28 -> 0.18 s of set-up on a VM where a fault costs
  // 12 us). What a run writes does not depend on it; a user's own GLIBC_TUNABLES wins.
  if (std::getenv("GLIBC_TUNABLES") == nullptr)
    env.emplace_back("GLIBC_TUNABLES=glibc.malloc.hugetlb=1");

  Progress progress(o.quiet, static_cast<int>(jobs.size()), o.jobs, o.tool);
  progress.start(out.done, out.failed);

  int interrupts = 0;
  {
    // Blocked while the pool runs, so that a signal cannot slip in before the wait for a worker.
    const BlockedSignals signals{SIGCHLD, SIGINT, SIGTERM};
    std::vector<Worker> running;
    std::size_t next = 0;
    for (;;) {
      while (interrupts == 0 && next < pending.size() &&
             static_cast<int>(running.size()) < o.jobs) {
        Worker w;
        w.job = pending[next++];
        w.start = std::chrono::steady_clock::now();
        w.pid = launch(o, jobs[w.job], env, signals.old_mask());
        running.push_back(w);
      }
      if (running.empty()) break;

      siginfo_t info;
      const int sig = signals.wait(1.0, &info);
      if (sig == SIGINT || sig == SIGTERM) {
        ++interrupts;
        if (!o.quiet)
          std::fprintf(stderr,
                       interrupts == 1 ? "\n%s: interrupted; waiting for %zu running worker(s) "
                                         "(interrupt again to stop them)\n"
                                       : "\n%s: stopping %zu running worker(s)\n",
                       tool.c_str(), running.size());
        if (interrupts >= 2)
          for (auto& w : running) {
            ::kill(-w.pid, interrupts == 2 ? SIGTERM : SIGKILL);
            w.terminated = true;
          }
        continue;
      }
      // Reap on SIGCHLD, and on every timeout too, in case a notification was merged.
      bool reaped = false;
      for (;;) {
        int status = 0;
        const pid_t pid = ::waitpid(-1, &status, WNOHANG);
        if (pid <= 0) break;
        const auto it = std::find_if(running.begin(), running.end(),
                                     [&](const Worker& w) { return w.pid == pid; });
        if (it == running.end()) continue;  // not one of ours
        reaped = true;
        const Worker w = *it;
        running.erase(it);
        const Job& job = jobs[w.job];
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - w.start).count();
        if (w.terminated) continue;  // stopped by the pool: not done, run again next time
        // Killed by a signal after the pool was interrupted: the same signal reached the worker
        // (a Slurm scancel or time limit signals every process of the task), so it is not done
        // either, and the backend says why.
        if (interrupts > 0 && WIFSIGNALED(status)) continue;
        std::optional<RunRow> r;
        std::string problem;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
          r = read_summary(job, &problem);
        else
          problem = exit_reason(status, job);
        if (!r) {
          r = failed_row(job, problem);
          record_failure(job, problem);
        }
        // An empty log says nothing; keep it only when the worker wrote something.
        std::error_code ec2;
        if (fs::file_size(job.dir / "worker.log", ec2) == 0 && !ec2)
          fs::remove(job.dir / "worker.log", ec2);
        ++out.done;
        out.failed += r->success ? 0 : 1;
        out.runs[w.job] = std::move(r);
        progress.finished(out.done, out.failed, wall, job, &*out.runs[w.job]);
      }
      if (!reaped && sig != SIGCHLD) progress.tick();
    }
  }
  progress.end();
  out.interrupted = interrupts > 0 && out.done < static_cast<int>(jobs.size());
  return out;
}

}  // namespace formsim::batch
