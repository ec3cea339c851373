formsim_add_test(io_test
  SOURCES
    atomic_file_test.cc
    mesh_loader_test.cc
    overrides_test.cc
    paper_worlds_test.cc
    shipped_worlds_test.cc
    robot_model_test.cc
    trial_record_test.cc
    world_keys_test.cc
    world_loader_test.cc
    world_plugins_test.cc
    yaml_schema_test.cc
  LIBS formsim_io
  LABELS io)
