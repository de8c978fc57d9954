# charts as png through plplot (libplplot-dev, plplot-driver-cairo)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
add_library(pushtamp_plot plot.cpp)
target_link_libraries(pushtamp_plot PUBLIC pushtamp_common PRIVATE PkgConfig::PLPLOT)
