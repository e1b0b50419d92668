# kpa_io: frames from image files (image.h), checked before decoding (image_header.h: format,
# size and, for PNG and JPEG, whether the file is whole), input files read without blocking
# (input_file.h), frames of a video file or a camera (frame_source.h), the detect YAML, a
# Detection <-> FileStorage (detection_yaml.h), and the one way outputs are written (output_file.h: unique temporaries, checked writes, fsync, rename,
# sets committed together, temporaries removed on errors and signals).
add_library(kpa_io image.cc image_header.cc input_file.cc detection_yaml.cc output_file.cc
            frame_source.cc)
target_link_libraries(kpa_io PUBLIC kpa_driver_core kpa_root ${OpenCV_LIBS}
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
