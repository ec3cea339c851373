formsim_add_test(vision_test SOURCES blob_detector_test.cc LIBS formsim_vision formsim_model)
formsim_add_test(vision_rendered_test SOURCES rendered_blob_test.cc
  LIBS formsim_vision formsim_render formsim_io formsim_sim LABELS gl)
formsim_add_test(oracle_test SOURCES oracle_test.cc LIBS formsim_vision)
formsim_add_test(oracle_vs_render_test SOURCES oracle_vs_render_test.cc
  LIBS formsim_vision formsim_render formsim_io formsim_sim formsim_model LABELS gl)
formsim_add_test(camera_model_test SOURCES camera_model_test.cc LIBS formsim_vision opencv_core opencv_calib3d)
# opencv_imgproc: cv::GaussianBlur, the operator the defocus blur replaces.
formsim_add_test(gaussian_blur_test SOURCES gaussian_blur_test.cc
  LIBS formsim_vision opencv_core opencv_imgproc)
formsim_add_test(camera_sensor_test SOURCES camera_sensor_test.cc LIBS formsim_vision opencv_core opencv_imgproc)
formsim_add_test(overlay_test SOURCES overlay_test.cc LIBS formsim_vision)
formsim_add_test(png_codec_test SOURCES png_codec_test.cc
  LIBS formsim_vision opencv_core opencv_imgcodecs)  # imgcodecs: the other PNG codec
# opencv_imgcodecs: the reference the JPEG stage must match byte for byte.
formsim_add_test(jpeg_codec_test SOURCES jpeg_codec_test.cc
  LIBS formsim_vision opencv_core opencv_imgproc opencv_imgcodecs)
formsim_add_test(jpeg_artifacts_test SOURCES jpeg_artifacts_test.cc LIBS formsim_vision)
