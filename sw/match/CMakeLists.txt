# The features of a frame (features.h), descriptor matching and sub-pixel refinement of matched
# pairs.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core video)
add_library(kpa_match features.cc match.cc subpixel.cc)
target_link_libraries(kpa_match PUBLIC kpa_root ${OpenCV_LIBS}
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mpopcnt KPA_HAVE_MPOPCNT)
if(KPA_HAVE_MPOPCNT)
  # One instruction a 64-bit popcount (every x86-64 CPU since 2008 has it).
  set_source_files_properties(match.cc PROPERTIES COMPILE_OPTIONS -mpopcnt)
endif()
