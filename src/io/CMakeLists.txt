add_library(formsim_io STATIC
  atomic_file.cc
  json_num.cc
  mesh_loader.cc
  robot_loader.cc
  trial_record.cc
  world_json.cc
  world_events_reader.cc
  world_plugins_reader.cc
  world_loader.cc
  world_schema.cc
  robot_schema.cc
  yaml_schema.cc
  yaml_text.cc
)
target_include_directories(formsim_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_io
  PUBLIC formsim_core formsim_formation formsim_model nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp assimp::assimp formsim_warnings)
