# Tests of the golden model: against cv::ORB, its parts against OpenCV calls and independent
# sums, and the descriptor quality of binned angles.
foreach(name golden_orb_test golden_parts_test golden_quality_test)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE kpa_golden kpa_testutil GTest::gtest_main kpa_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endforeach()
