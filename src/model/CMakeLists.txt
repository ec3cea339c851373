add_library(formsim_model
  marker_color.cc
  robot_model.cc
)
target_include_directories(formsim_model PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_model PUBLIC formsim_core formsim_formation PRIVATE formsim_warnings)
