# Calibration tests (opencv-doc's chessboard views).
add_executable(calib_test calib_test.cc)
target_link_libraries(calib_test PRIVATE kpa_calib ${OpenCV_LIBS} GTest::gtest_main kpa_warnings)
gtest_discover_tests(calib_test DISCOVERY_TIMEOUT 60)
