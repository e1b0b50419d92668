# kpa_io: frames from image files, and the detect YAML (a Detection <-> cv::FileStorage).
add_library(kpa_io image.cc)
target_link_libraries(kpa_io PUBLIC kpa_root ${OpenCV_LIBS} PRIVATE kpa_warnings)
