#pragma once
// A battery's or a sweep's output directory describes itself, so that `formsim collect DIR` and
// the array tasks of a cluster (`formsim run-task DIR`) need nothing but DIR:
//
// - DIR/plan.json: the plan (worlds as given, seeds, fixed overrides, factors, the spec, the
//   paper's tables) and the directory that relative world paths are taken from. A pure function
//   of the command line, written atomically when the plan starts; task runs write it only when
//   it is missing.
// - DIR/invocation.json: what the reports say about the last battery or sweep that wrote them
//   (workers at once, runs skipped, interrupted, wall seconds, backend), written just before its
//   reports, so that collect writes the same bytes.
#include <filesystem>
#include <optional>
#include <string>

#include "batch/plan.h"
#include "batch/reports.h"

namespace formsim::batch {

struct PlanFile {
  Plan plan;
  std::filesystem::path cwd;           // relative world paths are relative to it
  std::filesystem::path paper_tables;  // absolute; empty for a sweep
};

std::string plan_json(const PlanFile& p);
// Throws formsim::Error saying what is wrong.
PlanFile parse_plan_json(const std::string& text);

std::filesystem::path plan_file_path(const std::filesystem::path& out);
void write_plan_file(const std::filesystem::path& out, const PlanFile& p);
// Throws formsim::Error "DIR/plan.json: ..." when it is missing or garbled.
PlanFile read_plan_file(const std::filesystem::path& out);

struct StoredInvocation {
  Invocation inv;
  std::string backend = "local";
};
std::string invocation_json(const StoredInvocation& s);
void write_invocation_file(const std::filesystem::path& out, const StoredInvocation& s);
// nullopt when there is none (only task runs so far) or it does not parse.
std::optional<StoredInvocation> read_invocation_file(const std::filesystem::path& out);

// The jobs of a plan file with their world files made absolute (against its cwd), for workers
// started anywhere; their directories under `out`.
std::vector<Job> absolute_jobs(const PlanFile& p, const std::filesystem::path& out);

}  // namespace formsim::batch
