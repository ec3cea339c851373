#include "io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/diagnostics.h"

namespace formsim::io {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("formsim_io_atomic_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const fs::path p = dir_ / "summary.json";
  write_file_atomic(p, "first\n");
  EXPECT_EQ(read(p), "first\n");
  const std::string big(1 << 20, 'x');
  write_file_atomic(p, big);
  EXPECT_EQ(read(p), big);
  write_file_atomic(dir_ / "empty.txt", "");
  EXPECT_EQ(read(dir_ / "empty.txt"), "");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++entries;
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
  EXPECT_EQ(entries, 2);
}

TEST_F(AtomicFile, MissingDirectoryThrowsWithThePath) {
  const fs::path p = dir_ / "no" / "such" / "dir" / "out.csv";
  try {
    write_file_atomic(p, "x");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write '" + p.string() + "': No such file or directory");
  }
}

TEST_F(AtomicFile, UnwritableDirectoryThrowsWithThePath) {
  if (::geteuid() == 0) {
    // root ignores directory permissions; a path below a regular file fails for everyone.
    const fs::path file = dir_ / "plain";
    write_file_atomic(file, "x");
    const fs::path p = file / "out.csv";
    try {
      write_file_atomic(p, "x");
      FAIL() << "no exception";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), "cannot write '" + p.string() + "': Not a directory");
    }
    return;
  }
  const fs::path ro = dir_ / "readonly";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path p = ro / "out.csv";
  try {
    write_file_atomic(p, "x");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + p.string() + "': Permission denied");
  }
  EXPECT_FALSE(fs::exists(p));
}

TEST_F(AtomicFile, TargetIsADirectory) {
  const fs::path p = dir_ / "taken";
  fs::create_directories(p / "child");
  EXPECT_THROW(write_file_atomic(p, "x"), Error);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(AtomicFile, StaleTemporariesOfDeadPidsAreRemoved) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = std::to_string(child), me = std::to_string(::getpid());
  const std::vector<std::string> stale = {"a.csv.tmp." + dead, "v.tmp." + dead + ".mp4"};
  const std::vector<std::string> kept = {"b.csv.tmp." + me, "c.csv.tmp.1",  // pid 1 lives
                                         "d.tmp.x", ".tmp." + dead, "e.csv.tmp." + dead + "x"};
  for (const auto& n : stale) std::ofstream(dir_ / n);
  for (const auto& n : kept) std::ofstream(dir_ / n);
  fs::create_directories(dir_ / ("f.tmp." + dead));  // not a regular file
  EXPECT_EQ(remove_stale_temp_files(dir_), 2);
  for (const auto& n : stale) EXPECT_FALSE(fs::exists(dir_ / n)) << n;
  for (const auto& n : kept) EXPECT_TRUE(fs::exists(dir_ / n)) << n;
  EXPECT_TRUE(fs::is_directory(dir_ / ("f.tmp." + dead)));
  EXPECT_EQ(remove_stale_temp_files(dir_ / "missing"), 0);
}

TEST_F(AtomicFile, PrepareOutputDirCreatesOrRefuses) {
  prepare_output_dir(dir_ / "new" / "deeper");
  EXPECT_TRUE(fs::is_directory(dir_ / "new" / "deeper"));
  EXPECT_TRUE(fs::is_empty(dir_ / "new" / "deeper"));  // the probe file is gone
  std::ofstream(dir_ / "file") << "x";
  auto message = [](const fs::path& p) {
    try {
      prepare_output_dir(p);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(dir_ / "file"), "cannot use '" + (dir_ / "file").string() +
                                        "' as the output directory: Not a directory");
  EXPECT_EQ(message(""), "cannot use '' as the output directory: the path is empty");
  EXPECT_NE(message("/proc").find("cannot create files there"), std::string::npos);
  EXPECT_NE(message(dir_ / std::string(300, 'n')).find("File name too long"), std::string::npos);
}

// Written piece by piece: the old file stays until commit(), then the new one is whole; a writer
// given up leaves the old file and no temporary.
TEST_F(AtomicFile, StreamedWriterReplacesOnlyOnCommit) {
  const fs::path p = dir_ / "rec.bin";
  write_file_atomic(p, "old");
  {
    AtomicFileWriter w(p);
    w.append("new ");
    w.append("bytes");
    EXPECT_EQ(read(p), "old");
    w.commit();
    EXPECT_THROW(w.append("more"), Error);
  }
  EXPECT_EQ(read(p), "new bytes");
  {
    AtomicFileWriter w(p);
    w.append("lost");
  }
  EXPECT_EQ(read(p), "new bytes");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace formsim::io
