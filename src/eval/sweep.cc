#include "eval/sweep.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "core/rng.h"
#include "eval/report_text.h"
#include "io/atomic_file.h"
#include "io/json_num.h"
#include "io/world_loader.h"
#include "io/yaml_schema.h"

namespace formsim::eval {
namespace {

namespace fs = std::filesystem;
namespace yaml = io::yaml;
using Json = nlohmann::ordered_json;
using io::json_num;
using report::csv_cell;
using report::csv_num;
using report::fixed;
using report::md_escape;
using report::read_text;
using report::shortest;
using report::world_stem;
using yaml::MapView;
using yaml::Node;
using yaml::Range;

// ---------------------------------------------------------------------------------------------
// Special functions

// Continued fraction of the incomplete beta (modified Lentz; Numerical Recipes 6.4).
double beta_continued_fraction(double a, double b, double x) {
  constexpr int kMaxIterations = 500;
  constexpr double kEps = 1e-16;
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxIterations; ++m) {
    const double md = m;
    const double m2 = 2.0 * md;
    double aa = md * (b - md) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + md) * (qab + md) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < kEps) break;
  }
  return h;
}

// The regularised incomplete beta I_x(a, b).
double regularized_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

// P(T > t) for t >= 0.
double t_upper_tail(double t, double df) {
  return 0.5 * regularized_beta(0.5 * df, 0.5, df / (df + t * t));
}

// ---------------------------------------------------------------------------------------------
// Formatting

// "2.31 [1.90, 2.72]"; "2.31" for one value; "—" for none. The interval is clipped to [lo, hi]
// of the metric (a t interval knows nothing of a percentage's bounds).
std::string mean_text(const MeanInterval& m, int decimals, double clip_lo, double clip_hi) {
  if (!m.mean) return "—";
  std::string t = fixed(*m.mean, decimals);
  if (m.lo && m.hi) {
    t += " [";
    t += fixed(std::clamp(*m.lo, clip_lo, clip_hi), decimals);
    t += ", ";
    t += fixed(std::clamp(*m.hi, clip_lo, clip_hi), decimals);
    t += "]";
  }
  return t;
}

std::string success_text(const SweepCell& c) {
  if (c.runs == 0 || !c.success_ci) return "—";
  std::string t = std::to_string(c.successes) + "/" + std::to_string(c.runs) + ": ";
  t += fixed(static_cast<double>(c.successes) / c.runs, 2);
  t += " [";
  t += fixed(c.success_ci->lo, 2);
  t += ", ";
  t += fixed(c.success_ci->hi, 2);
  t += "]";
  return t;
}

Json mean_json(const MeanInterval& m) {
  Json j;
  j["n"] = m.n;
  j["mean"] = json_num(m.mean);
  j["lo"] = json_num(m.lo);
  j["hi"] = json_num(m.hi);
  return j;
}

// ---------------------------------------------------------------------------------------------
// Spec parsing

// A level or a set value as the YAML text of a --set value: scalars as written, lists and maps
// in flow style (their scalars quoted when they hold flow indicators).
std::string flow_text(const Node& n, bool nested) {
  switch (n.kind) {
    case Node::Kind::null:
      return "null";
    case Node::Kind::scalar: {
      if (!nested || (!n.text.empty() && n.text.find_first_of(",[]{}:#\"'") == std::string::npos &&
                      n.text.front() != ' ' && n.text.back() != ' '))
        return n.text;
      std::string q = "\"";
      for (char c : n.text) {
        if (c == '"' || c == '\\') q += '\\';
        q += c;
      }
      q += '"';
      return q;
    }
    case Node::Kind::sequence: {
      std::string s = "[";
      for (std::size_t i = 0; i < n.items.size(); ++i) {
        if (i > 0) s += ", ";
        s += flow_text(n.items[i], true);
      }
      s += "]";
      return s;
    }
    case Node::Kind::map: {
      std::string s = "{";
      for (std::size_t i = 0; i < n.entries.size(); ++i) {
        if (i > 0) s += ", ";
        s += flow_text(n.entries[i].first, true);
        s += ": ";
        s += flow_text(n.entries[i].second, true);
      }
      s += "}";
      return s;
    }
  }
  return {};
}

bool valid_dotted_key(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  if (key.find("..") != std::string::npos) return false;
  return key.find_first_of("= \t") == std::string::npos;
}

std::string key_of(const std::string& override_text) {
  return override_text.substr(0, override_text.find('='));
}

struct SpecReader {
  const fs::path& file;
  Diagnostics& d;

