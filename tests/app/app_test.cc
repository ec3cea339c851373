// The formsim command line, run as a user would: exit codes, error format, outputs, and the MP4
// checked with ffprobe.
#include <gtest/gtest.h>

#include "shell.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
  for (const char* flag : {"--out", "--seed", "--set", "--video", "--video-layout", "--video-size",
                           "--egl", "--perception", "--report"})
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
  for (const char* key : {"\"world\"", "\"seed\"", "\"sim_seconds\"", "\"wall_seconds\"",
                          "\"ft2_m\"", "\"pct_in_formation_after_ft2\"", "\"success\"",
                          "\"time_to_form_s\"", "\"times_lost\"", "\"longest_out_spell_s\"",
                          "\"longest_spin\"", "\"robot_errors\"", "\"contacts\"", "\"events\""})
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
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

// A run without --video never maps OpenCV's videoio or imgcodecs (FFmpeg and the image codecs,
// most of a process's start-up); with --video it opens the video module. ld.so's own log of
// every object it loads (LD_DEBUG=files) is the witness, dlopen included.
TEST(App, TheVideoModuleAndTheImageCodecsLoadOnlyForAVideo) {
  const fs::path d = scratch("lazy_video");
  const auto loaded = [&](const std::string& tag, const std::string& flags) {
    const fs::path log = d / tag;
    const ShellResult r =
        sh("LD_DEBUG=files LD_DEBUG_OUTPUT=" + log.string() + " " + kBin + " run " + kSrc +
           "/worlds/follow-n2.yaml --out " + (d / (tag + "_out")).string() +
           " -q --set duration.max_sim_s=1 " + flags);
    EXPECT_EQ(r.status, 0) << r.output;
    std::string all;
    for (const auto& e : fs::directory_iterator(d))
      if (e.path().filename().string().rfind(tag + ".", 0) == 0) all += slurp(e.path());
    EXPECT_FALSE(all.empty()) << "no LD_DEBUG log for " << tag;
    return all;
  };
  const std::string plain = loaded("plain", "");
  EXPECT_NE(plain.find("libBulletDynamics"), std::string::npos);  // the log is a real one
  for (const char* lib :
       {"libopencv_videoio", "libopencv_imgcodecs", "libavcodec", "libformsim_videoio"})
    EXPECT_EQ(plain.find(lib), std::string::npos) << lib << " loaded without --video";
  const std::string with_video = loaded("video", "--video " + (d / "v.mp4").string());
  for (const char* lib : {"libformsim_videoio", "libopencv_videoio", "libavcodec"})
    EXPECT_NE(with_video.find(lib), std::string::npos) << lib << " not loaded for --video";
}

