#pragma once
// `formsim run --record FILE` and `formsim replay FILE`: a trial's controller inputs and outputs
// recorded (record/recording.h), and replayed open loop against the same controllers or others
// (record/replay.h).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/plugin_flags.h"
#include "eval/control_tap.h"
#include "record/recording.h"

namespace formsim::app {

// Records what the trial's tap shows into `writer` (which must outlive the trial).
eval::ControlTap recording_tap(record::RecordingWriter& writer);

// The header of a recording of `world_file` with these overrides and seed. Throws formsim::Error
// when the world file cannot be read.
record::RecordingHeader recording_header(const std::string& world_file,
                                         const std::vector<std::string>& overrides,
                                         std::uint64_t seed);

struct ReplayArgs {
  std::string recording;
  std::string world;  // empty: the recorded world file, which must be unchanged
  std::vector<std::string> sets;
  PluginFlags plugins;  // --controller only
  bool no_limits = false;
  bool quiet = false;
};

// The `replay` subcommand's flags on `app`.
CLI::App* add_replay_command(CLI::App& app, ReplayArgs& args);

// Exit 0: every Command and Telemetry the same, bit for bit; 1: some differ (listed, as diff(1)
// does) or a controller failed; 2: bad input (a recording that cannot be read, a changed world).
int replay_command(const ReplayArgs& args);

}  // namespace formsim::app
