#include "render/raster_probe.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "render/gl_helpers.h"
#include "render/renderer.h"

namespace formsim::render {
namespace {

constexpr const char* kVert = R"(#version 330 core
layout(location = 0) in vec2 pos;
void main() { gl_Position = vec4(pos, 0.5, 1.0); }
)";
constexpr const char* kFrag = R"(#version 330 core
out vec4 color;
void main() { color = vec4(0.2, 0.6, 0.3, 1.0); }
)";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) throw Error("render: raster probe shader does not compile");
  return s;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Median seconds of `rounds` draws of [first, first + count) vertices, `repeat` times each.
double time_draws(GLint first, GLsizei count, int repeat, int rounds) {
  std::vector<double> t;
  glDrawArrays(GL_TRIANGLES, first, count);  // warm up (llvmpipe compiles the shaders lazily)
  glFinish();
  for (int r = 0; r < rounds; ++r) {
    const double t0 = now_s();
    for (int k = 0; k < repeat; ++k) {
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      glDrawArrays(GL_TRIANGLES, first, count);
    }
    glFinish();
    t.push_back(now_s() - t0);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

RasterLimits measure_raster_limits(GlContext& gl) {
  gl.make_current();
  constexpr int kSize = 512;
  Target target;
  target.ensure(kSize, kSize);
  glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
  glViewport(0, 0, kSize, kSize);
  const GLuint program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVert), fs = compile(GL_FRAGMENT_SHADER, kFrag);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  glUseProgram(program);
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  // A grid of tiny triangles (2 px legs) over the target, then one full-target quad.
  constexpr int kTriangles = 100000;
  std::vector<float> v;
  v.reserve(2 * 3 * kTriangles + 12);
  const float px = 2.0f / kSize;
  for (int i = 0; i < kTriangles; ++i) {
    const float x = -1.0f + px * static_cast<float>((i * 7) % (kSize - 2));
    const float y = -1.0f + px * static_cast<float>((i / (kSize - 2) * 5) % (kSize - 2));
    v.insert(v.end(), {x, y, x + 2 * px, y, x, y + 2 * px});
  }
  v.insert(v.end(), {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1});
  GLuint vao = 0, vbo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(v.size() * sizeof(float)), v.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  check_gl("raster probe setup");

  RasterLimits out;
  const double t_tri = time_draws(0, 3 * kTriangles, 4, 5);
  out.mtri_per_s = 4.0 * kTriangles / t_tri * 1e-6;
  constexpr int kQuads = 64;
  const double t_fill = time_draws(3 * kTriangles, 6, kQuads, 5);
  out.mpix_per_s = static_cast<double>(kQuads) * kSize * kSize / t_fill * 1e-6;
  check_gl("raster probe");

  glDeleteBuffers(1, &vbo);
  glDeleteVertexArrays(1, &vao);
  glDeleteProgram(program);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  target.release();
  return out;
}

}  // namespace formsim::render
