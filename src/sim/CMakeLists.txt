add_library(formsim_sim STATIC
  physics_world.cc
  physics_sensing.cc
  ptz_unit.cc
  ray_filter.cc
  roller_contacts.cc
  roofline_probe.cc
)
target_include_directories(formsim_sim PUBLIC ${PROJECT_SOURCE_DIR}/src)
# Bullet stays private: no src/sim header includes it, and it is SYSTEM so its own warnings do
# not fire under -Werror.
target_include_directories(formsim_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(formsim_sim
  PUBLIC formsim_core formsim_model
  PRIVATE ${BULLET_LIBRARIES} formsim_warnings
)
