#include "app/worker_command.h"

namespace formsim::app {

std::vector<std::string> run_worker_argv(const std::filesystem::path& exe, const batch::Job& job) {
  std::vector<std::string> args = {
      exe.string(),     run_flags::kCommand, job.file.string(),        run_flags::kOut,
      job.dir.string(), run_flags::kSeed,    std::to_string(job.seed), run_flags::kQuiet};
  for (const auto& s : job.sets) {
    args.emplace_back(run_flags::kSet);
    args.push_back(s);
  }
  return args;
}

batch::WorkerCommand run_worker_command(std::filesystem::path exe) {
  return [exe = std::move(exe)](const batch::Job& job) { return run_worker_argv(exe, job); };
}

}  // namespace formsim::app
