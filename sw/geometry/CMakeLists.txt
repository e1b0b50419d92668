# Two-view geometry: generic RANSAC, essential/fundamental/homography estimators, pose choice
# and refinement, linear and optimal triangulation.
add_library(kpa_geometry two_view.cc triangulation.cc)
target_link_libraries(kpa_geometry PUBLIC kpa_root Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
