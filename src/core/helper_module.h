#pragma once
// Libraries of formsim's own that it opens at run time (the Python bridge, the video module), so
// that a process that does not need them never maps them or what they link. Looked for beside
// the running binary and beside libformsim.so when that is what runs (Python, a user's program):
//   build tree: BUILD/src/app/formsim, BUILD/tests/x/..., BUILD/src/api/libformsim.so
//               -> BUILD/<build_subdir>/<file>
//   installed:  P/bin/formsim -> P/lib/formsim/<file>;  P/lib/libformsim.so -> P/lib/formsim/<file>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace formsim {

// Every place looked at, in order (empty when /proc/self/exe is unreadable).
std::vector<std::filesystem::path> helper_module_candidates(
    const std::string& file, const std::filesystem::path& build_subdir);

// The first candidate that is a regular file; `searched`, when given, gets the candidates.
std::optional<std::filesystem::path> find_helper_module(
    const std::string& file, const std::filesystem::path& build_subdir,
    std::vector<std::filesystem::path>* searched = nullptr);

}  // namespace formsim
