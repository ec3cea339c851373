#pragma once
// A shared library with formsim's plugin C ABI (formsim/plugin.h), loaded with dlopen. Opening
// checks everything the trial will need before it starts: the file, the ABI version and every
// function of the kinds asked for. Held by shared_ptr: each adapter keeps its library loaded.
#include <filesystem>
#include <memory>
#include <string>

#include "formsim/plugin.h"

namespace formsim::plugin {

// What a library must provide.
struct PluginKinds {
  bool controller = false;
  bool detector = false;
};

// RTLD_GLOBAL: the library's symbols become visible to libraries loaded later. The Python bridge
// needs it: it embeds libpython, whose symbols Python's extension modules expect to find.
enum class SymbolScope { local, global };

// The C functions of one library (null for a kind that was not asked for).
struct ControllerApi {
  decltype(&formsim_controller_create) create = nullptr;
  decltype(&formsim_controller_step) step = nullptr;
  decltype(&formsim_controller_destroy) destroy = nullptr;
  decltype(&formsim_controller_initial_telemetry) initial_telemetry = nullptr;  // optional
};
struct DetectorApi {
  decltype(&formsim_detector_create) create = nullptr;
  decltype(&formsim_detector_detect) detect = nullptr;
  decltype(&formsim_detector_destroy) destroy = nullptr;
};

class PluginLibrary {
 public:
  // Throws formsim::Error with one line saying what is wrong: no such file, not a regular file,
  // dlopen's own message, the ABI version found and expected, or the first missing function.
  static std::shared_ptr<const PluginLibrary> open(const std::filesystem::path& path,
                                                   PluginKinds kinds,
                                                   SymbolScope scope = SymbolScope::local);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const ControllerApi& controller() const { return controller_; }
  const DetectorApi& detector() const { return detector_; }

 private:
  PluginLibrary(std::filesystem::path path, void* handle);

  std::filesystem::path path_;
  void* handle_ = nullptr;
  ControllerApi controller_;
  DetectorApi detector_;
};

}  // namespace formsim::plugin
