#include "batch/spec.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "batch/report_text.h"
#include "io/world_loader.h"
#include "io/yaml_schema.h"

namespace formsim::batch {
namespace {

namespace fs = std::filesystem;
namespace yaml = io::yaml;
using yaml::MapView;
using yaml::Node;
using yaml::Range;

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

  void flatten_set(const Node& map, const std::string& prefix, Plan& spec) {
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

  void worlds(const MapView& top, Plan& spec) {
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

  void seeds(const MapView& top, Plan& spec) {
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

  void factors(const MapView& top, Plan& spec) {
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
      Factor factor;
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

  void read(const Node& root, Plan& spec) {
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

}  // namespace

std::optional<Plan> parse_sweep_spec(const std::string& text, const fs::path& file,
                                     Diagnostics& diags, bool check_overrides) {
  Diagnostics local;
  Plan spec;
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

std::optional<Plan> load_sweep_spec(const fs::path& file, Diagnostics& diags,
                                    bool check_overrides) {
  const auto text = yaml::read_text_file(file, io::InputLimits{}.yaml_file_bytes, diags);
  if (!text) return std::nullopt;
  return parse_sweep_spec(*text, file, diags, check_overrides);
}

bool validate_sweep_overrides(const Plan& spec, Diagnostics& diags) {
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

}  // namespace formsim::batch
