add_library(formsim_core
  diagnostics.cc
  helper_module.cc
  normal_quantile.cc
  rng.cc
  sha256.cc
)
target_include_directories(formsim_core PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(formsim_core PUBLIC Eigen3::Eigen PRIVATE formsim_warnings)
