# The `formsim run` worker command line, apart so that its test needs no simulation.
add_library(formsim_app_worker STATIC worker_command.cc)
target_include_directories(formsim_app_worker PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_app_worker PUBLIC formsim_batch PRIVATE formsim_warnings)

# `formsim report`: finds and runs the report package (python/), apart for its test.
add_library(formsim_app_report STATIC report_command.cc)
target_include_directories(formsim_app_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_app_report PRIVATE formsim_warnings)

# --controller / --detector, the crash handler of runs with plugins, and the world loaded with
# its plugins (run, replay), apart for their tests.
add_library(formsim_app_plugin STATIC load_world.cc plugin_crash.cc plugin_flags.cc)
target_include_directories(formsim_app_plugin PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_app_plugin
  PUBLIC formsim_batch formsim_plugin formsim_io CLI11::CLI11
  PRIVATE nlohmann_json::nlohmann_json formsim_warnings)

# --record and `formsim replay`.
add_library(formsim_app_record STATIC record_replay.cc)
target_include_directories(formsim_app_record PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_app_record
  PUBLIC formsim_record formsim_eval formsim_app_plugin CLI11::CLI11
  PRIVATE formsim_control formsim_warnings)

add_executable(formsim main.cc batch_flags.cc run_command.cc worker_server.cc)
target_link_libraries(formsim PRIVATE formsim_app_worker formsim_app_report formsim_app_plugin
                                      formsim_app_record
                                      formsim_batch formsim_eval formsim_io formsim_plugin
                                      CLI11::CLI11 formsim_warnings)
