# The judge: Definition 1 and detection quality, pure functions of ground truth and records.
# Below eval (which runs trials) and beside control (which it judges); no simulation, rendering
# or vision library.
add_library(formsim_scoring
  definition1.cc
  perception_metrics.cc
)
target_include_directories(formsim_scoring PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_scoring PUBLIC formsim_core formsim_formation formsim_io
                      PRIVATE formsim_warnings)
