# The MP4 writer, the one user of OpenCV's videoio: apart from io so that reading worlds and
# writing trial outputs (and everything that links io) needs no OpenCV.
add_library(formsim_video STATIC
  video_writer.cc
)
target_include_directories(formsim_video PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(formsim_video
  PUBLIC formsim_core
  PRIVATE opencv_core opencv_imgproc opencv_videoio opencv_imgcodecs formsim_warnings)
