# Matching tests (against cv::BFMatcher).
add_executable(match_test match_test.cc)
target_link_libraries(match_test PRIVATE kpa_match ${OpenCV_LIBS} GTest::gtest_main kpa_warnings)
gtest_discover_tests(match_test DISCOVERY_TIMEOUT 60)

add_executable(subpixel_test subpixel_test.cc)
target_link_libraries(subpixel_test PRIVATE kpa_match ${OpenCV_LIBS} GTest::gtest_main kpa_warnings)
gtest_discover_tests(subpixel_test DISCOVERY_TIMEOUT 60)
