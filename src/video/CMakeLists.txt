# The MP4 writer. Its encoder is OpenCV's videoio (FFmpeg), which maps about 240 shared libraries:
# it lives in the module formsim_videoio, opened by formsim_video only when a video is written, so
# that a trial without --video (every battery and sweep worker) starts without them.
add_library(formsim_videoio MODULE videoio_module.cc)
target_include_directories(formsim_videoio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_videoio PRIVATE opencv_core opencv_imgproc opencv_videoio formsim_warnings)
set_target_properties(formsim_videoio PROPERTIES PREFIX "lib" OUTPUT_NAME formsim_videoio
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/formsim  # core/helper_module.h
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

add_library(formsim_video STATIC
  video_writer.cc
)
target_include_directories(formsim_video PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_video PUBLIC formsim_core PRIVATE formsim_warnings)
add_dependencies(formsim_video formsim_videoio)  # whatever can write a video gets the module built
