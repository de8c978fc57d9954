# depth -> height -> binary observations (opencv), and the observer that renders them
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(pushtamp_perception
  cube_estimator.cpp
  depth_image.cpp
  images.cpp
  observation.cpp
  observer.cpp
  square_fit.cpp
)
target_include_directories(pushtamp_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pushtamp_perception PUBLIC pushtamp_render pushtamp_scene opencv_core opencv_imgproc)
