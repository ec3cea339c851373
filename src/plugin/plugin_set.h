#pragma once
// Every plugin a world names (`controller.robots` / `detector.robots`), loaded once per library
// and checked before the trial starts, so that a bad one is a located input error
// ("world.yaml:12:7: error: ...", exit 2) rather than a failed trial. Its make_controller and
// make_detector are eval::TrialConfig's factories.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "formsim/controller.h"
#include "formsim/detector.h"
#include "model/world.h"
#include "plugin/plugin_library.h"

namespace formsim::plugin {

// The Python bridge (a controller plugin that runs a Python class), found as
// $FORMSIM_PYTHON_BRIDGE when set, else next to the running binary: in the build tree
// (build/src/app/formsim -> build/python/formsim/) or installed (P/bin -> P/lib/formsim/).
// nullopt when none is there; `searched` then lists where it looked.
std::optional<std::filesystem::path> python_bridge_path(
    std::vector<std::filesystem::path>* searched = nullptr);

class PluginSet {
 public:
  PluginSet() = default;  // no plugins: every robot runs the built-in controller and detector
  // Loads every plugin of `world`; each problem goes into `diags` at the PluginRef's `where`.
  static PluginSet load(const model::World& world, Diagnostics& diags);

  bool empty() const { return controllers_.empty() && detectors_.empty(); }
  // A new instance for robot `id` (create() runs now and throws formsim::Error if it fails), or
  // nullptr when the world gives that robot no plugin.
  std::unique_ptr<formsim::Controller> make_controller(int id) const;
  std::unique_ptr<formsim::Detector> make_detector(int id) const;

 private:
  struct Entry {
    std::shared_ptr<const PluginLibrary> library;
    PluginParams params;
    std::string label;  // empty: the adapter's default
  };
  std::map<int, Entry> controllers_;
  std::map<int, Entry> detectors_;
};

}  // namespace formsim::plugin
