formsim_add_test(control_test SOURCES formation_test.cc controller_test.cc LIBS formsim_control)
