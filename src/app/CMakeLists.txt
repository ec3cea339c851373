# The `formsim run` worker command line, apart so that its test needs no simulation.
add_library(formsim_app_worker STATIC worker_command.cc)
target_include_directories(formsim_app_worker PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_app_worker PUBLIC formsim_batch PRIVATE formsim_warnings)

# `formsim report`: finds and runs the report package (python/), apart for its test.
add_library(formsim_app_report STATIC report_command.cc)
target_include_directories(formsim_app_report PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_app_report PRIVATE formsim_warnings)

add_executable(formsim main.cc batch_flags.cc)
target_link_libraries(formsim PRIVATE formsim_app_worker formsim_app_report formsim_batch
                                      formsim_eval formsim_io CLI11::CLI11 formsim_warnings)
