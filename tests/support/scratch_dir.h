#pragma once
// Scratch directories for tests, unique to the test process: test runs of several checkouts (or
// several ctest runs) on one machine must not share a fixed path under /tmp, where one run's
// clean-up would delete another's outputs mid-run. Everything lies under
// $TMPDIR/formsim_tests_<pid>/, removed when the process exits unless FORMSIM_KEEP_TEST_DIRS is
// set (to look at a failed test's outputs).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace formsim::testing {

// This process's root of scratch directories.
inline const std::filesystem::path& scratch_root() {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("formsim_tests_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ec;
      if (!std::getenv("FORMSIM_KEEP_TEST_DIRS")) std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

// An empty directory of its own (removed and re-made): scratch_root()/name.
inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path d = scratch_root() / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace formsim::testing
