# `cmake --install BUILD --prefix P`: the formsim binary (P/bin) and its video module, the public headers
# (P/include/formsim/), libformsim.so (the C++ API, target formsim_api from src/api) and a CMake
# package, so that `find_package(formsim)` gives
#   formsim::formsim  the C++ API (formsim/trial.h ...), needs Eigen3
#   formsim::plugin   the plugin C ABI (formsim/plugin.h), headers only: what a plugin builds on
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FORMSIM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/formsim)

install(TARGETS formsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The video module, where core/helper_module.h looks for it (P/lib/formsim, not the libdir).
install(TARGETS formsim_videoio LIBRARY DESTINATION lib/formsim)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/formsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")

set_target_properties(formsim_plugin_abi PROPERTIES EXPORT_NAME plugin)
set(FORMSIM_EXPORTED formsim_plugin_abi)
if(TARGET formsim_api)
  set_target_properties(formsim_api PROPERTIES EXPORT_NAME formsim)
  list(APPEND FORMSIM_EXPORTED formsim_api)
endif()
install(TARGETS ${FORMSIM_EXPORTED} EXPORT formsimTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT formsimTargets NAMESPACE formsim:: DESTINATION ${FORMSIM_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/formsimConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/formsimConfig.cmake
                              INSTALL_DESTINATION ${FORMSIM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/formsimConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/formsimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/formsimConfigVersion.cmake
        DESTINATION ${FORMSIM_INSTALL_CMAKEDIR})
