#pragma once
// The renderer's small OpenGL helpers: error checks, shader programs, uniforms, instanced draws
// and offscreen targets. Internal to src/render (it includes the GL headers).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <string>

#include "core/math.h"
#include "render/scene_geometry.h"

namespace formsim::render {

std::string gl_error_name(GLenum e);
// Throws formsim::Error naming `where` when GL has recorded an error (and clears the rest).
void check_gl(const char* where);
// The embedded shader `name` compiled with `defines` inserted after its #version line.
GLuint compile_shader(GLenum type, const char* name, const std::string& defines);
GLuint link_program(const char* vert, const char* frag, const std::string& defines);
GLint uniform(GLuint program, const char* name);
void set_mat4(GLint loc, const Mat4& m);
void draw_range(const IndexRange& r, GLsizei instances);
IndexRange span(const IndexRange& a, const IndexRange& b);  // a immediately followed by b
Mat4 isometry_matrix(const Isometry3& X);

// An offscreen colour + depth target of a fixed size.
struct Target {
  GLuint fbo = 0, color = 0, depth = 0;
  int width = 0, height = 0;

  void ensure(int w, int h);  // throws formsim::Error when the framebuffer is incomplete
  void release();
};

}  // namespace formsim::render
