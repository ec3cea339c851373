// The sweep's parts without GL: spec parsing and its errors (file:line:col, all in one pass, the
// world keys of factors checked by loading the real worlds), the run list, the Student-t and
// Wilson intervals against published values, the per-level and grid aggregation over hand-made
// rows, the report formats, and the process side with a shell script as the worker.
// Linked against formsim_batch alone: no Bullet, EGL or OpenCV.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "batch/aggregate.h"
#include "batch/plan.h"
#include "batch/reports.h"
#include "batch/runner.h"
#include "batch/spec.h"
#include "batch/stats.h"
#include "batch/summary_reader.h"
#include "core/diagnostics.h"
#include "script_worker.h"
#include "support/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace formsim;
using namespace formsim::batch;

const fs::path kSrc = FORMSIM_SOURCE_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

using formsim::testing::scratch;

// A spec as if it lay in the source tree's sweeps/ (so that ../worlds/ resolves); the file
// itself need not exist for parsing.
const fs::path kSpecFile = kSrc / "sweeps" / "unit.yaml";

// -----------------------------------------------------------------------------------------------
// Statistics

TEST(SweepStats, StudentTQuantileMatchesTables) {
  // Two-sided 95 % critical values, from any t table.
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3027, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.2622, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0423, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 120), 1.9799, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.95996, 1e-4);  // the normal's
  EXPECT_NEAR(student_t_quantile(0.95, 10), 1.8125, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.995, 2), 9.9248, 5e-4);
  EXPECT_NEAR(student_t_quantile(0.9995, 1), 636.619, 0.01);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.7764, 5e-4);  // symmetric
  EXPECT_DOUBLE_EQ(student_t_quantile(0.5, 3), 0.0);
  // The quantile inverts the CDF.
  for (double df : {1.0, 3.0, 7.5, 40.0})
    for (double p : {0.6, 0.9, 0.975, 0.999})
      EXPECT_NEAR(student_t_cdf(student_t_quantile(p, df), df), p, 1e-10) << df << " " << p;
  EXPECT_NEAR(student_t_cdf(0.0, 5), 0.5, 1e-15);
  EXPECT_NEAR(student_t_cdf(1.0, 1), 0.75, 1e-12);  // Cauchy: 1/2 + atan(1)/pi
  EXPECT_THROW(student_t_quantile(1.0, 3), std::domain_error);
  EXPECT_THROW(student_t_quantile(0.9, 0), std::domain_error);
}

TEST(SweepStats, WilsonIntervalMatchesPublishedValues) {
  // Newcombe (1998), Statistics in Medicine 17, Table I; and the closed forms at 0 and n.
  const Interval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.lo, 0.4902, 5e-5);
  EXPECT_NEAR(a.hi, 0.9433, 5e-5);
  const Interval b = wilson_interval(5, 10);
  EXPECT_NEAR(b.lo, 0.2366, 5e-5);
  EXPECT_NEAR(b.hi, 0.7634, 5e-5);
  const Interval none = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_NEAR(none.hi, 0.2775, 5e-5);
  const Interval all = wilson_interval(10, 10);
  EXPECT_NEAR(all.lo, 0.7225, 5e-5);
  EXPECT_DOUBLE_EQ(all.hi, 1.0);
  const Interval one = wilson_interval(0, 1);
  EXPECT_NEAR(one.hi, 0.7935, 5e-5);
  EXPECT_THROW(wilson_interval(1, 0), std::domain_error);
  EXPECT_THROW(wilson_interval(3, 2), std::domain_error);
}

TEST(SweepStats, MeanTInterval) {
  const Estimate m = estimate({1, 2, 3, 4, 5});
  EXPECT_EQ(m.n, 5);
  EXPECT_DOUBLE_EQ(*m.mean, 3.0);
  const double half = 2.7764451 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(*m.lo, 3.0 - half, 1e-6);
  EXPECT_NEAR(*m.hi, 3.0 + half, 1e-6);
  const Estimate single = estimate({7});
  EXPECT_DOUBLE_EQ(*single.mean, 7.0);
  EXPECT_FALSE(single.lo);
  EXPECT_FALSE(single.hi);
  const Estimate empty = estimate({});
  EXPECT_EQ(empty.n, 0);
  EXPECT_FALSE(empty.mean);
}

