# Synthetic scenes with exact per-pixel depth (used by the depth tests, the demo and the
# localization tests).
add_library(kpa_scene scene.cc)
target_link_libraries(kpa_scene PUBLIC kpa_root ${OpenCV_LIBS} PRIVATE kpa_warnings)
# `kpaccel demo` renders the built-in scene.
if(TARGET kpaccel)
  target_link_libraries(kpaccel PRIVATE kpa_scene)
endif()
