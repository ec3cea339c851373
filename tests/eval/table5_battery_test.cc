// A mini-battery of the paper's Table 5 (obstacle avoidance, N = 4), closed loop with rendering
// and blob detection as the paper battery runs it: each row's world, with each robot model
// (the Pioneer 2-DX and the paper's 25 cm robot), on seeds 1 and 2, must succeed (both
// formation phases formed within the course, no error), but for the known gaps listed below;
// and the obstacle field with the obstacle broadcast on.
// Success only: timings are the battery's business (docs/results.md), never asserted here.
#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "eval/trial.h"
#include "test_world.h"

namespace formsim::eval {
namespace {

struct Row {
  const char* world;  // under worlds/paper/
  const char* robot;  // models/<robot>/<robot>.yaml
  int seed;
  bool broadcast = false;  // radio.obstacle_broadcast
};

void PrintTo(const Row& r, std::ostream* os) {
  *os << r.world << " with " << r.robot << ", seed " << r.seed
      << (r.broadcast ? ", obstacle broadcast" : "");
}

class Table5Row : public ::testing::TestWithParam<Row> {};

TEST_P(Table5Row, Succeeds) {
  const Row& r = GetParam();
  const std::string robot =
      std::string(FORMSIM_SOURCE_DIR) + "/models/" + r.robot + "/" + r.robot + ".yaml";
  std::vector<std::string> overrides = {"robot_model=" + robot};
  if (r.broadcast) overrides.push_back("radio.obstacle_broadcast=true");
  const model::World world =
      testing::load_project_world(std::string("worlds/paper/") + r.world + ".yaml", overrides);
  ASSERT_EQ(world.robot.name, r.robot);
  TrialConfig cfg;
  cfg.seed = static_cast<std::uint64_t>(r.seed);
  cfg.record_trajectory = false;
  Trial trial(world, cfg, testing::gl_context());
  const io::TrialRecord rec = trial.run();
  EXPECT_TRUE(rec.summary.success) << r.world << " with " << r.robot << ", seed " << r.seed << ": "
                                   << rec.summary.failure_reason;
}

// Known gaps, not asserted (each fails on seed 1 or 2 with the default controller): the line at
// wall1 with either robot (Table 5 rows over seeds 1-30 with the turn clearance: the Pioneer
// 28/30, seed 1 among the failures; the 25 cm robot 21/30, seed 2 among them). It is issue 13's
// item 6; a (row, robot) comes back here once both seeds pass, never with one seed (the obstacle
// field with the Pioneer came back at 10/10). The line at wall2 is scored the paper's way: its
// second phase starts when the wall first cuts the link 2 -> 3 (eval::FormationScoring), so success
// includes the line's re-forming.
bool known_gap(const std::string& world, const std::string& robot) {
  return world == "t5-line-wall1-n4" && (robot == "pioneer2dx" || robot == "paper-25cm");
}

// Every Table 5 row x both robots x seeds 1, 2, but for the known gaps.
std::vector<Row> rows() {
  std::vector<Row> out;
  for (const char* world : {"t5-column-wall1-n4", "t5-line-wall1-n4", "t5-diamond-wall1-n4",
                            "t5-wedge-wall1-n4", "t5-diamond-obstacles-n4", "t5-line-wall2-n4"})
    for (const char* robot : {"pioneer2dx", "paper-25cm"})
      if (!known_gap(world, robot))
        for (int seed : {1, 2}) out.push_back({world, robot, seed});
  // The obstacle field again with radio.obstacle_broadcast (the paper's announced extension,
  // made for it): both robots, both seeds pass (Pioneer 28/30 over seeds 1-30 against 17/30).
  for (const char* robot : {"pioneer2dx", "paper-25cm"})
    for (int seed : {1, 2}) out.push_back({"t5-diamond-obstacles-n4", robot, seed, true});
  return out;
}

INSTANTIATE_TEST_SUITE_P(Paper, Table5Row, ::testing::ValuesIn(rows()), [](const auto& p) {
  std::string name = std::string(p.param.world) + "_" + p.param.robot + "_seed" +
                     std::to_string(p.param.seed) + (p.param.broadcast ? "_broadcast" : "");
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
});

}  // namespace
}  // namespace formsim::eval
