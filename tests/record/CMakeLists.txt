formsim_add_test(record_test SOURCES recording_test.cc LIBS formsim_record)
# Recording a real closed-loop trial through eval::Trial and replaying it.
formsim_add_test(record_replay_test SOURCES replay_test.cc LIBS formsim_record formsim_eval
                 formsim_app_record LABELS gl)
