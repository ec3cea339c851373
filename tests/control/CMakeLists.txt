formsim_add_test(control_test SOURCES controller_test.cc friend_fix_test.cc look_ahead_test.cc range_view_test.cc
  what_do_i_know_test.cc
  LIBS formsim_control formsim_io)
