# Batteries and sweeps: plans, the worker pool, the sweep spec, statistics, the paper's tables and
# the reports. No simulation, rendering or vision: the workers are other processes.
add_library(formsim_batch STATIC
  aggregate.cc
  battery_report.cc
  json_read.cc
  paper_tables.cc
  plan.cc
  plan_file.cc
  process.cc
  pool.cc
  progress.cc
  report_parts.cc
  report_text.cc
  reports.cc
  runner.cc
  slurm_backend.cc
  spec.cc
  stats.cc
  summary_reader.cc
  sweep_report.cc
  tasks.cc
  worker_protocol.cc
)
target_include_directories(formsim_batch PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_batch
  PUBLIC formsim_core formsim_io nlohmann_json::nlohmann_json
  PRIVATE formsim_warnings)