// A formsim binary without its video module beside it (copied elsewhere): a run without
// --video is unaffected, and --video fails that run with a message that says where it looked.
TEST(App, AMissingVideoModuleIsAClearErrorOnlyForVideos) {
  const fs::path d = scratch("no_module");
  const fs::path bin = d / "bin" / "formsim";
  fs::create_directories(bin.parent_path());
  fs::copy_file(kBin, bin);
  const std::string run = bin.string() + " run " + kSrc + "/worlds/follow-n2.yaml -q " +
                          "--set duration.max_sim_s=1 --out ";
  const ShellResult plain = sh(run + (d / "plain").string());
  EXPECT_EQ(plain.status, 0) << plain.output;
  const ShellResult video = sh(run + (d / "video").string() + " --video " + (d / "v.mp4").string());
  EXPECT_EQ(video.status, 1) << video.output;  // a failed run, not bad input
  EXPECT_NE(video.output.find("error: the video module libformsim_videoio.so is not installed"),
            std::string::npos)
      << video.output;
  EXPECT_NE(video.output.find((d / "lib/formsim/libformsim_videoio.so").string()),
            std::string::npos)
      << video.output;  // where an install would have it, beside bin/
  EXPECT_FALSE(fs::exists(d / "v.mp4"));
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

// follow-n2's world with `name_line` as its first line, written to dir/w.yaml.
fs::path small_world(const fs::path& dir, const std::string& name_line) {
  const fs::path p = dir / "w.yaml";
  std::ofstream(p) << name_line << "\n"
                   << "robot_model: " << kSrc << "/models/pioneer2dx/pioneer2dx.yaml\n"
                   << "duration: {max_sim_s: 2}\n"
                      "robots:\n"
                      "  list:\n"
                      "    - {id: 1, pose: {x: -4.0, y: 0.0, yaw_deg: 0}}\n"
                      "    - {id: 2, pose: {x: -5.5, y: 0.0, yaw_deg: 0}}\n"
                      "formation:\n"
                      "  initial: pair\n"
                      "  custom:\n"
                      "    - {name: pair, centred: false, right_camangles_deg: [0]}\n";
  return p;
}

// Bytes that are not UTF-8 used to pass the loader and throw while summary.json was written,
// after the whole trial; they are bad input, located.
TEST(App, InvalidUtf8InAStringIsALocatedBadInputError) {
  const fs::path d = scratch("utf8");
  const fs::path w = small_world(d, "name: caf\xe9");
  const ShellResult r = sh(kBin + " run " + w.string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("w.yaml:1:7: error: the value of 'name' has invalid UTF-8 at byte 4"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(App, QuotedNumberIsAnError) {
  const fs::path d = scratch("quoted");
  const ShellResult r = sh(kBin + " run " + small_world(d, "name: q").string() + " --out " +
                           (d / "out").string() + " --set 'duration.max_sim_s=\"7\"'");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("expected a number for 'duration.max_sim_s', got the string '7'"),
            std::string::npos)
      << r.output;
}

// An --out that cannot be an output directory is bad input (exit 2), found before the trial.
TEST(App, UnusableOutIsBadInput) {
  const fs::path d = scratch("badout");
  const fs::path w = small_world(d, "name: o");
  std::ofstream(d / "file") << "x";
  const std::string too_long = (d / std::string(300, 'a')).string();
  for (const std::string& out :
       std::vector<std::string>{(d / "file").string(), (d / "file" / "sub").string(), "/proc",
                                "/proc/formsim", "", too_long}) {
    const ShellResult r = sh(kBin + " run " + w.string() + " --out '" + out + "' -q");
    EXPECT_EQ(r.status, 2) << out << ": " << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << out << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  }
  EXPECT_EQ(slurp(d / "file"), "x");
}

TEST(App, VideoThatCannotBeWrittenIsBadInput) {
  const fs::path d = scratch("badvideo");
  const fs::path w = small_world(d, "name: v");
  fs::create_directories(d / "dir");
  for (const std::string& video : std::vector<std::string>{
           (d / "dir").string(), (d / "dir").string() + "/", "/proc/v.mp4", "/dev/null"}) {
    const ShellResult r =
        sh(kBin + " run " + w.string() + " --out " + (d / "out").string() + " -q --video " + video);
    EXPECT_EQ(r.status, 2) << video << ": " << r.output;
    EXPECT_NE(r.output.find("cannot write the video to"), std::string::npos) << r.output;
  }
  EXPECT_TRUE(fs::is_directory(d / "dir"));
}

// Past a file size limit the video is incomplete: no MP4 under its name, no temporary left, the
// summary says why and the command fails.
TEST(App, VideoPastAFileSizeLimitFailsTheRunAndLeavesNoFile) {
  const fs::path d = scratch("fsize");
  const fs::path w = small_world(d, "name: fsize");
  const fs::path video = d / "v" / "v.mp4";
  // sh's ulimit -f counts 512-byte blocks (dash) or KiB (bash): 16 KiB at most, enough for the
  // CSVs and the summary but not for 40 frames of 640x480 H.264 (about 35 KB).
  const ShellResult r =
      sh("ulimit -f 16; " + kBin + " run " + w.string() + " --out " + (d / "out").string() +
         " -q --set duration.max_sim_s=4 --video " + video.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("incomplete"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(video));
  for (const auto& e : fs::directory_iterator(d / "v")) ADD_FAILURE() << "left: " << e.path();
  const std::string summary = slurp(d / "out" / "summary.json");
  EXPECT_NE(summary.find("\"success\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find("incomplete"), std::string::npos) << summary;
}

// A run killed mid-write leaves "<file>.tmp.<pid>" behind; the next run into the directory
// removes those of dead processes and keeps those of live ones.
TEST(App, StaleTemporariesOfDeadRunsAreRemoved) {
  const fs::path d = scratch("stale");
  const fs::path out = d / "out";
  fs::create_directories(out);
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // now a pid of no process
  const std::string dead = std::to_string(child), live = std::to_string(::getpid());
  for (const std::string& name :
       std::vector<std::string>{"trajectory.csv.tmp." + dead, "v.tmp." + dead + ".mp4",
                                "summary.json.tmp." + live, "notes.tmp.x"})
    std::ofstream(out / name);
  const ShellResult r = sh(kBin + " run " + small_world(d, "name: s").string() + " --out " +
                           out.string() + " -q --set duration.max_sim_s=0.5");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(out / ("trajectory.csv.tmp." + dead)));
  EXPECT_FALSE(fs::exists(out / ("v.tmp." + dead + ".mp4")));
  EXPECT_TRUE(fs::exists(out / ("summary.json.tmp." + live)));
  EXPECT_TRUE(fs::exists(out / "notes.tmp.x"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

// A robot far outside the world is a blow-up: the trial stops at once and fails with the reason;
// the run still exits 0 with its outputs (a battery records the failure as a row).
TEST(App, RobotOutsideTheWorldBoundsFailsTheTrialAsABlowUp) {
  const fs::path d = scratch("bounds");
  const ShellResult r = sh(kBin + " run " + small_world(d, "name: far").string() + " --out " +
                           (d / "out").string() + " -q --set robots.list.0.pose.x=500");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string summary = slurp(d / "out" / "summary.json");
  EXPECT_NE(summary.find("\"failure_reason\": \"blow-up: robot 1 left the world bounds (x=500.00 "
                         "m, y="),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("m; bounds +-120.00 x +-106.00 m: the floor plus physics.world_bound_m) "
                         "at t=0.10 s\""),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"control_ticks\": 1,"), std::string::npos) << summary;
}

}  // namespace
