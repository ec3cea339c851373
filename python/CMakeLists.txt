# The report package (matplotlib), copied into the build tree so that `formsim report` finds it
# two levels above the binary: build/python/formsim-report.py (app/report_command.h).
file(GLOB FORMSIM_REPORT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/formsim-report.py
     ${CMAKE_CURRENT_SOURCE_DIR}/formsim_report/*.py)
foreach(f ${FORMSIM_REPORT_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${f})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${rel} COPYONLY)
endforeach()

# The `formsim` Python package (docs/python.md): build/python/formsim/ holds its .py files, the
# extension _formsim (the public C++ API, over libformsim) and libformsim_python_bridge.so (the
# controller plugin that runs a Python class). PYTHONPATH=build/python imports it.
file(GLOB FORMSIM_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/formsim/*.py)
foreach(f ${FORMSIM_PY_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${f})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${rel} COPYONLY)
endforeach()

# Debian's python3-numpy and python3-opencv are for /usr/bin/python3; a python3 earlier on PATH
# (pyenv, a venv) would build a module that interpreter cannot use with them. -DPython_EXECUTABLE
# picks another.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module Development.Embed)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "formsim Python package: skipped (needs python3-dev and pybind11-dev)")
  return()
endif()
set(FORMSIM_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)

set(FORMSIM_PY_OUT ${CMAKE_CURRENT_BINARY_DIR}/formsim)

# The bridge needs only the public headers: the types it hands to Python are registered by
# _formsim, which the `formsim` package imports.
add_library(formsim_python_bridge SHARED src/bridge.cc)
target_link_libraries(formsim_python_bridge PRIVATE formsim_plugin_abi pybind11::embed Eigen3::Eigen
                                                    ${CMAKE_DL_LIBS} formsim_warnings)
# Only the C ABI leaves the library.
set_target_properties(formsim_python_bridge PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${FORMSIM_PY_OUT})

if(TARGET formsim_api)
  # A MODULE without libpython: the interpreter that imports it provides Python's symbols.
  pybind11_add_module(_formsim MODULE src/module.cc src/types.cc src/trial_binding.cc)
  target_link_libraries(_formsim PRIVATE formsim_api formsim_warnings)
  set_target_properties(_formsim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FORMSIM_PY_OUT})
  set(FORMSIM_PYTHON_PACKAGE ON PARENT_SCOPE)
else()
  message(STATUS "formsim Python package: _formsim skipped (no formsim_api target yet)")
endif()

# `cmake --install BUILD --prefix P`: the package in P/lib/formsim, where the formsim binary looks
# for the bridge (../lib/formsim beside P/bin, src/plugin/plugin_set.cc); PYTHONPATH=P/lib imports
# it. _formsim finds libformsim.so in P/<libdir>.
include(GNUInstallDirs)
install(FILES ${FORMSIM_PY_SOURCES} DESTINATION lib/formsim)
install(TARGETS formsim_python_bridge LIBRARY DESTINATION lib/formsim)
if(TARGET _formsim)
  set_target_properties(_formsim PROPERTIES INSTALL_RPATH "$ORIGIN/../../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS _formsim LIBRARY DESTINATION lib/formsim)
endif()
