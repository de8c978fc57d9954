pushtamp_add_test(test_common SOURCES json_reader_test.cpp rotation_test.cpp assets_test.cpp png_test.cpp LIBS pushtamp_common)
