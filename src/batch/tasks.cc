#include "batch/tasks.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>

namespace formsim::batch {

namespace {

// A decimal whole number, all of the text.
std::optional<std::size_t> whole(std::string_view s) {
  std::size_t v = 0;
  if (s.empty()) return std::nullopt;
  const auto [at, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || at != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

TaskRange parse_task_range(std::string_view text, std::size_t n, const char* flag) {
  const std::string shown(text);
  const std::size_t dash = text.find('-');
  const auto a = whole(text.substr(0, dash));
  const auto b = dash == std::string_view::npos ? a : whole(text.substr(dash + 1));
  if (!a || !b) {
    throw ArgError(std::string(flag) + " '" + shown + "': expected " +
                   (dash == std::string_view::npos ? "a task index K" : "a range A-B") +
                   " of whole numbers");
  }
  if (*a > *b) throw ArgError(std::string(flag) + " '" + shown + "': the range is empty");
  if (n == 0 || *b >= n) {
    throw ArgError(std::string(flag) + " '" + shown + "': the plan's tasks are 0-" +
                   (n == 0 ? std::string("(none)") : std::to_string(n - 1)));
  }
  return {*a, *b};
}

const std::vector<std::string>& task_index_variables() {
  static const std::vector<std::string> vars = {"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX",
                                                "AWS_BATCH_JOB_ARRAY_INDEX"};
  return vars;
}

TaskRange task_range_from_env(const EnvLookup& env, const std::string& variable, std::size_t chunk,
                              std::size_t n, std::string* used) {
  if (chunk < 1) throw ArgError("--chunk must be at least 1");
  std::string name;
  const char* value = nullptr;
  if (!variable.empty()) {
    name = variable;
    value = env(name.c_str());
    if (value == nullptr) throw ArgError("--task-from-env: " + name + " is not set");
  } else {
    for (const auto& v : task_index_variables())
      if ((value = env(v.c_str())) != nullptr) {
        name = v;
        break;
      }
    if (value == nullptr) {
      std::string m = "--task-from-env: none of";
      for (const auto& v : task_index_variables()) m += " " + v;
      throw ArgError(m + " is set");
    }
  }
  if (used) *used = name;
  const auto index = whole(value);
  if (!index) throw ArgError(name + "='" + value + "' is not a whole number");
  if (n == 0 || *index > (n - 1) / chunk) {
    throw ArgError(name + "=" + value + " with --chunk " + std::to_string(chunk) +
                   " starts past the plan's last task (" +
                   (n == 0 ? std::string("none") : std::to_string(n - 1)) + ")");
  }
  return chunk_range(*index, chunk, n);
}

std::vector<std::size_t> chunks_of(const std::vector<std::size_t>& tasks, std::size_t chunk) {
  std::vector<std::size_t> out;
  for (std::size_t t : tasks) {
    const std::size_t c = t / chunk;
    if (out.empty() || out.back() != c) out.push_back(c);
  }
  return out;
}

TaskRange chunk_range(std::size_t index, std::size_t chunk, std::size_t n) {
  const std::size_t first = index * chunk;
  return {first, std::min(first + chunk, n) - 1};
}

std::string array_spec(const std::vector<std::size_t>& indices, int max_running) {
  if (indices.empty()) throw ArgError("no array tasks to submit");
  std::string s;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(indices[i]);
    if (j > i) s += '-' + std::to_string(indices[j]);
    i = j + 1;
  }
  if (max_running > 0) s += '%' + std::to_string(max_running);
  return s;
}

std::string shell_quote(std::string_view text) {
  bool plain = !text.empty();
  for (char c : text) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    std::string_view("_./=:,+@%-").find(c) != std::string_view::npos;
    plain = plain && ok;
  }
  if (plain) return std::string(text);
  std::string q = "'";
  for (char c : text) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string task_line(std::size_t index, const Job& job) {
  // "-" for none; built with push_back/append (GCC 12's -Wrestrict misfires on assigning a
  // literal to a string that was appended to).
  std::string overrides;
  for (const auto& s : job.sets) {
    if (!overrides.empty()) overrides.push_back(' ');
    overrides.append(shell_quote(s));
  }
  if (overrides.empty()) overrides.push_back('-');
  std::string line = std::to_string(index);
  line += '\t';
  line += job.world;
  line += '\t';
  line += overrides;
  line += '\t';
  line += std::to_string(job.seed);
  line += '\t';
  line += job.dir.string();
  return line;
}

}  // namespace formsim::batch