// -----------------------------------------------------------------------------------------------
// The spec

TEST(SweepSpec, GoodSpecExpandsToTheRunList) {
  Diagnostics d;
  const auto spec = parse_sweep_spec(R"(name: unit
worlds: [../worlds/follow-n2.yaml, ../worlds/demo-diamond-n4.yaml]
seeds: [3, 1]
set:
  duration.max_sim_s: 5
  controller: {k_bearing: 1.5}
factors:
  radio.loss: [0, 0.25]
  formation.d_desired_m: [0.6, 0.7, 0.8]
)",
                                     kSpecFile, d, /*check_overrides=*/true);
  ASSERT_TRUE(spec) << d.format_all();
  EXPECT_EQ(spec->name, "unit");
  ASSERT_EQ(spec->worlds.size(), 2u);
  EXPECT_TRUE(fs::equivalent(spec->worlds[0], kSrc / "worlds" / "follow-n2.yaml"));
  EXPECT_EQ(spec->seeds, (std::vector<int>{3, 1}));
  EXPECT_EQ(spec->sets,
            (std::vector<std::string>{"duration.max_sim_s=5", "controller.k_bearing=1.5"}));
  ASSERT_EQ(spec->factors.size(), 2u);
  EXPECT_EQ(spec->factors[0].key, "radio.loss");
  EXPECT_EQ(spec->factors[0].levels, (std::vector<std::string>{"0", "0.25"}));
  EXPECT_EQ(spec->factors[1].levels, (std::vector<std::string>{"0.6", "0.7", "0.8"}));
  EXPECT_EQ(spec->factors[1].loc.line, 9);
  EXPECT_EQ(spec->factors[1].level_locs[2].col, 37);

  const auto points = expand_plan(*spec);
  ASSERT_EQ(points.size(), 2u * 2u * 3u * 2u);  // worlds x grid x seeds
  // World, then the grid with the first factor slowest, then the seeds in the spec's order.
  EXPECT_EQ(points[0].world, 0u);
  EXPECT_EQ(points[0].levels, (std::vector<std::size_t>{0, 0}));
  EXPECT_EQ(points[0].seed, 3);
  EXPECT_EQ(points[1].seed, 1);
  EXPECT_EQ(points[2].levels, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(points[6].levels, (std::vector<std::size_t>{1, 0}));
  EXPECT_EQ(points[12].world, 1u);
  EXPECT_EQ(overrides_of(*spec, points[7]),
            (std::vector<std::string>{"duration.max_sim_s=5", "controller.k_bearing=1.5",
                                      "radio.loss=0.25", "formation.d_desired_m=0.6"}));
  EXPECT_EQ(run_dir_of(*spec, points[7]),
            fs::path("runs/follow-n2/radio.loss=0.25,formation.d_desired_m=0.6/seed-1"));
  // Every run has a directory of its own.
  std::set<fs::path> dirs;
  for (const auto& p : points) dirs.insert(run_dir_of(*spec, p));
  EXPECT_EQ(dirs.size(), points.size());
}

