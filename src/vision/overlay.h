#pragma once
// Drawing for videos and debugging: blob boxes, labels, and tiling images into one frame.
#include <string>

#include "core/blob.h"
#include "core/image.h"
#include "core/math.h"

namespace formsim::vision {

// Box and centre cross of `blob`, in colour rgb (0..255).
void draw_blob(ImageRgba& image, const Blob& blob, const Vec3& rgb);
void draw_label(ImageRgba& image, int x_px, int y_px, const std::string& text, const Vec3& rgb);
// A filled circle (e.g. a robot's spot in an overhead frame).
void draw_circle(ImageRgba& image, const Vec2& center_px, double radius_px, const Vec3& rgb,
                 bool filled);
// Copies src into dst with its top-left corner at (x, y), scaled to w x h (nearest neighbour
// for upscales so that camera pixels stay visible).
void blit_scaled(const ImageRgba& src, ImageRgba& dst, int x_px, int y_px, int w_px, int h_px);

}  // namespace formsim::vision
