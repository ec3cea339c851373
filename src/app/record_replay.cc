#include "app/record_replay.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/load_world.h"
#include "control/fredslund_mataric.h"
#include "core/sha256.h"
#include "eval/trial_params.h"
#include "io/yaml_schema.h"
#include "plugin/plugin_set.h"
#include "record/replay.h"

namespace formsim::app {

namespace {

constexpr int kExitDiffer = 1;
constexpr int kExitBadInput = 2;

std::string file_sha256(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error("cannot read '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  return sha256_hex(ss.str());
}

}  // namespace

eval::ControlTap recording_tap(record::RecordingWriter& writer) {
  eval::ControlTap tap;
  tap.robot_added = [&writer](int id, double t_s, const RobotGeometry& geometry) {
    writer.add_robot({id, t_s, geometry});
  };
  tap.tick = [&writer](double t_s, const std::vector<eval::RobotControl>& robots) {
    record::Tick tick;
    tick.t_s = t_s;
    for (const auto& r : robots)
      tick.robots.push_back({r.external, *r.observation, *r.command, *r.telemetry});
    writer.add_tick(tick);
  };
  return tap;
}

record::RecordingHeader recording_header(const std::string& world_file,
                                         const std::vector<std::string>& overrides,
                                         std::uint64_t seed) {
  record::RecordingHeader h;
  h.world_path = std::filesystem::absolute(world_file).lexically_normal().string();
  h.world_sha256 = file_sha256(world_file);
  h.overrides = overrides;
  h.seed = seed;
  return h;
}

CLI::App* add_replay_command(CLI::App& app, ReplayArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "replay",
      "Feed a recording's observations (formsim run --record) to controllers again, open loop, "
      "and compare their Commands and Telemetry bit for bit with the recorded ones: exit 0 when "
      "all are the same, 1 when some differ (the first differences are listed), 2 on bad input. "
      "See docs/record-format.md.");
  cmd->add_option("recording", args.recording, "A recording written by formsim run --record")
      ->required();
  cmd->add_option("--world", args.world,
                  "The world file to build the controllers from (default: the recorded one, "
                  "which must be unchanged)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", args.sets,
                  "Override a scalar of the world after the recorded overrides: dotted.key=value "
                  "(repeatable), e.g. to replay other controller parameters")
      ->allow_extra_args(false);
  add_controller_flag(cmd, args.plugins);
  cmd->add_flag("--no-limits", args.no_limits,
                "Lift the input limits, as formsim run --no-limits (for a recording of such a run)");
  cmd->add_flag("--quiet,-q", args.quiet, "Print nothing but errors and differences");
  return cmd;
}

int replay_command(const ReplayArgs& a) {
  record::Recording rec;
  try {
    rec = record::read_recording(a.recording);
  } catch (const InputError& e) {
    std::cerr << io::yaml::escape(e.what()) << '\n';
    return kExitBadInput;
  }
  const std::string world_file = a.world.empty() ? rec.header.world_path : a.world;
  if (a.world.empty()) {
    std::string now;
    try {
      now = file_sha256(world_file);
    } catch (const Error& e) {
      std::cerr << "formsim: error: the recorded world: " << io::yaml::escape(e.what())
                << " (pass --world)\n";
      return kExitBadInput;
    }
    if (now != rec.header.world_sha256) {
      std::cerr << "formsim: error: the world file '" << io::yaml::escape(world_file)
                << "' has changed since the recording (sha256 " << now << ", recorded "
                << rec.header.world_sha256 << "); pass --world to replay against it anyway\n";
      return kExitBadInput;
    }
  }
  std::vector<std::string> sets = rec.header.overrides;
  try {
    const auto more = plugin_overrides(a.plugins);
    sets.insert(sets.end(), more.begin(), more.end());
  } catch (const batch::ArgError& e) {
    std::cerr << "formsim: error: " << io::yaml::escape(e.what()) << '\n';
    return kExitBadInput;
  }
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  const auto loaded = load_world_and_plugins(
      world_file, sets, a.no_limits ? io::InputLimits::none() : io::InputLimits{});
  if (!loaded) return kExitBadInput;
  const model::World* const world = &loaded->world;
  const plugin::PluginSet& plugins = loaded->plugins;
  const control::ControllerParams params = eval::controller_params_for(*world);
  const record::ControllerFactory make = [&](int id, double t_s) {
    std::unique_ptr<Controller> c = plugins.make_controller(id);
    if (!c)
      c = std::make_unique<control::FredslundMataric>(params, id, world->formation.initial, t_s);
    return c;
  };
  record::ReplayResult r;
  try {
    r = record::replay(rec, make);
  } catch (const std::exception& e) {
    std::cerr << "formsim: error: " << e.what() << '\n';
    return kExitDiffer;
  }
  for (const record::Difference& d : r.first)
    std::printf("t %.17g s, robot %d: %s: recorded %s, replayed %s\n", d.t_s, d.robot_id,
                d.field.c_str(), d.recorded.c_str(), d.replayed.c_str());
  const std::uint64_t compared = r.steps - r.external_steps;
  if (!a.quiet || !r.same())
    std::fprintf(stderr,
                 "formsim replay: %llu ticks, %llu robot steps compared (%llu with external "
                 "commands not): %s; %llu Commands and %llu Telemetry differ\n",
                 static_cast<unsigned long long>(rec.ticks),
                 static_cast<unsigned long long>(compared),
                 static_cast<unsigned long long>(r.external_steps),
                 r.same() ? "the same, bit for bit" : "DIFFERENT",
                 static_cast<unsigned long long>(r.command_differences),
                 static_cast<unsigned long long>(r.telemetry_differences));
  return r.same() ? 0 : kExitDiffer;
}

}  // namespace formsim::app