TEST(SweepSpec, SeedCountAndDefaultName) {
  Diagnostics d;
  const auto spec = parse_sweep_spec(
      "worlds: [../worlds/follow-n2.yaml]\nseeds: 4\nfactors: {perception: [vision, oracle]}\n",
      kSpecFile, d);
  ASSERT_TRUE(spec) << d.format_all();
  EXPECT_EQ(spec->name, "unit");
  EXPECT_EQ(spec->seeds, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(spec->sets.empty());
  EXPECT_EQ(expand_plan(*spec).size(), 8u);
}

TEST(SweepSpec, DirectoryNamesAreSafeAndDistinct) {
  Plan spec;
  spec.worlds = {"w.yaml"};
  spec.factors = {{"a.b", {"x/y", "x_y", "[1, 2]"}, {}, {}}};
  const std::string slash = combination_dir_name(spec, {0});
  const std::string underscore = combination_dir_name(spec, {1});
  EXPECT_EQ(underscore, "a.b=x_y");
  EXPECT_EQ(slash.rfind("a.b=x_y-", 0), 0u) << slash;  // changed, so hashed: no clash
  EXPECT_NE(slash, underscore);
  EXPECT_EQ(combination_dir_name(spec, {2}).find_first_of("/[] "), std::string::npos);
}

// Every spec in sweeps/, each with its run count and world (a new one must be added here).
TEST(SweepSpec, ShippedSpecsAreValid) {
  const std::map<std::string, std::pair<std::size_t, std::string>> shipped = {
      {"noise.yaml", {50, "demo-diamond-n4.yaml"}},
      {"lighting.yaml", {180, "demo-diamond-n4.yaml"}},
      {"noise-filter.yaml", {90, "demo-diamond-n4.yaml"}},
      {"detector-mask.yaml", {120, "demo-diamond-n4.yaml"}},
      {"exposure.yaml", {64, "demo-diamond-n4.yaml"}},
      {"rolling-shutter.yaml", {24, "demo-diamond-n4.yaml"}},
      {"faults.yaml", {45, "t1-diamond-n4.yaml"}}};
  std::size_t seen = 0;
  for (const auto& entry : fs::directory_iterator(kSrc / "sweeps")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string file = entry.path().filename().string();
    ++seen;
    const auto it = shipped.find(file);
    ASSERT_NE(it, shipped.end()) << file << " is not listed here";
    Diagnostics d;
    const auto spec = load_sweep_spec(entry.path(), d, /*check_overrides=*/true);
    ASSERT_TRUE(spec) << file << "\n" << d.format_all();
    EXPECT_EQ(expand_plan(*spec).size(), it->second.first) << file;
    EXPECT_EQ(spec->worlds[0].filename(), it->second.second) << file;
  }
  EXPECT_EQ(seen, shipped.size());
}

TEST(SweepSpec, EveryErrorInOnePassWithItsPlace) {
  const std::string f = kSpecFile.string();
  Diagnostics d;
  const auto spec = parse_sweep_spec(R"(name: bad
worlds: [../worlds/follow-n2.yaml, ../worlds/nope.yaml]
seeds: [1, two, 1]
sed: 3
set: {duration.max_sim_s: -1}
factors:
  camera.widht: [160, 320]
  camera.width: [4, 160, abc]
  radio.loss: 0.5
  controller.k_bearing: [1, ~, 1]
)",
                                     kSpecFile, d, /*check_overrides=*/true);
  EXPECT_FALSE(spec);
  const std::vector<std::string> expected = {
      f + ":2:36: error: world file '../worlds/nope.yaml' not found (looked for '" +
          (kSrc / "worlds" / "nope.yaml").string() + "')",
      f + ":3:12: error: expected an integer for 'seeds.1', got 'two'",
      f + ":3:17: error: duplicate seed 1 (first at 3:9)",
      f + ":4:1: error: unknown key 'sed' at top level (expected one of: name, worlds, seeds, set, "
          "factors)",
      f + ":5:7: error: 'duration.max_sim_s' must be > 0, got -1",
      // A misspelt key fails at every level: reported once, at the key.
      f + ":7:3: error: unknown key 'widht' in 'camera' (expected one of: width, height, hfov_deg, "
          "fx_px, fy_px, principal_point_px, rate_hz, near_m, far_m, ptz, effects, pan_max_deg, "
          "pan_speed_max_deg_s)",
      // A bad value fails at its level.
      f + ":8:18: error: 'camera.width' must be >= 16, got 4",
      f + ":8:26: error: expected an integer for 'camera.width', got 'abc'",
      f + ":9:15: error: expected a list of levels for factor 'radio.loss', got '0.5'",
      f + ":10:29: error: empty level of factor 'controller.k_bearing'",
      f + ":10:32: error: duplicate level '1' of factor 'controller.k_bearing' (first at 10:26)",
  };
  const auto got = lines(d.format_all());
  ASSERT_EQ(got.size(), expected.size()) << d.format_all();
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(got[i], expected[i]);
}

