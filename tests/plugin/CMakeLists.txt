# Real plugins for the tests: shared libraries built from data/, dlopen'd by the tests. The good
# one is plain C, so that formsim/plugin.h is checked as C (with the project's warnings) too.
enable_language(C)

function(formsim_test_plugin name source)
  add_library(${name} MODULE ${source})
  set_target_properties(${name} PROPERTIES PREFIX "lib" C_STANDARD 11 C_EXTENSIONS OFF)
  target_link_libraries(${name} PRIVATE formsim_plugin_abi formsim_warnings)
endfunction()
formsim_test_plugin(formsim_test_plugin data/test_plugin.c)
formsim_test_plugin(formsim_test_missing_step data/missing_step.c)
formsim_test_plugin(formsim_test_abi_mismatch data/abi_mismatch.c)

set(FORMSIM_TEST_PLUGIN_DEFS
  TEST_PLUGIN="$<TARGET_FILE:formsim_test_plugin>"
  TEST_PLUGIN_MISSING_STEP="$<TARGET_FILE:formsim_test_missing_step>"
  TEST_PLUGIN_ABI_MISMATCH="$<TARGET_FILE:formsim_test_abi_mismatch>"
  TEST_NOT_A_LIBRARY="${CMAKE_CURRENT_SOURCE_DIR}/data/not_a_library.so")

formsim_add_test(plugin_test
  SOURCES
    plugin_controller_test.cc
    plugin_detector_test.cc
    plugin_library_test.cc
    plugin_set_test.cc
  LIBS formsim_plugin
  LABELS plugin)
target_compile_definitions(plugin_test PRIVATE ${FORMSIM_TEST_PLUGIN_DEFS})
add_dependencies(plugin_test formsim_test_plugin formsim_test_missing_step
                 formsim_test_abi_mismatch)

# Installed formsim + examples/cpp built out of tree + a successful run with its plugin.
add_test(NAME plugin_install_example
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_example_test.sh ${CMAKE_COMMAND}
                 ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_GENERATOR})
set_tests_properties(plugin_install_example PROPERTIES LABELS "gl;install" TIMEOUT 900)
