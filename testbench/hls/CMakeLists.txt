# C-simulation testbenches of the HLS kernels: per stage against the OpenCV calls, whole
# kernels against the golden model, and the synthesizable-subset check (docs/hls.md).
add_library(kpa_hls_run hls_run.cc)
target_link_libraries(kpa_hls_run PUBLIC kpa_hls kpa_root ${OpenCV_LIBS} PRIVATE kpa_warnings)

foreach(name hls_stage_test hls_kernel_test)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE kpa_hls kpa_hls_run kpa_golden kpa_testutil
                        GTest::gtest_main kpa_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hls TIMEOUT 300)
endforeach()
add_dependencies(hls_stage_test kpa_tables)
target_compile_definitions(hls_stage_test PRIVATE KPA_GENERATED_DIR="${PROJECT_BINARY_DIR}/generated")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME check_hls_subset
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-hls-subset
                 ${PROJECT_SOURCE_DIR}/hls)
add_test(NAME check_hls_subset_self_test
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-hls-subset --self-test)
set_tests_properties(check_hls_subset check_hls_subset_self_test PROPERTIES LABELS hls)

# The csim backend through the driver and the CLI.
add_executable(csim_backend_test csim_backend_test.cc)
target_link_libraries(csim_backend_test PRIVATE kpa_driver kpa_testutil GTest::gtest_main
                      kpa_warnings)
target_compile_definitions(csim_backend_test PRIVATE KPACCEL_BINARY="$<TARGET_FILE:kpaccel>")
add_dependencies(csim_backend_test kpaccel)
gtest_discover_tests(csim_backend_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hls)

# C-sim speed (not a test): built by the `benchmarks` target.
add_executable(hls_csim_bench EXCLUDE_FROM_ALL hls_csim_bench.cc)
target_link_libraries(hls_csim_bench PRIVATE kpa_hls_run kpa_testutil benchmark::benchmark
                      kpa_warnings)
add_dependencies(benchmarks hls_csim_bench)