TEST(SweepSpec, StructuralErrors) {
  const std::string f = kSpecFile.string();
  auto errors = [&](const std::string& text) {
    Diagnostics d;
    EXPECT_FALSE(parse_sweep_spec(text, kSpecFile, d));
    return d.format_all();
  };
  EXPECT_EQ(errors("name: x\n"),
            f + ":1:1: error: missing required key 'worlds' at top level\n" + f +
                ":1:1: error: missing required key 'seeds' at top level\n" + f +
                ":1:1: error: missing required key 'factors' at top level\n");
  EXPECT_EQ(errors("worlds: ../worlds/follow-n2.yaml\nseeds: 0\nfactors: []\n"),
            f + ":1:9: error: expected a list for 'worlds', got '../worlds/follow-n2.yaml'\n" + f +
                ":2:8: error: 'seeds' must be >= 1, got 0\n" + f +
                ":3:10: error: expected a map of key: [levels] for 'factors', got a list\n");
  EXPECT_EQ(errors("worlds: [../worlds/follow-n2.yaml, ../worlds/paper/../follow-n2.yaml]\n"
                   "seeds: {a: 1}\nset: {radio.loss: 0.1}\nfactors: {radio.loss: [0.2]}\n"),
            f +
                ":1:36: error: two worlds named 'follow-n2' (first at 1:10); their runs would "
                "share a directory\n" +
                f +
                ":2:8: error: expected a number of seeds or a list of seeds for 'seeds', got a "
                "map\n" +
                f + ":4:11: error: factor 'radio.loss' is also fixed in 'set'\n");
  EXPECT_NE(errors("worlds: [\n").find(f + ":"), std::string::npos);  // YAML syntax
}

// -----------------------------------------------------------------------------------------------
// Aggregation and reports over hand-made rows

Plan two_factor_spec() {
  Plan spec;
  spec.file = "sweeps/unit.yaml";
  spec.name = "unit";
  spec.worlds = {"worlds/w.yaml"};
  spec.seeds = {1, 2, 3};
  spec.sets = {"duration.max_sim_s=60"};
  spec.factors = {{"camera.effects.read_noise_dn", {"0", "20"}, {}, {}},
                  {"perception", {"vision", "oracle"}, {}, {}}};
  return spec;
}

RunRow row(const std::string& noise, const std::string& perception, int seed, bool success,
           std::optional<double> ft2, std::optional<double> pct,
           std::optional<double> recall = std::nullopt) {
  RunRow r;
  r.levels = {noise, perception};
  r.world = "w";
  r.seed = seed;
  r.perception = perception;
  r.success = success;
  r.failure_reason = success ? "" : "a formation phase never formed";
  r.ft2_m = {ft2};
  r.pct_in_formation_after_ft2 = pct;
  r.detection_recall = recall;
  r.sim_s = 10;
  r.wall_s = 2;
  return r;
}

std::vector<RunRow> hand_made_rows() {
  return {
      row("0", "vision", 1, true, 1.0, 90.0, 0.9),
      row("0", "vision", 2, true, 2.0, 80.0, 0.8),
      row("0", "vision", 3, true, 3.0, 70.0, 0.7),
      row("0", "oracle", 1, true, 1.5, 95.0),
      row("0", "oracle", 2, true, 2.5, 85.0),
      row("20", "vision", 1, false, std::nullopt, std::nullopt, 0.5),
      row("20", "vision", 2, true, 4.0, 60.0, 0.6),
      row("20", "oracle", 1, false, 3.0, 40.0),  // failed: out of the ft2 and % means
  };
}

