// Where formsim's run-time modules are looked for: beside the running binary, in the build tree
// and in an install, and the build's real video module is found from a test binary.
#include "core/helper_module.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace formsim {
namespace {

namespace fs = std::filesystem;

TEST(HelperModule, CandidatesAreTheBuildTreeThenTheInstall) {
  const fs::path exe = fs::read_symlink("/proc/self/exe");  // BUILD/tests/core/core_test
  const auto c = helper_module_candidates("libx.so", "lib/formsim");
  ASSERT_GE(c.size(), 2u);
  const fs::path build = exe.parent_path().parent_path().parent_path();
  EXPECT_EQ(c[0], build / "lib/formsim/libx.so");
  EXPECT_EQ(c[1], build / "tests/lib/formsim/libx.so");  // what P/bin/../lib/formsim is here
  for (const auto& p : c) EXPECT_EQ(p.filename(), "libx.so");
}

TEST(HelperModule, FindsTheVideoModuleAndSaysWhereItLookedForAMissingOne) {
  std::vector<fs::path> searched;
  const auto found = find_helper_module("libformsim_videoio.so", "lib/formsim", &searched);
  ASSERT_TRUE(found.has_value());
  EXPECT_TRUE(fs::is_regular_file(*found));
  EXPECT_EQ(*found, searched.front());

  const auto missing = find_helper_module("libno_such_module.so", "lib/formsim", &searched);
  EXPECT_FALSE(missing.has_value());
  EXPECT_FALSE(searched.empty());
  EXPECT_TRUE(std::all_of(searched.begin(), searched.end(), [](const fs::path& p) {
    return p.filename() == "libno_such_module.so";
  }));
}

}  // namespace
}  // namespace formsim
