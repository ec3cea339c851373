#include "plugin/plugin_library.h"

#include <dlfcn.h>

#include <system_error>

#include "formsim/error.h"

namespace formsim::plugin {
namespace {

// The symbol's address, or null (dlerror cleared first: a symbol may legitimately be null).
void* find_symbol(void* handle, const char* name) {
  dlerror();
  return dlsym(handle, name);
}

template <class F>
void bind(void* handle, const std::filesystem::path& path, const char* name, F& out) {
  void* sym = find_symbol(handle, name);
  if (!sym) throw Error("plugin " + path.string() + " does not export " + name + "()");
  out = reinterpret_cast<F>(sym);
}

}  // namespace

PluginLibrary::PluginLibrary(std::filesystem::path path, void* handle)
    : path_(std::move(path)), handle_(handle) {}

PluginLibrary::~PluginLibrary() {
  if (handle_) dlclose(handle_);
}

std::shared_ptr<const PluginLibrary> PluginLibrary::open(const std::filesystem::path& path,
                                                         PluginKinds kinds, SymbolScope scope) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw Error("plugin " + path.string() + ": no such file");
  if (!std::filesystem::is_regular_file(status))
    throw Error("plugin " + path.string() + ": not a regular file");

  // A path without a slash would make dlopen search the library path instead of opening it.
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  const int flags = RTLD_NOW | (scope == SymbolScope::global ? RTLD_GLOBAL : RTLD_LOCAL);
  void* handle = dlopen(abs.c_str(), flags);
  if (!handle) {
    const char* why = dlerror();
    throw Error("plugin " + path.string() + ": cannot load: " + (why ? why : "unknown error"));
  }
  // Owned from here: a throw below closes the library again.
  std::shared_ptr<PluginLibrary> lib(new PluginLibrary(abs, handle));

  decltype(&formsim_plugin_abi_version) version = nullptr;
  bind(handle, path, "formsim_plugin_abi_version", version);
  const std::uint32_t found = version();
  if (found != FORMSIM_PLUGIN_ABI_VERSION)
    throw Error("plugin " + path.string() + " was built for plugin ABI version " +
                std::to_string(found) + ", this formsim has version " +
                std::to_string(FORMSIM_PLUGIN_ABI_VERSION) +
                " (rebuild it against formsim/plugin.h)");

  if (kinds.controller) {
    bind(handle, path, "formsim_controller_create", lib->controller_.create);
    bind(handle, path, "formsim_controller_step", lib->controller_.step);
    bind(handle, path, "formsim_controller_destroy", lib->controller_.destroy);
    lib->controller_.initial_telemetry =
        reinterpret_cast<decltype(&formsim_controller_initial_telemetry)>(
            find_symbol(handle, "formsim_controller_initial_telemetry"));
  }
  if (kinds.detector) {
    bind(handle, path, "formsim_detector_create", lib->detector_.create);
    bind(handle, path, "formsim_detector_detect", lib->detector_.detect);
    bind(handle, path, "formsim_detector_destroy", lib->detector_.destroy);
  }
  return lib;
}

}  // namespace formsim::plugin