TEST(SweepReport, TablesMarginaliseAndCoverTheGrid) {
  const Plan spec = two_factor_spec();
  const auto tables = sweep_tables(spec, hand_made_rows());
  ASSERT_EQ(tables.size(), 3u);  // two factors, then the grid

  const SweepTable& noise = tables[0];
  EXPECT_EQ(noise.factors, (std::vector<std::size_t>{0}));
  ASSERT_EQ(noise.cells.size(), 2u);
  const SweepCell& n0 = noise.cells[0];
  EXPECT_EQ(n0.levels, (std::vector<std::string>{"0"}));
  EXPECT_EQ(n0.runs, 5);
  EXPECT_EQ(n0.successes, 5);
  EXPECT_DOUBLE_EQ(n0.success_ci->hi, 1.0);
  EXPECT_NEAR(n0.success_ci->lo, 0.5655, 5e-5);  // Wilson, 5 of 5
  EXPECT_NEAR(*n0.ft2_m.mean, 2.0, 1e-12);       // 1, 2, 3, 1.5, 2.5
  EXPECT_EQ(n0.ft2_m.n, 5);
  const double half = 2.7764451 * std::sqrt(0.625) / std::sqrt(5.0);
  EXPECT_NEAR(*n0.ft2_m.lo, 2.0 - half, 1e-6);
  EXPECT_NEAR(*n0.ft2_m.hi, 2.0 + half, 1e-6);
  EXPECT_NEAR(*n0.pct_in_formation_after_ft2.mean, 84.0, 1e-12);
  EXPECT_EQ(n0.detection_recall.n, 3);  // only the vision runs report it
  EXPECT_NEAR(*n0.detection_recall.mean, 0.8, 1e-12);
  const SweepCell& n20 = noise.cells[1];
  EXPECT_EQ(n20.runs, 3);
  EXPECT_EQ(n20.successes, 1);
  EXPECT_DOUBLE_EQ(*n20.ft2_m.mean, 4.0);  // the failed runs' 3.0 is left out
  EXPECT_FALSE(n20.ft2_m.lo);              // one value, no interval
  EXPECT_EQ(n20.detection_recall.n, 2);    // failed runs still report detection

  const SweepTable& perception = tables[1];
  ASSERT_EQ(perception.cells.size(), 2u);
  EXPECT_EQ(perception.cells[0].levels, (std::vector<std::string>{"vision"}));
  EXPECT_EQ(perception.cells[0].runs, 5);
  EXPECT_EQ(perception.cells[0].successes, 4);
  EXPECT_EQ(perception.cells[1].runs, 3);

  const SweepTable& grid = tables[2];
  EXPECT_EQ(grid.factors, (std::vector<std::size_t>{0, 1}));
  ASSERT_EQ(grid.cells.size(), 4u);
  EXPECT_EQ(grid.cells[1].levels, (std::vector<std::string>{"0", "oracle"}));
  EXPECT_EQ(grid.cells[1].runs, 2);
  EXPECT_DOUBLE_EQ(*grid.cells[1].ft2_m.mean, 2.0);
  EXPECT_EQ(grid.cells[3].levels, (std::vector<std::string>{"20", "oracle"}));
  EXPECT_EQ(grid.cells[3].successes, 0);
  EXPECT_FALSE(grid.cells[3].ft2_m.mean);

  // A level with no runs yet (say, interrupted) is still a row.
  const auto partial = sweep_tables(spec, {hand_made_rows()[0]});
  EXPECT_EQ(partial[0].cells[1].runs, 0);
  EXPECT_FALSE(partial[0].cells[1].success_ci);
}

