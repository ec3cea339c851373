#pragma once
// The colour marker every robot carries encodes its id as a hue, or with two bands as an ordered
// pair of hues (upper half, lower half). The renderer paints it and the blob detector looks for
// it, so both take the colours from here.
#include "core/math.h"
#include "formsim/detector.h"
#include "model/world.h"

namespace formsim::model {

// The built-in one-band palette: hue in degrees [0, 360). Ten hues, so ids repeat every ten;
// consecutive ids (which follow each other in the chain) are 90 degrees apart; reds (the
// Pioneer's body colour) are avoided.
double marker_hue_deg(int robot_id);

// Fully saturated linear RGB albedo for the marker of robot_id (built-in one-band palette).
Vec3 marker_albedo(int robot_id);

// How many ids have markers of their own under `appearance` before they repeat: the palette's
// size with one band; with two, n (n - 1) ordered pairs of distinct hues of an n-hue palette
// (the built-in two-band palette has 11 hues, so 110 ids).
int marker_code_count(const MarkerAppearance& appearance);

// What the detector looks for as robot_id: its nominal hue, or its upper and lower hue. Id k's
// code is the palette's k-th hue, or k-th pair (k = id - 1 with the built-in palettes, id with
// hues_deg), modulo marker_code_count; consecutive ids differ in both bands.
ColorTarget marker_target(const MarkerAppearance& appearance, int robot_id);

// Linear RGB albedo the renderer paints on the marker, or on its upper band: the nominal hue
// shifted by hue_offset_deg, with the appearance's saturation and value.
Vec3 marker_albedo(const MarkerAppearance& appearance, int robot_id);

// The same for the lower band (with one band, the marker's one colour).
Vec3 marker_lower_albedo(const MarkerAppearance& appearance, int robot_id);

// HSV (hue in degrees, s and v in [0, 1]) to RGB in [0, 1].
Vec3 hsv_to_rgb(double hue_deg, double saturation, double value);

}  // namespace formsim::model
