# Microbenchmarks (Google Benchmark) and the whole-trial benchmark. Not run by ctest; see README.
add_executable(formsim_microbench microbench.cc)
target_link_libraries(formsim_microbench PRIVATE formsim_eval benchmark::benchmark formsim_warnings)
target_compile_definitions(formsim_microbench PRIVATE FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}")

add_executable(formsim_trial_bench trial_bench.cc)
target_link_libraries(formsim_trial_bench PRIVATE formsim_eval formsim_warnings)
target_compile_definitions(formsim_trial_bench PRIVATE FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}")
