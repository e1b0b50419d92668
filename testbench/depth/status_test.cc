// Every status of the depth pipeline, provoked by the input that should produce it; and the
// known-pose path.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "testbench/depth/thesis_scene.h"

namespace kpa::testbench {
namespace {

using depth::Status;

const Detector& Detect() {
  static const Detector d = BackendDetector("golden", kTableFeatures);
  return d;
}

depth::Result Estimate(const cv::Mat& a, const cv::Mat& b, const calib::Camera& cam,
                       depth::Options o) {
  return depth::EstimateDepth(a, b, Detect()(a), Detect()(b), cam, o);
}

depth::Options WithBaseline(double b) {
  depth::Options o;
  o.baseline = b;
  return o;
}

// Two views of `s` from the given poses, noise sigma 2.
std::pair<cv::Mat, cv::Mat> Views(const scene::Scene& s, const scene::Pose& p1,
                                  const scene::Pose& p2) {
  scene::RenderOptions ro;
  ro.noise_sigma = 2;
  ro.seed = 1;
  const scene::Camera cam;
  cv::Mat a = scene::Render(s, cam, p1, ro).image;
  ro.seed = 2;
  return {a, scene::Render(s, cam, p2, ro).image};
}

const calib::Camera& Cam() {
  static const calib::Camera c = ToCalib(scene::Camera{});
  return c;
}

TEST(DepthStatus, OkWithItsCountsAndOutputsConsistent) {
  const CellFrames f = RenderCell(1.0, 0.1);
  const depth::Result r = Estimate(f.image1, f.image2, Cam(), WithBaseline(0.1));
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_EQ(depth::ExitCode(r.status), 0);
  EXPECT_EQ(r.counts.points, int(r.points.size()));
  EXPECT_LE(r.counts.points, r.counts.pose_inliers);
  EXPECT_LE(r.counts.pose_inliers, r.counts.refined);
  EXPECT_LE(r.counts.refined, r.counts.matches);
  EXPECT_EQ(r.counts.pose_inliers - r.counts.dropped_behind - r.counts.dropped_reprojection -
                r.counts.dropped_parallax,
            r.counts.points);
  EXPECT_NEAR(r.pose.t.norm(), 0.1, 1e-12);  // metric scale from the baseline
  // Camera 2 is 0.1 m to the right: X2 = X1 - (0.1, 0, 0).
  EXPECT_GT(r.pose.t.normalized().dot(Eigen::Vector3d(-1, 0, 0)), std::cos(0.5 * M_PI / 180));
  EXPECT_LT(r.rotation_deg, 0.05);
}

TEST(DepthStatus, KnownPoseGivesTheDepthWithoutEstimation) {
  const CellFrames f = RenderCell(2.5, 0.1);
  depth::Options o;
  o.method = depth::Method::kKnownPose;
  o.known_pose.t = Eigen::Vector3d(-0.1, 0, 0);  // X2 = X1 - (b, 0, 0): camera moved right
  const depth::Result r = Estimate(f.image1, f.image2, Cam(), o);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  const CellError e = BoxError(f, r);
  EXPECT_LE(e.median_rel_error, 0.005);
  EXPECT_NEAR(r.scale, 0.1, 1e-12);
}

TEST(DepthStatus, ZeroBaseline) {
  const CellFrames f = RenderCell(1.0, 0.1);
  const depth::Result r = Estimate(f.image1, f.image2, Cam(), WithBaseline(0));
  EXPECT_EQ(r.status, Status::kZeroBaseline);
  depth::Options o;
  o.method = depth::Method::kKnownPose;  // a known pose without translation
  EXPECT_EQ(Estimate(f.image1, f.image2, Cam(), o).status, Status::kZeroBaseline);
  o.baseline = 0.1;  // ... even with a baseline to scale it to
  EXPECT_EQ(Estimate(f.image1, f.image2, Cam(), o).status, Status::kZeroBaseline);
}

TEST(DepthStatus, NoParallaxWhenTheCameraStands) {
  const scene::Scene s = scene::BoxBeforeWall(1.0);
  const auto v = Views(s, scene::Pose{}, scene::Pose{});
  const depth::Result r = Estimate(v.first, v.second, Cam(), WithBaseline(0.1));
  EXPECT_EQ(r.status, Status::kNoParallax) << r.message;
  EXPECT_TRUE(r.points.empty());
  EXPECT_EQ(depth::ExitCode(r.status), 3);
}

TEST(DepthStatus, PureRotation) {
  const scene::Scene s = scene::BoxBeforeWall(1.0);
  const cv::Matx33d R(
      cv::Matx33d(std::cos(0.05), 0, std::sin(0.05), 0, 1, 0, -std::sin(0.05), 0, std::cos(0.05)));
  const auto v = Views(s, scene::Pose{}, scene::Pose::FromCenter(cv::Vec3d(0, 0, 0), R));
  const depth::Result r = Estimate(v.first, v.second, Cam(), WithBaseline(0.1));
  EXPECT_EQ(r.status, Status::kPureRotation) << r.message;
  EXPECT_NEAR(r.rotation_deg, 0.05 * 180 / M_PI, 0.05);
  EXPECT_TRUE(r.points.empty());
}

TEST(DepthStatus, PureRotationIsNotConfusedWithSmallTranslation) {
  // 2.9 px disparity on the box: little parallax, but parallax.
  const CellFrames f = RenderCell(15, 0.045);
  const depth::Result r = Estimate(f.image1, f.image2, Cam(), WithBaseline(0.045));
  EXPECT_TRUE(r.status == Status::kOk || r.status == Status::kLowParallax) << r.message;
}

TEST(DepthStatus, LowParallax) {
  const CellFrames f = RenderCell(15, 0.025);  // 1.6 px on the box, 0.8 px on the wall
  const depth::Result r = Estimate(f.image1, f.image2, Cam(), WithBaseline(0.025));
  EXPECT_EQ(r.status, Status::kLowParallax) << r.message;
  EXPECT_EQ(depth::ExitCode(r.status), 4);
  EXPECT_FALSE(r.points.empty());  // written, and flagged
  EXPECT_LT(r.median_parallax_deg, 0.1);
}

TEST(DepthStatus, TooFewMatchesOnATexturelessScene) {
  scene::Scene s;
  scene::Quad q;
  q.origin = cv::Vec3d(-5, -5, 3);
  q.edge_u = cv::Vec3d(10, 0, 0);
  q.edge_v = cv::Vec3d(0, 10, 0);
  q.texture = cv::Mat(8, 8, CV_8UC1, cv::Scalar(128));
  s.quads.push_back(q);
  const auto v = Views(s, scene::Pose{}, scene::Pose::FromCenter(cv::Vec3d(0.1, 0, 0)));
  const depth::Result r = Estimate(v.first, v.second, Cam(), WithBaseline(0.1));
  EXPECT_EQ(r.status, Status::kTooFewMatches) << r.message;
  EXPECT_LT(r.counts.matches, 15);
}

TEST(DepthStatus, PlanarDegenerateOnBothPaths) {
  scene::Scene s;
  s.AddWall(2.0, 0, 0, 6, 5, 380.0, 5, scene::kWallLabel);
  const auto v = Views(s, scene::Pose::FromCenter(cv::Vec3d(-0.1, 0, 0)),
                       scene::Pose::FromCenter(cv::Vec3d(0.1, 0, 0)));
  depth::Options o = WithBaseline(0.2);
  o.method = depth::Method::kFundamental;
  const depth::Result r = Estimate(v.first, v.second, Cam(), o);
  EXPECT_EQ(r.status, Status::kPlanarDegenerate) << r.message;
  EXPECT_NE(r.message.find("8-point"), std::string::npos);
  // The 5-point path finds an E, but two poses explain a plane equally: a status too.
  o.method = depth::Method::kEssential;
  const depth::Result e = Estimate(v.first, v.second, Cam(), o);
  EXPECT_EQ(e.status, Status::kPlanarDegenerate) << e.message;
  // With the pose known, the plane's depth is measured.
  o.method = depth::Method::kKnownPose;
  o.known_pose.t = Eigen::Vector3d(-0.2, 0, 0);
  o.baseline = 0;
  const depth::Result k = Estimate(v.first, v.second, Cam(), o);
  EXPECT_EQ(k.status, Status::kOk) << k.message;
  EXPECT_NEAR(k.median_depth, 2.0, 0.01);
}

// A box whose front face fills most of the view, before a wall seen only around it: one
// plane holds most of the matches, but the points off it determine the pose, so the depth is
// measured (within the depth table's bounds), not refused as planar.
TEST(DepthStatus, DominantPlaneWithPointsOffItGivesDepth) {
  CellFrames f;
  f.distance = 1.0;
  f.baseline = 0.1;
  f.scene.AddBox(cv::Vec3d(0, 0, 1.15), cv::Vec3d(0.50, 0.38, 0.3), 760.0, 3, scene::kBoxLabel);
  f.scene.AddWall(2.0, 0, 0, 4, 3, 380.0, 103, scene::kWallLabel);
  f.pose1 = scene::Pose::FromCenter(cv::Vec3d(-0.05, 0, 0));
  f.pose2 = scene::Pose::FromCenter(cv::Vec3d(0.05, 0, 0));
  std::tie(f.image1, f.image2) = Views(f.scene, f.pose1, f.pose2);
  const depth::Result r = Estimate(f.image1, f.image2, Cam(), WithBaseline(0.1));
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  // The front face holds over 90% of the points, the wall some.
  int box = 0, wall = 0;
  for (const depth::Point& p : r.points) {
    const scene::Hit h = scene::Trace(f.scene, f.camera, f.pose1, p.x1);
    box += h.hit && h.label == scene::kBoxLabel;
    wall += h.hit && h.label == scene::kWallLabel;
  }
  EXPECT_GT(box, 9 * wall);
  EXPECT_GE(wall, 15);
  const CellError e = BoxError(f, r);
  EXPECT_GE(e.box_points, 50);
  EXPECT_LE(e.median_rel_error, 0.01);
  EXPECT_GT(r.pose.t.normalized().dot(Eigen::Vector3d(-1, 0, 0)), std::cos(1.0 * M_PI / 180));
}

TEST(DepthStatus, FramesOfDifferentSizes) {
  const CellFrames f = RenderCell(1.0, 0.1);
  cv::Mat small = f.image2(cv::Rect(0, 0, 600, 480)).clone();
  const depth::Result r = Estimate(f.image1, small, Cam(), WithBaseline(0.1));
  EXPECT_EQ(r.status, Status::kSizeMismatch) << r.message;
  EXPECT_EQ(depth::ExitCode(r.status), 1);
}

TEST(DepthStatus, BadCalibration) {
  const CellFrames f = RenderCell(1.0, 0.1);
  calib::Camera wrong = Cam();
  wrong.width = 1280;  // calibrated for another size
  EXPECT_EQ(Estimate(f.image1, f.image2, wrong, WithBaseline(0.1)).status, Status::kBadCalibration);
  calib::Camera zero = Cam();
  zero.K(0, 0) = 0;
  EXPECT_EQ(Estimate(f.image1, f.image2, zero, WithBaseline(0.1)).status, Status::kBadCalibration);
  // Unreadable files: a clear exception naming the file (the CLI reports bad_calibration).
  const std::string path = testing::TempDir() + "/garbage.yml";
  std::ofstream(path) << "this is: [not a camera\n";
  try {
    calib::ReadCamera(path);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
  EXPECT_THROW(calib::ReadCamera(testing::TempDir() + "/missing.yml"), std::runtime_error);
}

TEST(DepthStatus, InvalidOptionsThrow) {
  depth::Options o;
  o.baseline = -1;
  EXPECT_FALSE(o.Check().empty());
  const CellFrames f = RenderCell(1.0, 0.1);
  EXPECT_THROW(Estimate(f.image1, f.image2, Cam(), o), std::invalid_argument);
}

}  // namespace
}  // namespace kpa::testbench
