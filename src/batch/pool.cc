#include "batch/pool.h"

#include "batch/blocked_signals.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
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
#include "batch/worker_protocol.h"
#include "core/diagnostics.h"

extern char** environ;

namespace formsim::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Worker {
  pid_t pid = -1;
  std::optional<std::size_t> job;  // the job it runs now; none: a persistent worker between jobs
  Clock::time_point start;         // of that job
  bool terminated = false;         // by the pool, after a second interrupt
  int sock = -1;                   // a persistent worker's socket; -1: none, or closed
  std::string answer;              // what a persistent worker has sent of its answer so far
  std::string broken;              // why the pool stopped a persistent worker that broke protocol
  int served = 0;                  // jobs a persistent worker has answered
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

fs::path log_path(const Job& job) { return job.dir / "worker.log"; }

void make_job_dir(const Job& job) {
  std::error_code ec;
  fs::create_directories(job.dir, ec);
  if (ec) throw Error("cannot create '" + job.dir.string() + "': " + ec.message());
}

std::vector<std::string> job_argv(const PoolOptions& o, const Job& job) {
  std::vector<std::string> args = o.command(job);
  if (args.empty()) throw Error("the worker command of '" + job.dir.string() + "' is empty");
  return args;
}

// Starts a worker process, its stdout and stderr in `log`; `sock` >= 0 becomes its fd
// kWorkerSocketFd (a persistent worker).
pid_t spawn(const std::string& tool, std::vector<std::string> args, const fs::path& log,
            const std::vector<std::string>& env, const sigset_t& child_mask, int sock) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_copy = env;
  std::vector<char*> envp;
  for (auto& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string log_name = log.string();
  const std::string exe = args.front();
  std::string exec_error = "formsim " + tool;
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
    // Out of the way of 0-3 first, whatever number it has.
    const int s = sock >= 0 ? ::fcntl(sock, F_DUPFD_CLOEXEC, 10) : -1;
    // O_CLOEXEC: the worker gets 0, 1 and 2 (dup2 clears the flag there), not these as well.
    const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (in >= 0) ::dup2(in, 0);
    const int fd = ::open(log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (s >= 0) ::dup2(s, kWorkerSocketFd);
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

// Why a job whose worker said `status` (non-zero) failed: the status and its log's last line.
std::string status_reason(int status, const Job& job) {
  std::string reason = "exit status " + std::to_string(status);
  const std::string line = last_line(read_text(log_path(job)));
  if (!line.empty()) {
    reason += ": ";
    reason += line;
  }
  return reason;
}

std::string exit_reason(int status, const Job& job) {
  if (!WIFSIGNALED(status)) return status_reason(WEXITSTATUS(status), job);
  const int sig = WTERMSIG(status);
  std::string reason = "worker exited with signal " + std::to_string(sig);
  if (const char* name = ::strsignal(sig)) {
    reason += " (";
    reason += name;
    reason += ")";
  }
  return reason;
}

// What the pool keeps of the jobs as they finish.
struct Tally {
  const std::vector<Job>& jobs;
  PoolOutcome& out;
  Progress& progress;

  // Job `index` is over: its summary when the worker succeeded, else a failed row saying
  // `problem`, recorded in its directory.
  void finish(std::size_t index, bool succeeded, std::string problem, Clock::time_point start) {
    const Job& job = jobs[index];
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    std::optional<RunRow> r;
    if (succeeded) r = read_summary(job, &problem);
    if (!r) {
      r = failed_row(job, problem);
      record_failure(job, problem);
    }
    // An empty log says nothing; keep it only when the worker wrote something.
    std::error_code ec;
    if (fs::file_size(log_path(job), ec) == 0 && !ec) fs::remove(log_path(job), ec);
    ++out.done;
    out.failed += r->success ? 0 : 1;
    out.runs[index] = std::move(r);
    progress.finished(out.done, out.failed, wall, job, &*out.runs[index]);
  }
};

// Says so, and after the second one stops the workers (SIGTERM, then SIGKILL).
void on_interrupt(int interrupts, std::vector<Worker>& workers, const std::string& tool,
                  bool quiet) {
  if (!quiet)
    std::fprintf(stderr,
                 interrupts == 1 ? "\n%s: interrupted; waiting for %zu running worker(s) "
                                   "(interrupt again to stop them)\n"
                                 : "\n%s: stopping %zu running worker(s)\n",
                 tool.c_str(), workers.size());
  if (interrupts >= 2)
    for (auto& w : workers) {
      ::kill(-w.pid, interrupts == 2 ? SIGTERM : SIGKILL);
      w.terminated = true;
    }
}

// A worker has exited with `status`: the row of the job it was running, unless that job is not
// done (stopped by the pool, or killed by a signal after the pool was interrupted: the same
// signal reached the worker, as a Slurm scancel or time limit signals every process of the
// task, and the backend says why).
void exited(const Worker& w, int status, int interrupts, Tally& tally) {
  if (!w.job || w.terminated) return;
  if (interrupts > 0 && WIFSIGNALED(status)) return;
  if (!w.broken.empty()) {
    tally.finish(*w.job, false, w.broken, w.start);
    return;
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  tally.finish(*w.job, ok, ok ? std::string() : exit_reason(status, tally.jobs[*w.job]), w.start);
}

// One of `workers` that has exited (its wait status in `status`), or end() when none has.
std::vector<Worker>::iterator reap(std::vector<Worker>& workers, int& status) {
  for (;;) {
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return workers.end();
    const auto it =
        std::find_if(workers.begin(), workers.end(), [&](const Worker& w) { return w.pid == pid; });
    if (it != workers.end()) return it;  // else not one of ours
  }
}

// One process per job.
void run_processes(const std::vector<Job>& jobs, const std::vector<std::size_t>& pending,
                   const PoolOptions& o, const std::vector<std::string>& env, Tally& tally,
                   int& interrupts) {
  // Blocked while the pool runs, so that a signal cannot slip in before the wait for a worker.
  const BlockedSignals signals{SIGCHLD, SIGINT, SIGTERM};
  std::vector<Worker> running;
  std::size_t next = 0;
  for (;;) {
    while (interrupts == 0 && next < pending.size() && static_cast<int>(running.size()) < o.jobs) {
      Worker w;
      w.job = pending[next++];
      const Job& job = jobs[*w.job];
      make_job_dir(job);
      w.start = Clock::now();
      w.pid = spawn(o.tool, job_argv(o, job), log_path(job), env, signals.old_mask(), -1);
      running.push_back(w);
    }
    if (running.empty()) break;

    const int sig = signals.wait(1.0);
    if (sig == SIGINT || sig == SIGTERM) {
      on_interrupt(++interrupts, running, "formsim " + o.tool, o.quiet);
      continue;
    }
    // Reap on SIGCHLD, and on every timeout too, in case a notification was merged.
    bool reaped = false;
    int status = 0;
    for (auto it = reap(running, status); it != running.end(); it = reap(running, status)) {
      reaped = true;
      const Worker w = *it;
      running.erase(it);
      exited(w, status, interrupts, tally);
    }
    if (!reaped && sig != SIGCHLD) tally.progress.tick();
  }
}

void close_socket(Worker& w) {
  if (w.sock >= 0) ::close(w.sock);
  w.sock = -1;
}

// Reads what a persistent worker has sent; a complete answer finishes its job.
void read_answers(Worker& w, Tally& tally) {
  char buf[256];
  while (w.sock >= 0) {
    const ssize_t n = ::recv(w.sock, buf, sizeof buf, MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n <= 0) {  // the worker is exiting; the pool reaps it
      close_socket(w);
      return;
    }
    w.answer.append(buf, static_cast<std::size_t>(n));
    try {
      while (const std::optional<WorkerReply> reply = take_reply(w.answer)) {
        if (w.job) {
          const int status = reply->status;
          tally.finish(*w.job, status == 0,
                       status == 0 ? std::string() : status_reason(status, tally.jobs[*w.job]),
                       w.start);
          w.job.reset();
          ++w.served;
        }
        if (reply->last) {  // it takes no more: its exit is reaped
          close_socket(w);
          return;
        }
      }
    } catch (const Error& e) {
      w.broken = e.what();  // its job fails with this when it has been reaped
      ::kill(-w.pid, SIGKILL);
      close_socket(w);
    }
  }
}

// Gives job `index` to a persistent worker. False when the worker has gone meanwhile: its
// socket is closed then, and the job stays the worker's (the caller takes it back from a worker
// that had run others; a new worker that never read its first job failed with it).
bool send_job(Worker& w, std::size_t index, const PoolOptions& o, const std::vector<Job>& jobs) {
  const Job& job = jobs[index];
  w.job = index;
  w.start = Clock::now();
  make_job_dir(job);
  std::vector<std::string> args = job_argv(o, job);
  args.erase(args.begin());
  if (send_all(w.sock, encode_request({log_path(job).string(), std::move(args)}))) return true;
  close_socket(w);
  return false;
}

// Whether the job of a persistent worker that died by a signal runs again, in a new worker: when
// the worker had run others before it, and the job has not run again already. A run is the same
// bytes in any worker, and a worker that has run others carries their state (the EGL context,
// the heap): in between 1 in 1 000 and 1 in 5 000 runs here, a reused worker crashed inside
// Mesa's llvmpipe while the same run alone succeeded. A crash in a new worker, or a second one,
// is the job's.
bool should_retry(const Worker& w, int status, int interrupts, const std::vector<bool>& retried) {
  return w.job && !w.terminated && interrupts == 0 && w.broken.empty() && WIFSIGNALED(status) &&
         w.served > 0 && !retried[*w.job];
}

// Says so on stderr (unless quiet), and in DIR/worker-crash.txt, which stays beside the run.
void note_retry(const Worker& w, int status, const Job& job, const PoolOptions& o) {
  const std::string why = exit_reason(status, job) + " after " + std::to_string(w.served) +
                          " earlier run(s) in it; the run went again in a new worker";
  record_worker_crash(job, why);
  if (!o.quiet)
    std::fprintf(stderr, "\nformsim %s: %s: %s\n", o.tool.c_str(), job.dir.string().c_str(),
                 why.c_str());
}

// Persistent workers: each runs job after job sent over its socket (batch/worker_protocol.h),
// and a new one starts when one has exited and there is work left.
void run_persistent(const std::vector<Job>& jobs, const std::vector<std::size_t>& pending,
                    const PoolOptions& o, const std::vector<std::string>& env, Tally& tally,
                    int& interrupts) {
  const BlockedSignals signals{SIGCHLD, SIGINT, SIGTERM};
  const int sfd = ::signalfd(-1, &signals.set(), SFD_CLOEXEC | SFD_NONBLOCK);
  if (sfd < 0) throw Error(std::string("signalfd failed: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } const sfd_closer{sfd};
  std::vector<Worker> workers;
  std::vector<std::size_t> queue(pending.rbegin(), pending.rend());  // next job at the back
  std::vector<bool> retried(jobs.size(), false);
  for (;;) {
    for (auto& w : workers) {
      if (interrupts > 0 || w.job || w.sock < 0 || queue.empty()) continue;
      if (send_job(w, queue.back(), o, jobs))
        queue.pop_back();
      else
        w.job.reset();
    }
    while (interrupts == 0 && !queue.empty() && static_cast<int>(workers.size()) < o.jobs) {
      const Job& job = jobs[queue.back()];
      make_job_dir(job);
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
        throw Error(std::string("socketpair failed: ") + std::strerror(errno));
      Worker w;
      try {
        w.pid = spawn(o.tool, o.server, log_path(job), env, signals.old_mask(), sv[1]);
      } catch (...) {
        ::close(sv[0]);
        ::close(sv[1]);
        throw;
      }
      ::close(sv[1]);
      w.sock = sv[0];
      send_job(w, queue.back(), o, jobs);
      queue.pop_back();
      workers.push_back(std::move(w));
    }
    // An idle worker with nothing more to do: closing its socket ends it.
    for (auto& w : workers)
      if (!w.job && (interrupts > 0 || queue.empty())) close_socket(w);
    if (workers.empty()) break;

    std::vector<pollfd> fds{{sfd, POLLIN, 0}};
    for (const auto& w : workers)
      if (w.sock >= 0) fds.push_back({w.sock, POLLIN, 0});
    const int ready = ::poll(fds.data(), fds.size(), 1000);
    if (ready < 0 && errno != EINTR)
      throw Error(std::string("poll failed: ") + std::strerror(errno));
    signalfd_siginfo si;
    while (::read(sfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si))
      if (si.ssi_signo == SIGINT || si.ssi_signo == SIGTERM)
        on_interrupt(++interrupts, workers, "formsim " + o.tool, o.quiet);
    const int done_before = tally.out.done;
    for (auto& w : workers) read_answers(w, tally);
    // Reaped on every wake-up: SIGCHLD notifications merge.
    int status = 0;
    for (auto it = reap(workers, status); it != workers.end(); it = reap(workers, status)) {
      read_answers(*it, tally);  // an answer it sent before exiting
      if (should_retry(*it, status, interrupts, retried)) {
        note_retry(*it, status, jobs[*it->job], o);
        retried[*it->job] = true;
        queue.push_back(*it->job);  // next, in a new worker
      } else {
        exited(*it, status, interrupts, tally);
      }
      close_socket(*it);
      workers.erase(it);
    }
    if (ready == 0 && tally.out.done == done_before) tally.progress.tick();
  }
}

}  // namespace

PoolOutcome run_pool(const std::vector<Job>& jobs, const PoolOptions& o) {
  if (o.jobs < 1) throw ArgError("-j must be at least 1");
  if (!o.command) throw Error("formsim " + o.tool + ": no worker command");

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
  Tally tally{jobs, out, progress};
  int interrupts = 0;
  if (o.server.empty())
    run_processes(jobs, pending, o, env, tally, interrupts);
  else
    run_persistent(jobs, pending, o, env, tally, interrupts);
  progress.end();
  out.interrupted = interrupts > 0 && out.done < static_cast<int>(jobs.size());
  return out;
}

}  // namespace formsim::batch
