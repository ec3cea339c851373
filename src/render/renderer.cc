// OpenGL 3.3 core renderer (see renderer.h). What it does per frame, and why:
//  - All geometry lives in one static vertex/index buffer uploaded at construction
//    (scene_geometry.h); per frame only the robots' instance data (a model matrix and an albedo
//    override per robot and role, 80 bytes each, once for all robots and once per view for the
//    robots whose bounding sphere meets that view's frustum) is written with one
//    glBufferSubData. Culled robots are not submitted at all for that view.
//  - Each view costs at most five draws: one instanced draw each for the robots' body, ptz and
//    marker parts, mesh obstacles (not culled), then boxes, cylinders and the floor, nearest
//    first so that early depth tests spare hidden floor fragments. Back faces of closed geometry
//    are culled; nothing is re-uploaded (on llvmpipe a frame's cost is the triangles submitted).
//  - Lighting is per vertex (shaders/scene.vert): per-fragment Blinn-Phong took ~90 % of a
//    frame on llvmpipe. Point lights are the exception (per fragment, shaders/scene.frag: their
//    falloff varies across the floor's few large triangles). The shaders are compiled for the
//    world's number of directional, shadowed and point lights, so no dead loop runs and a world
//    without point lights runs exactly the shaders it ran before they existed.
//  - Images are drawn with NDC y growing with the image row (projection.h), so glReadPixels
//    returns the top row first and readback needs no flip; triangles seen from outside then
//    wind clockwise in GL's window coordinates, hence glFrontFace(GL_CW).
//  - Every view of a batch is rendered into its own single-sample RGBA8 + depth24 framebuffer at
//    the origin, with exactly the state of a view rendered alone, and read back with
//    RGBA/UNSIGNED_BYTE (a memcpy on llvmpipe) straight into the caller's image (see
//    Impl::render_views for why not one tiled atlas).
//  - Shadows: one depth-texture layer per shadowed light, fitted to the casters each frame.
//  - Dithering and multisampling are off: pixels are deterministic and cheap.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include "core/diagnostics.h"
#include "model/marker_color.h"
#include "model/robot_model.h"
#include "render/gl_helpers.h"
#include "render/projection.h"
#include "render/renderer.h"
#include "render/scene_geometry.h"
#include "render/shader_sources.h"

namespace formsim::render {

namespace {

constexpr int kFloatsPerInstance = 20;  // mat4 model (column-major) + vec4 albedo override
constexpr GLsizei kInstanceStride = kFloatsPerInstance * sizeof(float);
// Body, ptz, marker (its upper band with two bands), with two bands the marker's lower band, and
// with a far_visual the far body: the instance buffer holds one block per role. A robot has one
// record per role but the far body's, which is its body's record.
constexpr int kMaxRecordRoles = 4;

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  Vec3 camera_mount_B_m;
  model::MarkerAppearance marker_appearance;
  SceneGeometry geometry;  // index ranges and bounds; the arrays are freed after upload
  int record_roles = kMaxRecordRoles - 1;  // kMaxRecordRoles with two-band markers
  int roles = record_roles;                // + 1 with a far body, its block last
  double far_below_px = 0.0;               // robot.far_visual_below_px; 0: no far body

  GLuint scene_program = 0, shadow_program = 0;
  GLint u_scene_clip = -1, u_eye = -1, u_two_sided = -1, u_shadow_from_W = -1;
  GLint u_shadow_limit = -1;
  GLint u_shadow_clip = -1;

  GLuint vbo = 0, ibo = 0, static_instance_vbo = 0, instance_vbo = 0;
  GLuint vao_static = 0;
  // Robot instances come in slots: slot 0 holds every visible robot (shadow maps, overhead),
  // slot 1 + v the robots whose bounding sphere meets camera view v's frustum. Each slot has
  // one block of robot_capacity instances per role, and one VAO per role.
  int robot_capacity = 0, slot_capacity = 0;
  std::vector<GLuint> vao_robot;  // [slot * roles + role]
  struct SlotInstances {
    GLsizei all = 0;   // ptz and marker instances: every robot of the slot
    GLsizei near = 0;  // body instances (the full mesh)
    GLsizei far = 0;   // far body instances
  };
  std::vector<SlotInstances> slot_instances;  // per slot, this frame
  std::vector<float> instance_data;           // all slots, as uploaded
  std::vector<float> robot_records;  // this frame's visible robots: record_roles records each
  std::vector<Vec3> robot_centre_W;  // their bounding-sphere centres
  double robot_sphere_radius_m = 0.0;

