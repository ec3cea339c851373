#pragma once
// A robot's marker detector: finds the requested marker colours in a delivered camera frame.
// The built-in OpenCV blob detector and a plugin (plugin.h) are each one of these. The trial
// calls a robot's detector once per delivered frame with the ids its controller asked for.
#include <optional>
#include <vector>

#include "formsim/blob.h"
#include "formsim/image_view.h"

namespace formsim {

// A marker to look for: the robot id it belongs to and its hue (degrees, 0-360, HSV). A two-band
// marker (appearance.marker.bands: 2) shows hue_deg on its upper half and lower_hue_deg on its
// lower half; the pair, not either hue, is the id.
struct ColorTarget {
  int id = 0;
  double hue_deg = 0.0;
  std::optional<double> lower_hue_deg = std::nullopt;  // set for a two-band marker only
};

class Detector {
 public:
  virtual ~Detector() = default;
  // Appends to `out` at most one blob per target (Blob::color_id = the target's id). The image
  // is valid for the call only. An exception fails the trial with its message.
  virtual void detect(const ImageView& image, const std::vector<ColorTarget>& targets,
                      std::vector<Blob>& out) = 0;
};

}  // namespace formsim
