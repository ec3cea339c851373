#pragma once
// A robot's marker detector in a plugin: formsim::Detector over the C ABI of formsim/plugin.h.
#include <memory>
#include <string>
#include <vector>

#include "formsim/controller.h"
#include "formsim/detector.h"
#include "formsim/plugin.h"
#include "plugin/plugin_instance.h"
#include "plugin/plugin_library.h"

namespace formsim::plugin {

class PluginDetector final : public formsim::Detector {
 public:
  // Calls the plugin's create(); throws formsim::Error "detector plugin PATH (robot ID): ..."
  // when it returns NULL.
  // `label` names it in errors and crash reports; empty: "detector plugin PATH (robot ID)".
  PluginDetector(std::shared_ptr<const PluginLibrary> library, int robot_id,
                 const PluginParams& params, std::string label = {});
  const std::string& label() const { return instance_.label(); }

  // Throws formsim::Error (same prefix) when the plugin returns non-zero, reports a blob count
  // outside 0..targets, or a blob of a colour it was not asked for.
  void detect(const ImageView& image, const std::vector<ColorTarget>& targets,
              std::vector<Blob>& out) override;

 private:
  PluginInstance instance_;
  std::vector<formsim_color_target> targets_;  // scratch, reused every frame
  std::vector<formsim_blob> blobs_;
};

}  // namespace formsim::plugin
