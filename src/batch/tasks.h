#pragma once
// A plan as a numbered task list: task K is the K-th job of jobs_of(plan, out), in plan order
// (world, grid, seed), so that an index names the same run on every machine and for every
// backend. Selecting tasks (--task, --task-range, an array index from the environment with a
// chunk size), listing them, and the shell quoting that the listing and the sbatch script share.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "batch/arg_error.h"
#include "batch/job.h"

namespace formsim::batch {

// Tasks first..last, both included (0-based).
struct TaskRange {
  std::size_t first = 0, last = 0;
  std::size_t size() const { return last - first + 1; }
  bool operator==(const TaskRange&) const = default;
};

// "K" or "A-B" (decimal, A <= B) -> the range, checked against a plan of n tasks. Throws
// ArgError naming `flag`.
TaskRange parse_task_range(std::string_view text, std::size_t n, const char* flag);

// The array variables that a task index is read from, in the order they are tried: Slurm's job
// arrays, Kubernetes Indexed Jobs, AWS Batch array jobs.
const std::vector<std::string>& task_index_variables();

// Looks a variable up (std::getenv in the command line; a table in tests).
using EnvLookup = std::function<const char*(const char*)>;

// The chunk of array index I: tasks I*chunk .. min((I+1)*chunk, n)-1. The index comes from
// `variable`, or when it is empty from the first of task_index_variables() that is set; `used`
// gets the variable's name. Throws ArgError when none is set, the value is not a whole number,
// chunk < 1, or the chunk starts past the last task.
TaskRange task_range_from_env(const EnvLookup& env, const std::string& variable, std::size_t chunk,
                              std::size_t n, std::string* used = nullptr);

// The chunks (array indices) that hold the given tasks, ascending, without repeats.
std::vector<std::size_t> chunks_of(const std::vector<std::size_t>& tasks, std::size_t chunk);
// The tasks of chunk `index` in a plan of n tasks.
TaskRange chunk_range(std::size_t index, std::size_t chunk, std::size_t n);

// Slurm's --array value: ascending indices as runs "0-7" or lists "3,7,9-11", then "%M" when
// max_running > 0. Throws ArgError for no indices.
std::string array_spec(const std::vector<std::size_t>& indices, int max_running);

// The text unchanged when it is only [A-Za-z0-9_./=:,+@%-] (and not empty), else in single
// quotes with each ' written '\'': safe to paste into sh or bash.
std::string shell_quote(std::string_view text);

// A line of --list-tasks: "K<TAB>world<TAB>overrides<TAB>seed<TAB>run dir", the overrides
// shell-quoted and space-separated ("-" for none), the run directory as jobs_of() made it (the
// jobs of out "" give runs/...).
std::string task_line(std::size_t index, const Job& job);

}  // namespace formsim::batch
