formsim_add_test(core_test SOURCES rng_test.cc pose2_test.cc diagnostics_test.cc sha256_test.cc
                 LIBS formsim_core)
