# Two-view metric depth pipeline and its outputs (CSV, PLY, PNG, JSON, written as one set through
# kpa_io's output files).
add_library(kpa_depth depth.cc output.cc)
target_link_libraries(kpa_depth PUBLIC kpa_match kpa_geometry kpa_calib kpa_io kpa_root
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
