# Batteries and sweeps without a simulation: formsim_batch alone (core, io, nlohmann_json), with
# shell scripts as the workers. Neither Bullet, EGL nor OpenCV is linked.
formsim_add_test(batch_battery_test SOURCES battery_test.cc LIBS formsim_batch)
formsim_add_test(batch_sweep_test SOURCES sweep_test.cc LIBS formsim_batch)
formsim_add_test(batch_tasks_test SOURCES tasks_test.cc LIBS formsim_batch)
formsim_add_test(batch_worker_protocol_test SOURCES worker_protocol_test.cc LIBS formsim_batch)
# --backend slurm against a real one-node Slurm (installs slurm-wlm, starts its daemons: root
# only; exit 77, a skip, otherwise). It runs the formsim binary, so it renders (label gl).
add_test(NAME batch_slurm_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:formsim>
                 ${FORMSIM_SOURCE_DIR})
set_tests_properties(batch_slurm_test PROPERTIES LABELS "slurm;gl" SKIP_RETURN_CODE 77
                                                 TIMEOUT 900)
