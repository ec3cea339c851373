formsim_add_test(core_test SOURCES rng_test.cc pose2_test.cc diagnostics_test.cc sha256_test.cc
                 normal_quantile_test.cc LIBS formsim_core)
formsim_add_test(helper_module_test SOURCES helper_module_test.cc LIBS formsim_core)
add_dependencies(helper_module_test formsim_videoio)  # the module it looks for
