#pragma once
// The pool's worker in these tests: a shell script, given the argv layout of `formsim run`
// (SCRIPT run WORLD --out DIR --seed S -q [--set S]...) so that it reads its job like the real
// worker. The real command line is src/app's, tested in tests/app/worker_command_test.cc.
#include <filesystem>
#include <string>
#include <vector>

#include "batch/pool.h"

inline formsim::batch::WorkerCommand script_worker(const std::filesystem::path& script) {
  return [script](const formsim::batch::Job& job) {
    std::vector<std::string> argv = {script.string(),  "run",    job.file.string(),        "--out",
                                     job.dir.string(), "--seed", std::to_string(job.seed), "-q"};
    for (const auto& s : job.sets) {
      argv.emplace_back("--set");
      argv.push_back(s);
    }
    return argv;
  };
}
