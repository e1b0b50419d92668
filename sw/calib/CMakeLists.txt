# Chessboard calibration, the OpenCV sample camera YAML (read and checked), undistortion. Images
# and camera files are read through kpa_io (checked before they are decoded or parsed).
add_library(kpa_calib calib.cc)
target_link_libraries(kpa_calib PUBLIC kpa_root kpa_io Eigen3::Eigen ${OpenCV_LIBS}
                      PRIVATE $<BUILD_INTERFACE:kpa_warnings>)
