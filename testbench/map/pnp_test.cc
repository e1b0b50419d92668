// P3P and EPnP in RANSAC with refinement on synthetic correspondences whose true pose is known.
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "sw/map/pnp.h"

namespace kpa::map {
namespace {

struct Problem {
  Correspondences c;
  Pose truth;
  Eigen::Matrix3d K;
  std::vector<bool> outlier;
};

Problem MakeProblem(int n, double noise_px, double outlier_fraction, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g(0, 1);
  Problem p;
  p.K << 951, 0, 319.5, 0, 951, 239.5, 0, 0, 1;
  p.truth.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  p.truth.t = Eigen::Vector3d(0.2, -0.1, 0.4);
  while (p.c.size() < n) {
    // Points in front of the camera, 2..4 m, inside the 640x480 image.
    const Eigen::Vector3d Xc(u(rng) * 0.9, u(rng) * 0.7, 3 + u(rng));
    const Eigen::Vector3d X = p.truth.R.transpose() * (Xc - p.truth.t);
    Eigen::Vector2d x = (p.K * Xc).hnormalized();
    const bool out = (p.c.size() % 100) < int(outlier_fraction * 100);
    if (out) x = Eigen::Vector2d(320 + 300 * u(rng), 240 + 220 * u(rng));
    x += noise_px * Eigen::Vector2d(g(rng), g(rng));
    p.c.Add(X, x, 1.0);
    p.outlier.push_back(out);
  }
  return p;
}

void Errors(const Pose& e, const Pose& t, double* dt, double* dr_deg) {
  *dt = (e.Center() - t.Center()).norm();
  *dr_deg = Eigen::AngleAxisd(Eigen::Matrix3d(e.R * t.R.transpose())).angle() * 180 / M_PI;
}

class PnpTest : public ::testing::TestWithParam<PnpSolver> {};

TEST_P(PnpTest, ExactDataGivesTheExactPose) {
  Problem p = MakeProblem(50, 0, 0, 1);
  PnpOptions o;
  o.solver = GetParam();
  Pose pose;
  std::vector<bool> inl;
  PnpReport r;
  ASSERT_TRUE(SolvePnpRansac(p.c, p.K, o, &pose, &inl, &r));
  double dt, dr;
  Errors(pose, p.truth, &dt, &dr);
  EXPECT_LT(dt, 1e-7);
  EXPECT_LT(dr, 1e-6);
  EXPECT_EQ(r.inliers, 50);
}

TEST_P(PnpTest, NoiseAndOutliers) {
  // 0.5 px noise, 40% outliers, 300 points at 3 m: the pose within 5 mm and 0.05 degrees
  // (about 0.5 px / sqrt(180 inliers) of image error, times 3 m / 951 px per metre, with
  // margin), and the outliers rejected.
  Problem p = MakeProblem(300, 0.5, 0.4, 2);
  PnpOptions o;
  o.solver = GetParam();
  Pose pose;
  std::vector<bool> inl;
  PnpReport r;
  ASSERT_TRUE(SolvePnpRansac(p.c, p.K, o, &pose, &inl, &r));
  double dt, dr;
  Errors(pose, p.truth, &dt, &dr);
  std::printf("  %s: %d inliers of %d, %d iterations, %.2f mm, %.4f deg\n",
              ToString(GetParam()).c_str(), r.inliers, r.correspondences, r.iterations, dt * 1e3,
              dr);
  EXPECT_LT(dt, 0.005);
  EXPECT_LT(dr, 0.05);
  int wrong = 0;
  for (int i = 0; i < p.c.size(); ++i) wrong += p.outlier[i] && inl[i];
  EXPECT_LE(wrong, 3);  // a random outlier may land within 1.5 px of its projection
  EXPECT_GE(r.inliers, 170);
}

TEST_P(PnpTest, TooFewPointsFail) {
  Problem p = MakeProblem(2, 0, 0, 3);
  PnpOptions o;
  o.solver = GetParam();
  Pose pose;
  std::vector<bool> inl;
  PnpReport r;
  EXPECT_FALSE(SolvePnpRansac(p.c, p.K, o, &pose, &inl, &r));
  EXPECT_FALSE(r.success);
}

INSTANTIATE_TEST_SUITE_P(Solvers, PnpTest, ::testing::Values(PnpSolver::kP3P, PnpSolver::kEPnP),
                         [](const auto& info) { return ToString(info.param); });

TEST(PnpRefine, LevelScaleWeighsTheResidual) {
  Pose p;
  Eigen::Matrix3d K;
  K << 100, 0, 50, 0, 100, 50, 0, 0, 1;
  const Eigen::Vector3d X(0, 0, 2);
  EXPECT_NEAR(Residual(p, K, X, Eigen::Vector2d(53, 54), 1.0), 5.0, 1e-12);
  EXPECT_NEAR(Residual(p, K, X, Eigen::Vector2d(53, 54), 2.0), 2.5, 1e-12);
  EXPECT_TRUE(std::isinf(Residual(p, K, Eigen::Vector3d(0, 0, -1), Eigen::Vector2d(50, 50), 1)));
}

}  // namespace
}  // namespace kpa::map
