#include "plugin/plugin_instance.h"

#include "formsim/error.h"
#include "plugin/active_call.h"
#include "plugin/c_params.h"

namespace formsim::plugin {

PluginInstance::PluginInstance(std::shared_ptr<const PluginLibrary> library, const char* kind,
                               Create create, Destroy destroy, int robot_id,
                               const PluginParams& params, std::string label)
    : library_(std::move(library)),
      destroy_(destroy),
      robot_id_(robot_id),
      label_(std::move(label)) {
  if (label_.empty())
    label_ = std::string(kind) + " plugin " + library_->path().string() + " (robot " +
             std::to_string(robot_id) + ")";
  const ActiveCall call(label_.c_str());
  const std::vector<formsim_param> c = c_params(params);
  instance_ = create(robot_id, c.data(), static_cast<std::int32_t>(c.size()), error_, kErrorSize);
  if (!instance_) fail_with_message(std::string("formsim_") + kind + "_create returned NULL");
}

PluginInstance::~PluginInstance() {
  if (!instance_) return;
  const ActiveCall call(label_.c_str());
  destroy_(instance_);
}

void PluginInstance::fail(const std::string& message) const {
  throw Error(label_ + ": " + message);
}

void PluginInstance::fail_with_message(const std::string& fallback) {
  fail(plugin_message(error_, kErrorSize, fallback.c_str()));
}

}  // namespace formsim::plugin
