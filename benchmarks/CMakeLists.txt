# Microbenchmarks (Google Benchmark) and the whole-trial benchmark. Not run by ctest; see README.
add_executable(formsim_microbench microbench.cc)
target_link_libraries(formsim_microbench PRIVATE formsim_eval benchmark::benchmark formsim_warnings)
target_compile_definitions(formsim_microbench PRIVATE FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}")

add_executable(formsim_trial_bench trial_bench.cc)
target_link_libraries(formsim_trial_bench PRIVATE formsim_eval formsim_warnings)
target_compile_definitions(formsim_trial_bench PRIVATE FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}")

# A controller plugin's round trip per robot per tick, with the example follower (examples/cpp)
# built here as the plugin.
add_library(formsim_bench_centre_follower MODULE ${PROJECT_SOURCE_DIR}/examples/cpp/centre_follower.cc)
target_link_libraries(formsim_bench_centre_follower PRIVATE formsim_plugin_abi)
set_target_properties(formsim_bench_centre_follower PROPERTIES CXX_VISIBILITY_PRESET hidden)
add_executable(formsim_plugin_bench plugin_bench.cc)
target_link_libraries(formsim_plugin_bench PRIVATE formsim_plugin benchmark::benchmark
                                                   formsim_warnings)
target_compile_definitions(formsim_plugin_bench PRIVATE
  BENCH_PLUGIN="$<TARGET_FILE:formsim_bench_centre_follower>")
add_dependencies(formsim_plugin_bench formsim_bench_centre_follower)

# The Python bridge's per-call cost (needs the Python package: python/CMakeLists.txt).
if(TARGET formsim_python_bridge AND TARGET _formsim)
  add_executable(formsim_python_bridge_bench python_bridge_bench.cc)
  target_link_libraries(formsim_python_bridge_bench PRIVATE formsim_plugin_abi benchmark::benchmark
                                                            ${CMAKE_DL_LIBS} formsim_warnings)
  target_compile_definitions(formsim_python_bridge_bench PRIVATE
    FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}"
    FORMSIM_PYTHON_BRIDGE="$<TARGET_FILE:formsim_python_bridge>")
  add_dependencies(formsim_python_bridge_bench formsim_python_bridge _formsim)
endif()

# The roofline report: the machine's limits and each stage's fraction of them (see roofline.cc).
add_executable(formsim_roofline roofline.cc)
target_link_libraries(formsim_roofline PRIVATE formsim_eval formsim_warnings)
target_compile_definitions(formsim_roofline PRIVATE FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}")
