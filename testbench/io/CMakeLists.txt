# Tests of reading inputs (sw/io): images checked before they are decoded (header, size limit,
# PNG and JPEG structure), and files that are not regular refused without blocking.
add_executable(image_test image_test.cc)
target_link_libraries(image_test PRIVATE kpa_io ${OpenCV_LIBS} GTest::gtest_main kpa_warnings)
gtest_discover_tests(image_test DISCOVERY_TIMEOUT 60)

# The one way outputs are written (sw/io/output_file.h): failures, sets, races and signals.
add_executable(output_file_test output_file_test.cc)
target_link_libraries(output_file_test PRIVATE kpa_io GTest::gtest_main kpa_warnings)
gtest_discover_tests(output_file_test DISCOVERY_TIMEOUT 60)

# Frames of a video file or a camera (sw/io/frame_source.h).
add_executable(frame_source_test frame_source_test.cc)
target_link_libraries(frame_source_test PRIVATE kpa_io ${OpenCV_LIBS} GTest::gtest_main
                      kpa_warnings)
gtest_discover_tests(frame_source_test DISCOVERY_TIMEOUT 60)