  void flatten_set(const Node& map, const std::string& prefix, SweepSpec& spec) {
    for (const auto& [k, v] : map.entries) {
      const std::string key = yaml::join_path(prefix, k.text);
      if (!valid_dotted_key(key)) {
        d.error(k.loc, "'" + key + "' is not a dotted.key in 'set'");
        continue;
      }
      if (v.is_map() && !v.entries.empty()) {
        flatten_set(v, key, spec);
        continue;
      }
      if (v.is_null()) {
        d.error(k.loc, "no value for '" + key + "' in 'set'");
        continue;
      }
      spec.sets.push_back(key + "=" + flow_text(v, false));
      spec.set_locs.push_back(k.loc);
    }
  }

  void worlds(const MapView& top, SweepSpec& spec) {
    if (!top.require("worlds")) return;
    const Node* list = top.list("worlds");
    if (!list) return;
    if (list->items.empty()) {
      d.error(list->loc, "'worlds' lists no world file");
      return;
    }
    std::map<std::string, SourceLocation> first_of;
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const Node& item = list->items[i];
      const auto text = yaml::read_string(item, "worlds." + std::to_string(i), d);
      if (!text) continue;
      if (text->empty()) {
        d.error(item.loc, "empty world path");
        continue;
      }
      fs::path p(*text);
      if (p.is_relative()) p = (file.parent_path() / p).lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) {
        d.error(item.loc, "world file '" + *text + "' not found (looked for '" + p.string() + "')");
        continue;
      }
      const std::string stem = world_stem(p);
      if (auto it = first_of.find(stem); it != first_of.end()) {
        d.error(item.loc, "two worlds named '" + stem + "' (first at " +
                              yaml::location_text(it->second, item.loc.file) +
                              "); their runs would share a directory");
        continue;
      }
      first_of.emplace(stem, item.loc);
      spec.worlds.push_back(p);
      spec.world_locs.push_back(item.loc);
    }
  }

  void seeds(const MapView& top, SweepSpec& spec) {
    if (!top.require("seeds")) return;
    const Node& n = *top.get("seeds");
    if (n.is_scalar()) {
      if (const auto count = yaml::read_int(n, "seeds", Range::closed(1, 1000000), d))
        for (int s = 1; s <= *count; ++s) spec.seeds.push_back(s);
      return;
    }
    if (!n.is_sequence()) {
      d.error(n.loc, "expected a number of seeds or a list of seeds for 'seeds', got " +
                         yaml::describe(n));
      return;
    }
    if (n.items.empty()) {
      d.error(n.loc, "'seeds' lists no seed");
      return;
    }
    std::map<int, SourceLocation> first_of;
    for (std::size_t i = 0; i < n.items.size(); ++i) {
      const Node& item = n.items[i];
      const auto s = yaml::read_int(item, "seeds." + std::to_string(i),
                                    Range::closed(0, std::numeric_limits<int>::max()), d);
      if (!s) continue;
      if (auto it = first_of.find(*s); it != first_of.end()) {
        d.error(item.loc, "duplicate seed " + std::to_string(*s) + " (first at " +
                              yaml::location_text(it->second, item.loc.file) + ")");
        continue;
      }
      first_of.emplace(*s, item.loc);
      spec.seeds.push_back(*s);
    }
  }

  void factors(const MapView& top, SweepSpec& spec) {
    if (!top.require("factors")) return;
    const Node& f = *top.get("factors");
    if (!f.is_map()) {
      d.error(f.loc, "expected a map of key: [levels] for 'factors', got " + yaml::describe(f));
      return;
    }
    if (f.entries.empty()) {
      d.error(f.loc, "'factors' names no factor");
      return;
    }
    std::set<std::string> fixed_keys;
    for (const auto& s : spec.sets) fixed_keys.insert(key_of(s));
    for (const auto& [k, v] : f.entries) {
      SweepFactor factor;
      factor.key = k.text;
      factor.loc = k.loc;
      if (!valid_dotted_key(factor.key)) {
        d.error(k.loc, "factor '" + factor.key + "' is not a dotted.key (a world --set key)");
        continue;
      }
      if (fixed_keys.count(factor.key)) {
        d.error(k.loc, "factor '" + factor.key + "' is also fixed in 'set'");
        continue;
      }
      if (!v.is_sequence()) {
        d.error(v.loc, "expected a list of levels for factor '" + factor.key + "', got " +
                           yaml::describe(v));
        continue;
      }
      if (v.items.empty()) {
        d.error(v.loc, "factor '" + factor.key + "' has no levels");
        continue;
      }
      bool ok = true;
      for (const Node& item : v.items) {
        if (item.is_null()) {
          d.error(item.loc, "empty level of factor '" + factor.key + "'");
          ok = false;
          continue;
        }
        const std::string text = flow_text(item, false);
        const auto dup = std::find(factor.levels.begin(), factor.levels.end(), text);
        if (dup != factor.levels.end()) {
          d.error(item.loc,
                  "duplicate level '" + text + "' of factor '" + factor.key + "' (first at " +
                      yaml::location_text(
                          factor.level_locs[static_cast<std::size_t>(dup - factor.levels.begin())],
                          item.loc.file) +
                      ")");
          ok = false;
          continue;
        }
        factor.levels.push_back(text);
        factor.level_locs.push_back(item.loc);
      }
      if (ok) spec.factors.push_back(std::move(factor));
    }
  }

  void read(const Node& root, SweepSpec& spec) {
    const MapView top(root, "", {"name", "worlds", "seeds", "set", "factors"}, d);
    if (!top.valid()) return;
    spec.name = world_stem(file);
    if (top.string("name", spec.name) && spec.name.empty())
      d.error(top.loc_of("name"), "'name' must not be empty");
    worlds(top, spec);
    seeds(top, spec);
    if (const Node* s = top.get("set")) {
      if (s->is_map())
        flatten_set(*s, "", spec);
      else if (!s->is_null())
        d.error(s->loc, "expected a map of dotted.key: value for 'set', got " + yaml::describe(*s));
    }
    factors(top, spec);
  }
};

