// `formsim run --record` and `formsim replay`, as a user runs them: a recording replays to the
// same bits (exit 0); other parameters or another controller differ (exit 1, the differences
// listed); a damaged recording, a changed world file or a bad target is bad input (exit 2).
#include <gtest/gtest.h>

#include "shell.h"

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using formsim::testing::scratch;
using formsim::testing::sh;
using formsim::testing::ShellResult;
using formsim::testing::slurp;

const std::string kBin = FORMSIM_BINARY;
const std::string kSource = FORMSIM_SOURCE_DIR;

// A copy of worlds/follow-n2.yaml (its robot model path made absolute), so that a test may
// change it after recording.
fs::path world_copy(const fs::path& dir) {
  std::string text = slurp(kSource + "/worlds/follow-n2.yaml");
  const std::string rel = "../models/";
  for (std::size_t at; (at = text.find(rel)) != std::string::npos;)
    text.replace(at, rel.size(), kSource + "/models/");
  const fs::path p = dir / "world.yaml";
  std::ofstream(p) << text;
  return p;
}

ShellResult record(const fs::path& dir, const fs::path& world) {
  return sh(kBin + " run " + world.string() + " -q --set duration.max_sim_s=4 --out " +
            (dir / "out").string() + " --record " + (dir / "rec.fsrec").string());
}

TEST(RecordReplay, ARecordingReplaysToTheSameBits) {
  const fs::path d = scratch("rr_same");
  ASSERT_EQ(record(d, world_copy(d)).status, 0);
  const ShellResult r = sh(kBin + " replay " + (d / "rec.fsrec").string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("40 ticks, 80 robot steps compared"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the same, bit for bit"), std::string::npos) << r.output;
  // Recording changes no output of the run.
  const fs::path plain = d / "plain";
  ASSERT_EQ(sh(kBin + " run " + (d / "world.yaml").string() +
               " -q --set duration.max_sim_s=4 --out " + plain.string())
                .status,
            0);
  for (const char* f : {"trajectory.csv", "formation.csv", "perception.csv"})
    EXPECT_TRUE(slurp(d / "out" / f) == slurp(plain / f)) << f;
}

TEST(RecordReplay, OtherParametersOrControllersDiffer) {
  const fs::path d = scratch("rr_differ");
  ASSERT_EQ(record(d, world_copy(d)).status, 0);
  const std::string rec = (d / "rec.fsrec").string();
  const ShellResult p = sh(kBin + " replay " + rec + " --set formation.d_desired_m=1.2");
  EXPECT_EQ(p.status, 1) << p.output;
  EXPECT_NE(p.output.find("robot 2: command."), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("DIFFERENT"), std::string::npos) << p.output;
  // A C-ABI plugin (Python controllers go through the same flag; the plugin keeps this test free
  // of the Python runtime, which the sanitizer build cannot host).
  const ShellResult c = sh(kBin + " replay " + rec + " --controller 2=plugin:" + TEST_PLUGIN);
  EXPECT_EQ(c.status, 1) << c.output;
  EXPECT_NE(c.output.find("robot 2: command."), std::string::npos) << c.output;
}

TEST(RecordReplay, BadInputExitsWithTwo) {
  const fs::path d = scratch("rr_bad");
  const fs::path world = world_copy(d);
  ASSERT_EQ(record(d, world).status, 0);
  const std::string rec = (d / "rec.fsrec").string();
  // Truncated.
  const std::string bytes = slurp(rec);
  std::ofstream(d / "cut.fsrec", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  ShellResult r = sh(kBin + " replay " + (d / "cut.fsrec").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cut.fsrec: error: "), std::string::npos) << r.output;
  // Not a recording.
  r = sh(kBin + " replay " + world.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a formsim recording"), std::string::npos) << r.output;
  // The world file changed since: refused, unless --world names it.
  std::ofstream(world, std::ios::app) << "# changed\n";
  r = sh(kBin + " replay " + rec);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("has changed since the recording"), std::string::npos) << r.output;
  r = sh(kBin + " replay " + rec + " --world " + world.string());
  EXPECT_EQ(r.status, 0) << r.output;
  // A directory as the recording's target, before any simulation.
  r = sh(kBin + " run " + world.string() + " -q --out " + (d / "o2").string() + " --record " +
         d.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot write the recording to"), std::string::npos) << r.output;
}

// A run past an input limit (a world file over 16 MiB, here a long comment) with --no-limits
// replays with --no-limits too; without it the replay is refused as the run would be.
TEST(RecordReplay, NoLimitsReplaysARunThatLiftedThem) {
  const fs::path d = scratch("rr_limits");
  const fs::path world = world_copy(d);
  std::ofstream(world, std::ios::app) << "# " << std::string(17u << 20, 'x') << "\n";
  ASSERT_EQ(sh(kBin + " run " + world.string() + " -q --no-limits --set duration.max_sim_s=2 " +
               "--out " + (d / "out").string() + " --record " + (d / "rec.fsrec").string())
                .status,
            0);
  const std::string rec = (d / "rec.fsrec").string();
  ShellResult r = sh(kBin + " replay " + rec);
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--no-limits"), std::string::npos) << r.output;
  r = sh(kBin + " replay " + rec + " --no-limits");
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
