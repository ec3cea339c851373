// The quality metrics of a trial summary against the per-tick record.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/math.h"
#include "eval/formation_scoring.h"
#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

// The summary's quality metrics agree with the per-tick record they are computed from.
TEST(Metrics, SummaryAgreesWithTheFormationRecord) {
  const model::World world = testing::load_project_world("worlds/paper/t2-line-n6.yaml");
  TrialConfig cfg;
  cfg.seed = 2;
  Trial trial(world, cfg, testing::gl_context());
  const io::TrialRecord rec = trial.run();
  const auto& s = rec.summary;
  std::optional<double> first;
  int lost = 0, ticks_after = 0, in_after = 0;
  double longest = 0.0, out_since = 0.0;
  bool prev = false;
  for (const auto& r : rec.formation) {
    if (r.in_formation && !first) first = r.t_s;
    if (first) {
      if (prev && !r.in_formation) {
        ++lost;
        out_since = r.t_s;
      }
      if (!r.in_formation) longest = std::max(longest, r.t_s - out_since);
      ++ticks_after;
      in_after += r.in_formation ? 1 : 0;
    }
    prev = r.in_formation;
  }
  ASSERT_TRUE(first.has_value());
  EXPECT_DOUBLE_EQ(*s.time_to_form_s, *first);
  EXPECT_EQ(s.times_lost, lost);
  EXPECT_DOUBLE_EQ(s.longest_out_spell_s, longest);
  EXPECT_NEAR(*s.pct_in_formation_after_ft2, 100.0 * in_after / ticks_after, 1e-9);
  EXPECT_GT(lost, 0);  // the 6-robot +-90 deg line without the dead zone drops out now and then
  ASSERT_EQ(s.robot_errors.size(), 5u);
  for (const auto& e : s.robot_errors) {
    EXPECT_GT(e.ticks, 100);
    EXPECT_LT(e.rms_distance_error_m, 0.1);
  }
}

// The longest spin on the spot agrees with the trajectory: per robot, the runs of consecutive
// ticks over which it moved slower than kSpinMaxSpeed_m_s while it turned faster than
// kSpinMinRate_rad_s. The obstacle field makes robots turn on the spot to look for a friend
// hidden behind a box.
TEST(Metrics, LongestSpinAgreesWithTheTrajectory) {
  const model::World world =
      testing::load_project_world("worlds/paper/t5-diamond-obstacles-n4.yaml");
  TrialConfig cfg;
  cfg.seed = 2;
  Trial trial(world, cfg, testing::gl_context());
  const io::TrialRecord rec = trial.run();
  struct Last {
    io::TrajectoryRow row;
    std::optional<double> since;
  };
  std::map<int, Last> last;
  std::optional<io::TrialSummary::Spin> longest;
  int spinning_ticks = 0;
  for (const auto& r : rec.trajectory) {
    if (!r.alive) continue;
    auto it = last.find(r.id);
    std::optional<double> since;
    if (it != last.end()) {
      // The definition's own form: what the tick moved and turned against the limits times dt.
      const double dt = r.t_s - it->second.row.t_s;
      const double moved_m = std::hypot(r.x_m - it->second.row.x_m, r.y_m - it->second.row.y_m);
      const double turned_rad = std::abs(wrap_angle_rad(r.yaw_rad - it->second.row.yaw_rad));
      if (moved_m < kSpinMaxSpeed_m_s * dt && turned_rad > kSpinMinRate_rad_s * dt) {
        ++spinning_ticks;
        since = it->second.since.value_or(it->second.row.t_s);
        if (!longest || r.t_s - *since > longest->duration_s)
          longest = io::TrialSummary::Spin{r.t_s - *since, r.id, *since};
      }
    }
    last[r.id] = {r, since};
  }
  ASSERT_TRUE(longest.has_value());
  EXPECT_GT(spinning_ticks, 10);
  ASSERT_TRUE(rec.summary.longest_spin.has_value());
  EXPECT_DOUBLE_EQ(rec.summary.longest_spin->duration_s, longest->duration_s);
  EXPECT_EQ(rec.summary.longest_spin->id, longest->id);
  EXPECT_DOUBLE_EQ(rec.summary.longest_spin->t_s, longest->t_s);
}

}  // namespace
}  // namespace formsim::eval
