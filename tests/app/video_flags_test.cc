// The trial video's flags, run as a user would: --video-layout and --video-size give real MP4s
// of the expected size with one frame per control tick (checked with ffprobe), the same bytes on
// a rerun, and leave every other output as it is; bad values are bad input.
#include <gtest/gtest.h>

#include "shell.h"

#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;
using formsim::testing::scratch;
using formsim::testing::sh;
using formsim::testing::ShellResult;
using formsim::testing::slurp;

const std::string kBin = FORMSIM_BINARY;
const std::string kWorld = std::string(FORMSIM_SOURCE_DIR) + "/worlds/demo-diamond-n4.yaml";

// 3 s at 10 Hz: 30 control ticks, one frame each.
ShellResult run(const fs::path& out, const std::string& flags) {
  return sh(kBin + " run " + kWorld + " --out " + out.string() +
            " -q --seed 2 --set duration.max_sim_s=3 " + flags);
}

std::string probe(const fs::path& video) {
  return sh("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
            "stream=codec_name,width,height,nb_read_frames -of csv=p=0 " +
            video.string())
      .output;
}

void expect_video(const std::string& name, const std::string& flags, const std::string& expected) {
  const fs::path d = scratch(name);
  const ShellResult r = run(d / "out", "--video " + (d / "v.mp4").string() + " " + flags);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(probe(d / "v.mp4"), expected) << flags;
}

TEST(VideoFlags, DefaultIsBothPanes) { expect_video("vboth", "", "h264,640,480,30\n"); }
TEST(VideoFlags, OverheadOnly) {
  expect_video("vover", "--video-layout overhead", "h264,480,480,30\n");
}
TEST(VideoFlags, TilesOnly) { expect_video("vtiles", "--video-layout tiles", "h264,160,480,30\n"); }

// 1080p, twice: the same bytes (the encoder's settings and the drawing are deterministic).
TEST(VideoFlags, FullHdIsReproducible) {
  const fs::path d = scratch("v1080");
  for (const char* v : {"a.mp4", "b.mp4"}) {
    const ShellResult r =
        run(d / (std::string("out-") + v), "--video-size 1080p --video " + (d / v).string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  EXPECT_EQ(probe(d / "a.mp4"), "h264,1920,1080,30\n");
  const std::string a = slurp(d / "a.mp4"), b = slurp(d / "b.mp4");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "two runs wrote different MP4s";
}

// The video observes the trial: the run's outputs are the bytes of a run without one.
TEST(VideoFlags, VideoChangesNoOtherOutput) {
  const fs::path d = scratch("vsame");
  ASSERT_EQ(run(d / "with", "--video-layout both --video " + (d / "v.mp4").string()).status, 0);
  ASSERT_EQ(run(d / "without", "").status, 0);
  for (const char* f :
       {"trajectory.csv", "formation.csv", "links.csv", "perception.csv", "world.json"})
    EXPECT_TRUE(slurp(d / "with" / f) == slurp(d / "without" / f)) << f;
}

TEST(VideoFlags, BadValuesAreBadInput) {
  const fs::path d = scratch("vbad");
  const std::string v = " --video " + (d / "v.mp4").string();
  for (const auto& [flags, says] : std::vector<std::pair<std::string, std::string>>{
           {"--video-layout side" + v, "--video-layout"},
           {"--video-layout" + v, "--video-layout"},
           {"--video-size 4k" + v, "--video-size"},
           {"--video-layout tiles", "--video"},
           {"--video-size 1080p", "--video"}}) {
    const ShellResult r = run(d / "out", flags);
    EXPECT_EQ(r.status, 2) << flags << ": " << r.output;
    EXPECT_NE(r.output.find(says), std::string::npos) << flags << ": " << r.output;
    EXPECT_FALSE(fs::exists(d / "v.mp4")) << flags;
    EXPECT_FALSE(fs::exists(d / "out")) << flags;
  }
}

}  // namespace
