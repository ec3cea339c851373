#pragma once
// What one trial produced, and the writers of the output contract (DESIGN.md section 5b):
// trajectory.csv, formation.csv and summary.json, each written atomically.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace formsim::io {

struct TrajectoryRow {
  double t_s;
  int id;
  double x_m, y_m, yaw_rad, pan_rad;
  bool conductor;
  int friend_id;  // -1 if none
  bool alive;
};

struct FormationRow {
  double t_s;
  double conductor_travel_m;
  std::string formation;
  int n_alive;
  bool in_formation;             // Definition 1 of the paper (all three criteria)
  bool links_in_place;           // every friend pair within eps_d1 and eps_a of its spot
  double max_distance_error_m;   // worst |dist - d_desired| over friend pairs
  double max_bearing_error_rad;  // worst |bearing - camangle| over friend pairs
  // Definition 1's margins (tolerance minus worst value; positive passes).
  double dispersion_margin_m;
  double shape_distance_margin_m;
  double shape_angle_margin_rad;
  double orientation_margin_rad;
};

struct StageTimes {
  double physics_s = 0, render_s = 0, vision_s = 0, control_s = 0, record_s = 0;
};

struct EventRecord {
  int index;  // in the world file's events list; -1 for events of the run (an obstacle sighted)
  double t_s;
  double conductor_travel_m;
  std::string action;  // e.g. "switch_to wedge", "remove 4", "add 7", "conductor_speed 0.2"
};

struct TrialSummary {
  std::string world;
  std::uint64_t seed = 0;
  std::string perception;
  int n_robots = 0;
  double sim_seconds = 0;
  double wall_seconds = 0;
  double conductor_travel_m = 0;
  std::vector<std::optional<double>> ft2_m;  // one per formation phase
  std::optional<double> pct_in_formation_after_ft2;
  bool success = false;
  std::string failure_reason;  // empty on success
  int control_ticks = 0;
  StageTimes stage_times;
  std::vector<EventRecord> events;
  // Formation quality beyond the paper's ft2 and %: from the first formation on.
  std::optional<double> time_to_form_s;
  int times_lost = 0;  // in -> out transitions after first forming
  double longest_out_spell_s = 0.0;
  struct RobotErrors {
    int id;
    int ticks;  // control ticks as a follower in the true chain, after the first formation
    double rms_distance_error_m, rms_bearing_error_rad;  // to its friend vs d and camangle
  };
  std::vector<RobotErrors> robot_errors;  // sorted by id
  int robot_robot_contacts = 0;           // contact onsets reported by Bullet
  int robot_obstacle_contacts = 0;
  long radio_sent = 0, radio_delivered = 0, radio_lost = 0;
  std::string gl_renderer;
  std::string gl_platform;
};

struct TrialRecord {
  std::vector<TrajectoryRow> trajectory;
  std::vector<FormationRow> formation;
  TrialSummary summary;
};

std::string trajectory_csv(const std::vector<TrajectoryRow>& rows);
std::string formation_csv(const std::vector<FormationRow>& rows);
std::string summary_json(const TrialSummary& s);

// Writes the three files into dir (created if needed). Throws formsim::Error.
void write_trial_outputs(const std::filesystem::path& dir, const TrialRecord& record);

}  // namespace formsim::io
