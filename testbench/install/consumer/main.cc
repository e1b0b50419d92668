// kpaccel_consumer: a program built against the installed kpaccel package (the test
// install_consumer). It renders the library's synthetic scene pair (a textured box 2 m in front
// of the camera, a wall at 4 m, the camera moved 0.1 m sideways, as `kpaccel demo` does),
// detects with the golden backend, runs the two-view depth pipeline and compares the depth of
// the box's points with the scene's exact depth; then it localizes the second camera in the
// triangulated points (PnP in RANSAC, kpaccel::map).
// Exit status: 0 when the depth pipeline succeeds, the median depth error of the box is at most
// 1% and the second camera is found within 5 mm of where it is; 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sw/calib/calib.h"
#include "sw/depth/depth.h"
#include "sw/driver/backend.h"
#include "sw/map/pnp.h"
#include "sw/match/features.h"
#include "sw/scene/scene.h"

namespace {

using namespace kpa;

int Run() {
  const double distance = 2.0, baseline = 0.1;
  const scene::Scene world = scene::BoxBeforeWall(distance);
  const scene::Camera camera;
  const scene::Pose p1 = scene::Pose::FromCenter(cv::Vec3d(-baseline / 2, 0, 0));
  const scene::Pose p2 = scene::Pose::FromCenter(cv::Vec3d(baseline / 2, 0, 0));
  scene::RenderOptions ro;
  ro.noise_sigma = 2;
  ro.seed = 1;
  const cv::Mat f1 = scene::Render(world, camera, p1, ro).image;
  ro.seed = 2;
  const cv::Mat f2 = scene::Render(world, camera, p2, ro).image;

  const std::unique_ptr<driver::Backend> backend = driver::MakeBackend("golden");
  Params params;
  params.features = 2000;
  const driver::Detection d1 = backend->Detect(f1, params), d2 = backend->Detect(f2, params);

  calib::Camera cam;
  cam.width = camera.width;
  cam.height = camera.height;
  cam.K = camera.K;
  depth::Options options;
  options.baseline = baseline;
  const depth::Result r = depth::EstimateDepth(
      f1, f2, match::FeaturesFromKeypoints(d1.keypoints, d1.descriptors),
      match::FeaturesFromKeypoints(d2.keypoints, d2.descriptors), cam, options);
  std::printf("backend %s: %zu and %zu keypoints; depth status %s: %s\n", backend->Name().c_str(),
              d1.keypoints.size(), d2.keypoints.size(), depth::StatusName(r.status),
              r.message.c_str());
  if (r.status != depth::Status::kOk) {
    std::printf("FAIL: the depth pipeline did not succeed\n");
    return 1;
  }

  // The depth error of the box's points against the exact depth of the scene.
  std::vector<double> err;
  for (const depth::Point& p : r.points) {
    const scene::Hit h = scene::Trace(world, camera, p1, p.x1);
    if (h.hit && h.label == scene::kBoxLabel) err.push_back(std::abs(p.X.z() - h.depth) / h.depth);
  }
  if (err.size() < 20) {
    std::printf("FAIL: %zu points on the box (at least 20 wanted)\n", err.size());
    return 1;
  }
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  const double median = err[err.size() / 2];
  std::printf("median depth error of the box: %.3f%% over %zu points (bound 1%%)\n", 100 * median,
              err.size());

  // The second camera localized in the points (camera-1 frame): its centre is `baseline` to
  // the right of the first.
  map::Correspondences c;
  for (const depth::Point& p : r.points) c.Add(p.X, Eigen::Vector2d(p.x2.x, p.x2.y), 1.0);
  Eigen::Matrix3d K;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K(i, j) = camera.K(i, j);
  map::Pose pose;
  std::vector<bool> inliers;
  map::PnpReport report;
  const bool found = map::SolvePnpRansac(c, K, map::PnpOptions(), &pose, &inliers, &report);
  const double centre_error = (pose.Center() - Eigen::Vector3d(baseline, 0, 0)).norm();
  std::printf("camera 2 by PnP: %s, %d/%d inliers, centre %.2f mm from the truth (bound 5 mm)\n",
              found ? "found" : "not found", report.inliers, report.correspondences,
              1e3 * centre_error);

  if (median > 0.01) {
    std::printf("FAIL: the median depth error of the box is above 1%%\n");
    return 1;
  }
  if (!found || centre_error > 0.005) {
    std::printf("FAIL: the second camera was not localized within 5 mm\n");
    return 1;
  }
  std::printf("OK\n");
  return 0;
}

}  // namespace

int main() {
  try {
    return Run();
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 1;
  }
}
