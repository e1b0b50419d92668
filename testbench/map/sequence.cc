#include "testbench/map/sequence.h"

#include <cmath>

#include <Eigen/Geometry>

namespace kpa::testbench {

calib::Camera CalibCamera(const scene::Camera& c) {
  calib::Camera cam;
  cam.width = c.width;
  cam.height = c.height;
  cam.K = c.K;
  cam.distortion = cv::Mat(1, 5, CV_64F, cv::Scalar(0));
  for (int i = 0; i < 5; ++i) cam.distortion.at<double>(0, i) = c.distortion[i];
  return cam;
}

void PoseError(const map::Pose& e, const map::Pose& g, double* translation, double* rotation_deg) {
  *translation = (e.Center() - g.Center()).norm();
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(e.R * g.R.transpose()));
  *rotation_deg = std::abs(aa.angle()) * 180 / 3.14159265358979323846;
}

}  // namespace kpa::testbench
