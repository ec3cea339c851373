#pragma once
// The first step of `formsim run` and `formsim replay`: the world file with its overrides, then
// every plugin it names, loaded and checked, so that either kind of problem is bad input (exit
// 2) reported as file:line:col before anything runs.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/input_limits.h"
#include "model/world.h"
#include "plugin/plugin_set.h"

namespace formsim::app {

struct LoadedWorld {
  model::World world;
  plugin::PluginSet plugins;
};

// The world and its plugins; nullopt when either is bad input, every problem then printed to
// stderr (all of them in one pass).
std::optional<LoadedWorld> load_world_and_plugins(const std::filesystem::path& file,
                                                  const std::vector<std::string>& overrides,
                                                  const io::InputLimits& limits = {});

}  // namespace formsim::app
