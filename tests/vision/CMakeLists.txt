formsim_add_test(vision_test SOURCES blob_detector_test.cc LIBS formsim_vision formsim_model)
formsim_add_test(vision_rendered_test SOURCES rendered_blob_test.cc
  LIBS formsim_vision formsim_render formsim_io formsim_sim LABELS gl)
