#include "app/load_world.h"

#include <iostream>
#include <utility>

#include "core/diagnostics.h"
#include "io/world_loader.h"

namespace formsim::app {

std::optional<LoadedWorld> load_world_and_plugins(const std::filesystem::path& file,
                                                  const std::vector<std::string>& overrides,
                                                  const io::InputLimits& limits) {
  Diagnostics diags;
  std::optional<model::World> world = io::load_world(file, overrides, diags, limits);
  if (!world) {
    std::cerr << diags.format_all();
    return std::nullopt;
  }
  plugin::PluginSet plugins = plugin::PluginSet::load(*world, diags);
  if (!diags.ok()) {
    std::cerr << diags.format_all();
    return std::nullopt;
  }
  return LoadedWorld{std::move(*world), std::move(plugins)};
}

}  // namespace formsim::app
