formsim_add_test(eval_closed_loop_test SOURCES closed_loop_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_determinism_test SOURCES determinism_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_paper_behaviour_test SOURCES paper_behaviour_test.cc LIBS formsim_eval LABELS gl)
