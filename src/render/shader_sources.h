#pragma once
// GLSL sources compiled into the library from shaders/*.vert and shaders/*.frag at build time
// (src/render/embed_shaders.cmake), looked up by file name, e.g. "scene.vert".
#include <string_view>

namespace formsim::render {

// The file's text, or an empty view when no shader of that name was embedded.
std::string_view shader_source(std::string_view name);

}  // namespace formsim::render
