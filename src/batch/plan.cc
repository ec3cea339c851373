#include "batch/plan.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "batch/report_text.h"
#include "core/rng.h"

namespace formsim::batch {

namespace fs = std::filesystem;

const char* tool_name(const Plan& plan) { return plan.is_battery() ? "battery" : "sweep"; }

Plan battery_plan(std::vector<fs::path> worlds, int seeds, std::vector<std::string> sets) {
  if (seeds < 1) throw ArgError("--seeds must be at least 1");
  Plan plan;
  std::stable_sort(worlds.begin(), worlds.end(), [](const fs::path& a, const fs::path& b) {
    return world_stem(a) < world_stem(b);
  });
  plan.worlds = std::move(worlds);
  for (int s = 1; s <= seeds; ++s) plan.seeds.push_back(s);
  plan.sets = std::move(sets);
  return plan;
}

std::vector<fs::path> expand_world_paths(const std::vector<std::string>& paths) {
  if (paths.empty()) throw ArgError("no world files given");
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
      if (ec) throw ArgError("cannot read directory '" + p + "': " + ec.message());
      if (found.empty()) throw ArgError("no *.yaml in directory '" + p + "'");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(path, ec)) {
      files.push_back(path);
    } else {
      throw ArgError("'" + p + "' is not a world file or a directory");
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
      throw ArgError("two world files named '" + name + "': '" + it->second.string() + "' and '" +
                     f.string() + "'");
    by_name.emplace(name, f);
    unique.push_back(f);
  }
  std::sort(unique.begin(), unique.end(),
            [](const fs::path& a, const fs::path& b) { return world_stem(a) < world_stem(b); });
  return unique;
}

std::vector<std::vector<std::size_t>> grid_of(const Plan& plan) {
  std::vector<std::vector<std::size_t>> out;
  if (plan.factors.empty()) return {{}};
  for (const auto& f : plan.factors)
    if (f.levels.empty()) return out;
  std::vector<std::size_t> idx(plan.factors.size(), 0);
  for (;;) {
    out.push_back(idx);
    std::size_t k = plan.factors.size();
    while (k > 0) {
      --k;
      if (++idx[k] < plan.factors[k].levels.size()) break;
      idx[k] = 0;
      if (k == 0) return out;
    }
  }
}

std::vector<Point> expand_plan(const Plan& plan) {
  std::vector<Point> out;
  const auto grid = grid_of(plan);
  for (std::size_t w = 0; w < plan.worlds.size(); ++w)
    for (const auto& levels : grid)
      for (int seed : plan.seeds) out.push_back({w, levels, seed});
  return out;
}

std::vector<std::string> overrides_of(const Plan& plan, const Point& point) {
  std::vector<std::string> out = plan.sets;
  for (std::size_t f = 0; f < plan.factors.size() && f < point.levels.size(); ++f) {
    std::string ov = plan.factors[f].key;
    ov += '=';
    ov += plan.factors[f].levels[point.levels[f]];
    out.push_back(std::move(ov));
  }
  return out;
}

std::vector<std::string> level_texts(const Plan& plan, const Point& point) {
  std::vector<std::string> out;
  for (std::size_t f = 0; f < plan.factors.size() && f < point.levels.size(); ++f)
    out.push_back(plan.factors[f].levels[point.levels[f]]);
  return out;
}

std::string combination_dir_name(const Plan& plan, const std::vector<std::size_t>& levels) {
  std::string exact;
  for (std::size_t f = 0; f < plan.factors.size() && f < levels.size(); ++f) {
    if (f > 0) exact += ',';
    exact += plan.factors[f].key;
    exact += '=';
    exact += plan.factors[f].levels[levels[f]];
  }
  if (exact.empty()) return "all";
  std::string name;
  bool changed = false;
  for (char c : exact) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '+' || c == '=' || c == ',' || c == '-';
    name += ok ? c : '_';
    changed = changed || !ok;
  }
  constexpr std::size_t kMaxName = 160;
  if (changed || name.size() > kMaxName) {
    if (name.size() > kMaxName) name.resize(kMaxName);
    char buf[32];
    std::snprintf(buf, sizeof buf, "-%016llx", static_cast<unsigned long long>(stable_hash(exact)));
    name += buf;
  }
  return name;
}

fs::path run_dir_of(const Plan& plan, const Point& point) {
  const fs::path world = fs::path("runs") / world_stem(plan.worlds[point.world]);
  const std::string seed = "seed-" + std::to_string(point.seed);
  // A battery's runs have always been runs/<world>/seed-<s>: no combination level between.
  if (plan.is_battery()) return world / seed;
  return world / combination_dir_name(plan, point.levels) / seed;
}

std::string levels_label(const Plan& plan, const std::vector<std::string>& levels) {
  std::string s;
  for (std::size_t f = 0; f < plan.factors.size() && f < levels.size(); ++f) {
    if (f > 0) s += ", ";
    s += plan.factors[f].key;
    s += '=';
    s += levels[f];
  }
  return s;
}

std::vector<Job> jobs_of(const Plan& plan, const fs::path& out) {
  std::vector<Job> jobs;
  for (const auto& p : expand_plan(plan)) {
    Job j;
    j.world = world_stem(plan.worlds[p.world]);
    j.file = plan.worlds[p.world];
    j.seed = p.seed;
    j.sets = overrides_of(plan, p);
    j.levels = level_texts(plan, p);
    j.dir = out / run_dir_of(plan, p);
    j.label = levels_label(plan, j.levels);
    jobs.push_back(std::move(j));
  }
  return jobs;
}

}  // namespace formsim::batch