// ---------------------------------------------------------------------------------------------
// Aggregation

SweepCell cell_of(const std::vector<const SweepRun*>& runs, std::vector<std::string> levels) {
  SweepCell c;
  c.levels = std::move(levels);
  std::vector<double> ft2, pct, recall, precision, bearing;
  for (const SweepRun* sr : runs) {
    const BatteryRun& r = sr->run;
    ++c.runs;
    if (r.detection_recall) recall.push_back(*r.detection_recall);
    if (r.detection_precision) precision.push_back(*r.detection_precision);
    if (r.bearing_error_rad_rms) bearing.push_back(*r.bearing_error_rad_rms);
    if (!r.success) continue;
    ++c.successes;
    if (!r.ft2_m.empty() && r.ft2_m[0]) ft2.push_back(*r.ft2_m[0]);
    if (r.pct_in_formation_after_ft2) pct.push_back(*r.pct_in_formation_after_ft2);
  }
  if (c.runs > 0) c.success_ci = wilson_interval(c.successes, c.runs);
  c.ft2_m = mean_t_interval(ft2);
  c.pct_in_formation_after_ft2 = mean_t_interval(pct);
  c.detection_recall = mean_t_interval(recall);
  c.detection_precision = mean_t_interval(precision);
  c.bearing_error_rad_rms = mean_t_interval(bearing);
  return c;
}

// Every combination of level indices, the first factor varying slowest.
std::vector<std::vector<std::size_t>> grid_of(const SweepSpec& spec) {
  std::vector<std::vector<std::size_t>> out;
  if (spec.factors.empty()) return {{}};
  for (const auto& f : spec.factors)
    if (f.levels.empty()) return out;
  std::vector<std::size_t> idx(spec.factors.size(), 0);
  for (;;) {
    out.push_back(idx);
    std::size_t k = spec.factors.size();
    while (k > 0) {
      --k;
      if (++idx[k] < spec.factors[k].levels.size()) break;
      idx[k] = 0;
      if (k == 0) return out;
    }
  }
}

std::string levels_label(const SweepSpec& spec, const std::vector<std::string>& levels) {
  std::string s;
  for (std::size_t f = 0; f < spec.factors.size() && f < levels.size(); ++f) {
    if (f > 0) s += ", ";
    s += spec.factors[f].key;
    s += '=';
    s += levels[f];
  }
  return s;
}

struct Times {
  double sim_s = 0, wall_s = 0;
};

Times times_of(const std::vector<SweepRun>& runs) {
  Times t;
  for (const auto& r : runs) {
    if (r.run.sim_s) t.sim_s += *r.run.sim_s;
    if (r.run.wall_s) t.wall_s += *r.run.wall_s;
  }
  return t;
}

bool any_detection(const std::vector<SweepRun>& runs) {
  return std::any_of(runs.begin(), runs.end(),
                     [](const SweepRun& r) { return r.run.detection_recall.has_value(); });
}

}  // namespace

