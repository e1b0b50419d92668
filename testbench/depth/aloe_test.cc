// Real images: the Middlebury 2006 pair Aloe (aloeL/aloeR/aloeGT of opencv-doc). The views are
// rectified, so the true rotation is the identity and the translation is along x. aloeGT.png
// holds the left view's disparity in pixels at full size (1282x1110, 0 = unknown; checked:
// the median ratio of matched disparities to its values is 1.000). Middlebury gives
// f = 3740 px for the full-size 2006 images; the principal point is taken at the centre.
// Frames are cropped to 1282x1080 (15 rows off the top and bottom) to fit the accelerator's
// 1080 lines.
//
// The pair is not rectified to a hundredth of a pixel: sub-pixel matches show a vertical
// misalignment growing to +-0.15 px towards the lower corners, the pattern f*x*y*delta of a
// rotation about the vertical axis of delta ~ 0.1 deg. With f = 3740 px that rotation is
// estimated (it is what the images say) and shifts every disparity by f*delta ~ 6.7 px, which
// a scale fit to aloeGT cannot absorb: the median error is then 1.6%, not <= 1%. With integer
// keypoint positions (sub-pixel refinement off) the misalignment is below the quantization,
// the rotation comes out as the identity and every bound holds. Both runs are tested; the
// bound on the median is 1% without and 2% with refinement (docs/depth.md).
#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "sw/depth/depth.h"
#include "testbench/depth/thesis_scene.h"

namespace kpa::testbench {
namespace {

constexpr int kCrop = 15;

cv::Mat Load(const char* name, int flags = cv::IMREAD_GRAYSCALE) {
  const cv::Mat m = cv::imread(std::string(KPA_SAMPLE_DATA) + "/" + name, flags);
  EXPECT_FALSE(m.empty()) << name;
  return m;
}

struct AloeFigures {
  depth::Status status;
  int points = 0;
  double rotation_deg = 0, direction_deg = 0;
  size_t with_gt = 0;
  double median = 1, within5 = 0;
};

AloeFigures RunAloe(bool subpixel) {
  AloeFigures out;
  const cv::Mat L = Load("aloeL.jpg"), R = Load("aloeR.jpg");
  const cv::Mat gt = Load("aloeGT.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(L.size(), cv::Size(1282, 1110));
  EXPECT_EQ(gt.size(), L.size());
  EXPECT_EQ(gt.type(), CV_8UC1);
  if (L.size() != cv::Size(1282, 1110) || gt.size() != L.size() || gt.type() != CV_8UC1) return out;
  const cv::Rect crop(0, kCrop, L.cols, L.rows - 2 * kCrop);
  const cv::Mat l = L(crop).clone(), r = R(crop).clone();
  calib::Camera cam;
  cam.width = l.cols;
  cam.height = l.rows;
  cam.K = cv::Matx33d(3740, 0, (l.cols - 1) / 2.0, 0, 3740, (L.rows - 1) / 2.0 - kCrop, 0, 0, 1);
  const Detector detect = BackendDetector("golden", 3000);
  depth::Options o;
  o.baseline = 0.16;  // Middlebury 2006: 160 mm
  o.subpixel.enabled = subpixel;
  const depth::Result res = depth::EstimateDepth(l, r, detect(l), detect(r), cam, o);
  out.status = res.status;
  out.points = res.counts.points;
  out.rotation_deg = geometry::RotationAngleDeg(res.pose.R);
  // The left camera is on the left: X_right = X_left - (B, 0, 0).
  out.direction_deg = std::acos(std::min(1.0, -res.pose.t.normalized().x())) * 180 / M_PI;

  // Inverse depth against the disparity, one global scale: d_est = k / Z with k the median of
  // d_gt * Z.
  std::vector<double> dz, d_gt, z;
  for (const depth::Point& p : res.points) {
    const int u = int(std::lround(p.x1.x)), v = int(std::lround(p.x1.y)) + kCrop;
    const int g = gt.at<uint8_t>(v, u);
    if (g == 0) continue;
    d_gt.push_back(g);
    z.push_back(p.X.z());
    dz.push_back(g * p.X.z());
  }
  out.with_gt = d_gt.size();
  if (d_gt.size() < 10) return out;
  std::vector<double> tmp = dz;
  std::nth_element(tmp.begin(), tmp.begin() + tmp.size() / 2, tmp.end());
  const double k = tmp[tmp.size() / 2];
  std::vector<double> rel;
  for (size_t i = 0; i < d_gt.size(); ++i) rel.push_back(std::abs(k / z[i] - d_gt[i]) / d_gt[i]);
  std::sort(rel.begin(), rel.end());
  out.median = rel[rel.size() / 2];
  out.within5 = double(std::upper_bound(rel.begin(), rel.end(), 0.05) - rel.begin()) / rel.size();
  std::printf(
      "Aloe, sub-pixel %s: %d points, rotation %.3f deg, translation %.3f deg off x; "
      "%zu with ground truth, f*B fit %.1f px m (3740 * 0.16 = 598.4), median relative "
      "error %.3f%%, %.1f%% within 5%%\n",
      subpixel ? "on" : "off", out.points, out.rotation_deg, out.direction_deg, rel.size(), k,
      100 * out.median, 100 * out.within5);
  return out;
}

void ExpectPoseAndSpread(const AloeFigures& a) {
  EXPECT_EQ(a.status, depth::Status::kOk);
  EXPECT_GT(a.points, 300);
  EXPECT_GT(a.with_gt, 200u);
  EXPECT_LT(a.rotation_deg, 1.0);
  EXPECT_LT(a.direction_deg, 2.0);
  EXPECT_GE(a.within5, 0.90);
}

TEST(DepthAloe, IntegerMatchesMeetEveryBound) {
  const AloeFigures a = RunAloe(false);
  ExpectPoseAndSpread(a);
  EXPECT_LE(a.median, 0.01);
}

TEST(DepthAloe, SubpixelMatchesSeeTheResidualMisalignment) {
  const AloeFigures a = RunAloe(true);
  ExpectPoseAndSpread(a);
  EXPECT_LE(a.median, 0.02);
}

}  // namespace
}  // namespace kpa::testbench
