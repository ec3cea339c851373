// The world file's formation and events sections (detail::WorldReader, io/world_reader.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "formation/builtin.h"
#include "formation/formation_def.h"
#include "io/world_reader.h"

namespace formsim::io::detail {

void WorldReader::formation(const MapView& top, model::FormationSpec& out) {
  const MapView f = top.map("formation", keys_at("formation"));
  f.number("d_desired_m", out.d_desired_m, Range::gt(0));
  std::vector<std::string> names = formation::builtin_formation_names();
  if (const Node* list = f.list("custom")) {
    std::map<std::string, SourceLocation> seen;
    for (std::size_t i = 0; i < list->items.size(); ++i) {
      const std::size_t errors_before = d.items().size();
      const MapView c(list->items[i], idx_path("formation.custom", i),
                      keys_at("formation.custom[]"), d);
      if (!c.valid()) continue;
      model::FormationDef def;
      if (c.require("name") && c.string("name", def.name)) {
        const SourceLocation at = c.loc_of("name");
        if (def.name.empty()) {
          d.error(at, yaml::quote(c.path_of("name")) + " must not be empty");
        } else if (const auto [it, inserted] = seen.emplace(def.name, at); !inserted) {
          std::string msg = "duplicate custom formation '" + def.name + "'";
          if (it->second.line > 0)
            msg += " (first at " + yaml::location_text(it->second, at.file) + ")";
          d.error(at, msg);
        } else if (std::find(names.begin(), names.end(), def.name) == names.end()) {
          names.push_back(def.name);
        }
      }
      c.boolean("centred", def.centred);
      auto camangles = [&](std::string_view key, std::vector<double>& dst) {
        const Node* n = c.get(key);
        if (!n) return;
        if (auto v = yaml::read_number_list(*n, c.path_of(key), Range::open(-180, 180), d))
          for (double deg : *v) dst.push_back(deg_to_rad(deg));
      };
      camangles("left_camangles_deg", def.left_camangle_rad);
      camangles("right_camangles_deg", def.right_camangle_rad);
      auto given = [&](std::string_view key) {  // a non-empty list
        const Node* n = c.get(key);
        return n && n->is_sequence() && !n->items.empty();
      };
      auto not_a_list = [&](std::string_view key) {  // reported already
        const Node* n = c.get(key);
        return n && !n->is_sequence();
      };
      const std::string left_path = c.path_of("left_camangles_deg");
      const std::string right_path = c.path_of("right_camangles_deg");
      if (!def.centred && given("left_camangles_deg"))
        d.error(c.loc_of("left_camangles_deg"),
                yaml::quote(left_path) + " must be empty for a formation that is not centred");
      if (def.centred && !given("left_camangles_deg") && !not_a_list("left_camangles_deg"))
        d.error(
            c.loc_of("left_camangles_deg"),
            yaml::quote(left_path) + " must list at least one camangle for a centred formation");
      if (!given("right_camangles_deg") && !not_a_list("right_camangles_deg"))
        d.error(c.loc_of("right_camangles_deg"),
                yaml::quote(right_path) + " must list at least one camangle");
      // The shared rule (the chain must fold forward), once the entry is otherwise sound.
      if (d.items().size() == errors_before) {
        if (const auto problem = formation::formation_def_problem(def))
          d.error(c.loc(), "custom formation '" + def.name + "': " + *problem);
      }
      out.custom.push_back(std::move(def));
    }
  }
  formation_names = names;
  if (f.string("initial", out.initial) &&
      std::find(names.begin(), names.end(), out.initial) == names.end()) {
    d.error(f.loc_of("initial"), "unknown formation '" + out.initial +
                                     "' for 'formation.initial' (expected one of: " + join(names) +
                                     ")");
  }
}

void WorldReader::remove_targets(const Node& n, const std::string& path,
                                 const std::map<int, SourceLocation>& known,
                                 std::vector<model::RemoveTarget>& out) {
  auto one = [&](const Node& item, const std::string& item_path) {
    const std::string expected = "expected a robot id, 'conductor' or 'peripheral:K' for " +
                                 yaml::quote(item_path) + ", got " + yaml::describe(item);
    if (!item.is_scalar()) {
      d.error(item.loc, expected);
      return;
    }
    model::RemoveTarget t;
    constexpr std::string_view kPeripheral = "peripheral:";
    const std::string& text = item.text;
    if (text == "conductor") {
      t.kind = model::RemoveTarget::Kind::conductor;
    } else if (text.rfind(kPeripheral, 0) == 0) {
      t.kind = model::RemoveTarget::Kind::peripheral;
      const std::optional<long long> k =
          yaml::parse_integer(std::string_view(text).substr(kPeripheral.size()));
      if (!k) {
        d.error(item.loc, "expected an integer K in 'peripheral:K' for " + yaml::quote(item_path) +
                              ", got " + yaml::quote(text));
        return;
      }
      if (*k < 1) {
        d.error(item.loc, "K in 'peripheral:K' for " + yaml::quote(item_path) +
                              " must be >= 1, got " + yaml::quote(text));
        return;
      }
      if (robots_ok && static_cast<unsigned long long>(*k) >= known.size()) {
        d.error(item.loc, yaml::quote(text) + " for " + yaml::quote(item_path) +
                              " would leave no robot: at most " + std::to_string(known.size()) +
                              " exist (the world's and those added by earlier events)");
        return;
      }
      t.value = static_cast<int>(*k);
    } else if (const std::optional<long long> id =
                   item.plain ? yaml::parse_integer(text) : std::nullopt) {
      if (*id <= 0 || *id > std::numeric_limits<int>::max()) {
        d.error(item.loc, yaml::quote(item_path) + " must be a robot id > 0, got " + text);
        return;
      }
      t.kind = model::RemoveTarget::Kind::id;
      t.value = static_cast<int>(*id);
      if (robots_ok && !known.count(t.value)) {
        std::string ids;
        for (const auto& entry : known)
          ids += (ids.empty() ? "" : ", ") + std::to_string(entry.first);
        d.error(item.loc, yaml::quote(item_path) + " names robot " + text +
                              ", which is neither a robot of the world nor added by an "
                              "earlier event (known ids: " +
                              ids + ")");
        return;
      }
    } else {
      d.error(item.loc, expected);
      return;
    }
    for (const auto& prev : out) {
      if (prev.kind == t.kind && prev.value == t.value) {
        d.error(item.loc, yaml::quote(item_path) + " repeats " + yaml::quote(item.text));
        return;
      }
    }
    out.push_back(t);
  };
  if (n.is_sequence()) {
    if (n.items.empty()) d.error(n.loc, yaml::quote(path) + " must name at least one robot");
    for (std::size_t i = 0; i < n.items.size(); ++i) one(n.items[i], idx_path(path, i));
  } else {
    one(n, path);
  }
}

using model::kFaultKinds;

// A robot id or a non-empty list of them, each known (the world's or added earlier), none twice.
bool WorldReader::robot_id_list(const Node& n, const std::string& path, bool scalar_ok,
                                const std::map<int, SourceLocation>& known, std::vector<int>& out) {
  bool ok = true;
  auto one = [&](const Node& item, const std::string& item_path) {
    const std::optional<long long> id =
        item.is_scalar() && item.plain ? yaml::parse_integer(item.text) : std::nullopt;
    if (!id || *id <= 0 || *id > std::numeric_limits<int>::max()) {
      d.error(item.loc,
              yaml::quote(item_path) + " must be a robot id > 0, got " + yaml::describe(item));
      ok = false;
      return;
    }
    const int value = static_cast<int>(*id);
    if (robots_ok && !known.count(value)) {
      std::string ids;
      for (const auto& entry : known)
        ids += (ids.empty() ? "" : ", ") + std::to_string(entry.first);
      d.error(item.loc, yaml::quote(item_path) + " names robot " + item.text +
                            ", which is neither a robot of the world nor added by an earlier "
                            "event (known ids: " +
                            ids + ")");
      ok = false;
      return;
    }
    if (std::find(out.begin(), out.end(), value) != out.end()) {
      d.error(item.loc, yaml::quote(item_path) + " repeats robot " + item.text);
      ok = false;
      return;
    }
    out.push_back(value);
  };
  if (n.is_sequence()) {
    if (n.items.empty()) {
      d.error(n.loc, yaml::quote(path) + " must name at least one robot");
      return false;
    }
    for (std::size_t i = 0; i < n.items.size(); ++i) one(n.items[i], idx_path(path, i));
  } else if (scalar_ok) {
    one(n, path);
  } else {
    d.error(n.loc,
            "expected a list of robot ids for " + yaml::quote(path) + ", got " + yaml::describe(n));
    return false;
  }
  return ok;
}

bool WorldReader::fault(const MapView& f, const std::map<int, SourceLocation>& known,
                        model::FaultSpec& out) {
  const std::size_t errors_before = d.items().size();
  std::string kind_name;
  bool kind_ok = false;
  if (f.require("kind") && f.string("kind", kind_name)) {
    for (const auto& k : kFaultKinds) {
      if (k.name != kind_name) continue;
      out.kind = k.kind;
      kind_ok = true;
    }
    if (!kind_ok) {
      std::string names;
      for (const auto& k : kFaultKinds) names += (names.empty() ? "" : ", ") + std::string(k.name);
      d.error(f.loc_of("kind"), "unknown fault kind '" + kind_name + "' for " +
                                    yaml::quote(f.path_of("kind")) + " (expected one of: " + names +
                                    ")");
    }
  }
  double duration_s = 0.0;
  if (f.number("duration_s", duration_s, Range::gt(0))) out.duration_s = duration_s;
  if (const Node* r = f.get("robots"))
    robot_id_list(*r, f.path_of("robots"), true, known, out.robots);
  if (f.has("wheel")) {
    std::string wheel;
    if (f.string("wheel", wheel)) {
      if (wheel == "left")
        out.wheel = model::Wheel::left;
      else if (wheel == "right")
        out.wheel = model::Wheel::right;
      else
        d.error(f.loc_of("wheel"), "expected 'left' or 'right' for " +
                                       yaml::quote(f.path_of("wheel")) + ", got '" + wheel + "'");
    }
  }
  if (const Node* g = f.get("groups")) {
    const std::string path = f.path_of("groups");
    if (!g->is_sequence() || g->items.empty()) {
      d.error(g->loc, "expected a non-empty list of robot id lists for " + yaml::quote(path) +
                          ", got " + yaml::describe(*g));
    } else {
      std::map<int, std::string> seen;  // id -> the group path that named it
      for (std::size_t i = 0; i < g->items.size(); ++i) {
        const std::string group_path = idx_path(path, i);
        std::vector<int> ids;
        robot_id_list(g->items[i], group_path, false, known, ids);
        for (std::size_t k = 0; k < ids.size(); ++k) {
          if (const auto [it, inserted] = seen.emplace(ids[k], group_path); !inserted)
            d.error(g->items[i].items[k].loc, yaml::quote(idx_path(group_path, k)) +
                                                  " names robot " + std::to_string(ids[k]) +
                                                  ", already in " + yaml::quote(it->second));
        }
        out.groups.push_back(std::move(ids));
      }
    }
  }
  if (kind_ok) {
    const std::string what = "a " + kind_name + " fault";
    const bool motor = out.kind == model::FaultKind::motor_failure;
    const bool partition = out.kind == model::FaultKind::radio_partition;
    if (!motor && !f.has("duration_s"))
      d.error(f.loc(), "missing required key 'duration_s' in " + yaml::quote(f.path()) + " (" +
                           what + " lasts a given time; only motor_failure may last for good)");
    if (motor && !f.has("wheel"))
      d.error(f.loc(), "missing required key 'wheel' in " + yaml::quote(f.path()) +
                           " (left or right, for a motor_failure fault)");
    if (!motor && f.has("wheel"))
      d.error(f.loc_of("wheel"), yaml::quote(f.path_of("wheel")) + " does not apply to " + what +
                                     " (only to motor_failure)");
    if (partition && !f.has("groups"))
      d.error(f.loc(), "missing required key 'groups' in " + yaml::quote(f.path()) +
                           " (the robot id lists that cannot hear each other)");
    if (!partition && f.has("groups"))
      d.error(f.loc_of("groups"), yaml::quote(f.path_of("groups")) + " does not apply to " + what +
                                      " (only to radio_partition)");
    if (partition && f.has("robots"))
      d.error(f.loc_of("robots"), yaml::quote(f.path_of("robots")) + " does not apply to " + what +
                                      " (its groups name the robots)");
  }
  return kind_ok && d.items().size() == errors_before;
}

void WorldReader::events(const MapView& top, std::vector<model::WorldEvent>& out) {
  const Node* list = top.list("events");
  if (!list) return;
  static constexpr std::string_view kTriggers[] = {"at_conductor_travel_m", "at_time_s"};
  static constexpr std::string_view kActions[] = {"switch_to", "remove", "add",
                                                  "conductor_speed_m_s", "fault"};
  std::map<int, SourceLocation> known = robot_ids;  // grows with each add
  for (std::size_t i = 0; i < list->items.size(); ++i) {
    const std::string path = idx_path("events", i);
    const MapView e(list->items[i], path, keys_at("events[]"), d);
    if (!e.valid()) continue;
    const std::string name = "event " + std::to_string(i);
    auto count = [&](const auto& keys, std::string& present) {
      int k = 0;
      for (std::string_view key : keys) {
        if (!e.has(key)) continue;
        present += (k++ ? ", " : "") + std::string(key);
      }
      return k;
    };
    std::string triggers, actions;
    const int n_triggers = count(kTriggers, triggers);
    const int n_actions = count(kActions, actions);
    if (n_triggers == 0)
      d.error(e.loc(), name + " has no trigger (expected at_conductor_travel_m or at_time_s)");
    else if (n_triggers > 1)
      d.error(e.loc(), name + " has " + std::to_string(n_triggers) + " triggers (" + triggers +
                           "); an event has exactly one");
    if (n_actions == 0)
      d.error(e.loc(), name +
                           " has no action (expected one of: switch_to, remove, add, "
                           "conductor_speed_m_s, fault)");
    else if (n_actions > 1)
      d.error(e.loc(), name + " has " + std::to_string(n_actions) + " actions (" + actions +
                           "); an event has exactly one");

    model::WorldEvent ev;
    double v = 0.0;
    if (e.number("at_conductor_travel_m", v, Range::ge(0))) ev.at_conductor_travel_m = v;
    if (e.number("at_time_s", v, Range::ge(0))) ev.at_time_s = v;
    std::string f;
    if (e.string("switch_to", f)) {
      if (std::find(formation_names.begin(), formation_names.end(), f) == formation_names.end())
        d.error(e.loc_of("switch_to"), "unknown formation '" + f + "' for " +
                                           yaml::quote(e.path_of("switch_to")) +
                                           " (expected one of: " + join(formation_names) + ")");
      else
        ev.switch_to = f;
    }
    if (const Node* r = e.get("remove")) remove_targets(*r, e.path_of("remove"), known, ev.remove);
    if (e.has("add")) {
      const MapView a = e.map("add", keys_at("events[].add"));
      model::RobotStart s;
      if (a.valid() && robot_start(a, "events[].add", s) && claim_id(known, s.id, a.loc_of("id"))) {
        ev.add = s;
        added_ids.insert(s.id);
      }
    }
    if (e.number("conductor_speed_m_s", v, Range::ge(0))) ev.conductor_speed_m_s = v;
    if (e.has("fault")) {
      const MapView fm = e.map("fault", keys_at("events[].fault"));
      model::FaultSpec spec;
      if (fm.valid() && fault(fm, known, spec)) ev.fault = std::move(spec);
    }
    out.push_back(std::move(ev));
  }
}

}  // namespace formsim::io::detail
