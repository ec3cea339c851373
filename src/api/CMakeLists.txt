# libformsim.so: the public C++ API (include/formsim/), the only symbols it exports; the modules
# it is built from stay inside (--exclude-libs), so that a program or plugin built against it
# sees formsim/*.h and nothing else.
add_library(formsim_api SHARED trial.cc)
set_target_properties(formsim_api PROPERTIES OUTPUT_NAME formsim VERSION ${PROJECT_VERSION}
                                             SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(formsim_api PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
target_link_libraries(formsim_api PUBLIC Eigen3::Eigen
                                  PRIVATE formsim_eval formsim_io formsim_render formsim_plugin formsim_warnings)
target_link_options(formsim_api PRIVATE -Wl,--exclude-libs,ALL)