  // Shadows: one depth-texture layer per shadowed light.
  int shadow_layers = 0;
  std::array<int, kMaxShadowedLights> shadow_used_px{};  // per layer, this frame
  std::vector<Vec3> light_dir_W;  // unit, direction of travel, per shadowed light
  GLuint shadow_texture = 0;
  std::vector<GLuint> shadow_fbo;
  int shadow_px = 1;

  std::vector<Target> targets;  // one per view slot of a batch; reused across frames
  Target overhead;

  Impl(const model::World& world, const RendererOptions& opt);
  ~Impl();
  void configure_vao(GLuint vao, GLuint instances, GLintptr instance_offset);
  void ensure_instance_capacity(int robots, int slots);
  void prepare_frame(const SceneState& scene, const CameraView* views, std::size_t n_views);
  void draw_robots(int slot);
  void render_shadow_maps();  // after prepare_frame has placed this frame's robots
  void draw_scene(int slot, const Mat4& clip_from_W, const Eigen::Vector4d& eye_W);
  void begin_target(Target& t, int w, int h);
  void render_views(const SceneState& scene, const CameraView* views, std::size_t n,
                    ImageRgba* out);
};

Renderer::Impl::Impl(const model::World& world, const RendererOptions& opt)
    : options(opt),
      camera_mount_B_m(world.robot.camera_mount_B_m),
      marker_appearance(world.appearance.marker) {
  // The shaders' light arrays have fixed sizes: more lights would write past them.
  if (world.lights.directional.size() > static_cast<std::size_t>(kMaxDirectionalLights))
    throw Error("render: " + std::to_string(world.lights.directional.size()) +
                " directional lights; at most " + std::to_string(kMaxDirectionalLights) +
                " are supported");
  if (world.lights.point.size() > static_cast<std::size_t>(kMaxPointLights))
    throw Error("render: " + std::to_string(world.lights.point.size()) + " point lights; at most " +
                std::to_string(kMaxPointLights) + " are supported");
  while (glGetError() != GL_NO_ERROR) {
  }

  // Lights, shadowed ones first (they are lights 0..shadow count-1 in the shaders).
  std::vector<const model::DirectionalLight*> ordered;
  for (const auto& l : world.lights.directional)
    if (options.shadows && l.shadows && ordered.size() < std::size_t{kMaxShadowedLights})
      ordered.push_back(&l);
  const std::size_t n_shadowed = ordered.size();
  for (const auto& l : world.lights.directional)
    if (std::find(ordered.begin(), ordered.end(), &l) == ordered.end()) ordered.push_back(&l);
  std::vector<float> to, radiance;
  for (const model::DirectionalLight* l : ordered) {
    const double len = l->direction_W.norm();
    const Vec3 d = len > 0.0 ? Vec3(l->direction_W / len) : Vec3(-Vec3::UnitZ());
    const Vec3 r = l->color * l->intensity;
    for (int k = 0; k < 3; ++k) {
      to.push_back(static_cast<float>(-d[k]));
      radiance.push_back(static_cast<float>(r[k]));
    }
    if (light_dir_W.size() < n_shadowed) light_dir_W.push_back(d);
  }
  shadow_layers = static_cast<int>(n_shadowed);

  // Programs, specialised for this world's lights so that llvmpipe runs no dead loops; their
  // uniforms other than the view's never change.
  const std::size_t n_point = world.lights.point.size();
  std::string defines = "#define FORMSIM_LIGHT_COUNT ";
  defines += std::to_string(ordered.size());
  defines += "\n#define FORMSIM_SHADOW_COUNT ";
  defines += std::to_string(n_shadowed);
  defines += "\n#define FORMSIM_POINT_COUNT ";
  defines += std::to_string(n_point);
  defines += "\n#define FORMSIM_SRGB ";
  defines += options.srgb_output ? "1\n" : "0\n";
  scene_program = link_program("scene.vert", "scene.frag", defines);
  shadow_program = link_program("shadow.vert", "shadow.frag", defines);
  u_scene_clip = uniform(scene_program, "u_clip_from_W");
  u_eye = uniform(scene_program, "u_eye_W");
  u_two_sided = uniform(scene_program, "u_two_sided");
  u_shadow_from_W = uniform(scene_program, "u_shadow_from_W");
  u_shadow_limit = uniform(scene_program, "u_shadow_limit");
  u_shadow_clip = uniform(shadow_program, "u_clip_from_W");

  glUseProgram(scene_program);
  const Vec3 ambient = world.lights.ambient.color * world.lights.ambient.intensity;
  glUniform3f(uniform(scene_program, "u_ambient"), static_cast<float>(ambient.x()),
              static_cast<float>(ambient.y()), static_cast<float>(ambient.z()));
  if (!ordered.empty()) {
    const auto n = static_cast<GLsizei>(ordered.size());
    glUniform3fv(uniform(scene_program, "u_light_to"), n, to.data());
    glUniform3fv(uniform(scene_program, "u_light_radiance"), n, radiance.data());
  }
  if (n_point > 0) {
    std::vector<float> pos, point_radiance, inv_falloff2;
    for (const model::PointLight& l : world.lights.point) {
      const Vec3 r = l.color * l.intensity;
      for (int k = 0; k < 3; ++k) {
        pos.push_back(static_cast<float>(l.position_W[k]));
        point_radiance.push_back(static_cast<float>(r[k]));
      }
      inv_falloff2.push_back(static_cast<float>(1.0 / (l.falloff_m * l.falloff_m)));
    }
    const auto n = static_cast<GLsizei>(n_point);
    glUniform3fv(uniform(scene_program, "u_point_W"), n, pos.data());
    glUniform3fv(uniform(scene_program, "u_point_radiance"), n, point_radiance.data());
    glUniform1fv(uniform(scene_program, "u_point_inv_falloff2"), n, inv_falloff2.data());
  }
  glUniform1i(uniform(scene_program, "u_shadow_maps"), 0);
  glUniform1f(uniform(scene_program, "u_checker_period_m"),
              static_cast<float>(options.floor_checker_m > 0.0 ? options.floor_checker_m : 1.0));
  check_gl("program setup");

  // Static geometry, uploaded once.
  geometry = build_scene_geometry(
      world, options.floor_checker_m > 0.0 ? options.floor_checker_contrast : 0.0);
  if (geometry.robot_marker_lower.count > 0) record_roles = kMaxRecordRoles;
  roles = record_roles;
  if (geometry.robot_body_far.count > 0) {
    far_below_px = world.robot.far_visual_below_px;
    ++roles;
  }
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(geometry.vertices.size() * sizeof(SceneVertex)),
               geometry.vertices.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &ibo);
  // The element buffer binding is VAO state; it is attached to each VAO in configure_vao.
  glGenVertexArrays(1, &vao_static);
  glBindVertexArray(vao_static);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(geometry.indices.size() * sizeof(std::uint32_t)),
               geometry.indices.data(), GL_STATIC_DRAW);
  geometry.vertices = {};
  geometry.indices = {};

  // Static geometry is drawn as one instance with the identity model matrix and no override.
  const float identity_instance[kFloatsPerInstance] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0,
                                                       1, 0, 0, 0, 0, 1, 0, 0, 0, 0};
  glGenBuffers(1, &static_instance_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, static_instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, sizeof identity_instance, identity_instance, GL_STATIC_DRAW);
  configure_vao(vao_static, static_instance_vbo, 0);

  glGenBuffers(1, &instance_vbo);
  {
    const double half_height = (geometry.robot_z_max_m - geometry.robot_z_min_m) / 2.0;
    robot_sphere_radius_m = std::hypot(geometry.robot_radius_m, half_height) + 0.01;
  }
  ensure_instance_capacity(std::max<int>(1, static_cast<int>(world.robots.size())), 2);

  // Shadow maps (a 1x1 dummy layer when there are none, so the sampler is always complete).
  const int layers = std::max<int>(1, shadow_layers);
  shadow_px = (shadow_layers == 0) ? 1 : std::max(16, options.shadow_map_px);
  glGenTextures(1, &shadow_texture);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_texture);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT24, shadow_px, shadow_px, layers, 0,
               GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  // Outside the map: depth 1, i.e. lit.
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float border[4] = {1.0f, 1.0f, 1.0f, 1.0f};
  glTexParameterfv(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_BORDER_COLOR, border);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  for (std::size_t i = 0; i < static_cast<std::size_t>(shadow_layers); ++i) {
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, shadow_texture, 0,
                              static_cast<GLint>(i));
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw Error("render: shadow-map framebuffer incomplete");
    shadow_fbo.push_back(fbo);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glBindVertexArray(0);
  check_gl("geometry upload");
}

