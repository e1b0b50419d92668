# kpa_scene: synthetic scenes with exact per-pixel depth (scene.h): what `kpaccel demo` renders,
# and what the depth and localization tests are built on.
# sequence.h: the camera path around three boxes that `kpaccel scene render` writes and the
# localization tests use.
add_library(kpa_scene scene.cc sequence.cc)
target_link_libraries(kpa_scene PUBLIC kpa_root Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
