pushtamp_add_test(test_perception
  SOURCES cube_estimator_test.cpp depth_image_test.cpp images_test.cpp observation_test.cpp observer_test.cpp
  LIBS pushtamp_perception pushtamp_sim opencv_imgcodecs)