Renderer::Impl::~Impl() {
  for (Target& t : targets) t.release();
  overhead.release();
  if (!shadow_fbo.empty())
    glDeleteFramebuffers(static_cast<GLsizei>(shadow_fbo.size()), shadow_fbo.data());
  glDeleteTextures(1, &shadow_texture);
  if (!vao_robot.empty())
    glDeleteVertexArrays(static_cast<GLsizei>(vao_robot.size()), vao_robot.data());
  glDeleteVertexArrays(1, &vao_static);
  const GLuint buffers[] = {vbo, ibo, static_instance_vbo, instance_vbo};
  glDeleteBuffers(4, buffers);
  glDeleteProgram(scene_program);
  glDeleteProgram(shadow_program);
}

void Renderer::Impl::configure_vao(GLuint vao, GLuint instances, GLintptr instance_offset) {
  glBindVertexArray(vao);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  for (GLuint a = 0; a < 4; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex),
                          reinterpret_cast<const void*>(std::uintptr_t{a} * 3u * sizeof(float)));
  }
  glBindBuffer(GL_ARRAY_BUFFER, instances);
  for (GLuint k = 0; k < 5; ++k) {
    const GLuint a = 4 + k;
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(
        a, 4, GL_FLOAT, GL_FALSE, kInstanceStride,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(instance_offset) +
                                      std::uintptr_t{k} * 4u * sizeof(float)));
    glVertexAttribDivisor(a, 1);
  }
  glBindVertexArray(0);
}

