# Recordings of a trial's observations and commands (formsim run --record) and their open-loop
# replay (formsim replay).
add_library(formsim_record STATIC recording.cc replay.cc)
target_include_directories(formsim_record PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_record
  PUBLIC formsim_core formsim_io
  PRIVATE formsim_vision nlohmann_json::nlohmann_json formsim_warnings)
