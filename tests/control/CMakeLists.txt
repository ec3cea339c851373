formsim_add_test(control_test SOURCES formation_test.cc controller_test.cc what_do_i_know_test.cc
  LIBS formsim_control)
