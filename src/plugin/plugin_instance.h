#pragma once
// What a controller and a detector plugin have in common: one instance a plugin's create() made
// for a robot, destroyed with this object; the library kept loaded while it lives; the label
// that names it in errors and crash reports; the buffer the plugin writes its messages into.
#include <cstddef>
#include <memory>
#include <string>

#include "formsim/controller.h"
#include "formsim/plugin.h"
#include "plugin/plugin_library.h"

namespace formsim::plugin {

class PluginInstance {
 public:
  // The controller's and the detector's create() and destroy() have these same signatures.
  using Create = decltype(&formsim_controller_create);
  using Destroy = decltype(&formsim_controller_destroy);

  // Calls create() (under an ActiveCall); throws formsim::Error "LABEL: ..." when it returns
  // NULL. `kind` is "controller" or "detector"; an empty `label` becomes
  // "KIND plugin PATH (robot ID)".
  PluginInstance(std::shared_ptr<const PluginLibrary> library, const char* kind, Create create,
                 Destroy destroy, int robot_id, const PluginParams& params, std::string label);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  void* get() const { return instance_; }
  const PluginLibrary& library() const { return *library_; }
  int robot_id() const { return robot_id_; }
  const std::string& label() const { return label_; }
  // The buffer a call's `error` argument points to, cleared for the next call.
  char* error_buffer() {
    error_[0] = '\0';
    return error_;
  }
  static constexpr std::size_t kErrorSize = 512;
  // Throws formsim::Error "LABEL: message".
  [[noreturn]] void fail(const std::string& message) const;
  // After a call returned non-zero: its message, or `fallback` when it wrote none.
  [[noreturn]] void fail_with_message(const std::string& fallback);

 private:
  std::shared_ptr<const PluginLibrary> library_;
  Destroy destroy_;
  int robot_id_ = 0;
  std::string label_;
  void* instance_ = nullptr;
  char error_[kErrorSize] = {};
};

}  // namespace formsim::plugin