void Renderer::Impl::ensure_instance_capacity(int robots, int slots) {
  if (robots <= robot_capacity && slots <= slot_capacity) return;
  robot_capacity = std::max(robots, robot_capacity);
  slot_capacity = std::max(slots, slot_capacity);
  const std::size_t vaos = static_cast<std::size_t>(slot_capacity * roles);
  const std::size_t old = vao_robot.size();
  vao_robot.resize(vaos, 0);
  glGenVertexArrays(static_cast<GLsizei>(vaos - old), vao_robot.data() + old);
  slot_instances.assign(static_cast<std::size_t>(slot_capacity), SlotInstances{});
  instance_data.assign(vaos * static_cast<std::size_t>(robot_capacity * kFloatsPerInstance), 0.0f);
  glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instance_data.size() * sizeof(float)),
               nullptr, GL_DYNAMIC_DRAW);
  for (std::size_t k = 0; k < vaos; ++k)
    configure_vao(vao_robot[k], instance_vbo,
                  static_cast<GLintptr>(k) * robot_capacity * kInstanceStride);
}

namespace {

// Whether a sphere (centre in C, radius r) can touch the view's frustum: the four planes
// through the image borders (from the same intrinsics as the projection), near and far.
bool sphere_in_view(const CameraView& v, const Vec3& c, double r) {
  const Intrinsics k = intrinsics_of(v);
  const double w = v.width_px, h = v.height_px;
  auto outside = [&](double nx, double ny, double nz) {
    return (nx * c.x() + ny * c.y() + nz * c.z()) / std::sqrt(nx * nx + ny * ny + nz * nz) < -r;
  };
  if (c.x() < v.near_m - r || c.x() > v.far_m + r) return false;
  return !(outside(k.cx_px, -k.fx_px, 0.0) || outside(w - k.cx_px, k.fx_px, 0.0) ||
           outside(k.cy_px, 0.0, -k.fy_px) || outside(h - k.cy_px, 0.0, k.fy_px));
}

}  // namespace

