# The Python package's tests (python3 -m unittest, PYTHONPATH=build/python): real trials, so they
# render (label gl). cli_test exits 77 (skipped) while formsim has no --controller flag.
if(NOT FORMSIM_PYTHON_PACKAGE)
  return()
endif()
foreach(t follower observation errors determinism cli)
  add_test(NAME python_${t}_test
           COMMAND ${FORMSIM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.py -v)
  set_tests_properties(python_${t}_test PROPERTIES
    LABELS "gl;python"
    SKIP_RETURN_CODE 77
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FORMSIM_SOURCE_DIR=${FORMSIM_SOURCE_DIR};FORMSIM_BIN=$<TARGET_FILE:formsim>")
endforeach()
