#pragma once
// When a plugin crashes (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT inside its code), `formsim run`
// still leaves a failed summary.json saying which plugin and which signal, so that the run and a
// battery's report say why. Installed only when plugins are loaded: formsim's own crashes keep
// their core dumps.
#include <cstdint>
#include <filesystem>
#include <string>

namespace formsim::app {

// From now on, a fatal signal writes `out_dir`/summary.json (atomically: a temporary renamed
// onto it) with success false and a failure_reason naming the plugin call in progress
// (plugin::active_plugin_call) and the signal, prints that reason on stderr and exits with 1.
// Everything but the reason is formatted here, so that the handler only copies bytes.
void install_plugin_crash_handler(const std::filesystem::path& out_dir, const std::string& world,
                                  std::uint64_t seed);

// Once the run has written its own summary.json: a fatal signal after this (exit handlers, a
// sanitizer's exit-time check) reports on stderr and exits 1 but leaves that summary as it is.
void keep_written_summary();

// The summary.json text it writes for `reason` (for the tests and the handler's template).
std::string crash_summary_json(const std::string& world, std::uint64_t seed,
                               const std::string& reason);

}  // namespace formsim::app
