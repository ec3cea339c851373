#pragma once
// The colour marker every robot carries encodes its id as a hue. The renderer paints it and the
// blob detector looks for it, so both take the colour from here.
#include "core/math.h"

namespace formsim::model {

// Hue in degrees [0, 360). Consecutive ids (which follow each other in the chain) are 90 degrees
// apart; reds (the Pioneer's body colour) are avoided.
double marker_hue_deg(int robot_id);

// Fully saturated linear RGB albedo for the marker of robot_id.
Vec3 marker_albedo(int robot_id);

}  // namespace formsim::model
