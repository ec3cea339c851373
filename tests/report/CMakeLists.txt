# `formsim report` end to end (real runs, real matplotlib; label gl: the runs render) and the
# headless Chromium check of its pages (label browser).
add_test(NAME report_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_test.sh $<TARGET_FILE:formsim>
                 ${FORMSIM_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/report_test)
set_tests_properties(report_test PROPERTIES LABELS "gl;report" PASS_REGULAR_EXPRESSION "PASS"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
add_test(NAME browser_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:formsim>
                 ${FORMSIM_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
set_tests_properties(browser_test PROPERTIES LABELS "gl;browser" PASS_REGULAR_EXPRESSION "PASS"
                     FAIL_REGULAR_EXPRESSION "FAIL:")
