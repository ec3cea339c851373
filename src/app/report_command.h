#pragma once
// `formsim report DIR`: the HTML report and its figures, made by the Python package shipped in
// python/formsim_report (matplotlib), which CMake copies into the build tree. This side finds
// the script and runs it; the script tells a run, battery or sweep directory apart.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace formsim::app {

// The report script: $FORMSIM_REPORT_SCRIPT when set, else python/formsim-report.py in the build
// tree (two levels above the binary, build/src/app/formsim), else in share/formsim beside an
// installed binary. `searched` gets the places looked at.
std::optional<std::filesystem::path> find_report_script(
    const std::filesystem::path& exe, std::vector<std::filesystem::path>* searched);

// Runs `$FORMSIM_PYTHON SCRIPT DIR [--quiet]` (default /usr/bin/python3, the interpreter
// Debian's python3-matplotlib is for, else python3 on PATH) and returns its exit status:
// 0 written, 2 DIR is no run, battery or sweep directory, 1 any other failure (no python3, no
// matplotlib, unreadable outputs). `tool` prefixes the messages ("formsim report").
int make_report(const std::filesystem::path& dir, bool quiet, const std::string& tool);

// The end of `run --report`, `battery` and `sweep`: when `want` and the command succeeded
// (rc 0), makes the report of `dir`. A failed report is a warning: the command's exit status
// and its other outputs stay as they are.
int report_after(int rc, bool want, const std::filesystem::path& dir, bool quiet,
                 const std::string& tool);

}  // namespace formsim::app
