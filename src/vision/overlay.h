#pragma once
// Drawing for videos and debugging: blob boxes, labels, lines, trails, polygons, captions, a
// scale bar, and tiling images into one frame. Points are in pixels of the image drawn on; an
// opacity blends over what is there (1: paint over).
#include <string>
#include <vector>

#include "core/blob.h"
#include "core/image.h"
#include "core/math.h"

namespace formsim::vision {

// Box and centre cross of `blob`, in colour rgb (0..255).
void draw_blob(ImageRgba& image, const Blob& blob, const Vec3& rgb);
// Text with its baseline's left end at (x, y); scale 1 is OpenCV's simplex font at 0.4.
void draw_label(ImageRgba& image, int x_px, int y_px, const std::string& text, const Vec3& rgb,
                double scale = 1.0);
// A filled circle (e.g. a robot's spot in an overhead frame).
void draw_circle(ImageRgba& image, const Vec2& center_px, double radius_px, const Vec3& rgb,
                 bool filled);
// A straight line, thickness_px wide, at opacity alpha in [0, 1].
void draw_line(ImageRgba& image, const Vec2& a_px, const Vec2& b_px, const Vec3& rgb, double alpha,
               int thickness_px);
// A path of past positions, oldest first, that fades in from transparent at the oldest to
// opaque at the newest.
void draw_trail(ImageRgba& image, const std::vector<Vec2>& points_px, const Vec3& rgb,
                int thickness_px);
// An opaque arrow from `from` to `to`, its head at `to`.
void draw_arrow(ImageRgba& image, const Vec2& from_px, const Vec2& to_px, const Vec3& rgb,
                int thickness_px);
// A closed polygon: an opaque outline, filled at opacity fill_alpha (0: no fill).
void draw_polygon(ImageRgba& image, const std::vector<Vec2>& points_px, const Vec3& rgb,
                  double fill_alpha);
// An X of half-size half_px centred at p (a true position beside a detection).
void draw_x(ImageRgba& image, const Vec2& p_px, double half_px, const Vec3& rgb);
// The outline of the rectangle [x, x + w) x [y, y + h), thickness_px wide, inside it.
void draw_frame(ImageRgba& image, int x_px, int y_px, int w_px, int h_px, const Vec3& rgb,
                int thickness_px);
// Text on a dark band, so that it reads over any background; the band's top-left corner is at
// (x, y). Returns the band's height in pixels.
int draw_caption(ImageRgba& image, int x_px, int y_px, const std::string& text, const Vec3& rgb,
                 double scale = 1.0);
// A white bar length_px long with its label above it, its left end at (x, y).
void draw_scale_bar(ImageRgba& image, int x_px, int y_px, int length_px, const std::string& label,
                    double scale = 1.0);
// Copies src into dst with its top-left corner at (x, y), scaled to w x h (nearest neighbour
// for upscales so that camera pixels stay visible).
void blit_scaled(const ImageRgba& src, ImageRgba& dst, int x_px, int y_px, int w_px, int h_px);

}  // namespace formsim::vision
