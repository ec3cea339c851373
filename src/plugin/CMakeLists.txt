# The C ABI for plugins: headers only (include/formsim/plugin.h), what an out-of-tree plugin
# builds against (installed as formsim::plugin, cmake/FormsimInstall.cmake).
add_library(formsim_plugin_abi INTERFACE)
target_include_directories(formsim_plugin_abi INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)

# Loading plugins (dlopen) and adapting them to formsim::Controller / formsim::Detector.
add_library(formsim_plugin STATIC
  active_call.cc
  plugin_controller.cc
  plugin_instance.cc
  plugin_detector.cc
  plugin_library.cc
  plugin_set.cc
)
target_include_directories(formsim_plugin PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_plugin
  PUBLIC formsim_core formsim_model formsim_plugin_abi
  PRIVATE ${CMAKE_DL_LIBS} formsim_warnings)