// -----------------------------------------------------------------------------------------------
// Statistics

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("normal_quantile: p must be in (0, 1)");
  // Acklam's rational approximation (relative error 1.15e-9), then one Halley step.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x = 0;
  if (p < p_low || p > 1.0 - p_low) {
    const double q = std::sqrt(-2.0 * std::log(p < p_low ? p : 1.0 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    if (p > 1.0 - p_low) x = -x;
  } else {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::domain_error("student_t_cdf: df must be > 0");
  const double tail = t_upper_tail(std::fabs(t), df);
  return t >= 0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0)) throw std::domain_error("student_t_quantile: p must be in (0, 1)");
  if (!(df > 0)) throw std::domain_error("student_t_quantile: df must be > 0");
  if (p == 0.5) return 0.0;
  // Solve P(T > t) = q for t > 0 by bisection: the tail falls monotonically in t.
  const double q = p > 0.5 ? 1.0 - p : p;
  double lo = 0.0, hi = 1.0;
  while (t_upper_tail(hi, df) > q && hi < 1e300) {
    lo = hi;
    hi *= 2.0;
  }
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (t_upper_tail(mid, df) > q)
      lo = mid;
    else
      hi = mid;
  }
  const double t = 0.5 * (lo + hi);
  return p > 0.5 ? t : -t;
}

Interval wilson_interval(int successes, int n, double confidence) {
  if (n < 1 || successes < 0 || successes > n)
    throw std::domain_error("wilson_interval: need 0 <= successes <= n, n >= 1");
  const double z = normal_quantile(1.0 - 0.5 * (1.0 - confidence));
  const double nn = n;
  const double p = successes / nn;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  Interval i;
  i.lo = successes == 0 ? 0.0 : std::max(0.0, centre - half);
  i.hi = successes == n ? 1.0 : std::min(1.0, centre + half);
  return i;
}

MeanInterval mean_t_interval(const std::vector<double>& values, double confidence) {
  MeanInterval m;
  m.n = static_cast<int>(values.size());
  if (values.empty()) return m;
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  m.mean = mean;
  if (values.size() < 2) return m;
  double ss = 0;
  for (double v : values) ss += (v - mean) * (v - mean);
  const double n = static_cast<double>(values.size());
  const double sd = std::sqrt(ss / (n - 1.0));
  const double half =
      student_t_quantile(1.0 - 0.5 * (1.0 - confidence), n - 1.0) * sd / std::sqrt(n);
  m.lo = mean - half;
  m.hi = mean + half;
  return m;
}

// -----------------------------------------------------------------------------------------------
// The spec

std::optional<SweepSpec> parse_sweep_spec(const std::string& text, const fs::path& file,
                                          Diagnostics& diags, bool check_overrides) {
  Diagnostics local;
  SweepSpec spec;
  spec.file = file;
  if (std::optional<Node> root = yaml::parse(text, file.string(), local)) {
    SpecReader reader{file, local};
    reader.read(*root, spec);
  }
  // The parts of the spec that read well are checked against the worlds too, so that one pass
  // reports every error.
  if (check_overrides) validate_sweep_overrides(spec, local);
  yaml::append_sorted(local, {file.string()}, diags);
  if (!local.ok()) return std::nullopt;
  return spec;
}

std::optional<SweepSpec> load_sweep_spec(const fs::path& file, Diagnostics& diags,
                                         bool check_overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    diags.error({file.string(), 0, 0}, "cannot read file");
    return std::nullopt;
  }
  std::stringstream s;
  s << in.rdbuf();
  return parse_sweep_spec(s.str(), file, diags, check_overrides);
}

