// The formation scoring's phases: an obstacle that cuts a link of the true chain starts the
// obstacle phase, as the conductor's first sighting does; its ft2 is taken once the formation has
// broken and formed again.
#include "eval/formation_scoring.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "eval/trial_params.h"
#include "formation/chain.h"
#include "formation/shape.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

// The 4-line of worlds/paper/t5-line-wall2-n4.yaml moved along +x in its desired shape, the
// conductor (robot 3) at y = conductor_y_m: at 0.05 (as the line forms there) the 4 m wall
// parallel to the way (x -3..1, y 0.30..0.40) lies between robots 2 and 3. `off_m` moves robot 2
// sideways, out of formation.
class LineAlongTheWall {
 public:
  // `obstacle`, when given, stands in for the wall.
  explicit LineAlongTheWall(double conductor_y_m = 0.05,
                            const std::optional<model::Obstacle>& obstacle = std::nullopt)
      : conductor_y_m_(conductor_y_m),
        world_(world_with(obstacle)),
        chain_(formation::assign_chain(formation_for(world_, "line", 4), {1, 2, 3, 4})),
        spots_(formation::desired_spots(chain_, world_.formation.d_desired_m)),
        scoring_(world_) {}

  // One control tick with the conductor at x_m (its travel counted from x = -9.5).
  void tick(double x_m, double off_m = 0.0) {
    const double travel_m = x_m + 9.5;
    t_s_ += 0.1;
    scoring_.score({t_s_, travel_m, formation_, chain_, 0.0,
                    [&](int id) {
                      for (std::size_t i = 0; i < chain_.size(); ++i)
                        if (chain_[i].id == id)
                          return Pose2{x_m + spots_[i].x_m,
                                       conductor_y_m_ + spots_[i].y_m + (id == 2 ? off_m : 0.0),
                                       0.0};
                      ADD_FAILURE() << "no robot " << id;
                      return Pose2{};
                    }},
                   record_);
  }
  FormationScoring& scoring() { return scoring_; }
  io::TrialRecord& record() { return record_; }

 private:
  static model::World world_with(const std::optional<model::Obstacle>& obstacle) {
    model::World w = testing::load_project_world("worlds/paper/t5-line-wall2-n4.yaml");
    if (obstacle) w.obstacles = {*obstacle};
    return w;
  }

  double conductor_y_m_;
  model::World world_;
  std::string formation_ = "line";
  std::vector<formation::ChainSlot> chain_;
  std::vector<formation::Spot> spots_;
  FormationScoring scoring_;
  io::TrialRecord record_;
  double t_s_ = 0.0;
};

TEST(FormationScoring, AnObstacleCuttingALinkStartsTheObstaclePhase) {
  LineAlongTheWall line;
  for (double x = -6.0; x < -3.1; x += 0.1) line.tick(x);
  EXPECT_FALSE(line.scoring().obstacle_phase_started());
  EXPECT_TRUE(line.record().summary.events.empty());
  line.tick(-2.9);  // the wall now lies between robots 2 and 3
  ASSERT_TRUE(line.scoring().obstacle_phase_started());
  ASSERT_EQ(line.record().summary.events.size(), 1u);
  EXPECT_EQ(line.record().summary.events[0].action, "an obstacle cuts the link 2 -> 3");
  EXPECT_NEAR(line.record().summary.events[0].conductor_travel_m, 6.6, 1e-9);
  // The line splits (robot 2 half a metre out) and forms again past the wall's end.
  for (double x = -2.8; x < 1.5; x += 0.1) line.tick(x, 0.5);
  line.scoring().start_obstacle_phase(11.0);  // a later sighting starts no second phase
  for (double x = 1.5; x < 3.0; x += 0.1) line.tick(x);
  io::TrialSummary& s = line.record().summary;
  EXPECT_TRUE(line.scoring().finish(s));
  ASSERT_EQ(s.ft2_m.size(), 2u);
  EXPECT_NEAR(*s.ft2_m[0], 3.5, 1e-9);   // formed at the first tick
  EXPECT_NEAR(*s.ft2_m[1], 11.0, 1e-9);  // formed again at x = 1.5
}

// Held through the cut (the line never breaks), the phase's ft2 is the travel at the cut.
TEST(FormationScoring, ALinkCutWithoutABreakIsFormedAtTheCut) {
  LineAlongTheWall line;
  for (double x = -6.0; x < 2.0; x += 0.1) line.tick(x);
  io::TrialSummary& s = line.record().summary;
  EXPECT_TRUE(line.scoring().finish(s));
  ASSERT_EQ(s.ft2_m.size(), 2u);
  EXPECT_NEAR(*s.ft2_m[1], 6.6, 1e-9);
}

// A cylinder (r 0.2 m at x = -1, y = 0.4) cuts the link 2 -> 3 once the segment between them
// (x fixed, y 0.05..0.75) passes within its radius of the axis.
TEST(FormationScoring, ACylinderCutsALinkWithinItsRadius) {
  model::Obstacle post;
  post.shape = model::ObstacleShape::cylinder;
  post.cylinder_radius_m = 0.2;
  post.pose_W = Pose2{-1.0, 0.4, 0.0};
  LineAlongTheWall line(0.05, post);
  line.tick(-1.3);
  EXPECT_FALSE(line.scoring().obstacle_phase_started());
  line.tick(-1.1);
  EXPECT_TRUE(line.scoring().obstacle_phase_started());
  ASSERT_EQ(line.record().summary.events.size(), 1u);
  EXPECT_EQ(line.record().summary.events[0].action, "an obstacle cuts the link 2 -> 3");
}

// A line that passes beside the wall, all four robots to its left, has no link cut: one phase.
TEST(FormationScoring, AnObstacleBesideTheFormationCutsNoLink) {
  LineAlongTheWall line(1.2);  // robot 4 at y = 0.5
  for (double x = -6.0; x < 2.0; x += 0.1) line.tick(x);
  EXPECT_FALSE(line.scoring().obstacle_phase_started());
  io::TrialSummary& s = line.record().summary;
  EXPECT_TRUE(line.scoring().finish(s));
  EXPECT_EQ(s.ft2_m.size(), 1u);
  EXPECT_TRUE(s.events.empty());
}

}  // namespace
}  // namespace formsim::eval
