#include "io/trial_record.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/diagnostics.h"
#include "core/sha256.h"
#include "io/atomic_file.h"
#include "io/json_num.h"

namespace formsim::io {
namespace {

// Fixed formatting so that the same trajectory gives the same bytes. A field can be longer than
// any fixed buffer (a custom formation name, a 1e300 printed with %f), so a row that does not fit
// is formatted again straight into the output at its full length.
void append(std::string& out, const char* fmt, auto... args) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, fmt, args...);
  if (n < 0) throw Error("cannot format an output row");
  const auto len = static_cast<std::size_t>(n);
  if (len < sizeof buf) {
    out.append(buf, len);
    return;
  }
  const std::size_t at = out.size();
  out.resize(at + len + 1);  // snprintf writes the terminating NUL too
  std::snprintf(out.data() + at, len + 1, fmt, args...);
  out.resize(at + len);
}

// A number cell: its fixed format, or empty when it is not finite, so that no inf or nan
// reaches an output (docs/architecture.md, the output contract).
void num(std::string& out, const char* fmt, double v) {
  if (std::isfinite(v)) append(out, fmt, v);
}

// ",<cell>".
void next_num(std::string& out, const char* fmt, double v) {
  out += ',';
  num(out, fmt, v);
}

void append_optional(std::string& out, const std::optional<double>& v) {
  out += ',';
  if (v) num(out, "%.6f", *v);
}

nlohmann::ordered_json detection_json(const DetectionStats& d) {
  return {{"frames", d.frames},
          {"truly_visible", d.truly_visible},
          {"detections", d.detections},
          {"true_positives", d.true_positives},
          {"precision", json_num(d.precision)},
          {"recall", json_num(d.recall)},
          {"bearing_error_rad_rms", json_num(d.bearing_error_rad_rms)},
          {"bearing_error_rad_mean", json_num(d.bearing_error_rad_mean)},
          {"bearing_error_rad_p95", json_num(d.bearing_error_rad_p95)},
          {"centroid_error_px_rms", json_num(d.centroid_error_px_rms)}};
}

}  // namespace

std::string links_csv(const std::vector<LinkRow>& rows) {
  std::string out = "t,id,friend,distance_error_m,bearing_error_rad\n";
  out.reserve(rows.size() * 40);
  for (const auto& r : rows) {
    num(out, "%.3f", r.t_s);
    append(out, ",%d,%d", r.id, r.friend_id);
    next_num(out, "%.6f", r.distance_error_m);
    next_num(out, "%.6f", r.bearing_error_rad);
    out += '\n';
  }
  return out;
}

std::string perception_csv(const std::vector<PerceptionRow>& rows) {
  std::string out =
      "t,id,friend,seen_vision,seen_oracle,truly_visible,visible_fraction,true_bearing_rad,"
      "true_range_m,centroid_error_px,bearing_error_rad,oracle_bearing_error_rad,"
      "vision_correct,oracle_correct,frame_delivered\n";
  out.reserve(rows.size() * 96);
  for (const auto& r : rows) {
    num(out, "%.3f", r.t_s);
    append(out, ",%d,%d,%d,%d,%d", r.id, r.friend_id, r.seen_vision ? 1 : 0, r.seen_oracle ? 1 : 0,
           r.truly_visible ? 1 : 0);
    next_num(out, "%.4f", r.visible_fraction);
    next_num(out, "%.6f", r.true_bearing_rad);
    next_num(out, "%.4f", r.true_range_m);
    append_optional(out, r.centroid_error_px);
    append_optional(out, r.bearing_error_rad);
    append_optional(out, r.oracle_bearing_error_rad);
    append(out, ",%d,%d,%d\n", r.vision_correct ? 1 : 0, r.oracle_correct ? 1 : 0,
           r.frame_delivered ? 1 : 0);
  }
  return out;
}

std::string trajectory_csv(const std::vector<TrajectoryRow>& rows) {
  std::string out = "t,id,x,y,yaw,pan,role,friend,alive\n";
  out.reserve(rows.size() * 64);
  for (const auto& r : rows) {
    num(out, "%.3f", r.t_s);
    append(out, ",%d", r.id);
    for (const double v : {r.x_m, r.y_m, r.yaw_rad, r.pan_rad}) next_num(out, "%.6f", v);
    append(out, ",%s,%d,%d\n", r.conductor ? "conductor" : "follower", r.friend_id,
           r.alive ? 1 : 0);
  }
  return out;
}

std::string formation_csv(const std::vector<FormationRow>& rows) {
  std::string out =
      "t,conductor_travel_m,formation,n_alive,in_formation,links_in_place,max_distance_error_m,"
      "max_bearing_error_rad,dispersion_margin_m,shape_distance_margin_m,shape_angle_margin_rad,"
      "orientation_margin_rad\n";
  for (const auto& r : rows) {
    num(out, "%.3f", r.t_s);
    next_num(out, "%.4f", r.conductor_travel_m);
    append(out, ",%s,%d,%d,%d", r.formation.c_str(), r.n_alive, r.in_formation ? 1 : 0,
           r.links_in_place ? 1 : 0);
    for (const double v :
         {r.max_distance_error_m, r.max_bearing_error_rad, r.dispersion_margin_m,
          r.shape_distance_margin_m, r.shape_angle_margin_rad, r.orientation_margin_rad})
      next_num(out, "%.4f", v);
    out += '\n';
  }
  return out;
}

