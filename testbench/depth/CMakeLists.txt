# Depth pipeline tests, the accuracy table generator.
add_library(kpa_thesis_scene STATIC thesis_scene.cc)
target_link_libraries(kpa_thesis_scene PUBLIC kpa_depth kpa_scene kpa_driver ${OpenCV_LIBS}
                      PRIVATE kpa_warnings)
add_executable(depth_table depth_table.cc)
target_link_libraries(depth_table PRIVATE kpa_thesis_scene kpa_warnings)
foreach(name accuracy_test status_test aloe_test)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE kpa_thesis_scene GTest::gtest_main kpa_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
