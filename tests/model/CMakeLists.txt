formsim_add_test(model_test SOURCES robot_model_test.cc marker_color_test.cc LIBS formsim_model)
