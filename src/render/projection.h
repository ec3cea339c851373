#pragma once
// The camera and overhead projections as matrices, written from the pixel contract in
// renderer.h (Intrinsics / project_C) so that what GL rasterises lands exactly where project_C
// says. The matrices produce GL clip coordinates whose NDC y grows with the image row: the
// renderer draws images "upside down" for GL so that glReadPixels' first row is the picture's
// top row and no row flip is needed on readback.
#include "core/math.h"
#include "render/renderer.h"

namespace formsim::render {

// clip = P * [p_C; 1] for a point p_C in the camera frame C (x forward, y left, z up).
// NDC x = 2u/w - 1 and NDC y = 2v/h - 1 with (u, v) = project_C(k, p_C); NDC z is -1 at
// near_m and +1 at far_m (depth along C's x).
Mat4 camera_clip_from_C(const Intrinsics& k, int width_px, int height_px, double near_m,
                        double far_m);

// clip = P * [p_W; 1] for the overhead view of render_overhead: orthographic, looking down -z,
// image x along world +x, image y along world -y, covering width_m horizontally and
// width_m * height_px / width_px vertically around center_W; depth covers z in [-1, 50] m.
Mat4 overhead_clip_from_W(const Vec2& center_W, double width_m, int width_px, int height_px);

// Pixel coordinates (same conventions as project_C) of a world point in that overhead view.
Vec2 project_overhead(const Vec2& center_W, double width_m, int width_px, int height_px,
                      const Vec3& p_W);

}  // namespace formsim::render
