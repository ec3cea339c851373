formsim_add_test(app_test SOURCES app_test.cc LIBS formsim_core LABELS gl)
target_compile_definitions(app_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(app_test formsim)
