# Synthetic scenes with exact per-pixel depth (used by the depth tests, the demo and the
# localization tests).
add_library(kpa_scene scene.cc)
target_link_libraries(kpa_scene PUBLIC kpa_root ${OpenCV_LIBS} PRIVATE kpa_warnings)
# `kpaccel demo` renders the built-in scene.
if(TARGET kpaccel)
  target_link_libraries(kpaccel PRIVATE kpa_scene)
endif()
add_executable(scene_test scene_test.cc)
target_link_libraries(scene_test PRIVATE kpa_scene GTest::gtest_main kpa_warnings)
gtest_discover_tests(scene_test DISCOVERY_TIMEOUT 60)