bool validate_sweep_overrides(const SweepSpec& spec, Diagnostics& diags) {
  // Diagnostics keyed by (location, message), with the worlds that gave each.
  struct Found {
    SourceLocation where;
    std::string message;
    std::vector<std::string> worlds;
  };
  std::vector<Found> found;
  auto add = [&](const SourceLocation& where, const std::string& message,
                 const std::string& world) {
    for (auto& f : found)
      if (f.where.file == where.file && f.where.line == where.line && f.where.col == where.col &&
          f.message == message) {
        if (std::find(f.worlds.begin(), f.worlds.end(), world) == f.worlds.end())
          f.worlds.push_back(world);
        return;
      }
    found.push_back({where, message, {world}});
  };
  // An error of an override made by `set` goes to that entry; others keep their place.
  auto relocate_set = [&](const Diagnostic& dg) -> std::optional<SourceLocation> {
    for (std::size_t i = 0; i < spec.sets.size(); ++i)
      if (dg.where.file == yaml::override_origin(spec.sets[i])) return spec.set_locs[i];
    return std::nullopt;
  };

  for (const auto& world : spec.worlds) {
    const std::string name = world.string();
    Diagnostics base;
    io::load_world(world, spec.sets, base);
    // (Each factor level below repeats these errors; they are reported once.)
    for (const auto& dg : base.items()) add(relocate_set(dg).value_or(dg.where), dg.message, name);
    for (const auto& f : spec.factors) {
      // Per level: the messages caused by the factor's override, and the others.
      std::vector<std::vector<std::string>> own(f.levels.size());
      std::vector<std::vector<Diagnostic>> other(f.levels.size());
      for (std::size_t l = 0; l < f.levels.size(); ++l) {
        std::string ov = f.key;
        ov += '=';
        ov += f.levels[l];
        std::vector<std::string> sets = spec.sets;
        sets.push_back(ov);
        Diagnostics dl;
        io::load_world(world, sets, dl);
        for (const auto& dg : dl.items()) {
          if (dg.where.file == yaml::override_origin(ov))
            own[l].push_back(dg.message);
          else
            other[l].push_back(dg);
        }
      }
      for (std::size_t l = 0; l < f.levels.size(); ++l) {
        for (const auto& m : own[l]) {
          // The same message for every level is about the key (say, a misspelt one).
          const bool every =
              f.levels.size() > 1 && std::all_of(own.begin(), own.end(), [&](const auto& msgs) {
                return std::find(msgs.begin(), msgs.end(), m) != msgs.end();
              });
          add(every ? f.loc : f.level_locs[l], m, name);
        }
        for (const auto& dg : other[l]) add(relocate_set(dg).value_or(dg.where), dg.message, name);
      }
    }
  }
  Diagnostics local;
  for (const auto& f : found) {
    std::string message = f.message;
    if (spec.worlds.size() > 1 && f.worlds.size() < spec.worlds.size()) {
      message += " (with world";
      for (std::size_t i = 0; i < f.worlds.size(); ++i) {
        message += i == 0 ? " " : ", ";
        message += f.worlds[i];
      }
      message += ")";
    }
    local.error(f.where, std::move(message));
  }
  yaml::append_sorted(local, {spec.file.string()}, diags);
  return local.ok();
}

std::vector<SweepPoint> expand_sweep(const SweepSpec& spec) {
  std::vector<SweepPoint> out;
  const auto grid = grid_of(spec);
  for (std::size_t w = 0; w < spec.worlds.size(); ++w)
    for (const auto& levels : grid)
      for (int seed : spec.seeds) out.push_back({w, levels, seed});
  return out;
}

std::vector<std::string> overrides_of(const SweepSpec& spec, const SweepPoint& point) {
  std::vector<std::string> out = spec.sets;
  for (std::size_t f = 0; f < spec.factors.size() && f < point.levels.size(); ++f) {
    std::string ov = spec.factors[f].key;
    ov += '=';
    ov += spec.factors[f].levels[point.levels[f]];
    out.push_back(std::move(ov));
  }
  return out;
}

