# OpenCV from Debian's narrow packages (libopencv-core-dev, -imgproc-dev, -imgcodecs-dev,
# -videoio-dev, -calib3d-dev; calib3d only for tests) ships headers and libraries but no
# OpenCVConfig.cmake (that comes only with the big libopencv-dev). Use the config when present,
# else make the same imported targets by hand.
set(_formsim_cv_components core imgproc imgcodecs videoio calib3d)
find_package(OpenCV QUIET COMPONENTS ${_formsim_cv_components})
if(OpenCV_FOUND)
  message(STATUS "OpenCV ${OpenCV_VERSION} (config package)")
  return()
endif()

find_path(FORMSIM_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(c IN LISTS _formsim_cv_components)
  find_library(FORMSIM_OPENCV_${c}_LIBRARY opencv_${c} REQUIRED)
  if(NOT TARGET opencv_${c})
    add_library(opencv_${c} SHARED IMPORTED)
    set_target_properties(opencv_${c} PROPERTIES
      IMPORTED_LOCATION "${FORMSIM_OPENCV_${c}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${FORMSIM_OPENCV_INCLUDE_DIR}")
  endif()
endforeach()
message(STATUS "OpenCV (narrow Debian packages): ${FORMSIM_OPENCV_INCLUDE_DIR}")
