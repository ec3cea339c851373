add_library(formsim_vision
  blob_detector.cc
  overlay.cc
)
target_include_directories(formsim_vision PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_vision PUBLIC formsim_core PRIVATE opencv_core opencv_imgproc formsim_warnings)
target_sources(formsim_vision PRIVATE camera_model.cc png_codec.cc)
target_link_libraries(formsim_vision PRIVATE opencv_imgcodecs)
target_sources(formsim_vision PRIVATE oracle.cc)
