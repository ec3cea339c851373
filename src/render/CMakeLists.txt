# The shaders live in shaders/ at the repository root and are compiled into the library as
# strings, regenerated whenever one of them changes.
file(GLOB FORMSIM_SHADER_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/shaders/*.vert
  ${PROJECT_SOURCE_DIR}/shaders/*.frag)
list(SORT FORMSIM_SHADER_FILES)
string(REPLACE ";" "|" _formsim_shader_arg "${FORMSIM_SHADER_FILES}")
set(FORMSIM_SHADER_CC ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cc)
add_custom_command(
  OUTPUT ${FORMSIM_SHADER_CC}
  COMMAND ${CMAKE_COMMAND} -DOUT=${FORMSIM_SHADER_CC} -DINPUTS=${_formsim_shader_arg}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${FORMSIM_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders"
  VERBATIM)

add_library(formsim_render STATIC
  gl_context.cc
  projection.cc
  renderer.cc
  gl_helpers.cc
  scene_geometry.cc
  raster_probe.cc
  ${FORMSIM_SHADER_CC}
)
target_include_directories(formsim_render PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_render
  PUBLIC formsim_core formsim_model
  PRIVATE OpenGL::OpenGL OpenGL::EGL formsim_warnings)
