#include "render/gl_helpers.h"

#include <cstdint>
#include <cstdio>

#include "core/diagnostics.h"
#include "render/shader_sources.h"

namespace formsim::render {

std::string gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "GL error 0x%04x", e);
      return buf;
    }
  }
}

void check_gl(const char* where) {
  const GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  while (glGetError() != GL_NO_ERROR) {
  }
  throw Error(std::string("render: ") + gl_error_name(e) + " in " + where);
}

// Compiles an embedded shader with `defines` inserted after its #version line.
GLuint compile_shader(GLenum type, const char* name, const std::string& defines) {
  const std::string_view src = shader_source(name);
  if (src.empty()) throw Error(std::string("render: shader ") + name + " was not embedded");
  const std::size_t eol = src.find('\n');
  if (src.rfind("#version", 0) != 0 || eol == std::string_view::npos)
    throw Error(std::string("render: shader ") + name + " does not start with #version");
  const std::string text_s =
      std::string(src.substr(0, eol + 1)) + defines + std::string(src.substr(eol + 1));
  const GLuint s = glCreateShader(type);
  const GLchar* text = text_s.c_str();
  const GLint length = static_cast<GLint>(text_s.size());
  glShaderSource(s, 1, &text, &length);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    std::string msg(log);
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(std::string("render: shader ") + name + " does not compile: " + msg);
  }
  return s;
}

GLuint link_program(const char* vert, const char* frag, const std::string& defines) {
  const GLuint vs = compile_shader(GL_VERTEX_SHADER, vert, defines);
  const GLuint fs = compile_shader(GL_FRAGMENT_SHADER, frag, defines);
  const GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    std::string msg(log);
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(std::string("render: program ") + vert + " + " + frag + " does not link: " + msg);
  }
  return p;
}

GLint uniform(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

void set_mat4(GLint loc, const Mat4& m) {
  const Mat4f f = m.cast<float>();  // Eigen is column-major, as GL expects
  glUniformMatrix4fv(loc, 1, GL_FALSE, f.data());
}

void draw_range(const IndexRange& r, GLsizei instances) {
  if (r.count == 0 || instances == 0) return;
  glDrawElementsInstanced(GL_TRIANGLES, static_cast<GLsizei>(r.count), GL_UNSIGNED_INT,
                          reinterpret_cast<const void*>(std::uintptr_t{r.first} * 4u), instances);
}

IndexRange span(const IndexRange& a, const IndexRange& b) {  // a immediately followed by b
  return {a.first, a.count + b.count};
}

Mat4 isometry_matrix(const Isometry3& X) { return X.matrix(); }

void Target::ensure(int w, int h) {
  if (fbo != 0 && w == width && h == height) return;
  release();
  width = w;
  height = h;
  glGenFramebuffers(1, &fbo);
  glGenRenderbuffers(1, &color);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "render: %dx%d framebuffer incomplete (0x%04x)", w, h, status);
    throw Error(buf);
  }
}

void Target::release() {
  if (fbo) glDeleteFramebuffers(1, &fbo);
  if (color) glDeleteRenderbuffers(1, &color);
  if (depth) glDeleteRenderbuffers(1, &depth);
  fbo = color = depth = 0;
  width = height = 0;
}

}  // namespace formsim::render