std::string summary_json(const TrialSummary& s) {
  nlohmann::ordered_json j;
  j["world"] = s.world;
  j["seed"] = s.seed;
  j["perception"] = s.perception;
  j["n_robots"] = s.n_robots;
  j["robot_model"] = {{"name", s.robot_model}, {"size_m", s.robot_size_m}};
  j["sim_seconds"] = s.sim_seconds;
  j["wall_seconds"] = s.wall_seconds;
  j["real_time_factor"] = s.wall_seconds > 0 ? s.sim_seconds / s.wall_seconds : 0.0;
  j["conductor_travel_m"] = s.conductor_travel_m;
  auto ft2 = nlohmann::ordered_json::array();
  for (const auto& f : s.ft2_m) ft2.push_back(json_num(f));
  j["ft2_m"] = ft2;
  j["pct_in_formation_after_ft2"] = json_num(s.pct_in_formation_after_ft2);
  j["success"] = s.success;
  j["failure_reason"] = s.failure_reason;
  j["control_ticks"] = s.control_ticks;
  auto events = nlohmann::ordered_json::array();
  for (const auto& e : s.events)
    events.push_back({{"index", e.index},
                      {"t_s", e.t_s},
                      {"conductor_travel_m", e.conductor_travel_m},
                      {"action", e.action}});
  j["events"] = events;
  j["time_to_form_s"] = json_num(s.time_to_form_s);
  j["times_lost"] = s.times_lost;
  j["longest_out_spell_s"] = s.longest_out_spell_s;
  j["longest_spin"] = s.longest_spin
                          ? nlohmann::ordered_json{{"duration_s", s.longest_spin->duration_s},
                                                   {"id", s.longest_spin->id},
                                                   {"t_s", s.longest_spin->t_s}}
                          : nlohmann::ordered_json(nullptr);
  auto errors = nlohmann::ordered_json::array();
  for (const auto& e : s.robot_errors)
    errors.push_back({{"id", e.id},
                      {"ticks", e.ticks},
                      {"rms_distance_error_m", e.rms_distance_error_m},
                      {"rms_bearing_error_rad", e.rms_bearing_error_rad}});
  j["robot_errors"] = errors;
  j["contacts"] = {{"robot_robot", s.robot_robot_contacts},
                   {"robot_obstacle", s.robot_obstacle_contacts}};
  j["radio"] = {{"sent", s.radio_sent},
                {"delivered", s.radio_delivered},
                {"lost", s.radio_lost},
                {"blocked", s.radio_blocked}};
  const double ticks = s.control_ticks > 0 ? s.control_ticks : 1;
  j["ms_per_tick"] = {{"physics", 1e3 * s.stage_times.physics_s / ticks},
                      {"render", 1e3 * s.stage_times.render_s / ticks},
                      {"vision", 1e3 * s.stage_times.vision_s / ticks},
                      {"control", 1e3 * s.stage_times.control_s / ticks},
                      {"record", 1e3 * s.stage_times.record_s / ticks}};
  j["gl"] = {{"platform", s.gl_platform}, {"renderer", s.gl_renderer}};
  // "detection" is the pixel pipeline's quality against the ground truth, whichever path drove
  // the controllers; the oracle's own figures are beside it.
  j["detection"] = detection_json(s.vision_detection);
  j["oracle_detection"] = detection_json(s.oracle_detection);
  j["camera_frames_dropped"] = s.camera_frames_dropped;
  j["state_sha256"] = s.state_sha256;
  nlohmann::ordered_json outputs = nlohmann::ordered_json::object();
  for (const auto& [file, hash] : s.outputs_sha256) outputs[file] = hash;
  j["outputs_sha256"] = outputs;
  // A string that is not UTF-8 (none should get this far: the loader rejects them) is written
  // with replacement characters rather than throwing after the trial.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

void write_trial_outputs(const std::filesystem::path& dir, const TrialRecord& record) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create '" + dir.string() + "': " + ec.message());
  TrialSummary summary = record.summary;
  summary.outputs_sha256.clear();
  // world.json, when the run wrote one before the trial (formsim run, formsim::Trial).
  if (std::ifstream world(dir / "world.json", std::ios::binary); world) {
    std::ostringstream text;
    text << world.rdbuf();
    summary.outputs_sha256.emplace_back("world.json", sha256_hex(text.str()));
  }
  const auto write = [&](const char* name, const std::string& text) {
    write_file_atomic(dir / name, text);
    summary.outputs_sha256.emplace_back(name, sha256_hex(text));
  };
  write("trajectory.csv", trajectory_csv(record.trajectory));
  write("formation.csv", formation_csv(record.formation));
  write("links.csv", links_csv(record.links));
  write("perception.csv", perception_csv(record.perception));
  // The summary goes last: its presence says the other files are complete.
  write_file_atomic(dir / "summary.json", summary_json(summary));
}

}  // namespace formsim::io
