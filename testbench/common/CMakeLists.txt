# kpa_testutil: helpers shared by the project's tests (sample images, seeded random frames).
add_library(kpa_testutil testutil.cc)
target_link_libraries(kpa_testutil PUBLIC kpa_root kpa_io GTest::gtest ${OpenCV_LIBS}
                      PRIVATE kpa_warnings)
