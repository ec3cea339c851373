#include "batch/plan_file.h"

#include "batch/json_read.h"
#include "batch/report_text.h"
#include "core/diagnostics.h"
#include "io/atomic_file.h"

namespace formsim::batch {

namespace fs = std::filesystem;
using json::Json;

namespace {

constexpr int kPlanVersion = 1;

std::vector<std::string> strings_of(const Json& j, const char* key) {
  const Json& v = json::required(j, key);
  if (!v.is_array()) throw Error(std::string("'") + key + "' is not a list");
  std::vector<std::string> out;
  for (const auto& e : v) {
    if (!e.is_string()) throw Error(std::string("'") + key + "' holds a non-string");
    out.push_back(e.get<std::string>());
  }
  return out;
}

}  // namespace

std::string plan_json(const PlanFile& p) {
  Json j;
  j["formsim_plan"] = kPlanVersion;
  j["tool"] = tool_name(p.plan);
  j["name"] = p.plan.name;
  j["spec"] = p.plan.file.string();
  j["cwd"] = p.cwd.string();
  Json worlds = Json::array();
  for (const auto& w : p.plan.worlds) worlds.push_back(w.string());
  j["worlds"] = worlds;
  j["seeds"] = p.plan.seeds;
  j["sets"] = p.plan.sets;
  Json factors = Json::array();
  for (const auto& f : p.plan.factors) factors.push_back({{"key", f.key}, {"levels", f.levels}});
  j["factors"] = factors;
  j["paper_tables"] = p.paper_tables.string();
  return j.dump(2) + "\n";
}

PlanFile parse_plan_json(const std::string& text) {
  const Json j = json::parse_object(text);
  PlanFile p;
  try {
    if (json::required(j, "formsim_plan") != kPlanVersion)
      throw Error("unknown 'formsim_plan' version (this formsim reads version " +
                  std::to_string(kPlanVersion) + ")");
    p.plan.name = json::opt_string(j, "name");
    p.plan.file = json::opt_string(j, "spec");
    p.cwd = json::opt_string(j, "cwd");
    for (const auto& w : strings_of(j, "worlds")) p.plan.worlds.emplace_back(w);
    const Json& seeds = json::required(j, "seeds");
    if (!seeds.is_array()) throw Error("'seeds' is not a list");
    for (const auto& s : seeds) p.plan.seeds.push_back(s.get<int>());
    p.plan.sets = strings_of(j, "sets");
    const Json& factors = json::required(j, "factors");
    if (!factors.is_array()) throw Error("'factors' is not a list");
    for (const auto& f : factors) {
      Factor factor;
      factor.key = json::required(f, "key").get<std::string>();
      factor.levels = strings_of(f, "levels");
      factor.level_locs.resize(factor.levels.size());
      p.plan.factors.push_back(std::move(factor));
    }
    p.paper_tables = json::opt_string(j, "paper_tables");
    if (json::opt_string(j, "tool") != tool_name(p.plan))
      throw Error("'tool' does not fit its factors");
  } catch (const nlohmann::json::exception& e) {
    throw Error(e.what());
  }
  return p;
}

fs::path plan_file_path(const fs::path& out) { return out / "plan.json"; }

void write_plan_file(const fs::path& out, const PlanFile& p) {
  io::write_file_atomic(plan_file_path(out), plan_json(p));
}

PlanFile read_plan_file(const fs::path& out) {
  const fs::path path = plan_file_path(out);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw Error(path.string() + ": no such file (not the --out of a battery or a sweep?)");
  try {
    return parse_plan_json(read_text(path));
  } catch (const std::exception& e) {
    throw Error(path.string() + ": " + e.what());
  }
}

std::string invocation_json(const StoredInvocation& s) {
  Json j;
  j["backend"] = s.backend;
  j["jobs"] = s.inv.jobs;
  j["skipped"] = s.inv.skipped;
  j["interrupted"] = s.inv.interrupted;
  j["wall_seconds"] = s.inv.wall_s;
  return j.dump(2) + "\n";
}

void write_invocation_file(const fs::path& out, const StoredInvocation& s) {
  io::write_file_atomic(out / "invocation.json", invocation_json(s));
}

std::optional<StoredInvocation> read_invocation_file(const fs::path& out) {
  try {
    const Json j = json::parse_object(read_text(out / "invocation.json"));
    StoredInvocation s;
    s.backend = json::opt_string(j, "backend");
    s.inv.jobs = json::required(j, "jobs").get<int>();
    s.inv.skipped = json::required(j, "skipped").get<int>();
    s.inv.interrupted = json::required(j, "interrupted").get<bool>();
    s.inv.wall_s = json::required(j, "wall_seconds").get<double>();
    return s;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::vector<Job> absolute_jobs(const PlanFile& p, const fs::path& out) {
  std::vector<Job> jobs = jobs_of(p.plan, out);
  for (auto& j : jobs)
    if (j.file.is_relative() && !p.cwd.empty()) j.file = p.cwd / j.file;
  return jobs;
}

}  // namespace formsim::batch
