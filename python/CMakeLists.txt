# The report package (matplotlib), copied into the build tree so that `formsim report` finds it
# two levels above the binary: build/python/formsim-report.py (app/report_command.h).
file(GLOB FORMSIM_REPORT_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/formsim-report.py
     ${CMAKE_CURRENT_SOURCE_DIR}/formsim_report/*.py)
foreach(f ${FORMSIM_REPORT_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${f})
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${rel} COPYONLY)
endforeach()
