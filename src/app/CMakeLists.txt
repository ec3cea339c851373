add_executable(formsim main.cc)
target_link_libraries(formsim PRIVATE formsim_eval formsim_io CLI11::CLI11 formsim_warnings)
