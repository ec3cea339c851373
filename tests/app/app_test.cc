// The formsim command line, run as a user would: exit codes, error format, outputs, and the MP4
// checked with ffprobe.
#include <gtest/gtest.h>

#include "shell.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using formsim::testing::scratch;
using formsim::testing::sh;
using formsim::testing::ShellResult;
using formsim::testing::slurp;

const std::string kBin = FORMSIM_BINARY;
const std::string kSrc = FORMSIM_SOURCE_DIR;

TEST(App, HelpDocumentsEveryFlag) {
  const ShellResult r = sh(kBin + " run --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag :
       {"--out", "--seed", "--set", "--video", "--egl", "--perception", "--report"})
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag;
  EXPECT_EQ(sh(kBin + " --help").status, 0);
}

TEST(App, BadWorldFailsWithLocatedErrorsAndWritesNothing) {
  const fs::path d = scratch("bad");
  std::ofstream(d / "bad.yaml") << "name: bad\n"
                                   "robot_model: "
                                << kSrc
                                << "/models/pioneer2dx/pioneer2dx.yaml\n"
                                   "robots: {ids: [1, 2]}\n"
                                   "camera: {width: 4, hfv_deg: 50}\n";
  const ShellResult r =
      sh(kBin + " run " + (d / "bad.yaml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(": error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hfv_deg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(App, BadOverrideIsAnError) {
  const fs::path d = scratch("badset");
  const ShellResult r = sh(kBin + " run " + kSrc + "/worlds/demo-diamond-n4.yaml --out " +
                           (d / "out").string() + " --set camera.widht=3");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("widht"), std::string::npos) << r.output;
}

TEST(App, SeedOutsideSixtyFourBitsIsAnError) {
  const fs::path d = scratch("badseed");
  for (const char* seed : {"-1", "18446744073709551616", "3x", "1.5", "+2"}) {
    const ShellResult r = sh(kBin + " run " + kSrc + "/worlds/demo-diamond-n4.yaml --out " +
                             (d / "out").string() + " --seed " + seed);
    EXPECT_EQ(r.status, 2) << seed << ": " << r.output;
    EXPECT_NE(r.output.find("the seed must be a whole number"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "out")) << seed;
  }
}

TEST(App, SetTakesOneValueSoTheWorldMayFollow) {
  const fs::path d = scratch("setfirst");
  const ShellResult r = sh(kBin + " run --set duration.max_sim_s=1 " + kSrc +
                           "/worlds/demo-diamond-n4.yaml --out " + (d / "out").string() + " -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(slurp(d / "out" / "summary.json").find("\"control_ticks\": 10"), std::string::npos);
}

TEST(App, RunWritesContractOutputsAndVideo) {
  const fs::path d = scratch("run");
  const fs::path video = d / "v.mp4";
  const ShellResult r =
      sh(kBin + " run " + kSrc + "/worlds/demo-diamond-n4.yaml --out " + (d / "out").string() +
         " --seed 3 --set duration.max_sim_s=4 --video " + video.string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string traj = slurp(d / "out" / "trajectory.csv");
  EXPECT_EQ(traj.rfind("t,id,x,y,yaw,pan,role,friend,alive\n", 0), 0u);
  const std::string form = slurp(d / "out" / "formation.csv");
  EXPECT_EQ(form.rfind("t,conductor_travel_m,formation,n_alive,in_formation", 0), 0u);
  const std::string summary = slurp(d / "out" / "summary.json");
  for (const char* key :
       {"\"world\"", "\"seed\"", "\"sim_seconds\"", "\"wall_seconds\"", "\"ft2_m\"",
        "\"pct_in_formation_after_ft2\"", "\"success\"", "\"time_to_form_s\"", "\"times_lost\"",
        "\"longest_out_spell_s\"", "\"robot_errors\"", "\"contacts\"", "\"events\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  const std::string perception = slurp(d / "out" / "perception.csv");
  EXPECT_EQ(perception.rfind("t,id,friend,seen_vision,seen_oracle,", 0), 0u);
  EXPECT_NE(summary.find("\"detection\""), std::string::npos);
  EXPECT_NE(summary.find("\"perception\": \"vision\""), std::string::npos);
  // 4 s at 10 Hz: 40 control ticks, one trajectory row per robot per tick, one video frame each.
  std::size_t lines = 0;
  for (char c : traj) lines += c == '\n';
  EXPECT_EQ(lines, 1u + 4u * 40u);
  const ShellResult probe =
      sh("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
         "stream=codec_name,width,height,nb_read_frames -of csv=p=0 " +
         video.string());
  ASSERT_EQ(probe.status, 0) << probe.output;
  EXPECT_EQ(probe.output, "h264,640,480,40\n");
  for (const auto& e : fs::directory_iterator(d))  // no temporary files left behind
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
}

TEST(App, PerceptionFlagPicksTheOracle) {
  const fs::path d = scratch("oracle");
  const ShellResult r =
      sh(kBin + " run " + kSrc + "/worlds/follow-n2.yaml --out " + (d / "out").string() +
         " --perception oracle -q --set duration.max_sim_s=3");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(slurp(d / "out" / "summary.json").find("\"perception\": \"oracle\""),
            std::string::npos);
  EXPECT_EQ(sh(kBin + " run " + kSrc + "/worlds/follow-n2.yaml --out " + (d / "x").string() +
               " --perception stage")
                .status,
            2);
}

}  // namespace
