#pragma once
// A robot's controller in a plugin: formsim::Controller over the C ABI of formsim/plugin.h.
// Each step converts the Observation into scratch buffers kept between ticks (no allocation per
// tick once they have grown), calls the plugin, and checks what it wrote before trusting it.
#include <memory>
#include <string>
#include <vector>

#include "formsim/controller.h"
#include "formsim/plugin.h"
#include "plugin/plugin_instance.h"
#include "plugin/plugin_library.h"

namespace formsim::plugin {

class PluginController final : public formsim::Controller {
 public:
  // Calls the plugin's create(); throws formsim::Error "controller plugin PATH (robot ID): ..."
  // when it returns NULL.
  // `label` names it in errors and crash reports; empty: "controller plugin PATH (robot ID)".
  PluginController(std::shared_ptr<const PluginLibrary> library, int robot_id,
                   const PluginParams& params, std::string label = {});
  const std::string& label() const { return instance_.label(); }

  // Throws formsim::Error (same prefix) when the plugin returns non-zero or writes a command
  // that cannot be valid (a formation name without its NUL, a speed that is not finite).
  Command step(const Observation& obs, Telemetry& telemetry) override;
  // The plugin's formsim_controller_initial_telemetry(), when it exports one.
  Telemetry initial_telemetry() const override;

 private:
  PluginInstance instance_;
  // Scratch for the C observation, reused every tick.
  std::vector<formsim_blob> blobs_;
  std::vector<std::int32_t> heartbeat_ids_;
  std::vector<std::int32_t> conductor_ids_;
  std::vector<const char*> conductor_formations_;
};

}  // namespace formsim::plugin
