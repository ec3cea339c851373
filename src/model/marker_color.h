#pragma once
// The colour marker every robot carries encodes its id as a hue. The renderer paints it and the
// blob detector looks for it, so both take the colour from here.
#include "core/math.h"
#include "model/world.h"

namespace formsim::model {

// Hue in degrees [0, 360). Consecutive ids (which follow each other in the chain) are 90 degrees
// apart; reds (the Pioneer's body colour) are avoided.
double marker_hue_deg(int robot_id);

// Fully saturated linear RGB albedo for the marker of robot_id.
Vec3 marker_albedo(int robot_id);

// The hue the blob detector looks for: appearance.hues_deg when set, else the palette above.
double marker_hue_deg(const MarkerAppearance& appearance, int robot_id);

// Linear RGB albedo the renderer paints: the nominal hue shifted by hue_offset_deg, with the
// appearance's saturation and value.
Vec3 marker_albedo(const MarkerAppearance& appearance, int robot_id);

// HSV (hue in degrees, s and v in [0, 1]) to RGB in [0, 1].
Vec3 hsv_to_rgb(double hue_deg, double saturation, double value);

}  // namespace formsim::model
