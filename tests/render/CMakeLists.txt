# Maths and data checks that need no GL context.
formsim_add_test(render_unit_test
  SOURCES projection_test.cc robot_mesh_test.cc
  LIBS formsim_render)
# Pixels from a real EGL context (Mesa llvmpipe on CPU machines).
formsim_add_test(render_test
  SOURCES gl_context_test.cc renderer_test.cc
  LIBS formsim_render
  LABELS gl)
