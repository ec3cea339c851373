formsim_add_test(formation_test SOURCES library_test.cc shape_test.cc LIBS formsim_formation)
