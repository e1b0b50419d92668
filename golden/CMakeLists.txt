# The golden model: OpenCV calls plus ORB's published pattern. Depends on OpenCV only (never on
# sw/ or hls/).
add_library(kpa_golden golden.cc orb_pattern.cc)
target_link_libraries(kpa_golden PUBLIC kpa_root ${OpenCV_LIBS}
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
target_include_directories(kpa_golden SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
