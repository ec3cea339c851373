formsim_add_test(scoring_test SOURCES definition1_test.cc perception_metrics_test.cc
                 LIBS formsim_scoring)
