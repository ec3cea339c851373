# Maths and data checks that need no GL context.
formsim_add_test(render_unit_test
  SOURCES projection_test.cc robot_mesh_test.cc scene_geometry_test.cc
  LIBS formsim_render)
# Pixels from a real EGL context (Mesa llvmpipe on CPU machines).
formsim_add_test(render_test
  SOURCES gl_context_test.cc renderer_test.cc
  LIBS formsim_render
  LABELS gl)
# Golden images (tests/render/golden/, FORMSIM_UPDATE_GOLDEN=1 rewrites them) and lighting,
# marker-appearance and intrinsics properties.
formsim_add_test(golden_test SOURCES golden_test.cc
  LIBS formsim_render formsim_io formsim_model opencv_imgcodecs opencv_core
  LABELS gl)
