formsim_add_test(app_test SOURCES app_test.cc LIBS formsim_core LABELS gl)
target_compile_definitions(app_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(app_test formsim)
formsim_add_test(battery_test SOURCES battery_test.cc LIBS formsim_core nlohmann_json::nlohmann_json LABELS gl)
target_compile_definitions(battery_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(battery_test formsim)
formsim_add_test(sweep_test SOURCES sweep_test.cc LIBS formsim_core nlohmann_json::nlohmann_json LABELS gl)
target_compile_definitions(sweep_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(sweep_test formsim)
# The worker command line alone (no binary run, no GL).
formsim_add_test(app_worker_command_test SOURCES worker_command_test.cc LIBS formsim_app_worker)
# Finding and running the report script (no binary run, no GL; /bin/sh stands in for python).
formsim_add_test(app_report_command_test SOURCES report_command_test.cc LIBS formsim_app_report)
# --controller / --detector and the crash handler (no binary run, no GL; real fatal signals in
# a forked child).
formsim_add_test(app_plugin_test SOURCES plugin_flags_test.cc plugin_crash_test.cc
                 LIBS formsim_app_plugin)
target_compile_definitions(app_plugin_test PRIVATE
  TEST_PLUGIN="$<TARGET_FILE:formsim_test_plugin>")
add_dependencies(app_plugin_test formsim_test_plugin)
# The binary with real plugins: bad input, a plugin's error, a crash, a battery that goes on.
formsim_add_test(app_plugin_run_test SOURCES plugin_run_test.cc
                 LIBS formsim_core nlohmann_json::nlohmann_json LABELS gl)
target_compile_definitions(app_plugin_run_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>"
  TEST_PLUGIN="$<TARGET_FILE:formsim_test_plugin>"
  TEST_PLUGIN_MISSING_STEP="$<TARGET_FILE:formsim_test_missing_step>"
  TEST_PLUGIN_ABI_MISMATCH="$<TARGET_FILE:formsim_test_abi_mismatch>")
add_dependencies(app_plugin_run_test formsim formsim_test_plugin formsim_test_missing_step
                 formsim_test_abi_mismatch)
# --video-layout and --video-size: real MP4s checked with ffprobe.
formsim_add_test(app_video_test SOURCES video_flags_test.cc LIBS formsim_core LABELS gl)
target_compile_definitions(app_video_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>")
add_dependencies(app_video_test formsim)
# --record and `formsim replay` through the binary.
formsim_add_test(app_record_replay_test SOURCES record_replay_test.cc LIBS formsim_core LABELS gl)
target_compile_definitions(app_record_replay_test PRIVATE FORMSIM_BINARY="$<TARGET_FILE:formsim>"
  TEST_PLUGIN="$<TARGET_FILE:formsim_test_plugin>")
add_dependencies(app_record_replay_test formsim formsim_test_plugin)
