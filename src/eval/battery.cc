#include "eval/battery.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/diagnostics.h"
#include "eval/report_text.h"
#include "io/atomic_file.h"
#include "io/json_num.h"

extern char** environ;

namespace formsim::eval {

std::string duration_text(double s) {
  if (!(s >= 0)) s = 0;
  const long t = std::lround(s);
  char buf[64];
  if (t < 60)
    std::snprintf(buf, sizeof buf, "%lds", t);
  else if (t < 3600)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  return buf;
}

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using io::json_num;
using report::csv_cell;
using report::csv_num;
using report::fixed;
using report::md_escape;
using report::read_text;
using report::shortest;
using report::world_stem;

// ---------------------------------------------------------------------------------------------
// Formatting

Json stat_json(const Stat& s) {
  Json j;
  j["n"] = s.n;
  j["mean"] = json_num(s.mean);
  j["std"] = json_num(s.std);
  return j;
}

// "0.83 (0.210)"; "0.83 (—)" for a single value; "—" for none.
std::string stat_text(const Stat& s, int mean_decimals, int std_decimals) {
  if (!s.mean) return "—";
  std::string t = fixed(*s.mean, mean_decimals);
  t += " (";
  t += s.std ? fixed(*s.std, std_decimals) : std::string("—");
  t += ")";
  return t;
}

std::string paper_text(const std::optional<double>& mean, const std::optional<double>& sd,
                       int mean_decimals, int std_decimals) {
  if (!mean) return "—";
  std::string t = fixed(*mean, mean_decimals);
  if (sd) {
    t += " (";
    t += fixed(*sd, std_decimals);
    t += ")";
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// JSON helpers

std::optional<double> opt_number(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_number()) throw Error(std::string("'") + key + "' is not a number");
  return it->get<double>();
}

const Json& required(const Json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) throw Error(std::string("no '") + key + "'");
  return *it;
}

std::string opt_string(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// ---------------------------------------------------------------------------------------------
// Paper tables

const char* table_title(int table) {
  switch (table) {
    case 1:
      return "Table 1: Stability, averaged over 10 runs for each formation.";
    case 2:
      return "Table 2: Stability, averaged over 10 (9) runs for each.";
    case 3:
      return "Table 3: Robustness, averaged over 10 runs for each.";
    case 4:
      return "Table 4: Switching, averaged over 10 (9) runs for each.";
    case 5:
      return "Table 5: Simulation, obstacle avoidance; average over 10 (9) runs.";
    default:
      return "";
  }
}

// The N of a table from its key ("table1_stability_n4" -> 4), 0 if none.
int table_n(const std::string& key) {
  const auto pos = key.rfind("_n");
  if (pos == std::string::npos) return 0;
  int n = 0;
  const char* b = key.data() + pos + 2;
  const char* e = key.data() + key.size();
  const auto r = std::from_chars(b, e, n);
  return r.ec == std::errc() && r.ptr == e ? n : 0;
}

bool pattern_matches(const std::string& pattern, const std::string& name) {
  if (!pattern.empty() && pattern.back() == '*') {
    const std::string prefix = pattern.substr(0, pattern.size() - 1);
    return name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0;
  }
  return pattern == name;
}

// Short obstacle name of a Table 5 row, as in the world names: wall1, wall2, obstacles.
std::string obstacle_short(const std::string& obstacle) {
  if (obstacle.rfind("wall1", 0) == 0) return "wall1";
  if (obstacle.rfind("wall2", 0) == 0) return "wall2";
  if (obstacle.find("field") != std::string::npos || obstacle.find("obstacle") != std::string::npos)
    return "obstacles";
  std::string s = obstacle.substr(0, obstacle.find(' '));
  return s;
}

// ---------------------------------------------------------------------------------------------
// Signals: blocked while the pool runs and taken with sigtimedwait, so there is no race between
// a signal and the wait for a worker.

struct SignalGuard {
  sigset_t pool_set{};
  sigset_t old_mask{};
  SignalGuard() {
    sigemptyset(&pool_set);
    sigaddset(&pool_set, SIGCHLD);
    sigaddset(&pool_set, SIGINT);
    sigaddset(&pool_set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &pool_set, &old_mask);
  }
  ~SignalGuard() {
    // Drop what is pending for us (it was meant for the pool), then restore the mask.
    timespec zero{0, 0};
    while (sigtimedwait(&pool_set, nullptr, &zero) > 0) {
    }
    pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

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

// The run of a job from its summary.json; nullopt when there is none or it does not parse (and
// then `problem` says why).
std::optional<BatteryRun> read_summary(const PoolJob& job, std::string* problem) {
  const fs::path p = job.dir / "summary.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    if (problem) *problem = "worker wrote no summary.json";
    return std::nullopt;
  }
  try {
    return parse_summary(read_text(p), job.world, job.seed);
  } catch (const std::exception& e) {
    if (problem) {
      *problem = "garbled summary.json: ";
      *problem += e.what();
    }
    return std::nullopt;
  }
}

BatteryRun failed_run(const PoolJob& job, std::string reason) {
  BatteryRun r;
  r.world = job.world;
  r.seed = job.seed;
  r.success = false;
  r.failure_reason = std::move(reason);
  return r;
}

// Starts `formsim run` for a job; stdout and stderr go to DIR/worker.log.
pid_t launch(const PoolOptions& o, const PoolJob& job, const std::vector<std::string>& env,
             const sigset_t& child_mask) {
  std::error_code ec;
  fs::create_directories(job.dir, ec);
  if (ec) throw Error("cannot create '" + job.dir.string() + "': " + ec.message());

  std::vector<std::string> args = {o.exe.string(),   "run",    job.file.string(),        "--out",
                                   job.dir.string(), "--seed", std::to_string(job.seed), "-q"};
  for (const auto& s : job.sets) {
    args.emplace_back("--set");
    args.push_back(s);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_copy = env;
  std::vector<char*> envp;
  for (auto& e : env_copy) envp.push_back(e.data());
  envp.push_back(nullptr);
  const std::string log = (job.dir / "worker.log").string();
  std::string exec_error = "formsim " + o.tool;
  exec_error += ": cannot execute ";
  exec_error += o.exe.string();
  exec_error += ": ";
  const std::string exe = o.exe.string();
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
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) ::dup2(in, 0);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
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

std::string exit_reason(int status, const PoolJob& job) {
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

class Progress {
 public:
  Progress(bool quiet, int total, int jobs, std::string tool)
      : quiet_(quiet), tty_(::isatty(2) == 1), total_(total), jobs_(jobs), tool_(std::move(tool)) {}

  void finished(int done, int failed, double wall_s, const PoolJob& job, const BatteryRun* run) {
    wall_sum_ += wall_s;
    ++timed_;
    last_finish_ = std::chrono::steady_clock::now();
    eta_at_finish_ = timed_ > 0 ? wall_sum_ / timed_ * (total_ - done) / std::max(1, jobs_) : -1;
    done_ = done;
    failed_ = failed;
    if (quiet_) return;
    if (tty_) {
      redraw();
      return;
    }
    std::string line = head();
    if (run) {
      line += "  ";
      line += run->world;
      if (!job.label.empty()) {
        line += ' ';
        line += job.label;
      }
      line += " seed ";
      line += std::to_string(run->seed);
      line += run->success ? ": success" : ": failed (" + run->failure_reason + ")";
    }
    std::fprintf(stderr, "%s\n", line.c_str());
  }

  void start(int done, int failed) {
    done_ = done;
    failed_ = failed;
    if (quiet_) return;
    if (done > 0)
      std::fprintf(stderr, "formsim %s: %d of %d runs already done (summary.json present)\n",
                   tool_.c_str(), done, total_);
    if (tty_) redraw();
  }

  void tick() {
    if (!quiet_ && tty_) redraw();
  }

  void end() {
    if (!quiet_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  std::string head() const {
    std::string s = "[" + std::to_string(done_) + "/" + std::to_string(total_) + "] " +
                    std::to_string(failed_) + " failed, ETA ";
    if (done_ >= total_) {
      s += "0s";
    } else if (eta_at_finish_ < 0) {
      s += "?";
    } else {
      const double since =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_finish_).count();
      s += duration_text(std::max(0.0, eta_at_finish_ - since));
    }
    return s;
  }
  void redraw() const { std::fprintf(stderr, "\r%s\033[K", head().c_str()); }

  bool quiet_, tty_;
  int total_, jobs_;
  std::string tool_;
  int done_ = 0, failed_ = 0, timed_ = 0;
  double wall_sum_ = 0, eta_at_finish_ = -1;
  std::chrono::steady_clock::time_point last_finish_;
};

// A JSON document that must be an object; throws formsim::Error saying what is wrong.
Json parse_json_object(std::string_view json_text) {
  Json j;
  try {
    j = Json::parse(json_text.begin(), json_text.end());
  } catch (const std::exception& e) {
    throw Error(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) throw Error("not a JSON object");
  return j;
}

}  // namespace

// -----------------------------------------------------------------------------------------------

BatteryRun parse_summary(std::string_view json_text, const std::string& world, int seed) {
  const Json j = parse_json_object(json_text);
  BatteryRun r;
  r.world = world;
  r.seed = seed;
  try {
    r.perception = opt_string(j, "perception");
    const Json& ft2 = required(j, "ft2_m");
    if (!ft2.is_array()) throw Error("'ft2_m' is not a list");
    for (const auto& f : ft2) {
      if (f.is_null())
        r.ft2_m.emplace_back(std::nullopt);
      else if (f.is_number())
        r.ft2_m.emplace_back(f.get<double>());
      else
        throw Error("'ft2_m' holds a non-number");
    }
    required(j, "pct_in_formation_after_ft2");
    r.pct_in_formation_after_ft2 = opt_number(j, "pct_in_formation_after_ft2");
    const Json& success = required(j, "success");
    if (!success.is_boolean()) throw Error("'success' is not a boolean");
    r.success = success.get<bool>();
    r.failure_reason = opt_string(j, "failure_reason");
    if (!r.success && r.failure_reason.empty()) r.failure_reason = "unsuccessful";
    if (r.success) r.failure_reason.clear();
    required(j, "sim_seconds");
    required(j, "wall_seconds");
    r.sim_s = opt_number(j, "sim_seconds");
    r.wall_s = opt_number(j, "wall_seconds");
    if (const auto d = j.find("detection"); d != j.end() && !d->is_null()) {
      if (!d->is_object()) throw Error("'detection' is not an object");
      r.detection_precision = opt_number(*d, "precision");
      r.detection_recall = opt_number(*d, "recall");
      r.bearing_error_rad_rms = opt_number(*d, "bearing_error_rad_rms");
      r.centroid_error_px_rms = opt_number(*d, "centroid_error_px_rms");
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(e.what());
  }
  return r;
}

Stat stat_of(const std::vector<double>& values) {
  Stat s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  s.mean = mean;
  if (values.size() >= 2) {
    double ss = 0;
    for (double v : values) ss += (v - mean) * (v - mean);
    s.std = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return s;
}

std::vector<WorldStats> aggregate(const std::vector<BatteryRun>& runs) {
  std::vector<WorldStats> out;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<std::vector<double>>> ft2;  // world, phase, values
  std::vector<std::vector<double>> pct;
  for (const auto& r : runs) {
    auto it = index.find(r.world);
    if (it == index.end()) {
      it = index.emplace(r.world, out.size()).first;
      out.emplace_back();
      out.back().world = r.world;
      ft2.emplace_back();
      pct.emplace_back();
    }
    const std::size_t w = it->second;
    WorldStats& s = out[w];
    ++s.runs;
    s.phases = std::max(s.phases, static_cast<int>(r.ft2_m.size()));
    if (ft2[w].size() < r.ft2_m.size()) ft2[w].resize(r.ft2_m.size());
    if (r.sim_s) s.sim_s += *r.sim_s;
    if (r.wall_s) s.wall_s += *r.wall_s;
    if (!r.success) continue;
    ++s.successes;
    for (std::size_t k = 0; k < r.ft2_m.size(); ++k)
      if (r.ft2_m[k]) ft2[w][k].push_back(*r.ft2_m[k]);
    if (r.pct_in_formation_after_ft2) pct[w].push_back(*r.pct_in_formation_after_ft2);
  }
  for (std::size_t w = 0; w < out.size(); ++w) {
    for (const auto& values : ft2[w]) out[w].ft2_m.push_back(stat_of(values));
    out[w].ft2_m.resize(static_cast<std::size_t>(out[w].phases));
    out[w].pct_in_formation_after_ft2 = stat_of(pct[w]);
  }
  return out;
}

PaperTables parse_paper_tables(std::string_view json_text) {
  const Json j = parse_json_object(json_text);
  PaperTables p;
  try {
    p.source = opt_string(j, "source");
    if (auto c = j.find("criteria"); c != j.end() && c->is_object()) {
      if (auto course = opt_number(*c, "course_m")) p.course_m = *course;
      if (auto event = opt_number(*c, "event_at_m")) p.event_at_m = *event;
    }
    std::vector<std::pair<int, std::string>> keys;
    for (const auto& [key, value] : j.items()) {
      if (key.size() > 6 && key.rfind("table", 0) == 0 && key[5] >= '1' && key[5] <= '5' &&
          key[6] == '_' && value.is_array())
        keys.emplace_back(key[5] - '0', key);
    }
    std::sort(keys.begin(), keys.end());
    for (const auto& [table, key] : keys) {
      const int key_n = table_n(key);
      for (const auto& row : j[key]) {
        if (!row.is_object()) throw Error(key + " holds a non-object");
        PaperRow r;
        r.table = table;
        r.key = key;
        const int n = row.contains("n") ? row["n"].get<int>() : key_n;
        std::string nt = "-n";
        nt += std::to_string(n);
        const std::string formation = opt_string(row, "formation");
        std::string prefix = "t";
        prefix += std::to_string(table);
        prefix += '-';
        if (table == 4) {
          const std::string from = opt_string(row, "from"), to = opt_string(row, "to");
          r.label = from + " → " + to;
          r.match = prefix + from + "-to-" + to + nt;
        } else if (table == 3) {
          r.label = formation;
          if (auto drop = opt_number(row, "drop")) {
            r.label += ", ";
            r.label += std::to_string(static_cast<int>(*drop));
            r.label += " out";
          }
          r.match = prefix + formation + nt + "-*";
        } else if (table == 5) {
          const std::string obstacle = obstacle_short(opt_string(row, "obstacle"));
          r.label = formation + ", " + obstacle;
          r.match = prefix + formation + "-" + obstacle + nt;
        } else {
          r.label = formation;
          r.match = prefix + formation + nt;
        }
        if (table <= 2) {
          r.ft2_m = opt_number(row, "ft2_m");
          r.pct = opt_number(row, "pct_in_formation");
          r.pct_std = opt_number(row, "pct_std");
        } else {
          r.ft2_m = opt_number(row, "ft2_1_m");
          r.ft2_std = opt_number(row, "ft2_1_std");
          r.ft2_2_m = opt_number(row, "ft2_2_m");
          r.ft2_2_std = opt_number(row, "ft2_2_std");
        }
        r.runs = row.contains("runs") ? row["runs"].get<int>() : 0;
        p.rows.push_back(std::move(r));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(e.what());
  }
  if (p.rows.empty()) throw Error("no table1_..table5_ rows");
  return p;
}

const PaperRow* paper_row_for(const PaperTables& paper, const std::string& world) {
  for (const auto& r : paper.rows)
    if (pattern_matches(r.match, world)) return &r;
  return nullptr;
}

std::optional<fs::path> find_paper_tables(const std::vector<fs::path>& world_files,
                                          const fs::path& exe, std::vector<fs::path>* searched) {
  std::vector<fs::path> candidates;
  auto add = [&](const fs::path& p) {
    const fs::path c = p.lexically_normal();
    if (std::find(candidates.begin(), candidates.end(), c) == candidates.end())
      candidates.push_back(c);
  };
  for (const auto& w : world_files) {
    std::error_code ec;
    fs::path dir = fs::absolute(w, ec).parent_path();
    add(dir / ".." / ".." / "data" / "paper-tables.json");
  }
  if (!exe.empty()) {
    std::error_code ec;
    fs::path e = fs::canonical(exe, ec);
    if (ec) e = fs::absolute(exe, ec);
    add(e.parent_path() / ".." / ".." / ".." / "data" / "paper-tables.json");
  }
  if (searched) *searched = candidates;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
  }
  return std::nullopt;
}

std::vector<fs::path> expand_world_paths(const std::vector<std::string>& paths) {
  if (paths.empty()) throw BatteryArgError("no world files given");
  std::vector<fs::path> files;
  for (const auto& p : paths) {
    std::error_code ec;
    const fs::path path(p);
    if (fs::is_directory(path, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(path, ec)) {
        std::error_code ec2;
        if (e.path().extension() == ".yaml" && fs::is_regular_file(e.path(), ec2))
          found.push_back(e.path());
      }
      if (ec) throw BatteryArgError("cannot read directory '" + p + "': " + ec.message());
      if (found.empty()) throw BatteryArgError("no *.yaml in directory '" + p + "'");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path, ec)) {
      files.push_back(path);
    } else {
      throw BatteryArgError("'" + p + "' is not a world file or a directory");
    }
  }
  // One entry per file; two different files of one name would share DIR/runs/<name>.
  std::vector<fs::path> unique;
  std::set<fs::path> seen;
  std::map<std::string, fs::path> by_name;
  for (const auto& f : files) {
    std::error_code ec;
    fs::path canon = fs::canonical(f, ec);
    if (ec) canon = fs::absolute(f);
    if (!seen.insert(canon).second) continue;
    const std::string name = world_stem(f);
    if (auto it = by_name.find(name); it != by_name.end())
      throw BatteryArgError("two world files named '" + name + "': '" + it->second.string() +
                            "' and '" + f.string() + "'");
    by_name.emplace(name, f);
    unique.push_back(f);
  }
  std::sort(unique.begin(), unique.end(),
            [](const fs::path& a, const fs::path& b) { return world_stem(a) < world_stem(b); });
  return unique;
}

std::string runs_csv(const std::vector<BatteryRun>& runs) {
  std::size_t phases = 2;
  for (const auto& r : runs) phases = std::max(phases, r.ft2_m.size());
  std::string out =
      "world,seed,perception,ft2_1_m,ft2_2_m,pct_in_formation_after_ft2,success,failure_reason,"
      "sim_s,wall_s";
  for (std::size_t k = 2; k < phases; ++k) out += ",ft2_" + std::to_string(k + 1) + "_m";
  out += '\n';
  auto ft2 = [](const BatteryRun& r, std::size_t k) {
    return k < r.ft2_m.size() ? csv_num(r.ft2_m[k]) : std::string();
  };
  for (const auto& r : runs) {
    out += csv_cell(r.world);
    out += ',';
    out += std::to_string(r.seed);
    out += ',';
    out += csv_cell(r.perception);
    out += ',';
    out += ft2(r, 0);
    out += ',';
    out += ft2(r, 1);
    out += ',';
    out += csv_num(r.pct_in_formation_after_ft2);
    out += ',';
    out += r.success ? "true" : "false";
    out += ',';
    out += csv_cell(r.failure_reason);
    out += ',';
    out += csv_num(r.sim_s);
    out += ',';
    out += csv_num(r.wall_s);
    for (std::size_t k = 2; k < phases; ++k) {
      out += ',';
      out += ft2(r, k);
    }
    out += '\n';
  }
  return out;
}

namespace {

struct Aggregate {
  double sim_s = 0, wall_s = 0;
};

Aggregate totals_of(const std::vector<WorldStats>& stats) {
  Aggregate a;
  for (const auto& s : stats) {
    a.sim_s += s.sim_s;
    a.wall_s += s.wall_s;
  }
  return a;
}

}  // namespace

std::string report_json(const std::vector<BatteryRun>& runs,
                        const std::vector<fs::path>& world_files, const PaperTables& paper,
                        const BatteryTotals& t) {
  const auto stats = aggregate(runs);
  const Aggregate a = totals_of(stats);
  Json j;
  Json b;
  b["seeds"] = t.seeds;
  b["jobs"] = t.jobs;
  b["sets"] = t.sets;
  b["worlds"] = static_cast<int>(world_files.size());
  b["runs_planned"] = t.planned;
  b["runs_done"] = t.done;
  b["runs_failed"] = t.failed;
  b["runs_skipped_existing"] = t.skipped;
  b["interrupted"] = t.interrupted;
  b["wall_seconds"] = t.wall_s;
  b["sim_seconds"] = a.sim_s;
  b["worker_wall_seconds"] = a.wall_s;
  b["real_time_factor"] = a.wall_s > 0 ? Json(a.sim_s / a.wall_s) : Json(nullptr);
  j["battery"] = b;
  j["statistics"] =
      "mean and sample standard deviation (n-1) over the successful runs (every formation phase "
      "formed, no error), for the phases that formed; std null for fewer than 2 values";
  std::map<std::string, fs::path> file_of;
  for (const auto& f : world_files) file_of.emplace(world_stem(f), f);
  Json worlds = Json::array();
  for (const auto& s : stats) {
    Json w;
    w["world"] = s.world;
    if (auto it = file_of.find(s.world); it != file_of.end())
      w["file"] = it->second.string();
    else
      w["file"] = nullptr;
    if (const PaperRow* row = paper_row_for(paper, s.world))
      w["paper"] = {{"table", row->table}, {"key", row->key}, {"row", row->label}};
    else
      w["paper"] = nullptr;
    w["runs"] = s.runs;
    w["successes"] = s.successes;
    Json ft2 = Json::array();
    for (const auto& f : s.ft2_m) ft2.push_back(stat_json(f));
    w["ft2_m"] = ft2;
    w["pct_in_formation_after_ft2"] = stat_json(s.pct_in_formation_after_ft2);
    w["sim_seconds"] = s.sim_s;
    w["wall_seconds"] = s.wall_s;
    w["real_time_factor"] = s.wall_s > 0 ? Json(s.sim_s / s.wall_s) : Json(nullptr);
    Json failures = Json::array();
    for (const auto& r : runs)
      if (r.world == s.world && !r.success)
        failures.push_back({{"seed", r.seed}, {"reason", r.failure_reason}});
    w["failures"] = failures;
    worlds.push_back(w);
  }
  j["worlds"] = worlds;
  return j.dump(2) + "\n";
}

std::string report_md(const std::vector<BatteryRun>& runs, const PaperTables& paper,
                      const BatteryTotals& t) {
  const auto stats = aggregate(runs);
  const Aggregate a = totals_of(stats);
  int successes = 0;
  for (const auto& s : stats) successes += s.successes;

  std::string md = "# formsim battery\n\n";
  md += std::to_string(stats.size());
  md += stats.size() == 1 ? " world × " : " worlds × ";
  md += t.seeds == 1 ? std::string("1 seed (seed 1)")
                     : std::to_string(t.seeds) + " seeds (1–" + std::to_string(t.seeds) + ")";
  md += ": " + std::to_string(t.done) + " of " + std::to_string(t.planned) + " runs done";
  if (t.interrupted) md += " (interrupted)";
  md += ", " + std::to_string(successes) + " successful, " + std::to_string(t.done - successes) +
        " failed. ";
  if (t.sets.empty()) {
    md += "No overrides.";
  } else {
    md += "Overrides:";
    for (const auto& s : t.sets) {
      md += " `--set ";
      md += s;
      md += "`";
    }
    md += ".";
  }
  md += "\n\nBattery wall time " + duration_text(t.wall_s) + " (" + std::to_string(t.jobs) +
        " workers at once); the workers simulated " + fixed(a.sim_s, 1) + " s in " +
        fixed(a.wall_s, 1) + " s";
  if (a.wall_s > 0) md += " (real-time factor " + fixed(a.sim_s / a.wall_s, 2) + ")";
  md +=
      ".\n\nformsim: mean (std) of its runs; paper: Fredslund & Matarić, Stage. ft2 is the "
      "distance travelled by the conductor, in metres, until the formation is first "
      "established (ft2(2): the adapted formation after the event at " +
      fixed(paper.event_at_m, 1) + " m).\n";

  std::map<std::string, const WorldStats*> by_world;
  for (const auto& s : stats) by_world.emplace(s.world, &s);
  std::set<std::string> in_paper;

  auto runs_text = [](const WorldStats& s) {
    return std::to_string(s.successes) + "/" + std::to_string(s.runs);
  };
  auto phase = [](const WorldStats& s, std::size_t k) {
    return k < s.ft2_m.size() ? s.ft2_m[k] : Stat{};
  };

  for (int table = 1; table <= 5; ++table) {
    std::vector<std::pair<const PaperRow*, const WorldStats*>> rows;
    for (const auto& r : paper.rows) {
      if (r.table != table) continue;
      for (const auto& s : stats)
        if (!in_paper.count(s.world) && pattern_matches(r.match, s.world) &&
            paper_row_for(paper, s.world) == &r) {
          rows.emplace_back(&r, &s);
          in_paper.insert(s.world);
        }
    }
    if (rows.empty()) continue;
    const int n = table_n(rows.front().first->key);
    md += "\n## ";
    md += table_title(table);
    md += "\n\n";
    if (table <= 2) {
      md += "| N = " + std::to_string(n) + ", " + fixed(paper.course_m, 1) +
            " meters | formsim ft2, m (std) | formsim % in formation after ft2 (std) | formsim "
            "successful runs | paper ft2, m | paper % in formation after ft2 (std) | paper runs "
            "|\n|---|---|---|---|---|---|---|\n";
      for (const auto& [r, s] : rows) {
        md += "| " + r->label + " (`" + s->world + "`) | " + stat_text(phase(*s, 0), 2, 3) + " | " +
              stat_text(s->pct_in_formation_after_ft2, 1, 1) + " | " + runs_text(*s) + " | " +
              paper_text(r->ft2_m, std::nullopt, 1, 3) + " | " +
              paper_text(r->pct, r->pct_std, 1, 1) + " | " + std::to_string(r->runs) + " |\n";
      }
    } else {
      const std::string first = table == 3
                                    ? "robot drop-outs (start: N = " + std::to_string(n) + ")"
                                    : "N = " + std::to_string(n);
      md += "| " + first +
            " | formsim ft2(1), m (std) | formsim ft2(2), m (std) | formsim successful runs | "
            "paper ft2(1) (std) | paper ft2(2) (std) | paper runs |\n"
            "|---|---|---|---|---|---|---|\n";
      for (const auto& [r, s] : rows) {
        md += "| " + r->label + " (`" + s->world + "`) | " + stat_text(phase(*s, 0), 2, 3) + " | " +
              stat_text(phase(*s, 1), 2, 3) + " | " + runs_text(*s) + " | " +
              paper_text(r->ft2_m, r->ft2_std, 1, 3) + " | " +
              paper_text(r->ft2_2_m, r->ft2_2_std, 1, 3) + " | " + std::to_string(r->runs) + " |\n";
      }
    }
  }

  std::vector<const WorldStats*> others;
  int other_phases = 1;
  for (const auto& s : stats)
    if (!in_paper.count(s.world)) {
      others.push_back(&s);
      other_phases = std::max(other_phases, s.phases);
    }
  if (!others.empty()) {
    md += "\n## Other worlds\n\n| world |";
    std::string rule = "|---|";
    for (int k = 0; k < other_phases; ++k) {
      md += other_phases == 1 ? std::string(" ft2, m (std) |")
                              : " ft2(" + std::to_string(k + 1) + "), m (std) |";
      rule += "---|";
    }
    md += " % in formation after ft2 (std) | successful runs |\n";
    rule += "---|---|\n";
    md += rule;
    for (const WorldStats* s : others) {
      md += "| `" + s->world + "` |";
      for (int k = 0; k < other_phases; ++k) {
        md += ' ';
        md += stat_text(phase(*s, static_cast<std::size_t>(k)), 2, 3);
        md += " |";
      }
      md += ' ';
      md += stat_text(s->pct_in_formation_after_ft2, 1, 1);
      md += " | ";
      md += runs_text(*s);
      md += " |\n";
    }
  }

  md +=
      "\nformsim's means and standard deviations (sample, n − 1) are over its successful runs "
      "(every formation phase formed, no error), for the phases that formed; — where there is no "
      "such run (or, for a std, fewer than two). The paper's runs column is the number of runs its "
      "averages are over; its Tables 1–2 give no std for ft2.\n";

  std::string failures;
  for (const auto& r : runs)
    if (!r.success)
      failures += "| `" + r.world + "` | " + std::to_string(r.seed) + " | " +
                  md_escape(r.failure_reason) + " |\n";
  if (!failures.empty()) {
    md += "\n## Failed runs\n\n| world | seed | reason |\n|---|---|---|\n";
    md += failures;
  }
  return md;
}

PoolOutcome run_pool(const std::vector<PoolJob>& jobs, const PoolOptions& o) {
  if (o.jobs < 1) throw BatteryArgError("-j must be at least 1");
  const std::string tool = "formsim " + o.tool;

  // Which runs are done already.
  PoolOutcome out;
  out.runs.resize(jobs.size());
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (auto r = read_summary(jobs[i], nullptr)) {
      out.runs[i] = std::move(r);
      ++out.done;
      ++out.skipped;
      out.failed += out.runs[i]->success ? 0 : 1;
    } else {
      pending.push_back(i);
    }
  }

  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) env.emplace_back(*e);
  if (o.jobs > 1 && std::getenv("LP_NUM_THREADS") == nullptr) env.emplace_back("LP_NUM_THREADS=1");

  Progress progress(o.quiet, static_cast<int>(jobs.size()), o.jobs, o.tool);
  progress.start(out.done, out.failed);

  int interrupts = 0;
  {
    SignalGuard signals;
    std::vector<Worker> running;
    std::size_t next = 0;
    for (;;) {
      while (interrupts == 0 && next < pending.size() &&
             static_cast<int>(running.size()) < o.jobs) {
        Worker w;
        w.job = pending[next++];
        w.start = std::chrono::steady_clock::now();
        w.pid = launch(o, jobs[w.job], env, signals.old_mask);
        running.push_back(w);
      }
      if (running.empty()) break;

      timespec one_second{1, 0};
      siginfo_t info;
      const int sig = sigtimedwait(&signals.pool_set, &info, &one_second);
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
        const PoolJob& job = jobs[w.job];
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - w.start).count();
        if (w.terminated) continue;  // stopped by the pool: not done, run again next time
        std::optional<BatteryRun> r;
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
          std::string problem;
          r = read_summary(job, &problem);
          if (!r) r = failed_run(job, problem);
        } else {
          r = failed_run(job, exit_reason(status, job));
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

void prepare_out_dir(const fs::path& out, const std::string& tool, const char* section,
                     const char* key, const std::vector<std::string>& sets, bool quiet) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error("cannot create '" + out.string() + "': " + ec.message());
  if (quiet || !fs::exists(out / "report.json", ec)) return;
  try {
    const Json previous = Json::parse(read_text(out / "report.json"));
    if (previous.at(section).at(key).get<std::vector<std::string>>() != sets)
      std::fprintf(stderr,
                   "formsim %s: warning: %s was made with other fixed overrides; its finished "
                   "runs are kept as they are\n",
                   tool.c_str(), out.string().c_str());
  } catch (const std::exception&) {
  }
}

int run_battery(const BatteryOptions& o) {
  const auto battery_start = std::chrono::steady_clock::now();
  if (o.seeds < 1) throw BatteryArgError("--seeds must be at least 1");
  if (o.jobs < 1) throw BatteryArgError("-j must be at least 1");

  std::vector<PoolJob> jobs;
  for (const auto& w : o.worlds)
    for (int seed = 1; seed <= o.seeds; ++seed) {
      PoolJob j;
      j.world = world_stem(w);
      j.file = w;
      j.seed = seed;
      j.sets = o.sets;
      j.dir = o.out / "runs" / j.world / ("seed-" + std::to_string(seed));
      jobs.push_back(std::move(j));
    }
  prepare_out_dir(o.out, "battery", "battery", "sets", o.sets, o.quiet);

  PoolOptions po;
  po.jobs = o.jobs;
  po.exe = o.exe;
  po.quiet = o.quiet;
  po.tool = "battery";
  PoolOutcome pool = run_pool(jobs, po);

  std::vector<BatteryRun> runs;
  for (auto& r : pool.runs)
    if (r) runs.push_back(std::move(*r));
  std::stable_sort(runs.begin(), runs.end(), [](const BatteryRun& x, const BatteryRun& y) {
    return x.world != y.world ? x.world < y.world : x.seed < y.seed;
  });

  BatteryTotals t;
  t.seeds = o.seeds;
  t.jobs = o.jobs;
  t.sets = o.sets;
  t.planned = static_cast<int>(jobs.size());
  t.done = static_cast<int>(runs.size());
  t.failed = pool.failed;
  t.skipped = pool.skipped;
  t.interrupted = pool.interrupted;
  t.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - battery_start).count();

  io::write_file_atomic(o.out / "runs.csv", runs_csv(runs));
  io::write_file_atomic(o.out / "report.json", report_json(runs, o.worlds, o.paper, t));
  io::write_file_atomic(o.out / "report.md", report_md(runs, o.paper, t));

  if (!o.quiet) {
    const auto stats = aggregate(runs);
    const Aggregate a = totals_of(stats);
    std::fprintf(stderr,
                 "formsim battery: %d of %d runs done, %d failed, in %s (real-time factor %.2f); "
                 "%s\n",
                 t.done, t.planned, t.failed, duration_text(t.wall_s).c_str(),
                 a.wall_s > 0 ? a.sim_s / a.wall_s : 0.0, (o.out / "report.md").string().c_str());
  }
  return t.interrupted ? 130 : 0;
}

}  // namespace formsim::eval
