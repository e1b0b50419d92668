// Calibration on opencv-doc's chessboard views left01..left14 reproduces the sample's own
// result (left_intrinsics.yml); the camera file round-trips; undistortion inverts distortion.
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "sw/calib/calib.h"

namespace kpa::calib {
namespace {

std::string Data(const std::string& name) {
  return std::string(KPA_SAMPLE_DATA) + "/" + name;
}

std::vector<std::string> LeftImages() {
  std::vector<std::string> v;
  for (int i = 1; i <= 14; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "left%02d.jpg", i);
    v.push_back(Data(buf));  // left10.jpg is not in opencv-doc: reported as missing
  }
  return v;
}

TEST(Calib, ReadsTheSampleCameraFile) {
  const Camera c = ReadCamera(Data("left_intrinsics.yml"));
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_NEAR(c.K(0, 0), 535.9157, 1e-3);
  EXPECT_NEAR(c.K(1, 2), 235.5708, 1e-3);
  EXPECT_EQ(c.distortion.total(), 5u);
}

TEST(Calib, ReproducesTheSampleIntrinsicsWithinOnePercent) {
  const Camera ref = ReadCamera(Data("left_intrinsics.yml"));
  CalibrateOptions o;
  o.board = cv::Size(9, 6);
  o.square = 0.025;
  const CalibrationResult r = Calibrate(LeftImages(), o);
  std::printf(
      "calibration: %zu views, RMS %.3f px, fx %.2f fy %.2f cx %.2f cy %.2f "
      "(sample: %.2f %.2f %.2f %.2f)\n",
      r.used.size(), r.rms, r.camera.K(0, 0), r.camera.K(1, 1), r.camera.K(0, 2), r.camera.K(1, 2),
      ref.K(0, 0), ref.K(1, 1), ref.K(0, 2), ref.K(1, 2));
  EXPECT_EQ(r.used.size(), 13u);
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_NE(r.rejected[0].find("left10"), std::string::npos);
  EXPECT_LT(r.rms, 1.0);
  for (int k : {0, 1}) {
    EXPECT_NEAR(r.camera.K(k, k), ref.K(k, k), 0.01 * ref.K(k, k));
    EXPECT_NEAR(r.camera.K(k, 2), ref.K(k, 2), 0.01 * ref.K(k, 2));
  }
  // The file written reads back as the same camera.
  const std::string path = testing::TempDir() + "/camera.yml";
  WriteCamera(path, r, o.board, o.square);
  const Camera back = ReadCamera(path);
  EXPECT_EQ(back.width, 640);
  EXPECT_LT(cv::norm(cv::Mat(back.K), cv::Mat(r.camera.K)), 1e-9);
  EXPECT_LT(cv::norm(back.distortion, r.camera.distortion), 1e-12);
}

TEST(Calib, TooFewBoardsIsAClearError) {
  try {
    Calibrate({Data("left01.jpg"), Data("left02.jpg")}, CalibrateOptions{});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  try {
    Calibrate({Data("left01.jpg"), Data("graf1.png")}, CalibrateOptions{});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("graf1.png is"), std::string::npos) << e.what();
  }
}

TEST(Calib, UndistortPointsInvertsProjectPoints) {
  const Camera c = ReadCamera(Data("left_intrinsics.yml"));
  std::vector<cv::Point3d> rays;
  for (double x = -0.5; x <= 0.5; x += 0.1)
    for (double y = -0.4; y <= 0.4; y += 0.1) rays.emplace_back(x, y, 1);
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K, c.distortion, distorted);
  std::vector<cv::Point2f> df(distorted.begin(), distorted.end());
  const std::vector<cv::Point2d> ideal = UndistortPoints(df, c);
  for (size_t i = 0; i < rays.size(); ++i) {
    const cv::Point2d expect(c.K(0, 0) * rays[i].x + c.K(0, 2), c.K(1, 1) * rays[i].y + c.K(1, 2));
    EXPECT_LT(cv::norm(ideal[i] - expect), 1e-3) << i;  // float input: ~1e-4 px
  }
}

TEST(Calib, RejectsInvalidCameraFiles) {
  const std::string path = testing::TempDir() + "/bad_camera.yml";
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(-1, 0, 320, 0, 500, 240, 0, 0, 1));
  }
  EXPECT_THROW(ReadCamera(path), std::runtime_error);
  cv::Size b;
  EXPECT_TRUE(ParseBoard("9x6", &b));
  EXPECT_EQ(b, cv::Size(9, 6));
  EXPECT_FALSE(ParseBoard("9by6", &b));
  EXPECT_FALSE(ParseBoard("9x6x", &b));
}

}  // namespace
}  // namespace kpa::calib
