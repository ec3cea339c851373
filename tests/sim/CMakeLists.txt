formsim_add_test(sim_test SOURCES physics_world_test.cc LIBS formsim_sim)
formsim_add_test(ptz_unit_test SOURCES ptz_unit_test.cc LIBS formsim_sim formsim_model)
