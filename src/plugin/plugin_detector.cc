#include "plugin/plugin_detector.h"

#include <algorithm>

#include "formsim/error.h"
#include "plugin/active_call.h"
#include "plugin/c_params.h"

namespace formsim::plugin {

PluginDetector::PluginDetector(std::shared_ptr<const PluginLibrary> library, int robot_id,
                               const PluginParams& params, std::string label)
    : library_(std::move(library)), robot_id_(robot_id), label_(std::move(label)) {
  if (label_.empty())
    label_ = "detector plugin " + library_->path().string() + " (robot " +
             std::to_string(robot_id) + ")";
  const ActiveCall call(label_.c_str());
  const std::vector<formsim_param> c = c_params(params);
  instance_ = library_->detector().create(robot_id, c.data(), static_cast<std::int32_t>(c.size()),
                                          error_, sizeof error_);
  if (!instance_)
    fail(plugin_message(error_, sizeof error_, "formsim_detector_create returned NULL"));
}

PluginDetector::~PluginDetector() {
  if (!instance_) return;
  const ActiveCall call(label_.c_str());
  library_->detector().destroy(instance_);
}

void PluginDetector::fail(const std::string& message) const {
  throw Error(label_ + ": " + message);
}

void PluginDetector::detect(const ImageView& image, const std::vector<ColorTarget>& targets,
                            std::vector<Blob>& out) {
  const formsim_image_view view{image.rgba, image.width_px, image.height_px, image.stride_bytes};
  targets_.clear();
  for (const ColorTarget& t : targets) targets_.push_back({t.id, t.hue_deg});
  const auto capacity = static_cast<std::int32_t>(targets_.size());
  blobs_.resize(targets_.size());

  std::int32_t n = 0;
  error_[0] = '\0';
  std::int32_t rc = 0;
  {
    const ActiveCall call(label_.c_str());
    rc = library_->detector().detect(instance_, &view, targets_.data(), capacity, blobs_.data(),
                                     capacity, &n, error_, sizeof error_);
  }
  if (rc != 0)
    fail(plugin_message(error_, sizeof error_,
                        ("formsim_detector_detect returned " + std::to_string(rc)).c_str()));
  if (n < 0 || n > capacity)
    fail("formsim_detector_detect reported " + std::to_string(n) + " blobs, capacity " +
         std::to_string(capacity) + " (one per target at most)");
  for (std::int32_t i = 0; i < n; ++i) {
    const formsim_blob& b = blobs_[static_cast<std::size_t>(i)];
    const bool asked = std::any_of(targets.begin(), targets.end(),
                                   [&](const ColorTarget& t) { return t.id == b.color_id; });
    if (!asked)
      fail("formsim_detector_detect reported a blob of color_id " + std::to_string(b.color_id) +
           ", which is none of the targets");
    out.push_back(
        {b.color_id, b.cx_px, b.cy_px, b.area_px, b.left_px, b.top_px, b.right_px, b.bottom_px});
  }
}

}  // namespace formsim::plugin
