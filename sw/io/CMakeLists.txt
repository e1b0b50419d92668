# kpa_io: frames from image files (image.h), and the detect YAML, a Detection <-> FileStorage
# (detection_yaml.h).
add_library(kpa_io image.cc detection_yaml.cc)
target_link_libraries(kpa_io PUBLIC kpa_driver_core kpa_root ${OpenCV_LIBS} PRIVATE kpa_warnings)
