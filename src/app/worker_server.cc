#include "app/worker_server.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <iostream>

#include "app/report_command.h"
#include "app/run_command.h"
#include "batch/worker_protocol.h"
#include "core/diagnostics.h"

namespace formsim::app {
namespace {

void flush_all() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
}

// stdout and stderr onto `fd` (closed here).
void redirect(int fd) {
  ::dup2(fd, 1);
  ::dup2(fd, 2);
  ::close(fd);
}

// One run, its output in its log: what `formsim run ARGS` would return.
int serve(const batch::WorkerRequest& r, RunHost& host) {
  flush_all();
  const int log = ::open(r.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) return 1;  // the job fails with "exit status 1", as a worker without its log would
  redirect(log);
  int status = 0;
  {
    CLI::App parser{"formsim"};
    parser.require_subcommand(1);
    RunArgs a;
    add_run_command(parser, a);
    std::vector<std::string> args(r.args.rbegin(), r.args.rend());  // CLI11 takes them reversed
    try {
      parser.parse(args);
      status = report_after(run_command(a, &host), a.report, a.out, a.quiet, "formsim run");
    } catch (const CLI::ParseError& e) {
      const int rc = parser.exit(e);
      status = rc != 0 ? 2 : 0;  // as main's: bad arguments exit with 2
    }
  }
  flush_all();
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) redirect(null);
  return status;
}

}  // namespace

int worker_command() {
  const int sock = batch::kWorkerSocketFd;
  struct stat st {};
  if (::fstat(sock, &st) != 0 || !S_ISSOCK(st.st_mode)) {
    std::cerr << "formsim worker: error: fd " << sock
              << " is not a socket (the battery's and sweep's pool start this command)\n";
    return 2;
  }
  ::fcntl(sock, F_SETFD, FD_CLOEXEC);  // not handed on to what a run starts (ffmpeg, python)
  RunHost host;
  batch::RequestReader reader;
  char buf[4096];
  for (;;) {
    std::optional<batch::WorkerRequest> request;
    try {
      request = reader.next();
    } catch (const Error& e) {
      std::cerr << "formsim worker: error: " << e.what() << '\n';
      return 2;
    }
    if (!request) {
      const ssize_t n = ::read(sock, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return reader.pending() ? 2 : 0;
      reader.feed(buf, static_cast<std::size_t>(n));
      continue;
    }
    batch::WorkerReply reply;
    reply.status = serve(*request, host);
    reply.last = host.plugins_loaded;
    if (!batch::send_all(sock, batch::encode_reply(reply))) return 1;
    if (reply.last) return 0;
  }
}

std::vector<std::string> worker_server_argv(const std::filesystem::path& exe) {
  return {exe.string(), kWorkerCommand};
}

}  // namespace formsim::app
