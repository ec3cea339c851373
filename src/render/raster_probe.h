#pragma once
// What the GL implementation (llvmpipe on the CI machines) can rasterise, for the roofline
// report (benchmarks/roofline.cc): the floor under the renderer's camera views.
namespace formsim::render {

class GlContext;

struct RasterLimits {
  double mtri_per_s = 0.0;  // tiny (~2 px) flat-shaded triangles, one draw call, into 512 x 512
  double mpix_per_s = 0.0;  // full-target flat-shaded quads, depth test on, no blending
};

// Runs on the context current on this thread (GlContext::create makes it current). Medians of a
// few rounds, each ended by glFinish (wall clock: llvmpipe rasterises on its own threads).
RasterLimits measure_raster_limits(GlContext& gl);

}  // namespace formsim::render
