# kpaccel: the one build of golden model, HLS C-sim, RTL (Verilator), host software, tests and
# benchmarks. Include paths are rooted at the repository top: #include "golden/constants.h".
cmake_minimum_required(VERSION 3.25)
project(kpaccel VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d videoio)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
include(GNUInstallDirs)

enable_testing()
include(GoogleTest)

# Warnings for the project's own code (not for generated Verilator sources).
# -ffp-contract=off: float code that must round exactly like OpenCV's (pattern rotation,
# level scales) is never fused into FMA. The installed libraries link it as
# $<BUILD_INTERFACE:kpa_warnings>, so that it stays out of the exported package.
add_library(kpa_warnings INTERFACE)
target_compile_options(kpa_warnings INTERFACE -Wall -Wextra -Werror -ffp-contract=off)
# The include root of every target: the source and build tops here, include/kpaccel installed.
add_library(kpa_root INTERFACE)
target_include_directories(kpa_root INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/kpaccel>)
target_compile_features(kpa_root INTERFACE cxx_std_17)

# Where the sample images come from (Debian's opencv-doc).
set(KPA_SAMPLE_DATA "/usr/share/doc/opencv-doc/examples/data" CACHE PATH "OpenCV sample images")
add_compile_definitions(KPA_SAMPLE_DATA="${KPA_SAMPLE_DATA}")

# Benchmarks are built by `make bench` (target `benchmarks`), never run by `make test`.
add_custom_target(benchmarks)

add_subdirectory(golden)
add_subdirectory(hls)
add_subdirectory(rtl)
add_subdirectory(sw)
# The Python module kpaccel (python/, docs/install.md): only with pybind11 and the Python 3
# headers; before testbench/, whose python/ tests it.
add_subdirectory(python)
add_subdirectory(testbench)
add_subdirectory(board)

# The product stands alone: no product target links a testbench library (checked now) and no
# product source includes a testbench header (the test below).
include(testbench/product_check.cmake)
kpa_check_product_links()
add_test(NAME product_includes_no_testbench
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/testbench/product_check.cmake)

# Installation (docs/install.md): `cmake --install <build> --prefix <prefix>` puts the host
# library there as the CMake package kpaccel (find_package(kpaccel)):
#   include/kpaccel/  the public headers at their paths from the source root: every header of
#                     the components below, and the headers of golden/ and hls/ they include
#   lib/              the static libraries libkpa_<name>.a, exported as kpaccel::<name>
#   lib/cmake/kpaccel kpaccelConfig.cmake, kpaccelConfigVersion.cmake, kpaccelTargets*.cmake
#   bin/kpaccel       the executable
# kpa_rtl_accel (the Verilator model the rtl backend runs) and kpa_hls are exported because
# kpa_driver and kpa_driver_core link them; neither has installed headers. kpa_warnings, the
# 4-level builds and everything of testbench/ are not installed. The test install_consumer
# (testbench/install) installs into a temporary prefix and builds a project against it.
include(CMakePackageConfigHelpers)
set(KPA_INSTALL_COMPONENTS driver io scene match geometry calib depth map)
set(KPA_INSTALL_LIBRARIES kpa_root kpa_golden kpa_hls kpa_rtl_accel kpa_driver_core)
foreach(component IN LISTS KPA_INSTALL_COMPONENTS)
  list(APPEND KPA_INSTALL_LIBRARIES kpa_${component})
  install(DIRECTORY sw/${component} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kpaccel/sw
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(FILES golden/constants.h golden/golden.h golden/orb_pattern.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kpaccel/golden)
install(FILES hls/kpa_config.h hls/kpa_types.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kpaccel/hls)
foreach(lib IN LISTS KPA_INSTALL_LIBRARIES)
  string(REGEX REPLACE "^kpa_" "" name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${KPA_INSTALL_LIBRARIES} EXPORT kpaccelTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS kpaccel RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(KPA_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/kpaccel)
install(EXPORT kpaccelTargets NAMESPACE kpaccel:: DESTINATION ${KPA_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kpaccelConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
# kpaccelConfig.cmake finds the packages the exported targets name, with the versions and
# components this build asks for (OpenCV: those of the top, sw/match and sw/map; Ceres: kpa_map
# links it), then defines kpaccel::kpaccel.
list(TRANSFORM KPA_INSTALL_COMPONENTS PREPEND kpaccel:: OUTPUT_VARIABLE KPA_UMBRELLA_LINKS)
list(JOIN KPA_INSTALL_COMPONENTS ", " KPA_INSTALL_COMPONENT_NAMES)
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/kpaccelConfig.cmake @ONLY CONTENT [=[
# kpaccel @PROJECT_VERSION@: the host library of the keypoint accelerator as a CMake package.
# Targets: kpaccel::<component> for each of @KPA_INSTALL_COMPONENT_NAMES@
# (with golden, hls, driver_core, rtl_accel and root as their dependencies), and
# kpaccel::kpaccel, which links all the components.
include(CMakeFindDependencyMacro)
find_dependency(OpenCV 4.6 COMPONENTS core imgproc imgcodecs features2d calib3d videoio video)
find_dependency(Eigen3 3.4 NO_MODULE)
find_dependency(Ceres)
include("${CMAKE_CURRENT_LIST_DIR}/kpaccelTargets.cmake")
if(NOT TARGET kpaccel::kpaccel)
  add_library(kpaccel::kpaccel INTERFACE IMPORTED)
  set_target_properties(kpaccel::kpaccel PROPERTIES
                        INTERFACE_LINK_LIBRARIES "@KPA_UMBRELLA_LINKS@")
endif()
]=])
install(FILES ${PROJECT_BINARY_DIR}/kpaccelConfig.cmake
              ${PROJECT_BINARY_DIR}/kpaccelConfigVersion.cmake
        DESTINATION ${KPA_INSTALL_CMAKEDIR})
