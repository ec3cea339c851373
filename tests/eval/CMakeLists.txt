formsim_add_test(eval_closed_loop_test SOURCES closed_loop_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_blow_up_test SOURCES blow_up_test.cc LIBS formsim_eval)
formsim_add_test(eval_determinism_test SOURCES determinism_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_paper_behaviour_test SOURCES paper_behaviour_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_metrics_test SOURCES metrics_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_formation_scoring_test SOURCES formation_scoring_test.cc LIBS formsim_eval)
formsim_add_test(eval_perception_test SOURCES perception_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_sensor_rates_test SOURCES sensor_rates_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_video_layout_test SOURCES video_layout_test.cc LIBS formsim_eval)
formsim_add_test(eval_faults_test SOURCES faults_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_radio_test SOURCES radio_test.cc LIBS formsim_eval)
# The Table 5 mini-battery (2 seeds, both robots; ctest -R eval_table5_battery_test): 18
# closed-loop trials, run by CI with the rest (scripts/test).
formsim_add_test(eval_table5_battery_test SOURCES table5_battery_test.cc LIBS formsim_eval LABELS gl)
# The 32-robot column forms (worlds/scale/column-n32.yaml, seeds 1 and 2; about 20 s each).
formsim_add_test(eval_scale_test SOURCES scale_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_regain_test SOURCES regain_test.cc LIBS formsim_eval LABELS gl)
formsim_add_test(eval_rolling_shutter_test SOURCES rolling_shutter_test.cc LIBS formsim_eval LABELS gl)
