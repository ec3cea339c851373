#pragma once
// Offscreen rendering of the scene: one view per robot camera and an overhead view. OpenGL and
// EGL never appear in this header; GlContext hides the platform (Mesa surfaceless on CPU
// machines, the EGL device platform on NVIDIA servers).
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "model/world.h"

namespace formsim::render {

enum class EglPlatform {
  automatic,    // FORMSIM_EGL_PLATFORM env var if set, else device when an NVIDIA device exists, else surfaceless
  surfaceless,  // EGL_PLATFORM_SURFACELESS_MESA
  device,       // EGL_PLATFORM_DEVICE_EXT
};

struct GlInfo {
  std::string platform;  // "surfaceless" or "device"
  std::string vendor;
  std::string renderer;
  std::string version;
};

// One EGL display + GL 3.3+ core context, current on the creating thread.
class GlContext {
 public:
  static std::unique_ptr<GlContext> create(EglPlatform platform);  // throws formsim::Error
  ~GlContext();
  const GlInfo& info() const;

 private:
  GlContext();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What moves between frames.
struct RobotDrawState {
  int id = 0;
  Isometry3 X_W_B = Isometry3::Identity();
  double pan_rad = 0.0;
  bool visible = true;
};

struct SceneState {
  std::vector<RobotDrawState> robots;
};

// A pinhole camera: C frame as in sim::PhysicsWorld::X_W_C (x forward, y left, z up).
struct CameraView {
  Isometry3 X_W_C = Isometry3::Identity();
  double hfov_rad = deg_to_rad(48.8);
  int width_px = 160;
  int height_px = 120;
  double near_m = 0.05;
  double far_m = 30.0;
};

// Pixel coordinates of a point in C under CameraView's projection (x right, y down, origin at the
// top-left corner of the top-left pixel, so pixel centres sit at +0.5). The renderer uses exactly
// this model; tests and the vision code rely on it.
struct Intrinsics {
  double fx_px, fy_px, cx_px, cy_px;
  static Intrinsics from_view(const CameraView& v);
};
Vec2 project_C(const Intrinsics& k, const Vec3& p_C);

class Renderer {
 public:
  // Uploads the floor, obstacles and the robot mesh of `world`. The context must be current.
  Renderer(GlContext& ctx, const model::World& world);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders every view in one batch and reads each back into out[i] (resized as needed).
  void render_cameras(const SceneState& scene, const std::vector<CameraView>& views,
                      std::vector<ImageRgba>& out);
  void render_camera(const SceneState& scene, const CameraView& view, ImageRgba& out);

  // Orthographic top-down view centred at center_W covering width_m horizontally.
  void render_overhead(const SceneState& scene, const Vec2& center_W, double width_m, int width_px,
                       int height_px, ImageRgba& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim::render
