#pragma once
// What one trial produced, and the writers of the output contract (docs/architecture.md):
// trajectory.csv, formation.csv, links.csv, perception.csv and summary.json, each written
// atomically.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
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

// One row per control tick and follower of the true chain: its distance and bearing to its friend
// against the formation's desired distance and camangle, judged in the formation's heading like
// Definition 1 (signed: positive is too far, or the friend counter-clockwise of its spot).
struct LinkRow {
  double t_s;
  int id;
  int friend_id;
  double distance_error_m;
  double bearing_error_rad;
};

// One row per camera tick and follower looking for its friend: what the pixel pipeline (vision)
// and the geometric oracle reported, against the ground truth. Bearings are relative to the
// robot's body x axis: vision's uses the pan encoder, the truth the head's true angle.
struct PerceptionRow {
  double t_s;
  int id;
  int friend_id;
  bool seen_vision;
  bool seen_oracle;
  bool truly_visible;       // visible fraction >= oracle.min_visible_fraction, within range
  double visible_fraction;  // of the friend's marker in this camera (occlusion and image edges)
  double true_bearing_rad;  // of the friend's marker axis, body frame
  double true_range_m;      // camera to the friend's marker axis
  // |vision centroid - true centroid of the marker's visible part| (with camera latency, the truth
  // when the delivered frame was taken; the bearing errors are against the truth now).
  std::optional<double> centroid_error_px;
  std::optional<double> bearing_error_rad;  // vision bearing - true bearing (signed)
  std::optional<double> oracle_bearing_error_rad;
  // A detection is correct when the friend is truly visible and the blob's centroid lies inside
  // its true projected box grown by 2 px.
  bool vision_correct;
  bool oracle_correct;
  bool frame_delivered;  // false: the camera model dropped or has not yet delivered a frame
};

// Detection quality over the perception rows of one run, for one perception path.
struct DetectionStats {
  long frames = 0;                               // rows (camera ticks x followers)
  long truly_visible = 0;                        // rows where the friend was truly visible
  long detections = 0;                           // rows where this path reported the friend
  long true_positives = 0;                       // correct detections of a truly visible friend
  std::optional<double> precision;               // true_positives / detections
  std::optional<double> recall;                  // true_positives / truly_visible
  std::optional<double> bearing_error_rad_rms;   // over true positives
  std::optional<double> bearing_error_rad_mean;  // signed bias
  std::optional<double> bearing_error_rad_p95;   // of |error|
  std::optional<double> centroid_error_px_rms;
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
  std::string robot_model;  // the robot file's name (pioneer2dx, paper-25cm, ...)
  double robot_size_m = 0;  // its robot-size, the larger chassis extent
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
  // The longest a live robot turned on the spot, from the start (eval/formation_scoring.h says
  // what counts): how long it went without translating, which robot and from when.
  struct Spin {
    double duration_s;
    int id;
    double t_s;
  };
  std::optional<Spin> longest_spin;
  struct RobotErrors {
    int id;
    int ticks;  // control ticks as a follower in the true chain, after the first formation
    double rms_distance_error_m, rms_bearing_error_rad;  // to its friend vs d and camangle
  };
  std::vector<RobotErrors> robot_errors;  // sorted by id
  int robot_robot_contacts = 0;           // contact onsets reported by Bullet
  int robot_obstacle_contacts = 0;
  long radio_sent = 0, radio_delivered = 0, radio_lost = 0;
  long radio_blocked = 0;  // receptions a radio fault (jamming, partition) prevented
  std::string gl_renderer;
  std::string gl_platform;
  DetectionStats vision_detection;  // the pixel pipeline
  DetectionStats oracle_detection;  // the geometric oracle (its recall is 1 by construction)
  long camera_frames_dropped = 0;   // frames the camera model lost or delayed past the end
  // SHA-256 of the final simulation state (sim::PhysicsWorld::state_values as little-endian
  // IEEE doubles): equal for the same world and seed, whatever -j, backend or machine runs it.
  std::string state_sha256;
  // SHA-256 of each output written beside the summary (write_trial_outputs fills it), in the
  // order written; what `sha256sum` gives for the file.
  std::vector<std::pair<std::string, std::string>> outputs_sha256;
};

struct TrialRecord {
  std::vector<TrajectoryRow> trajectory;
  std::vector<FormationRow> formation;
  std::vector<LinkRow> links;
  std::vector<PerceptionRow> perception;
  TrialSummary summary;
  // Why a requested video could not be written (it is then absent; the summary's failure
  // reason says so too unless the trial had failed already); empty otherwise.
  std::string video_error;
};

std::string trajectory_csv(const std::vector<TrajectoryRow>& rows);
std::string formation_csv(const std::vector<FormationRow>& rows);
std::string links_csv(const std::vector<LinkRow>& rows);
std::string perception_csv(const std::vector<PerceptionRow>& rows);
std::string summary_json(const TrialSummary& s);

// Writes the five files into dir (created if needed). Throws formsim::Error.
void write_trial_outputs(const std::filesystem::path& dir, const TrialRecord& record);

}  // namespace formsim::io
