#pragma once
// The `formsim run` command line in one place: the flag names that main.cc gives the `run`
// subcommand, and the worker command built from them that batteries and sweeps hand to the
// pool (batch::PoolOptions::command).
#include <filesystem>
#include <string>
#include <vector>

#include "batch/job.h"
#include "batch/pool.h"

namespace formsim::app {

namespace run_flags {
inline constexpr const char* kCommand = "run";
inline constexpr const char* kOut = "--out";
inline constexpr const char* kSeed = "--seed";
inline constexpr const char* kSet = "--set";
inline constexpr const char* kQuiet = "-q";
}  // namespace run_flags

// EXE run FILE --out DIR --seed SEED -q [--set S]...: the job's run, its outputs in job.dir.
std::vector<std::string> run_worker_argv(const std::filesystem::path& exe, const batch::Job& job);

// run_worker_argv() of `exe`; by default this very binary.
batch::WorkerCommand run_worker_command(std::filesystem::path exe = "/proc/self/exe");

}  // namespace formsim::app
