# Batteries and sweeps without a simulation: formsim_batch alone (core, io, nlohmann_json), with
# shell scripts as the workers. Neither Bullet, EGL nor OpenCV is linked.
formsim_add_test(batch_battery_test SOURCES battery_test.cc LIBS formsim_batch)
formsim_add_test(batch_sweep_test SOURCES sweep_test.cc LIBS formsim_batch)
