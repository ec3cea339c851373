formsim_add_test(sim_test SOURCES physics_world_test.cc LIBS formsim_sim)
formsim_add_test(ptz_unit_test SOURCES ptz_unit_test.cc LIBS formsim_sim formsim_model)
formsim_add_test(sim_ray_filter_test SOURCES ray_filter_test.cc LIBS formsim_sim)
formsim_add_test(sim_ray_filter_solid_test SOURCES ray_filter_solid_test.cc LIBS formsim_sim)
target_include_directories(sim_ray_filter_solid_test SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(sim_ray_filter_solid_test PRIVATE ${BULLET_LIBRARIES})  # its own shapes
formsim_add_test(sim_roller_contacts_test SOURCES roller_contacts_test.cc LIBS formsim_sim)
target_include_directories(sim_roller_contacts_test SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(sim_roller_contacts_test PRIVATE ${BULLET_LIBRARIES})
