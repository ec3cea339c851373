#pragma once
// Offscreen rendering of the scene: one view per robot camera and an overhead view. OpenGL and
// EGL never appear in this header; GlContext hides the platform (Mesa surfaceless on CPU
// machines, the EGL device platform on NVIDIA servers).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/math.h"
#include "core/pinhole.h"
#include "model/world.h"

namespace formsim::render {

// automatic: the FORMSIM_EGL_PLATFORM env var (surfaceless | device | auto) if set; else the
// device platform when an EGL device other than Mesa's software one exists (falling back to
// surfaceless if it fails); else surfaceless. The device platform tries NVIDIA devices first,
// then other GPUs, then Mesa's software device; FORMSIM_EGL_DEVICE=N picks device N.
enum class EglPlatform {
  automatic,
  surfaceless,  // EGL_PLATFORM_SURFACELESS_MESA
  device,       // EGL_PLATFORM_DEVICE_EXT
};

struct GlInfo {
  std::string platform;  // "surfaceless" or "device"
  std::string vendor;
  std::string renderer;
  std::string version;
  int version_major = 0;  // GL_MAJOR_VERSION / GL_MINOR_VERSION of the context
  int version_minor = 0;
};

// One EGL display + GL 3.3+ core context, current on the creating thread.
class GlContext {
 public:
  static std::unique_ptr<GlContext> create(EglPlatform platform);  // throws formsim::Error
  ~GlContext();
  const GlInfo& info() const;
  // Makes the context current on the calling thread (create() already did on its thread).
  void make_current();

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

// A pinhole camera: C frame as model::X_W_C places it (x forward, y left, z up). The renderer's
// input for robot cameras (camera_view() below), the video's overhead view and tests; unset
// members take the world's camera defaults.
struct CameraView {
  Isometry3 X_W_C = Isometry3::Identity();
  double hfov_rad = model::CameraSpec{}.hfov_rad;
  int width_px = model::CameraSpec{}.width_px;
  int height_px = model::CameraSpec{}.height_px;
  double near_m = model::CameraSpec{}.near_m;
  double far_m = model::CameraSpec{}.far_m;
  std::optional<Intrinsics> intrinsics;  // overrides hfov_rad (focal lengths, principal point)
};

// The pixel model of a view (core/pinhole.h): the intrinsics when set, else square pixels centred
// from hfov_rad. The renderer uses exactly this model; tests and the vision code rely on it.
using formsim::Intrinsics;
using formsim::project_C;
Intrinsics intrinsics_of(const CameraView& v);

// A robot camera's view as the world describes it: size, clip distances and intrinsics
// (camera.intrinsics(): hfov, or the fx/fy/principal-point overrides), seen from X_W_C.
CameraView camera_view(const model::CameraSpec& camera, const Isometry3& X_W_C);

// How images are made; the defaults are what the simulation uses.
struct RendererOptions {
  // Output encoding. false (default): the shaded linear radiance, clamped to [0, 1], is written
  // as is, so a marker's hue in the image is the hue of its albedo under white light (what the
  // blob detector keys on). true: encoded with the sRGB transfer curve (nicer for people, but
  // the curve moves the hues of the marker colours by up to ~8 degrees).
  bool srgb_output = false;
  Vec3 sky_color{0.60, 0.64, 0.70};  // linear; background where no geometry is (low saturation)
  // Floor checker of squares floor_checker_m wide whose albedo is scaled by 1 +- contrast:
  // low enough not to disturb colour-blob detection, enough to see motion in videos.
  double floor_checker_m = 1.0;
  double floor_checker_contrast = 0.04;
  // Shadow maps for directional lights with shadows = true (at most kMaxShadowedLights of them;
  // the rest light without shadows). Off: no light casts shadows.
  // Each map covers the shadow casters (obstacles and visible robots) with texels of
  // shadow_texel_m, coarsened by powers of two when they would not fit shadow_map_px.
  bool shadows = true;
  int shadow_map_px = 1024;
  double shadow_texel_m = 0.01;
};

// Lighting (linear RGB, Blinn-Phong, white specular): albedo * ambient colour * intensity, plus
// per directional light colour * intensity * (albedo max(n.l, 0) + highlight), shadowed when
// RendererOptions::shadows and the light's shadows are on, plus per point light the same with
// colour * intensity / (1 + (d / falloff_m)^2) at distance d (point lights cast no shadows).
class Renderer {
 public:
  static constexpr int kMaxDirectionalLights = 8;
  static constexpr int kMaxShadowedLights = 4;
  static constexpr int kMaxPointLights = static_cast<int>(model::kMaxPointLights);  // 8

  // Makes ctx current on the calling thread and uploads the floor, obstacles and the robot mesh
  // of `world` to it; every later call must run on a thread where ctx is current. The world's
  // values are taken as the loader validated them; only the shaders' capacity is checked here:
  // throws formsim::Error when a shader fails to build or the world has more than
  // kMaxDirectionalLights directional or kMaxPointLights point lights.
  Renderer(GlContext& ctx, const model::World& world);
  Renderer(GlContext& ctx, const model::World& world, const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders every view in one batch and reads each back into out[i] (resized as needed).
  // Robots in `scene` are drawn with world.robot.visual: parts with PartRole::ptz turned by
  // pan_rad about the vertical through camera_mount_B_m; PartRole::marker parts painted
  // model::marker_albedo(world.appearance.marker, id), scaled by appearance.marker.scale about
  // world.robot.marker_center_B_m, with its specular/shininess when set; robots with
  // visible = false are skipped. Every view honours CameraView::intrinsics (projection and
  // culling). Images are byte-identical whether a view is rendered alone or in a batch, and
  // from run to run.
  void render_cameras(const SceneState& scene, const std::vector<CameraView>& views,
                      std::vector<ImageRgba>& out);
  void render_camera(const SceneState& scene, const CameraView& view, ImageRgba& out);

  // Orthographic top-down view centred at center_W covering width_m horizontally: image x along
  // world +x, image y along world -y (north up); see render/projection.h project_overhead.
  void render_overhead(const SceneState& scene, const Vec2& center_W, double width_m, int width_px,
                       int height_px, ImageRgba& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim::render
