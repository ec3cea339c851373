#include "plugin/plugin_set.h"

#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <tuple>

#include "core/helper_module.h"
#include "formsim/plugin.h"
#include "plugin/plugin_controller.h"
#include "plugin/plugin_detector.h"

namespace formsim::plugin {
namespace fs = std::filesystem;

std::optional<fs::path> python_bridge_path(std::vector<fs::path>* searched) {
  if (const char* env = std::getenv("FORMSIM_PYTHON_BRIDGE"); env && *env) {
    const fs::path c(env);  // set: the only place looked at
    if (searched) *searched = {c};
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
    return std::nullopt;
  }
  return find_helper_module("libformsim_python_bridge.so", "python/formsim", searched);
}

namespace {

std::string searched_text(const std::vector<fs::path>& searched) {
  if (searched.empty()) return "found no place to look: /proc/self/exe is unreadable";
  std::string s = std::getenv("FORMSIM_PYTHON_BRIDGE") ? "FORMSIM_PYTHON_BRIDGE=" : "searched ";
  for (std::size_t i = 0; i < searched.size(); ++i) s += (i ? ", " : "") + searched[i].string();
  return s;
}

// One library to open: the kinds it must provide, and every ref that needs it.
struct Wanted {
  PluginKinds kinds;
  std::vector<const model::PluginRef*> refs;
};

}  // namespace

PluginSet PluginSet::load(const model::World& world, Diagnostics& diags) {
  PluginSet set;
  std::map<std::pair<fs::path, SymbolScope>, Wanted> wanted;
  std::map<const model::PluginRef*, fs::path> library_of;

  std::optional<fs::path> bridge;
  std::vector<fs::path> searched;
  bool bridge_looked = false;
  auto want = [&](const model::PluginRef& ref, bool controller) {
    fs::path lib = ref.path;
    SymbolScope scope = SymbolScope::local;
    // formsim_color_target (plugin ABI 1) holds one hue: a two-band marker cannot be asked for.
    if (!controller && world.appearance.marker.bands == 2) {
      diags.error(ref.where,
                  "a detector plugin gets one hue per marker (plugin ABI " +
                      std::to_string(FORMSIM_PLUGIN_ABI_VERSION) +
                      "), so it cannot look for two-band markers ('appearance.marker.bands: 2')");
      return false;
    }
    if (ref.kind == model::PluginRef::Kind::python) {
      if (!controller) {
        diags.error(ref.where, "a detector cannot be a Python file (give a shared library)");
        return false;
      }
      if (!bridge_looked) bridge = python_bridge_path(&searched);
      bridge_looked = true;
      if (!bridge) {
        diags.error(ref.where,
                    "python controllers need the Python bridge (" + searched_text(searched) + ")");
        return false;
      }
      lib = *bridge;
      scope = SymbolScope::global;
    }
    Wanted& w = wanted[{lib, scope}];
    (controller ? w.kinds.controller : w.kinds.detector) = true;
    w.refs.push_back(&ref);
    library_of[&ref] = lib;
    return true;
  };
  for (const auto& [id, ref] : world.controller_plugins) want(ref, true);
  for (const auto& [id, ref] : world.detector_plugins) want(ref, false);

  std::map<std::pair<fs::path, SymbolScope>, std::shared_ptr<const PluginLibrary>> open;
  for (const auto& [key, w] : wanted) {
    try {
      open[key] = PluginLibrary::open(key.first, w.kinds, key.second);
    } catch (const std::runtime_error& e) {
      for (const model::PluginRef* ref : w.refs) diags.error(ref->where, e.what());
    }
  }

  auto add = [&](std::map<int, Entry>& out, int id, const model::PluginRef& ref) {
    const auto lib = library_of.find(&ref);
    if (lib == library_of.end()) return;
    const SymbolScope scope =
        ref.kind == model::PluginRef::Kind::python ? SymbolScope::global : SymbolScope::local;
    const auto it = open.find({lib->second, scope});
    if (it == open.end()) return;
    Entry e{it->second, {}, {}};
    if (ref.kind == model::PluginRef::Kind::python) {
      // The bridge learns which file to run from its first parameter.
      e.params.emplace_back("file", ref.path.string());
      e.label = "python controller " + ref.path.string() + " (robot " + std::to_string(id) + ")";
    }
    e.params.insert(e.params.end(), ref.params.begin(), ref.params.end());
    out.emplace(id, std::move(e));
  };
  for (const auto& [id, ref] : world.controller_plugins) add(set.controllers_, id, ref);
  for (const auto& [id, ref] : world.detector_plugins) add(set.detectors_, id, ref);
  return set;
}

std::unique_ptr<formsim::Controller> PluginSet::make_controller(int id) const {
  const auto it = controllers_.find(id);
  if (it == controllers_.end()) return nullptr;
  const Entry& e = it->second;
  return std::make_unique<PluginController>(e.library, id, e.params, e.label);
}

std::unique_ptr<formsim::Detector> PluginSet::make_detector(int id) const {
  const auto it = detectors_.find(id);
  if (it == detectors_.end()) return nullptr;
  const Entry& e = it->second;
  return std::make_unique<PluginDetector>(e.library, id, e.params, e.label);
}

}  // namespace formsim::plugin
