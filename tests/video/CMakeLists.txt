formsim_add_test(video_test SOURCES video_writer_test.cc LIBS formsim_video LABELS video)
