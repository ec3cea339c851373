add_library(formsim_vision
  blob_detector.cc
  overlay.cc
)
target_include_directories(formsim_vision PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_vision PUBLIC formsim_core PRIVATE opencv_core opencv_imgproc formsim_warnings)
# PNG and JPEG through libpng and libjpeg-turbo, not OpenCV's imgcodecs (and its codec libraries).
target_sources(formsim_vision PRIVATE camera_model.cc gaussian_blur.cc jpeg_artifacts.cc jpeg_codec.cc png_codec.cc)
# The camera model never reads errno, and without it std::sqrt vectorises (sqrtps: exactly
# rounded, the same bits).
set_source_files_properties(camera_model.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
target_link_libraries(formsim_vision PRIVATE PNG::PNG JPEG::JPEG)
target_sources(formsim_vision PRIVATE oracle.cc)