std::string combination_dir_name(const SweepSpec& spec, const std::vector<std::size_t>& levels) {
  std::string exact;
  for (std::size_t f = 0; f < spec.factors.size() && f < levels.size(); ++f) {
    if (f > 0) exact += ',';
    exact += spec.factors[f].key;
    exact += '=';
    exact += spec.factors[f].levels[levels[f]];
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

fs::path run_dir_of(const SweepSpec& spec, const SweepPoint& point) {
  return fs::path("runs") / world_stem(spec.worlds[point.world]) /
         combination_dir_name(spec, point.levels) / ("seed-" + std::to_string(point.seed));
}

// -----------------------------------------------------------------------------------------------
// Rows and reports

std::vector<SweepTable> sweep_tables(const SweepSpec& spec, const std::vector<SweepRun>& runs) {
  std::vector<SweepTable> tables;
  const auto grid = grid_of(spec);
  for (const auto& world : spec.worlds) {
    const std::string name = world_stem(world);
    std::vector<const SweepRun*> of_world;
    for (const auto& r : runs)
      if (r.run.world == name && r.levels.size() == spec.factors.size()) of_world.push_back(&r);
    for (std::size_t f = 0; f < spec.factors.size(); ++f) {
      SweepTable t;
      t.world = name;
      t.factors = {f};
      for (const auto& level : spec.factors[f].levels) {
        std::vector<const SweepRun*> at;
        for (const SweepRun* r : of_world)
          if (r->levels[f] == level) at.push_back(r);
        t.cells.push_back(cell_of(at, {level}));
      }
      tables.push_back(std::move(t));
    }
    if (spec.factors.size() >= 2) {
      SweepTable t;
      t.world = name;
      for (std::size_t f = 0; f < spec.factors.size(); ++f) t.factors.push_back(f);
      for (const auto& combo : grid) {
        std::vector<std::string> levels;
        for (std::size_t f = 0; f < spec.factors.size(); ++f)
          levels.push_back(spec.factors[f].levels[combo[f]]);
        std::vector<const SweepRun*> at;
        for (const SweepRun* r : of_world)
          if (r->levels == levels) at.push_back(r);
        t.cells.push_back(cell_of(at, levels));
      }
      tables.push_back(std::move(t));
    }
  }
  return tables;
}

std::string sweep_runs_csv(const SweepSpec& spec, const std::vector<SweepRun>& runs) {
  std::size_t phases = 1;
  for (const auto& r : runs) phases = std::max(phases, r.run.ft2_m.size());
  const bool perception_factor =
      std::any_of(spec.factors.begin(), spec.factors.end(),
                  [](const SweepFactor& f) { return f.key == "perception"; });
  std::string out = "world,seed";
  for (const auto& f : spec.factors) {
    out += ',';
    out += csv_cell(f.key);
  }
  if (!perception_factor) out += ",perception";
  out += ",success,failure_reason";
  for (std::size_t k = 0; k < phases; ++k) out += ",ft2_" + std::to_string(k + 1) + "_m";
  out +=
      ",pct_in_formation_after_ft2,detection_precision,detection_recall,bearing_error_rad_rms,"
      "centroid_error_px_rms,sim_s,wall_s\n";
  for (const auto& sr : runs) {
    const BatteryRun& r = sr.run;
    out += csv_cell(r.world);
    out += ',';
    out += std::to_string(r.seed);
    for (std::size_t f = 0; f < spec.factors.size(); ++f) {
      out += ',';
      if (f < sr.levels.size()) out += csv_cell(sr.levels[f]);
    }
    if (!perception_factor) {
      out += ',';
      out += csv_cell(r.perception);
    }
    out += r.success ? ",true," : ",false,";
    out += csv_cell(r.failure_reason);
    for (std::size_t k = 0; k < phases; ++k) {
      out += ',';
      if (k < r.ft2_m.size()) out += csv_num(r.ft2_m[k]);
    }
    for (const auto& v : {r.pct_in_formation_after_ft2, r.detection_precision, r.detection_recall,
                          r.bearing_error_rad_rms, r.centroid_error_px_rms, r.sim_s, r.wall_s}) {
      out += ',';
      out += csv_num(v);
    }
    out += '\n';
  }
  return out;
}

namespace {

constexpr const char* kStatistics =
    "success rate: Wilson score interval (95 %) over all runs of a level; ft2 (first formation "
    "phase, conductor travel in m) and % in formation after ft2: mean over the successful runs "
    "with a two-sided 95 % Student-t interval (n - 1 degrees of freedom); detection metrics: "
    "mean over the runs that report them, same interval; lo/hi null for fewer than 2 values";

Json levels_json(const SweepSpec& spec, const std::vector<std::size_t>& factors,
                 const std::vector<std::string>& levels) {
  Json j = Json::object();
  for (std::size_t i = 0; i < factors.size() && i < levels.size(); ++i)
    j[spec.factors[factors[i]].key] = levels[i];
  return j;
}

}  // namespace

std::string sweep_report_json(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                              const SweepTotals& t) {
  const Times times = times_of(runs);
  Json j;
  Json s;
  s["name"] = spec.name;
  s["spec"] = spec.file.string();
  Json worlds = Json::array();
  for (const auto& w : spec.worlds) worlds.push_back(w.string());
  s["worlds"] = worlds;
  s["seeds"] = spec.seeds;
  s["set"] = spec.sets;
  Json factors = Json::array();
  for (const auto& f : spec.factors) factors.push_back({{"key", f.key}, {"levels", f.levels}});
  s["factors"] = factors;
  s["jobs"] = t.jobs;
  s["runs_planned"] = t.planned;
  s["runs_done"] = t.done;
  s["runs_failed"] = t.failed;
  s["runs_skipped_existing"] = t.skipped;
  s["interrupted"] = t.interrupted;
  s["wall_seconds"] = t.wall_s;
  s["sim_seconds"] = times.sim_s;
  s["worker_wall_seconds"] = times.wall_s;
  s["real_time_factor"] = times.wall_s > 0 ? Json(times.sim_s / times.wall_s) : Json(nullptr);
  j["sweep"] = s;
  j["statistics"] = kStatistics;
  Json tables = Json::array();
  for (const auto& table : sweep_tables(spec, runs)) {
    Json tj;
    tj["world"] = table.world;
    Json keys = Json::array();
    for (std::size_t f : table.factors) keys.push_back(spec.factors[f].key);
    tj["factors"] = keys;
    Json rows = Json::array();
    for (const auto& c : table.cells) {
      Json row;
      row["levels"] = levels_json(spec, table.factors, c.levels);
      row["runs"] = c.runs;
      row["successes"] = c.successes;
      Json rate;
      rate["p"] = c.runs > 0 ? Json(static_cast<double>(c.successes) / c.runs) : Json(nullptr);
      rate["lo"] = c.success_ci ? Json(c.success_ci->lo) : Json(nullptr);
      rate["hi"] = c.success_ci ? Json(c.success_ci->hi) : Json(nullptr);
      row["success_rate"] = rate;
      row["ft2_m"] = mean_json(c.ft2_m);
      row["pct_in_formation_after_ft2"] = mean_json(c.pct_in_formation_after_ft2);
      row["detection_recall"] = mean_json(c.detection_recall);
      row["detection_precision"] = mean_json(c.detection_precision);
      row["bearing_error_rad_rms"] = mean_json(c.bearing_error_rad_rms);
      rows.push_back(row);
    }
    tj["rows"] = rows;
    tables.push_back(tj);
  }
  j["tables"] = tables;
  std::vector<std::size_t> all;
  for (std::size_t f = 0; f < spec.factors.size(); ++f) all.push_back(f);
  Json failures = Json::array();
  for (const auto& r : runs)
    if (!r.run.success)
      failures.push_back({{"world", r.run.world},
                          {"levels", levels_json(spec, all, r.levels)},
                          {"seed", r.run.seed},
                          {"reason", r.run.failure_reason}});
  j["failures"] = failures;
  return j.dump(2) + "\n";
}

std::string sweep_report_md(const SweepSpec& spec, const std::vector<SweepRun>& runs,
                            const SweepTotals& t) {
  const Times times = times_of(runs);
  const bool detection = any_detection(runs);
  int successes = 0;
  for (const auto& r : runs) successes += r.run.success ? 1 : 0;

  std::string md = "# formsim sweep: ";
  md += md_escape(spec.name);
  md += "\n\nSpec `";
  md += spec.file.string();
  md += "`: ";
  md += std::to_string(spec.worlds.size());
  md += spec.worlds.size() == 1 ? " world" : " worlds";
  for (const auto& f : spec.factors) {
    md += " × ";
    md += std::to_string(f.levels.size());
    md += " levels of `";
    md += f.key;
    md += "`";
  }
  md += " × " + std::to_string(spec.seeds.size()) + (spec.seeds.size() == 1 ? " seed" : " seeds");
  md += " = " + std::to_string(t.planned) + " runs; " + std::to_string(t.done) + " done";
  if (t.interrupted) md += " (interrupted)";
  md += ", " + std::to_string(successes) + " successful, " + std::to_string(t.done - successes) +
        " failed. ";
  if (spec.sets.empty()) {
    md += "No fixed overrides.";
  } else {
    md += "Fixed overrides:";
    for (const auto& s : spec.sets) {
      md += " `";
      md += s;
      md += "`";
    }
    md += ".";
  }
  md += "\n\nSweep wall time " + duration_text(t.wall_s) + " (" + std::to_string(t.jobs) +
        " workers at once); the workers simulated " + fixed(times.sim_s, 1) + " s in " +
        fixed(times.wall_s, 1) + " s";
  if (times.wall_s > 0) md += " (real-time factor " + fixed(times.sim_s / times.wall_s, 2) + ")";
  md +=
      ".\n\nEach cell: estimate [95 % interval]. Success rate: successes/runs, Wilson score "
      "interval. ft2 (conductor travel in m until the first formation is established) and % in "
      "formation after ft2: mean over the successful runs, Student-t interval (n − 1 degrees of "
      "freedom), clipped to the metric's range";
  md += detection
            ? "; detection recall and precision (the pixel pipeline's, against the ground "
              "truth) and the RMS bearing error of its detections in mrad: mean over the runs "
              "that report them, Student-t interval"
            : "";
  md += ". — where there is no value; a single value has no interval.\n";

  const bool many_worlds = spec.worlds.size() > 1;
  const std::string h2 = many_worlds ? "### " : "## ";
  std::string current_world;
  for (const auto& table : sweep_tables(spec, runs)) {
    if (many_worlds && table.world != current_world) {
      current_world = table.world;
      md += "\n## World `" + table.world + "`\n";
    }
    md += "\n" + h2;
    if (table.factors.size() == 1) {
      md += "`" + spec.factors[table.factors[0]].key + "`";
      if (spec.factors.size() > 1) md += " (over the other factors)";
    } else {
      md += "All combinations";
    }
    md += "\n\n|";
    std::string rule = "|";
    for (std::size_t f : table.factors) {
      md += ' ';
      md += md_escape(spec.factors[f].key);
      md += " |";
      rule += "---|";
    }
    md += " runs | success rate | ft2, m | % in formation after ft2 |";
    rule += "---|---|---|---|";
    if (detection) {
      md += " detection recall | detection precision | bearing error RMS, mrad |";
      rule += "---|---|---|";
    }
    md += "\n" + rule + "\n";
    for (const auto& c : table.cells) {
      md += "|";
      for (const auto& level : c.levels) {
        md += ' ';
        md += md_escape(level);
        md += " |";
      }
      constexpr double kInf = std::numeric_limits<double>::infinity();
      for (const std::string& cell :
           {std::to_string(c.runs), success_text(c), mean_text(c.ft2_m, 2, 0.0, kInf),
            mean_text(c.pct_in_formation_after_ft2, 1, 0.0, 100.0)}) {
        md += ' ';
        md += cell;
        md += " |";
      }
      if (detection) {
        MeanInterval mrad = c.bearing_error_rad_rms;
        for (auto* v : {&mrad.mean, &mrad.lo, &mrad.hi})
          if (*v) **v *= 1e3;
        for (const std::string& cell :
             {mean_text(c.detection_recall, 3, 0.0, 1.0),
              mean_text(c.detection_precision, 3, 0.0, 1.0), mean_text(mrad, 1, 0.0, kInf)}) {
          md += ' ';
          md += cell;
          md += " |";
        }
      }
      md += "\n";
    }
  }

  std::string failures;
  for (const auto& r : runs)
    if (!r.run.success)
      failures += "| `" + r.run.world + "` | " + md_escape(levels_label(spec, r.levels)) + " | " +
                  std::to_string(r.run.seed) + " | " + md_escape(r.run.failure_reason) + " |\n";
  if (!failures.empty()) {
    md += "\n## Failed runs\n\n| world | levels | seed | reason |\n|---|---|---|---|\n";
    md += failures;
  }
  return md;
}

int run_sweep(const SweepOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.jobs < 1) throw BatteryArgError("-j must be at least 1");
  const SweepSpec& spec = o.spec;
  if (spec.worlds.empty() || spec.seeds.empty()) throw BatteryArgError("the sweep has no runs");

  const std::vector<SweepPoint> points = expand_sweep(spec);
  std::vector<PoolJob> jobs;
  std::vector<std::vector<std::string>> level_texts;
  for (const auto& p : points) {
    PoolJob j;
    j.world = world_stem(spec.worlds[p.world]);
    j.file = spec.worlds[p.world];
    j.seed = p.seed;
    j.sets = overrides_of(spec, p);
    j.dir = o.out / run_dir_of(spec, p);
    std::vector<std::string> levels;
    for (std::size_t f = 0; f < spec.factors.size(); ++f)
      levels.push_back(spec.factors[f].levels[p.levels[f]]);
    j.label = levels_label(spec, levels);
    jobs.push_back(std::move(j));
    level_texts.push_back(std::move(levels));
  }
  // Resumed with other fixed overrides, the finished runs (whose directories name only the
  // factors) would mix both: prepare_out_dir says so.
  prepare_out_dir(o.out, "sweep", "sweep", "set", spec.sets, o.quiet);

  PoolOptions po;
  po.jobs = o.jobs;
  po.exe = o.exe;
  po.quiet = o.quiet;
  po.tool = "sweep";
  PoolOutcome pool = run_pool(jobs, po);

  std::vector<SweepRun> runs;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (pool.runs[i]) runs.push_back({std::move(*pool.runs[i]), level_texts[i]});

  SweepTotals t;
  t.jobs = o.jobs;
  t.planned = static_cast<int>(jobs.size());
  t.done = static_cast<int>(runs.size());
  t.failed = pool.failed;
  t.skipped = pool.skipped;
  t.interrupted = pool.interrupted;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  io::write_file_atomic(o.out / "runs.csv", sweep_runs_csv(spec, runs));
  io::write_file_atomic(o.out / "report.json", sweep_report_json(spec, runs, t));
  io::write_file_atomic(o.out / "report.md", sweep_report_md(spec, runs, t));

  if (!o.quiet) {
    const Times times = times_of(runs);
    std::fprintf(stderr,
                 "formsim sweep: %d of %d runs done (%d skipped: done before), %d failed, in %s "
                 "(real-time factor %.2f); %s\n",
                 t.done, t.planned, t.skipped, t.failed, duration_text(t.wall_s).c_str(),
                 times.wall_s > 0 ? times.sim_s / times.wall_s : 0.0,
                 (o.out / "report.md").string().c_str());
  }
  return t.interrupted ? 130 : 0;
}

}  // namespace formsim::eval
