# The public API through libformsim.so and formsim/*.h only, as a program outside formsim uses it.
formsim_add_test(api_trial_test SOURCES trial_test.cc LIBS formsim_api LABELS gl)
