formsim_add_test(sim_test SOURCES physics_world_test.cc LIBS formsim_sim)
