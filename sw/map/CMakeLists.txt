# Localization in a 3D feature map: the map and its file, map building (bundle adjustment with
# Ceres: Debian package libceres-dev), duplicate filtering, PnP in RANSAC, the localizer, the
# AR overlay, the PLY export.
find_package(Ceres QUIET)
if(NOT Ceres_FOUND)
  message(FATAL_ERROR "Ceres not found: install Debian's libceres-dev (scripts/setup.sh does)")
endif()
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc calib3d video)
add_library(kpa_map map.cc pnp.cc build.cc filter.cc localize.cc overlay.cc export.cc)
target_link_libraries(kpa_map PUBLIC kpa_depth kpa_match kpa_geometry kpa_calib kpa_golden
                      kpa_root Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE Ceres::ceres $<BUILD_INTERFACE:kpa_warnings>)