void Renderer::Impl::prepare_frame(const SceneState& scene, const CameraView* views,
                                   std::size_t n_views) {
  // Per visible robot: its instance records (body, ptz turned about the camera mount, marker
  // painted with the world's marker appearance, and its lower band's when it has two) and its
  // bounding-sphere centre.
  const Isometry3 T_mount_inv{Eigen::Translation3d(-camera_mount_B_m)};
  const Vec3 centre_B(0.0, 0.0, (geometry.robot_z_min_m + geometry.robot_z_max_m) / 2.0);
  robot_records.clear();
  robot_centre_W.clear();
  auto record = [&](const Isometry3& X, const Vec3& albedo, float replace) {
    const Mat4f m = X.matrix().cast<float>();
    robot_records.insert(robot_records.end(), m.data(), m.data() + 16);
    robot_records.insert(robot_records.end(),
                         {static_cast<float>(albedo.x()), static_cast<float>(albedo.y()),
                          static_cast<float>(albedo.z()), replace});
  };
  for (const RobotDrawState& r : scene.robots) {
    if (!r.visible) continue;
    record(r.X_W_B, Vec3::Zero(), 0.0f);
    // The head's mesh is modelled in B: take it to the mount, then along with the camera frame.
    record(model::X_W_C(r.X_W_B, camera_mount_B_m, r.pan_rad) * T_mount_inv, Vec3::Zero(), 0.0f);
    record(r.X_W_B, model::marker_albedo(marker_appearance, r.id), 1.0f);
    if (record_roles == kMaxRecordRoles)
      record(r.X_W_B, model::marker_lower_albedo(marker_appearance, r.id), 1.0f);
    robot_centre_W.push_back(r.X_W_B * centre_B);
  }
  const int n = static_cast<int>(robot_centre_W.size());
  const int slots = static_cast<int>(n_views) + 1;
  ensure_instance_capacity(n, slots);

  constexpr std::size_t kRecord = kFloatsPerInstance;
  // keep(i): whether robot i is drawn in the slot, and whether with its far body.
  enum class Keep { no, near, far };
  auto fill_slot = [&](int slot, auto&& keep) {
    SlotInstances count;
    auto copy = [&](int block, GLsizei at, int i, int role) {
      const std::size_t dst =
          (static_cast<std::size_t>((slot * roles + block) * robot_capacity) + at) * kRecord;
      std::memcpy(
          instance_data.data() + dst,
          robot_records.data() + static_cast<std::size_t>(i * record_roles + role) * kRecord,
          kRecord * sizeof(float));
    };
    for (int i = 0; i < n; ++i) {
      const Keep k = keep(i);
      if (k == Keep::no) continue;
      if (k == Keep::near)
        copy(0, count.near++, i, 0);
      else
        copy(roles - 1, count.far++, i, 0);
      for (int role = 1; role < record_roles; ++role) copy(role, count.all, i, role);
      ++count.all;
    }
    slot_instances[static_cast<std::size_t>(slot)] = count;
  };
  fill_slot(0, [](int) { return Keep::near; });
  for (std::size_t v = 0; v < n_views; ++v) {
    const Isometry3 X_C_W = views[v].X_W_C.inverse();
    // A far robot: its bounding sphere's radius in the image below far_below_px.
    const Intrinsics k = intrinsics_of(views[v]);
    const double far_from_m =
        far_below_px > 0.0 ? std::max(k.fx_px, k.fy_px) * robot_sphere_radius_m / far_below_px
                           : std::numeric_limits<double>::infinity();
    fill_slot(static_cast<int>(v) + 1, [&](int i) {
      const Vec3 c_C = X_C_W * robot_centre_W[static_cast<std::size_t>(i)];
      if (!sphere_in_view(views[v], c_C, robot_sphere_radius_m)) return Keep::no;
      return c_C.norm() > far_from_m ? Keep::far : Keep::near;
    });
  }
  if (n > 0) {
    glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0,
                    static_cast<GLsizeiptr>(static_cast<std::size_t>(slots * roles) *
                                            robot_capacity * kInstanceStride),
                    instance_data.data());
  }

  // Fixed-function state every view relies on; set per frame so nothing else can leak in.
  glDisable(GL_DITHER);
  glDisable(GL_BLEND);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D_ARRAY, shadow_texture);

  render_shadow_maps();
}

