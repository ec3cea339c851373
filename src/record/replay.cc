#include "record/replay.h"

#include <cstdio>
#include <cstring>
#include <map>

#include "formsim/error.h"

namespace formsim::record {

namespace {

constexpr std::size_t kMaxDifferencesKept = 20;

std::string text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string text(bool v) { return v ? "true" : "false"; }
std::string text(int v) { return std::to_string(v); }
std::string text(const std::string& v) { return "'" + v + "'"; }
std::string text(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}
template <typename T>
std::string text(const std::optional<T>& v) {
  return v ? text(*v) : std::string("none");
}

// Equal bits, so that -0.0 and 0.0 differ and a NaN equals itself.
bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
template <typename T>
bool same(const T& a, const T& b) {
  return a == b;
}
template <typename T>
bool same(const std::optional<T>& a, const std::optional<T>& b) {
  return a.has_value() == b.has_value() && (!a || same(*a, *b));
}

// Collects the differing fields of one step.
class Comparison {
 public:
  Comparison(double t_s, int id, std::vector<Difference>& out) : t_s_(t_s), id_(id), out_(out) {}
  template <typename T>
  void field(const char* name, const T& recorded, const T& replayed) {
    if (same(recorded, replayed)) return;
    differs_ = true;
    if (out_.size() < kMaxDifferencesKept)
      out_.push_back({t_s_, id_, name, text(recorded), text(replayed)});
  }
  bool differs() const { return differs_; }

 private:
  double t_s_;
  int id_;
  std::vector<Difference>& out_;
  bool differs_ = false;
};

std::optional<std::string> conductor_formation(const Command& c) {
  if (!c.outbox.conductor) return std::nullopt;
  return c.outbox.conductor->formation;
}
std::optional<int> conductor_from(const Command& c) {
  if (!c.outbox.conductor) return std::nullopt;
  return c.outbox.conductor->from_id;
}

std::optional<int> obstacle_from(const Command& c) {
  if (!c.outbox.obstacle) return std::nullopt;
  return c.outbox.obstacle->from_id;
}
std::optional<int> obstacle_turn_sign(const Command& c) {
  if (!c.outbox.obstacle) return std::nullopt;
  return c.outbox.obstacle->turn_sign;
}

bool compare_commands(const Command& rec, const Command& rep, Comparison c) {
  c.field("command.tspeed_m_s", rec.tspeed_m_s, rep.tspeed_m_s);
  c.field("command.rspeed_rad_s", rec.rspeed_rad_s, rep.rspeed_rad_s);
  c.field("command.pan_target_rad", rec.pan_target_rad, rep.pan_target_rad);
  c.field("command.pan_rate_rad_s", rec.pan_rate_rad_s, rep.pan_rate_rad_s);
  c.field("command.watch_ids", rec.watch_ids, rep.watch_ids);
  c.field("command.outbox.heartbeat", rec.outbox.heartbeat, rep.outbox.heartbeat);
  c.field("command.outbox.conductor.from_id", conductor_from(rec), conductor_from(rep));
  c.field("command.outbox.conductor.formation", conductor_formation(rec), conductor_formation(rep));
  c.field("command.outbox.obstacle.from_id", obstacle_from(rec), obstacle_from(rep));
  c.field("command.outbox.obstacle.turn_sign", obstacle_turn_sign(rec), obstacle_turn_sign(rep));
  return c.differs();
}

bool compare_telemetry(const Telemetry& rec, const Telemetry& rep, Comparison c) {
  c.field("telemetry.conductor", rec.conductor, rep.conductor);
  c.field("telemetry.friend_id", rec.friend_id, rep.friend_id);
  c.field("telemetry.camangle_rad", rec.camangle_rad, rep.camangle_rad);
  c.field("telemetry.watch_ids", rec.watch_ids, rep.watch_ids);
  c.field("telemetry.obstacle_ahead", rec.obstacle_ahead, rep.obstacle_ahead);
  c.field("telemetry.aheadbuffer_m", rec.aheadbuffer_m, rep.aheadbuffer_m);
  c.field("telemetry.friend_seen", rec.friend_seen, rep.friend_seen);
  c.field("telemetry.friend_range_m", rec.friend_range_m, rep.friend_range_m);
  c.field("telemetry.friend_bearing_rad", rec.friend_bearing_rad, rep.friend_bearing_rad);
  return c.differs();
}

}  // namespace

ReplayResult replay(const Recording& recording, const ControllerFactory& make_controller) {
  ReplayResult result;
  std::map<int, std::unique_ptr<Controller>> controllers;
  for (const Recording::Entry& e : recording.entries) {
    if (!e.is_tick) {
      controllers[e.added.id] = make_controller(e.added.id, e.added.t_s);
      continue;
    }
    for (const RobotStep& step : e.tick.robots) {
      const int id = step.observation.robot_id;
      ++result.steps;
      if (step.external) {
        ++result.external_steps;
        continue;
      }
      Controller* controller = controllers.at(id).get();
      Telemetry telemetry;
      Command command;
      try {
        command = controller->step(step.observation, telemetry);
      } catch (const std::exception& ex) {
        throw Error("the controller of robot " + std::to_string(id) +
                    " failed at t = " + text(e.tick.t_s) + " s: " + ex.what());
      }
      // As the trial records it (eval::command_robots): markers watched are the Command's when
      // the controller names none.
      if (telemetry.watch_ids.empty()) telemetry.watch_ids = command.watch_ids;
      if (compare_commands(step.command, command, {e.tick.t_s, id, result.first}))
        ++result.command_differences;
      if (compare_telemetry(step.telemetry, telemetry, {e.tick.t_s, id, result.first}))
        ++result.telemetry_differences;
    }
  }
  return result;
}

}  // namespace formsim::record
