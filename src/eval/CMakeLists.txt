add_library(formsim_eval
  blow_up.cc
  radio.cc
  range_sensor.cc
  trial.cc
  trial_setup.cc
  trial_params.cc
  trial_events.cc
  faults.cc
  control_robots.cc
  trial_video.cc
  video_layout.cc
  camera_pipeline.cc
  odometry_sensor.cc
  formation_scoring.cc
  marker_geometry.cc
)
target_include_directories(formsim_eval PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_eval
  PUBLIC formsim_core formsim_formation formsim_model formsim_io formsim_sim formsim_render formsim_vision formsim_control formsim_scoring
  PRIVATE formsim_video formsim_warnings)