void Renderer::Impl::render_shadow_maps() {
  if (shadow_layers == 0) return;
  // Fit each light's orthographic frustum to the shadow casters: the obstacles and the visible
  // robots (the floor only receives).
  Eigen::AlignedBox3d casters = geometry.obstacles_bounds_W;
  const Vec3 r = Vec3::Constant(robot_sphere_radius_m);
  for (const Vec3& c : robot_centre_W) {
    casters.extend(c - r);
    casters.extend(c + r);
  }
  std::array<Mat4, kMaxShadowedLights> shadow_from_W;
  shadow_from_W.fill(Mat4::Identity());
  if (!casters.isEmpty()) {
    for (std::size_t i = 0; i < static_cast<std::size_t>(shadow_layers); ++i) {
      const Vec3 d = light_dir_W[i];
      const Vec3 hint = std::abs(d.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
      const Vec3 e0 = d.cross(hint).normalized();
      const Vec3 e1 = e0.cross(d);
      Mat3 R;
      R.row(0) = e0;
      R.row(1) = e1;
      R.row(2) = d;
      Eigen::AlignedBox3d box_L;
      for (int c = 0; c < 8; ++c)
        box_L.extend(R * casters.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      // Texels of options.shadow_texel_m (doubled until the casters fit the map), the origin
      // on the texel grid: shadow edges stay put while the casters move. Only the lower-left
      // used_px^2 corner of the map is cleared and drawn; the shader treats the rest as lit.
      double texel = options.shadow_texel_m > 0.0 ? options.shadow_texel_m : 0.01;
      Vec2 lo;
      int used = 0;
      for (;;) {
        lo = Vec2(std::floor((box_L.min().x() - 0.05) / texel) * texel,
                  std::floor((box_L.min().y() - 0.05) / texel) * texel);
        const Vec2 span_px = (box_L.max().head<2>() + Vec2(0.05, 0.05) - lo) / texel;
        used = 64 * static_cast<int>(std::ceil((span_px.maxCoeff() + 1.0) / 64.0));
        if (used <= shadow_px) break;
        texel *= 2.0;
      }
      shadow_used_px[i] = used;
      const double extent = texel * shadow_px;  // the whole map, in metres
      const double z0 = box_L.min().z() - 0.05, z1 = box_L.max().z() + 0.05;
      Mat4 M = Mat4::Identity();  // world -> [0,1]^3
      M.block<1, 3>(0, 0) = R.row(0) / extent;
      M(0, 3) = -lo.x() / extent;
      M.block<1, 3>(1, 0) = R.row(1) / extent;
      M(1, 3) = -lo.y() / extent;
      M.block<1, 3>(2, 0) = R.row(2) / (z1 - z0);
      M(2, 3) = -z0 / (z1 - z0);
      shadow_from_W[i] = M;
    }
  }

  Mat4 to_clip = Mat4::Identity();  // [0,1] -> [-1,1]
  to_clip.diagonal() << 2, 2, 2, 1;
  to_clip.block<3, 1>(0, 3).setConstant(-1.0);

  glUseProgram(shadow_program);
  glViewport(0, 0, shadow_px, shadow_px);
  glDisable(GL_CULL_FACE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(2.0f, 4.0f);
  glEnable(GL_SCISSOR_TEST);
  for (std::size_t i = 0; i < static_cast<std::size_t>(shadow_layers); ++i) {
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo[i]);
    // One texel more than used, for the bilinear lookups at the region's edge.
    const int clear_px = std::min(shadow_px, shadow_used_px[i] + 1);
    glScissor(0, 0, clear_px, clear_px);
    glClear(GL_DEPTH_BUFFER_BIT);
    if (casters.isEmpty()) continue;
    set_mat4(u_shadow_clip, to_clip * shadow_from_W[i]);
    glBindVertexArray(vao_static);
    draw_range(span(geometry.obstacles_two_sided, geometry.obstacles_culled), 1);
    draw_robots(0);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_SCISSOR_TEST);

  glUseProgram(scene_program);
  std::array<float, 16 * kMaxShadowedLights> m{};
  std::array<float, kMaxShadowedLights> limit{};
  for (int i = 0; i < std::min(shadow_layers, kMaxShadowedLights); ++i) {
    const Mat4f f = shadow_from_W[static_cast<std::size_t>(i)].cast<float>();
    std::memcpy(m.data() + 16 * i, f.data(), 16 * sizeof(float));
    limit[static_cast<std::size_t>(i)] =
        casters.isEmpty() ? 1.0f
                          : static_cast<float>(shadow_used_px[static_cast<std::size_t>(i)]) /
                                static_cast<float>(shadow_px);
  }
  glUniformMatrix4fv(u_shadow_from_W, shadow_layers, GL_FALSE, m.data());
  glUniform1fv(u_shadow_limit, shadow_layers, limit.data());
}

void Renderer::Impl::begin_target(Target& t, int w, int h) {
  glBindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  glViewport(0, 0, w, h);
  const Vec3& sky = options.sky_color;
  glClearColor(static_cast<float>(sky.x()), static_cast<float>(sky.y()),
               static_cast<float>(sky.z()), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::Impl::draw_robots(int slot) {
  const SlotInstances& n = slot_instances[static_cast<std::size_t>(slot)];
  if (n.all == 0) return;
  const IndexRange* ranges[kMaxRecordRoles] = {&geometry.robot_body, &geometry.robot_ptz,
                                               &geometry.robot_marker,
                                               &geometry.robot_marker_lower};
  for (int block = 0; block < roles; ++block) {
    const bool far = block == record_roles;  // the far body's block, last
    const GLsizei count = block == 0 ? n.near : far ? n.far : n.all;
    if (count == 0) continue;
    glBindVertexArray(vao_robot[static_cast<std::size_t>(slot * roles + block)]);
    draw_range(far ? geometry.robot_body_far : *ranges[block], count);
  }
}

void Renderer::Impl::draw_scene(int slot, const Mat4& clip_from_W, const Eigen::Vector4d& eye_W) {
  glUseProgram(scene_program);
  glUniform1i(u_two_sided, 0);
  set_mat4(u_scene_clip, clip_from_W);
  glUniform4f(u_eye, static_cast<float>(eye_W.x()), static_cast<float>(eye_W.y()),
              static_cast<float>(eye_W.z()), static_cast<float>(eye_W.w()));
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CW);  // see the file comment: images are drawn with y flipped for GL

  // Nearest first, so that early depth tests spare the floor's fragments behind robots.
  draw_robots(slot);
  glBindVertexArray(vao_static);
  if (geometry.obstacles_two_sided.count > 0) {
    glDisable(GL_CULL_FACE);
    glUniform1i(u_two_sided, 1);
    draw_range(geometry.obstacles_two_sided, 1);
    glUniform1i(u_two_sided, 0);
    glEnable(GL_CULL_FACE);
  }
  draw_range(span(geometry.obstacles_culled, geometry.floor), 1);
}

// Batching, measured on llvmpipe (2 vCPU, 160x120 views, 4 Pioneers): rendering every view at
// the origin of its own framebuffer and reading each back (1.7 ms for 10 views) was as fast as
// or faster than one tiled atlas with a viewport per tile and a single glReadPixels (2.2 ms:
// 160-pixel tiles straddle llvmpipe's 64-pixel bins). The atlas also changed pixels with a
// view's place in the batch (an offset viewport changes the float window coordinates, hence the
// snapped vertex positions); here a view's pixels cannot depend on the batch.
void Renderer::Impl::render_views(const SceneState& scene, const CameraView* views, std::size_t n,
                                  ImageRgba* out) {
  prepare_frame(scene, views, n);
  if (targets.size() < n) targets.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CameraView& v = views[i];
    if (v.width_px <= 0 || v.height_px <= 0)
      throw Error("render: camera view " + std::to_string(i) + " has no pixels");
    targets[i].ensure(v.width_px, v.height_px);
    begin_target(targets[i], v.width_px, v.height_px);
    const Intrinsics k = intrinsics_of(v);
    const Mat4 clip_from_W = camera_clip_from_C(k, v.width_px, v.height_px, v.near_m, v.far_m) *
                             isometry_matrix(v.X_W_C.inverse());
    const Vec3 eye = v.X_W_C.translation();
    draw_scene(static_cast<int>(i) + 1, clip_from_W,
               Eigen::Vector4d(eye.x(), eye.y(), eye.z(), 1.0));
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (std::size_t i = 0; i < n; ++i) {
    const CameraView& v = views[i];
    if (out[i].width != v.width_px || out[i].height != v.height_px)
      out[i].resize(v.width_px, v.height_px);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, targets[i].fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glReadPixels(0, 0, v.width_px, v.height_px, GL_RGBA, GL_UNSIGNED_BYTE, out[i].pixels.data());
  }
  glBindVertexArray(0);
  check_gl("render_cameras");
}

CameraView camera_view(const model::CameraSpec& camera, const Isometry3& X_W_C) {
  CameraView v;
  v.X_W_C = X_W_C;
  v.hfov_rad = camera.hfov_rad;
  v.width_px = camera.width_px;
  v.height_px = camera.height_px;
  v.near_m = camera.near_m;
  v.far_m = camera.far_m;
  v.intrinsics = camera.intrinsics();
  return v;
}

Renderer::Renderer(GlContext& ctx, const model::World& world)
    : Renderer(ctx, world, RendererOptions{}) {}

Renderer::Renderer(GlContext& ctx, const model::World& world, const RendererOptions& options) {
  ctx.make_current();  // the uploads below, and every later frame, go to this context
  impl_ = std::make_unique<Impl>(world, options);
}

Renderer::~Renderer() = default;

void Renderer::render_cameras(const SceneState& scene, const std::vector<CameraView>& views,
                              std::vector<ImageRgba>& out) {
  out.resize(views.size());
  if (views.empty()) return;
  impl_->render_views(scene, views.data(), views.size(), out.data());
}

void Renderer::render_camera(const SceneState& scene, const CameraView& view, ImageRgba& out) {
  impl_->render_views(scene, &view, 1, &out);
}

void Renderer::render_overhead(const SceneState& scene, const Vec2& center_W, double width_m,
                               int width_px, int height_px, ImageRgba& out) {
  if (width_px <= 0 || height_px <= 0 || !(width_m > 0.0))
    throw Error("render: overhead view needs a positive size");
  Impl& m = *impl_;
  m.prepare_frame(scene, nullptr, 0);
  m.overhead.ensure(width_px, height_px);
  m.begin_target(m.overhead, width_px, height_px);
  m.draw_scene(0, overhead_clip_from_W(center_W, width_m, width_px, height_px),
               Eigen::Vector4d(0.0, 0.0, 1.0, 0.0));
  if (out.width != width_px || out.height != height_px) out.resize(width_px, height_px);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.overhead.fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, width_px, height_px, GL_RGBA, GL_UNSIGNED_BYTE, out.pixels.data());
  glBindVertexArray(0);
  check_gl("render_overhead");
}

}  // namespace formsim::render
