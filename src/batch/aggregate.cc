#include "batch/aggregate.h"

#include <algorithm>
#include <map>

#include "batch/report_text.h"

namespace formsim::batch {
namespace {

SweepCell cell_of(const std::vector<const RunRow*>& runs, std::vector<std::string> levels) {
  SweepCell c;
  c.levels = std::move(levels);
  std::vector<double> ft2, pct, recall, precision, bearing;
  for (const RunRow* r : runs) {
    ++c.runs;
    if (r->detection_recall) recall.push_back(*r->detection_recall);
    if (r->detection_precision) precision.push_back(*r->detection_precision);
    if (r->bearing_error_rad_rms) bearing.push_back(*r->bearing_error_rad_rms);
    if (!r->success) continue;
    ++c.successes;
    if (!r->ft2_m.empty() && r->ft2_m[0]) ft2.push_back(*r->ft2_m[0]);
    if (r->pct_in_formation_after_ft2) pct.push_back(*r->pct_in_formation_after_ft2);
  }
  if (c.runs > 0) c.success_ci = wilson_interval(c.successes, c.runs);
  c.ft2_m = estimate(ft2);
  c.pct_in_formation_after_ft2 = estimate(pct);
  c.detection_recall = estimate(recall);
  c.detection_precision = estimate(precision);
  c.bearing_error_rad_rms = estimate(bearing);
  return c;
}

}  // namespace

Times times_of(const std::vector<RunRow>& runs) {
  Times t;
  for (const auto& r : runs) {
    if (r.sim_s) t.sim_s += *r.sim_s;
    if (r.wall_s) t.wall_s += *r.wall_s;
  }
  return t;
}

std::vector<WorldStats> aggregate(const std::vector<RunRow>& runs) {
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
    if (r.sim_s) s.times.sim_s += *r.sim_s;
    if (r.wall_s) s.times.wall_s += *r.wall_s;
    if (!r.success) continue;
    ++s.successes;
    for (std::size_t k = 0; k < r.ft2_m.size(); ++k)
      if (r.ft2_m[k]) ft2[w][k].push_back(*r.ft2_m[k]);
    if (r.pct_in_formation_after_ft2) pct[w].push_back(*r.pct_in_formation_after_ft2);
  }
  for (std::size_t w = 0; w < out.size(); ++w) {
    for (const auto& values : ft2[w]) out[w].ft2_m.push_back(estimate(values));
    out[w].ft2_m.resize(static_cast<std::size_t>(out[w].phases));
    out[w].pct_in_formation_after_ft2 = estimate(pct[w]);
  }
  return out;
}

Times times_of(const std::vector<WorldStats>& stats) {
  Times t;
  for (const auto& s : stats) {
    t.sim_s += s.times.sim_s;
    t.wall_s += s.times.wall_s;
  }
  return t;
}

std::vector<SweepTable> sweep_tables(const Plan& plan, const std::vector<RunRow>& runs) {
  std::vector<SweepTable> tables;
  const auto grid = grid_of(plan);
  for (const auto& world : plan.worlds) {
    const std::string name = world_stem(world);
    std::vector<const RunRow*> of_world;
    for (const auto& r : runs)
      if (r.world == name && r.levels.size() == plan.factors.size()) of_world.push_back(&r);
    for (std::size_t f = 0; f < plan.factors.size(); ++f) {
      SweepTable t;
      t.world = name;
      t.factors = {f};
      for (const auto& level : plan.factors[f].levels) {
        std::vector<const RunRow*> at;
        for (const RunRow* r : of_world)
          if (r->levels[f] == level) at.push_back(r);
        t.cells.push_back(cell_of(at, {level}));
      }
      tables.push_back(std::move(t));
    }
    if (plan.factors.size() >= 2) {
      SweepTable t;
      t.world = name;
      for (std::size_t f = 0; f < plan.factors.size(); ++f) t.factors.push_back(f);
      for (const auto& combo : grid) {
        std::vector<std::string> levels;
        for (std::size_t f = 0; f < plan.factors.size(); ++f)
          levels.push_back(plan.factors[f].levels[combo[f]]);
        std::vector<const RunRow*> at;
        for (const RunRow* r : of_world)
          if (r->levels == levels) at.push_back(r);
        t.cells.push_back(cell_of(at, levels));
      }
      tables.push_back(std::move(t));
    }
  }
  return tables;
}

}  // namespace formsim::batch
