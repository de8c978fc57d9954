# the hybrid planner: solver, pusher and bullet execution in one stepped loop (paper fig. 2), and
# the contact sheet of a run
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(pushtamp_hybrid contact_sheet.cpp evaluation.cpp evaluation_options.cpp hybrid_planner.cpp hybrid_world.cpp report.cpp
            scene_estimator.cpp)
target_link_libraries(pushtamp_hybrid PUBLIC pushtamp_pusher PRIVATE pushtamp_distributed opencv_imgproc)
