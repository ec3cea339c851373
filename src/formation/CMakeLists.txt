add_library(formsim_formation
  builtin.cc
  chain.cc
  formation_def.cc
  library.cc
  shape.cc
)
target_include_directories(formsim_formation PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_formation PUBLIC formsim_core PRIVATE formsim_warnings)
