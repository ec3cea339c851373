#include "plugin/plugin_detector.h"

#include <algorithm>

#include "formsim/error.h"
#include "plugin/active_call.h"
#include "plugin/c_params.h"

namespace formsim::plugin {

PluginDetector::PluginDetector(std::shared_ptr<const PluginLibrary> library, int robot_id,
                               const PluginParams& params, std::string label)
    : instance_(library, "detector", library->detector().create, library->detector().destroy,
                robot_id, params, std::move(label)) {}

void PluginDetector::detect(const ImageView& image, const std::vector<ColorTarget>& targets,
                            std::vector<Blob>& out) {
  const formsim_image_view view{image.rgba, image.width_px, image.height_px, image.stride_bytes};
  targets_.clear();
  for (const ColorTarget& t : targets) targets_.push_back({t.id, t.hue_deg});
  const auto capacity = static_cast<std::int32_t>(targets_.size());
  blobs_.resize(targets_.size());

  std::int32_t n = 0;
  std::int32_t rc = 0;
  {
    const ActiveCall call(instance_.label().c_str());
    rc = instance_.library().detector().detect(
        instance_.get(), &view, targets_.data(), capacity, blobs_.data(), capacity, &n,
        instance_.error_buffer(), PluginInstance::kErrorSize);
  }
  if (rc != 0)
    instance_.fail_with_message("formsim_detector_detect returned " + std::to_string(rc));
  if (n < 0 || n > capacity)
    instance_.fail("formsim_detector_detect reported " + std::to_string(n) + " blobs, capacity " +
                   std::to_string(capacity) + " (one per target at most)");
  for (std::int32_t i = 0; i < n; ++i) {
    const formsim_blob& b = blobs_[static_cast<std::size_t>(i)];
    const bool asked = std::any_of(targets.begin(), targets.end(),
                                   [&](const ColorTarget& t) { return t.id == b.color_id; });
    if (!asked)
      instance_.fail("formsim_detector_detect reported a blob of color_id " +
                     std::to_string(b.color_id) + ", which is none of the targets");
    out.push_back(
        {b.color_id, b.cx_px, b.cy_px, b.area_px, b.left_px, b.top_px, b.right_px, b.bottom_px});
  }
}

}  // namespace formsim::plugin
