#include "video/video_writer.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/diagnostics.h"

namespace formsim::video {
namespace {

namespace fs = std::filesystem;

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return out;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
  ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

class Video : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("formsim_io_video_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The writer's temporary for <stem>.mp4 (io/atomic_file.h's naming).
  fs::path tmp(const std::string& stem) const {
    return dir_ / (stem + ".tmp." + std::to_string(::getpid()) + ".mp4");
  }
  fs::path dir_;
};

ImageRgba frame(int w, int h, int t) {
  ImageRgba img;
  img.resize(w, h);
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = img.row(y);
    for (int x = 0; x < w; ++x) {
      row[4 * x + 0] = static_cast<std::uint8_t>((x + 4 * t) & 0xff);
      row[4 * x + 1] = static_cast<std::uint8_t>(y & 0xff);
      row[4 * x + 2] = static_cast<std::uint8_t>(t * 8);
      row[4 * x + 3] = 255;
    }
  }
  return img;
}

TEST_F(Video, WritesH264Mp4ThatFfprobeReads) {
  const fs::path out = dir_ / "run.mp4";
  {
    VideoWriter v(out, 320, 240, 10.0);
    for (int t = 0; t < 30; ++t) v.write(frame(320, 240, t));
    EXPECT_EQ(v.frames_written(), 30);
    EXPECT_FALSE(fs::exists(out));  // still the temporary until close()
    EXPECT_TRUE(fs::exists(tmp("run")));
    v.close();
  }
  ASSERT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(tmp("run")));
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=codec_name,width,height,nb_read_frames -of csv=p=0 '" +
          out.string() + "'");
  EXPECT_EQ(probe, "h264,320,240,30");
}

TEST_F(Video, DestructorClosesAndRenames) {
  const fs::path out = dir_ / "auto.mp4";
  {
    VideoWriter v(out, 64, 48, 5.0);
    for (int t = 0; t < 3; ++t) v.write(frame(64, 48, t));
  }
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(tmp("auto")));
}

TEST_F(Video, WrongFrameSizeThrows) {
  VideoWriter v(dir_ / "size.mp4", 64, 48, 5.0);
  EXPECT_THROW(v.write(frame(32, 48, 0)), Error);
  EXPECT_EQ(v.frames_written(), 0);
}

// Past a file size limit the encoder's writes fail; OpenCV does not say so, so close() must
// notice the incomplete file, throw, and leave neither the target nor the temporary.
TEST_F(Video, FileSizeLimitFailsCloseAndLeavesNoFile) {
  const fs::path out = dir_ / "limited.mp4";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);  // as formsim does: EFBIG instead of death
    const rlimit lim{8192, 8192};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    int code = 3;
    try {
      VideoWriter v(out, 320, 240, 10.0);
      for (int t = 0; t < 30; ++t) v.write(frame(320, 240, 7 * t));
      v.close();
      code = 1;  // close() did not notice
    } catch (const Error&) {
      code = 0;
    }
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir_)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST_F(Video, UnopenableThrows) {
  EXPECT_THROW(VideoWriter(dir_ / "no" / "such" / "dir" / "x.mp4", 64, 48, 5.0), Error);
  EXPECT_THROW(VideoWriter(dir_ / "zero.mp4", 0, 48, 5.0), Error);
}

}  // namespace
}  // namespace formsim::video
