add_library(formsim_control
  controller.cc
  friend_fix.cc
  look_ahead.cc
  range_view.cc
  search_sweep.cc
  what_do_i_know.cc
)
target_include_directories(formsim_control PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_control PUBLIC formsim_core formsim_formation PRIVATE formsim_warnings)
