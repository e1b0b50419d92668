// The thesis's depth accuracy table on synthetic scenes (testbench/depth/thesis_scene.h): every
// cell where the views overlap by at least half, the relative pose estimated from the images
// (5-point essential matrix, optimal triangulation, sub-pixel matches, golden backend).
// Required: median relative depth error of the box's points <= 1% where the box's disparity is
// >= 20 px; elsewhere <= 5% or the named status low_parallax. Baseline 0: zero_baseline.
#include <cstdio>

#include <opencv2/calib3d.hpp>

#include <gtest/gtest.h>

#include "testbench/depth/thesis_scene.h"

namespace kpa::testbench {
namespace {

TEST(DepthAccuracy, ThesisTableOnSyntheticScenes) {
  const Detector detect = BackendDetector("golden", kTableFeatures);
  int cells = 0, goal_met = 0;
  for (double d : TableDistances())
    for (double b : TableBaselines()) {
      if (!CellInTable(d, b)) continue;
      ++cells;
      const CellFrames f = RenderCell(d, b);
      const CellError e = RunOurs(f, detect, depth::Options{});
      std::printf(
          "distance %5.2f m baseline %.2f m disparity %6.1f px: %-12s %d box points, "
          "median error %.3f%%\n",
          d, b, f.nominal_disparity, e.status.c_str(), e.box_points, 100 * e.median_rel_error);
      if (f.nominal_disparity >= 20) {
        EXPECT_EQ(e.status, "ok") << d << " m, " << b << " m";
        EXPECT_GE(e.box_points, 50) << d << " m, " << b << " m";
        EXPECT_LE(e.median_rel_error, 0.01) << d << " m, " << b << " m";
      } else if (e.status != "low_parallax") {
        EXPECT_EQ(e.status, "ok") << d << " m, " << b << " m";
        EXPECT_GE(e.box_points, 50) << d << " m, " << b << " m";
        EXPECT_LE(e.median_rel_error, 0.05) << d << " m, " << b << " m";
      }
      const double goal = f.nominal_disparity >= 10 ? 0.01 : 0.03;
      goal_met += e.status == "ok" && e.median_rel_error <= goal;
    }
  EXPECT_EQ(cells, 35);
  std::printf("goal (<= 1%% at >= 10 px, <= 3%% elsewhere, status ok) met in %d of %d cells\n",
              goal_met, cells);
}

TEST(DepthAccuracy, LinearTriangulationIsAlsoWithinTheBound) {
  // The thesis's method on a cell with a large parallax: the same bound holds.
  depth::Options o;
  o.triangulation = geometry::Triangulation::kLinear;
  const CellError e = RunOurs(RenderCell(1.0, 0.1), BackendDetector("golden", kTableFeatures), o);
  EXPECT_EQ(e.status, "ok");
  EXPECT_LE(e.median_rel_error, 0.01);
}

TEST(DepthAccuracy, ZeroBaselineIsAStatus) {
  const CellFrames f = RenderCell(1.0, 0.1);
  const Detector detect = BackendDetector("golden", kTableFeatures);
  depth::Options o;  // baseline 0
  const depth::Result r = depth::EstimateDepth(f.image1, f.image2, detect(f.image1),
                                               detect(f.image2), ToCalib(f.camera), o);
  EXPECT_EQ(r.status, depth::Status::kZeroBaseline);
  EXPECT_TRUE(r.points.empty());
  EXPECT_NE(r.message.find("baseline"), std::string::npos);
  EXPECT_EQ(depth::ExitCode(r.status), 3);
}

}  // namespace
}  // namespace kpa::testbench

namespace kpa::testbench {
namespace {

// A camera with barrel distortion: undistorting the keypoints (default) or the whole frames
// before detection both give the bound; ignoring the distortion does not.
TEST(DepthAccuracy, DistortedCameraUndistortedByKeypointsOrImages) {
  const double d = 2.5, b = 0.15;
  CellFrames f;
  f.scene = scene::BoxBeforeWall(d, 77);
  f.camera.distortion = cv::Vec<double, 5>(-0.25, 0.08, 0, 0, 0);
  f.pose1 = scene::Pose::FromCenter(cv::Vec3d(-b / 2, 0, 0));
  f.pose2 = scene::Pose::FromCenter(cv::Vec3d(b / 2, 0, 0));
  f.baseline = b;
  scene::RenderOptions ro;
  ro.noise_sigma = 2;
  ro.seed = 1;
  f.image1 = scene::Render(f.scene, f.camera, f.pose1, ro).image;
  ro.seed = 2;
  f.image2 = scene::Render(f.scene, f.camera, f.pose2, ro).image;
  const Detector detect = BackendDetector("golden", kTableFeatures);
  depth::Options o;
  o.baseline = b;

  const calib::Camera cam = ToCalib(f.camera);
  const depth::Result by_points =
      depth::EstimateDepth(f.image1, f.image2, detect(f.image1), detect(f.image2), cam, o);
  const CellError ep = BoxError(f, by_points);
  EXPECT_EQ(ep.status, "ok");
  EXPECT_LE(ep.median_rel_error, 0.01);

  // Whole frames undistorted: the points are then in undistorted pixels; compare each with
  // the truth at its distorted position.
  const cv::Mat u1 = calib::UndistortImage(f.image1, cam),
                u2 = calib::UndistortImage(f.image2, cam);
  calib::Camera pinhole = cam;
  pinhole.distortion = cv::Mat();
  depth::Result by_images = depth::EstimateDepth(u1, u2, detect(u1), detect(u2), pinhole, o);
  EXPECT_EQ(by_images.status, depth::Status::kOk) << by_images.message;
  std::vector<cv::Point3d> rays;
  for (const depth::Point& p : by_images.points)
    rays.emplace_back((p.x1.x - cam.K(0, 2)) / cam.K(0, 0), (p.x1.y - cam.K(1, 2)) / cam.K(1, 1),
                      1);
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.K, cam.distortion, distorted);
  for (size_t i = 0; i < distorted.size(); ++i) by_images.points[i].x1 = distorted[i];
  const CellError ei = BoxError(f, by_images);
  EXPECT_LE(ei.median_rel_error, 0.01);

  const depth::Result ignored =
      depth::EstimateDepth(f.image1, f.image2, detect(f.image1), detect(f.image2), pinhole, o);
  const CellError en = BoxError(f, ignored);
  std::printf(
      "distorted camera: keypoints undistorted %.3f%%, images undistorted %.3f%%, "
      "distortion ignored %.3f%% (%s)\n",
      100 * ep.median_rel_error, 100 * ei.median_rel_error, 100 * en.median_rel_error,
      en.status.c_str());
  EXPECT_TRUE(en.status != "ok" || en.median_rel_error > 2 * ep.median_rel_error);
}

}  // namespace
}  // namespace kpa::testbench
