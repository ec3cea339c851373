#pragma once
// The scoring of a trial, from ground truth only: Definition 1 every control tick (with the
// simpler per-link test as a diagnostic column), one phase per formation-changing event and one
// for the conductor's first obstacle, the paper's ft2 per phase and % in formation after the
// first ft2, and the quality metrics of io::TrialSummary (time to form, times lost, longest spell
// out, per-robot RMS errors, the longest spin on the spot).
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "formation/chain.h"
#include "io/trial_record.h"
#include "model/world.h"

namespace formsim::eval {

// The ground truth of one control tick.
struct TruthTick {
  double t_s = 0.0;
  double conductor_travel_m = 0.0;
  const std::string& formation;                    // the conductor's formation
  const std::vector<formation::ChainSlot>& chain;  // the true chain over live robots
  double heading_W_rad = 0.0;                      // the formation's heading (the conductor's)
  std::function<Pose2(int id)> pose_W;             // a live robot's true pose
};

class FormationScoring {
 public:
  explicit FormationScoring(const model::World& world);

  // A formation-changing event (switch, removal, addition) starts a new phase.
  void start_event_phase();
  // The formation meets its first obstacle, the conductor's travel then being travel_m: a new
  // phase that only counts the re-forming (ft2 is taken once the formation has broken, or is
  // travel_m if it never breaks). Called when the conductor's look-ahead first sights one; score()
  // starts it itself when an obstacle first cuts a link of the true chain (a wall between the
  // line's robots, parallel to their way, which the conductor never has ahead). Once per trial.
  void start_obstacle_phase(double travel_m);
  bool obstacle_phase_started() const { return obstacle_phase_started_; }
  // Scores one control tick: appends its io::FormationRow and updates the summary's metrics.
  void score(const TruthTick& truth, io::TrialRecord& record);
  // Writes ft2 per phase, % in formation and the per-robot errors into `summary`; true when every
  // phase formed.
  bool finish(io::TrialSummary& summary);

 private:
  const model::World& world_;
  std::vector<std::optional<double>> phase_ft2_;
  bool phase_waits_for_break_ = false;
  bool obstacle_phase_started_ = false;
  // Each obstacle's footprint in its own frame: a box's or mesh's extents (lo, hi), or a
  // cylinder's disc about the frame's origin.
  struct Footprint {
    bool round = false;
    double radius_m = 0.0;  // round
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  };
  std::vector<Footprint> footprints_;  // as world_.obstacles
  double phase_start_travel_m_ = 0.0;
  int ticks_after_ft2_ = 0;
  int in_formation_after_ft2_ = 0;
  bool was_in_formation_ = false;
  double out_since_s_ = 0.0;
  struct ErrorSums {
    int ticks = 0;
    double de2 = 0.0, be2 = 0.0;
  };
  std::map<int, ErrorSums> error_sums_;  // by robot id
  struct SpinTrack {
    Pose2 last;  // the pose at the last tick
    double last_t_s = 0.0;
    std::optional<double> since_s;  // spinning since (the tick before the first spinning step)
  };
  std::map<int, SpinTrack> spins_;  // by robot id (a robot gone keeps its entry: ids are unique)
  void track_spins(const TruthTick& truth, io::TrialSummary& summary);
};

// A robot spins on the spot over a control tick when it translates slower than
// kSpinMaxSpeed_m_s (a twelfth of a follower's top speed) while it turns faster than
// kSpinMinRate_rad_s (11 deg/s): it turns without getting anywhere.
inline constexpr double kSpinMaxSpeed_m_s = 0.05;
inline constexpr double kSpinMinRate_rad_s = 0.2;

}  // namespace formsim::eval
