pushtamp_add_test(test_perception
  SOURCES images_test.cpp observation_test.cpp observer_test.cpp
  LIBS pushtamp_perception opencv_imgcodecs)