TEST(SweepReport, MarkdownJsonAndCsv) {
  const Plan spec = two_factor_spec();
  const auto runs = hand_made_rows();
  Totals t;
  t.jobs = 2;
  t.planned = 12;
  t.done = 8;
  t.failed = 2;
  const std::string md = sweep_report_md(spec, runs, t);
  EXPECT_NE(md.find("# formsim sweep: unit"), std::string::npos) << md;
  EXPECT_NE(md.find("1 world × 2 levels of `camera.effects.read_noise_dn` × 2 levels of "
                    "`perception` × 3 seeds = 12 runs; 8 done, 6 successful, 2 failed."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("## `camera.effects.read_noise_dn` (over the other factors)\n\n"
                    "| camera.effects.read_noise_dn | runs | success rate | ft2, m | % in "
                    "formation after ft2 | detection recall | detection precision | bearing "
                    "error RMS, mrad |\n|---|---|---|---|---|---|---|---|\n"
                    "| 0 | 5 | 5/5: 1.00 [0.57, 1.00] | 2.00 [1.02, 2.98] | 84.0 [72.1, 95.9] | "
                    "0.800 [0.552, 1.000] | — | — |\n"
                    "| 20 | 3 | 1/3: 0.33 [0.06, 0.79] | 4.00 | 60.0 | 0.550 [0.000, 1.000] | — | "
                    "— |\n"),
            std::string::npos)
      << md;
  // Precision and the bearing error (shown in mrad) when the runs report them.
  auto with_bearing = runs;
  for (auto& r : with_bearing) {
    r.detection_precision = 0.98;
    r.bearing_error_rad_rms = 0.0125;
  }
  EXPECT_NE(sweep_report_md(spec, with_bearing, t)
                .find("| 0 | 5 | 5/5: 1.00 [0.57, 1.00] | 2.00 [1.02, 2.98] | 84.0 [72.1, 95.9] "
                      "| 0.800 [0.552, 1.000] | 0.980 [0.980, 0.980] | 12.5 [12.5, 12.5] |"),
            std::string::npos)
      << sweep_report_md(spec, with_bearing, t);
  EXPECT_NE(md.find("## All combinations\n\n| camera.effects.read_noise_dn | perception | runs |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 20 | oracle | 1 | 0/1: 0.00 [0.00, 0.79] | — | — | — |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| `w` | camera.effects.read_noise_dn=20, perception=vision | 1 | a formation "
                    "phase never formed |"),
            std::string::npos)
      << md;

  // Without detection metrics the column is left out.
  std::vector<RunRow> no_detection = runs;
  for (auto& r : no_detection) r.detection_recall.reset();
  EXPECT_EQ(sweep_report_md(spec, no_detection, t).find("detection recall"), std::string::npos);

  const auto j = nlohmann::json::parse(sweep_report_json(spec, runs, t));
  EXPECT_EQ(j["sweep"]["name"], "unit");
  EXPECT_EQ(j["sweep"]["runs_planned"], 12);
  EXPECT_EQ(j["sweep"]["set"][0], "duration.max_sim_s=60");
  EXPECT_EQ(j["sweep"]["factors"][1]["levels"][1], "oracle");
  EXPECT_DOUBLE_EQ(j["sweep"]["real_time_factor"].get<double>(), 5.0);
  ASSERT_EQ(j["tables"].size(), 3u);
  const auto& cell = j["tables"][0]["rows"][0];
  EXPECT_EQ(cell["levels"]["camera.effects.read_noise_dn"], "0");
  EXPECT_EQ(cell["runs"], 5);
  EXPECT_NEAR(cell["ft2_m"]["lo"].get<double>(), 2.0 - 2.7764451 * std::sqrt(0.125), 1e-6);
  EXPECT_TRUE(j["tables"][0]["rows"][1]["ft2_m"]["lo"].is_null());
  EXPECT_EQ(j["failures"].size(), 2u);
  EXPECT_EQ(j["failures"][0]["levels"]["perception"], "vision");

  // A factor named perception takes the place of the perception column.
  const auto csv = lines(sweep_runs_csv(spec, runs));
  ASSERT_EQ(csv.size(), 9u);
  EXPECT_EQ(csv[0],
            "world,seed,camera.effects.read_noise_dn,perception,success,failure_reason,ft2_1_m,"
            "pct_in_formation_after_ft2,detection_precision,detection_recall,"
            "bearing_error_rad_rms,centroid_error_px_rms,sim_s,wall_s");
  EXPECT_EQ(csv[1], "w,1,0,vision,true,,1,90,,0.9,,,10,2");
  EXPECT_EQ(csv[6], "w,1,20,vision,false,a formation phase never formed,,,,0.5,,,10,2");
  Plan one = spec;
  one.factors.pop_back();
  std::vector<RunRow> one_runs = {runs[0]};
  one_runs[0].levels = {"0"};
  EXPECT_EQ(lines(sweep_runs_csv(one, one_runs))[0].rfind(
                "world,seed,camera.effects.read_noise_dn,perception,success,", 0),
            0u);
  EXPECT_EQ(sweep_tables(one, one_runs).size(), 1u);  // no grid table for a single factor
}

TEST(SweepReport, ParsesTheDetectionBlock) {
  const auto r = parse_summary(
      R"({"ft2_m":[1.0],"pct_in_formation_after_ft2":50,"success":true,"sim_seconds":1,
          "wall_seconds":1,"perception":"vision","detection":{"precision":0.98,"recall":0.9,
          "bearing_error_rad_rms":0.01,"centroid_error_px_rms":null}})",
      "w", 1);
  EXPECT_DOUBLE_EQ(*r.detection_precision, 0.98);
  EXPECT_DOUBLE_EQ(*r.detection_recall, 0.9);
  EXPECT_DOUBLE_EQ(*r.bearing_error_rad_rms, 0.01);
  EXPECT_FALSE(r.centroid_error_px_rms);
  const auto absent = parse_summary(
      R"({"ft2_m":[1.0],"pct_in_formation_after_ft2":50,"success":true,"sim_seconds":1,
          "wall_seconds":1,"detection":null})",
      "w", 1);
  EXPECT_FALSE(absent.detection_recall);
}

