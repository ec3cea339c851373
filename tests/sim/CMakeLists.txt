formsim_add_test(sim_test SOURCES physics_world_test.cc LIBS formsim_sim)
formsim_add_test(ptz_unit_test SOURCES ptz_unit_test.cc LIBS formsim_sim formsim_model)
formsim_add_test(sim_ray_filter_test SOURCES ray_filter_test.cc LIBS formsim_sim)
