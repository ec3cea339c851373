# libFuzzer targets (FORMSIM_FUZZ=ON, clang): scripts/ci-fuzz builds and runs them. Each links the
# project libraries it exercises, built here with coverage, ASan and UBSan (top CMakeLists.txt).
# `formsim_fuzzers` builds them all and their seed corpora (fuzz/seeds/<target>/ in the build
# dir, made from the shipped worlds, robots, meshes and sweeps by make_seeds.cmake).
set(_fuzzers
  world_loader_fuzz:formsim_io
  robot_mesh_fuzz:formsim_io
  sweep_spec_fuzz:formsim_batch
  blob_detector_fuzz:formsim_vision
  png_codec_fuzz:formsim_vision
  worker_protocol_fuzz:formsim_batch)

add_custom_target(formsim_fuzz_seeds
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/seeds
          -P ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cmake
  COMMENT "fuzz seed corpora")
add_custom_target(formsim_fuzzers ALL DEPENDS formsim_fuzz_seeds)

foreach(entry IN LISTS _fuzzers)
  string(REPLACE ":" ";" entry "${entry}")
  list(GET entry 0 name)
  list(GET entry 1 lib)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${lib} formsim_warnings)
  target_compile_definitions(${name} PRIVATE FORMSIM_SOURCE_DIR="${FORMSIM_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(formsim_fuzzers ${name})
endforeach()