// -----------------------------------------------------------------------------------------------
// Processes, with a script as the worker: `SCRIPT run WORLD --out DIR --seed S -q --set ...`.

const char* kFakeWorker = R"(#!/bin/sh
ulimit -c 0
out=$4; seed=$6
echo "$*" > "$out/args"
case "$*" in
  *mode=crash*) kill -SEGV $$ ;;
  *mode=exit3*) echo "bad things" >&2; exit 3 ;;
esac
printf '{"world":"w","seed":%s,"perception":"vision","sim_seconds":10,"wall_seconds":2,"ft2_m":[1.5],"pct_in_formation_after_ft2":90,"success":true,"failure_reason":"","detection":{"precision":1,"recall":0.75}}\n' "$seed" > "$out/summary.json"
)";

TEST(SweepProcesses, RunsTheGridResumesAndRecordsFailures) {
  const fs::path d = scratch("processes");
  std::ofstream(d / "w.yaml") << "name: w\n";
  const fs::path exe = d / "fake-formsim";
  std::ofstream(exe) << kFakeWorker;
  fs::permissions(exe, fs::perms::owner_all);
  std::ofstream(d / "spec.yaml") << "name: fake\nworlds: [w.yaml]\nseeds: 2\nset: {x.y: 1}\n"
                                    "factors:\n  fake.mode: [good, crash, exit3]\n";
  Diagnostics diags;
  auto spec = load_sweep_spec(d / "spec.yaml", diags);  // no world checks: the worlds are fake
  ASSERT_TRUE(spec) << diags.format_all();
  RunOptions o;
  o.jobs = 2;
  o.out = d / "out";
  o.command = script_worker(exe);
  o.quiet = true;
  ASSERT_EQ(run_plan(*spec, o), 0);

  const auto csv = lines(slurp(d / "out" / "runs.csv"));
  ASSERT_EQ(csv.size(), 7u) << slurp(d / "out" / "runs.csv");
  EXPECT_EQ(csv[1], "w,1,good,vision,true,,1.5,90,1,0.75,,,10,2");
  EXPECT_EQ(csv[2], "w,2,good,vision,true,,1.5,90,1,0.75,,,10,2");
  EXPECT_EQ(csv[3].rfind("w,1,crash,,false,worker exited with signal 11", 0), 0u) << csv[3];
  EXPECT_EQ(csv[5], "w,1,exit3,,false,exit status 3: bad things,,,,,,,,");
  const fs::path good1 = d / "out" / "runs" / "w" / "fake.mode=good" / "seed-1";
  EXPECT_EQ(slurp(good1 / "args"), "run " + (d / "w.yaml").string() + " --out " + good1.string() +
                                       " --seed 1 -q --set x.y=1 --set fake.mode=good\n");
  const std::string md = slurp(d / "out" / "report.md");
  EXPECT_NE(md.find("| good | 2 | 2/2: 1.00 [0.34, 1.00] | 1.50 [1.50, 1.50] | 90.0 [90.0, 90.0] | "
                    "0.750 [0.750, 0.750] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| crash | 2 | 0/2: 0.00 [0.00, 0.66] | — | — | — |"), std::string::npos) << md;
  for (const auto& e : fs::directory_iterator(d / "out"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();

  // Again: the good runs are skipped, the failed ones run again.
  const auto mtime = fs::last_write_time(good1 / "summary.json");
  fs::remove(good1 / "args");
  ASSERT_EQ(run_plan(*spec, o), 0);
  EXPECT_EQ(fs::last_write_time(good1 / "summary.json"), mtime);
  EXPECT_FALSE(fs::exists(good1 / "args"));
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "w" / "fake.mode=crash" / "seed-1" / "args"));
  const auto j = nlohmann::json::parse(slurp(d / "out" / "report.json"));
  EXPECT_EQ(j["sweep"]["runs_skipped_existing"], 2);
  EXPECT_EQ(j["sweep"]["runs_failed"], 4);
  EXPECT_EQ(lines(slurp(d / "out" / "runs.csv")), csv);

  o.jobs = 0;
  EXPECT_THROW(run_plan(*spec, o), ArgError);
}

}  // namespace
