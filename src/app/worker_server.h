#pragma once
// `formsim worker`: the persistent worker of the battery's and sweep's pool
// (batch::PoolOptions::server). It reads runs from its socket (fd 3, batch/worker_protocol.h),
// parses each as `formsim run` would parse that command line, runs it with the EGL context it
// keeps from run to run, and answers with `formsim run`'s exit status. Each run's stdout and
// stderr go to the log its request names. Starting a process, Mesa's driver and the context are
// what a short run spends most of its time on; a run writes the same bytes either way.
//
// A run that loaded plugins is the worker's last: a plugin's code, its static state and the crash
// handler that names its run stay with that run.
#include <filesystem>
#include <string>
#include <vector>

namespace formsim::app {

inline constexpr const char* kWorkerCommand = "worker";

// The loop; returns the worker's exit status: 0 when the pool closed the socket (or after a run
// with plugins), 2 when fd 3 is not a socket or a request is garbled, 1 when the answer cannot be
// sent.
int worker_command();

// EXE worker: the pool's persistent worker, by default this very binary.
std::vector<std::string> worker_server_argv(const std::filesystem::path& exe = "/proc/self/exe");

}  // namespace formsim::app
