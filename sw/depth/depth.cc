#include "sw/depth/depth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>

#include "sw/geometry/ransac.h"

namespace kpa::depth {
namespace {

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, size_t(p * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

std::string Fmt(double v, int prec = 3) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(prec);
  s << v;
  return s.str();
}

Eigen::Matrix3d ToEigen(const cv::Matx33d& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m(r, c);
  return e;
}

// The rotation R minimizing sum |b2 - R b1|^2 over unit bearing vectors (Kabsch / Horn's
// orthogonal Procrustes solution by SVD).
Eigen::Matrix3d FitRotation(const std::vector<Eigen::Vector3d>& b1,
                            const std::vector<Eigen::Vector3d>& b2) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < b1.size(); ++i) M += b2[i] * b1[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

struct PlaneTest {
  bool degenerate = false;
  int on_plane = 0;      // inliers of the dominant plane's homography
  double threshold = 0;  // the bound on transfer and Sampson errors, pixels
  int off_plane = 0;     // inliers off that plane
  int only[2] = {0, 0};  // points off the plane that one of its two poses explains, not the other
  double needed = 0;     // the difference between only[0] and only[1] that decides
};

// Planar degeneracy, decided by comparing how well the models explain the inliers, as
// ORB-SLAM's model selection does (R. Mur-Artal, J. M. M. Montiel and J. D. Tardos, T-RO 2015,
// section IV-B), not by the share of points on one plane. The homography H of the dominant
// plane (RANSAC, then the DLT on its inliers, at 3 robust standard deviations of the epipolar
// residuals, at least 0.1 px) admits two relative poses (O. Faugeras and F. Lustman, "Motion
// and structure from motion in a piecewise planar environment", 1988; MVG section 13.1), and
// both explain every point of the plane: only the points off it can tell them apart. Each of
// those is counted when one pose explains it (Sampson distance within three times the bound,
// at most the RANSAC threshold: fitted to the plane alone, the poses are less precise off it)
// and the other does not. On a plane these counts are two samples of one distribution, so the poses
// are told apart when the counts differ by at least max(margin, 3 sqrt(sum)) (a sign test at
// three standard deviations). A plane that holds half of the inliers or less is not
// dominant: the points off it determine the pose. On the 8-point path, F is not determined
// either when the poses are not told apart.
PlaneTest TestPlane(const std::vector<Eigen::Vector2d>& x1, const std::vector<Eigen::Vector2d>& x2,
                    const std::vector<bool>& inl, const Eigen::Matrix3d& F,
                    const Eigen::Matrix3d& K, const geometry::RansacOptions& ro, double margin) {
  PlaneTest pt;
  std::vector<Eigen::Vector2d> h1, h2;
  std::vector<double> se;
  for (size_t i = 0; i < x1.size(); ++i)
    if (inl[i]) {
      h1.push_back(x1[i]);
      h2.push_back(x2[i]);
      se.push_back(std::abs(geometry::SampsonDistance(F, x1[i], x2[i])));
    }
  const int inliers = int(h1.size());
  geometry::HomographyEstimator hest(h1, h2);
  // A plane holding half of the points is found within 100 samples with probability
  // 1 - (1 - 0.5^4)^100 > 0.998.
  geometry::RansacOptions hro = ro;
  hro.min_iterations = 10;
  hro.max_iterations = 100;
  hro.threshold = std::min(ro.threshold, std::max(0.1, 3 * 1.4826 * Percentile(se, 0.5)));
  pt.threshold = hro.threshold;
  Eigen::Matrix3d H;
  std::vector<bool> hin;
  geometry::RansacReport hr;
  geometry::Ransac(hest, hro, &H, &hin, &hr);
  if (!hr.success) return pt;
  std::vector<Eigen::Vector2d> p1, p2;
  for (int i = 0; i < inliers; ++i)
    if (hin[i]) {
      p1.push_back(h1[i]);
      p2.push_back(h2[i]);
    }
  if (!geometry::HomographyDLT(p1.data(), p2.data(), int(p1.size()), &H)) return pt;
  for (int i = 0; i < inliers; ++i) hin[i] = hest.Residual(H, i) < pt.threshold;
  pt.on_plane = int(std::count(hin.begin(), hin.end(), true));
  pt.off_plane = inliers - pt.on_plane;
  if (2 * pt.on_plane <= inliers) return pt;

  cv::Matx33d Hc, Kc;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      Hc(r, c) = H(r, c);
      Kc(r, c) = K(r, c);
    }
  std::vector<cv::Mat> Rs, ts, ns;
  const int solutions = cv::decomposeHomographyMat(Hc, Kc, Rs, ts, ns);
  // The solutions come in pairs (R, t, n), (R, -t, -n) of one epipolar geometry.
  std::vector<Eigen::Matrix3d> E;
  for (int s = 0; s < solutions; ++s) {
    geometry::Pose p;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) p.R(r, c) = Rs[s].at<double>(r, c);
      p.t(r) = ts[s].at<double>(r);
    }
    if (!(p.t.norm() > 1e-9)) return pt;  // a rotation: the pure-rotation test's case
    p.t.normalize();
    const Eigen::Matrix3d e = geometry::EssentialFromPose(p);
    bool repeat = false;
    for (const Eigen::Matrix3d& o : E)
      repeat = repeat || (e - o).norm() < 1e-6 || (e + o).norm() < 1e-6;
    if (!repeat) E.push_back(e);
  }
  if (E.size() != 2) return pt;  // one pose: the plane determines it
  const double explained = std::min(ro.threshold, 3 * pt.threshold);
  const Eigen::Matrix3d F0 = geometry::FundamentalFromEssential(E[0], K);
  const Eigen::Matrix3d F1 = geometry::FundamentalFromEssential(E[1], K);
  for (int i = 0; i < inliers; ++i) {
    if (hin[i]) continue;
    const bool e0 = std::abs(geometry::SampsonDistance(F0, h1[i], h2[i])) < explained;
    const bool e1 = std::abs(geometry::SampsonDistance(F1, h1[i], h2[i])) < explained;
    pt.only[0] += e0 && !e1;
    pt.only[1] += e1 && !e0;
  }
  pt.needed = std::max(margin, 3 * std::sqrt(double(pt.only[0] + pt.only[1])));
  pt.degenerate = std::abs(pt.only[0] - pt.only[1]) < pt.needed;
  return pt;
}

// One run of EstimateDepth: its inputs, the result so far and what each stage hands on to the
// next. A stage that returns bool returns false when it has ended the run with a failing
// status (Fail); the result is then res as it stands.
struct Estimation {
  Estimation(const cv::Mat& img1, const cv::Mat& img2, const match::Features& f1,
             const match::Features& f2, const calib::Camera& camera, const Options& options)
      : img1(img1), img2(img2), f1(f1), f2(f2), camera(camera), options(options) {
    res.method = options.method;
    res.triangulation = options.triangulation;
    res.counts.keypoints1 = int(f1.points.size());
    res.counts.keypoints2 = int(f2.points.size());
  }

  // Ends the run with status s and message msg, without points; returns false.
  bool Fail(Status s, const std::string& msg) {
    res.status = s;
    res.message = msg;
    res.points.clear();
    res.counts.points = 0;
    return false;
  }

  // Adds the milliseconds since the previous lap as stage `name` of res.ms.
  void Lap(const char* name) {
    const Clock::time_point now = Clock::now();
    res.ms.emplace_back(name, Ms(last, now));
    last = now;
  }

  // Checks the frames, the calibration and the baseline; sets baseline and K. False on failure.
  bool CheckInputs() {
    if (img1.empty() || img2.empty() || img1.type() != CV_8UC1 || img2.type() != CV_8UC1)
      return Fail(Status::kBadInput, "frames must be non-empty 8-bit grey images");
    if (img1.size() != img2.size())
      return Fail(Status::kSizeMismatch,
                  "frames differ in size: " + std::to_string(img1.cols) + "x" +
                      std::to_string(img1.rows) + " and " + std::to_string(img2.cols) + "x" +
                      std::to_string(img2.rows) + "; both must come from one camera");
    const std::string cerr = camera.Check();
    if (!cerr.empty()) return Fail(Status::kBadCalibration, "calibration: " + cerr);
    if (camera.width != img1.cols || camera.height != img1.rows)
      return Fail(Status::kBadCalibration,
                  "calibration is for " + std::to_string(camera.width) + "x" +
                      std::to_string(camera.height) + " images, the frames are " +
                      std::to_string(img1.cols) + "x" + std::to_string(img1.rows));
    baseline = options.baseline;
    if (options.method == Method::kKnownPose &&
        (baseline == 0 || !(options.known_pose.t.norm() > 0)))
      baseline = options.known_pose.t.norm();  // a known pose without translation has no scale
    if (!(baseline > 0))
      return Fail(Status::kZeroBaseline,
                  options.method == Method::kKnownPose
                      ? "the known pose has no translation: no metric depth; give --baseline"
                      : "baseline is 0 m: no metric depth; give --baseline METERS (> 0), the "
                        "distance the camera moved between the frames");
    K = ToEigen(camera.K);
    return true;
  }

  // Matches the descriptors into matches (stage "match"). False when too few.
  bool MatchFeatures() {
    last = Clock::now();
    matches =
        match::MatchDescriptors(f1.descriptors, f2.descriptors, options.match, &res.match_report);
    Lap("match");
    res.counts.matches = int(matches.size());
    if (res.counts.matches < options.min_matches)
      return Fail(Status::kTooFewMatches,
                  std::to_string(res.counts.matches) + " matches, at least " +
                      std::to_string(options.min_matches) +
                      " are needed: frames too different or too little texture");
    return true;
  }

  // Refines the matches to sub-pixel in the measured, distorted images: the pairs kept in q1,
  // q2 and their match indices in mi (stage "subpixel"). False when too few are kept.
  bool RefineSubpixel() {
    std::vector<cv::Point2f> p1(matches.size()), p2(matches.size());
    for (size_t i = 0; i < matches.size(); ++i) {
      p1[i] = f1.points[matches[i].query];
      p2[i] = f2.points[matches[i].train];
    }
    std::vector<bool> keep;
    // Fewer aligned pairs than the pose needs: the failed ones stay at their keypoints.
    match::SubpixelOptions sub = options.subpixel;
    sub.fallback_below = std::max(sub.fallback_below, options.min_matches);
    match::RefineMatches(img1, img2, p1, &p2, &keep, sub, &res.subpixel_report);
    for (size_t i = 0; i < matches.size(); ++i)
      if (keep[i]) {
        q1.push_back(p1[i]);
        q2.push_back(p2[i]);
        mi.push_back(int(i));
      }
    Lap("subpixel");
    res.counts.refined = int(q1.size());
    if (res.counts.refined < options.min_matches)
      return Fail(Status::kTooFewMatches,
                  std::to_string(res.counts.refined) + " matches survived sub-pixel refinement, " +
                      "at least " + std::to_string(options.min_matches) +
                      " are needed (--subpixel on keeps the pairs that do not align at their "
                      "keypoint positions when too few align)");
    return true;
  }

  // Undistorts the pairs to ideal pixels of K in x1, x2 (n of them) and sets the median
  // disparity (stage "undistort"). False when the frames show no motion.
  bool Undistort() {
    const std::vector<cv::Point2d> u1 = calib::UndistortPoints(q1, camera);
    const std::vector<cv::Point2d> u2 = calib::UndistortPoints(q2, camera);
    n = int(u1.size());
    x1.resize(n);
    x2.resize(n);
    std::vector<double> disp(n);
    for (int i = 0; i < n; ++i) {
      x1[i] = {u1[i].x, u1[i].y};
      x2[i] = {u2[i].x, u2[i].y};
      disp[i] = (x2[i] - x1[i]).norm();
    }
    res.median_disparity = Percentile(disp, 0.5);
    Lap("undistort");
    if (res.median_disparity < options.min_motion)
      return Fail(Status::kNoParallax, "the frames show no motion (median match displacement " +
                                           Fmt(res.median_disparity) +
                                           " px): the camera did not move between them");
    return true;
  }

  // The epipolar model (of the known pose, or by RANSAC) and its inliers in model, inl and
  // inliers. False when too few pairs agree with it.
  bool RelativePose() {
    const geometry::RansacOptions& ro = options.ransac;
    geometry::RansacReport rr;
    if (options.method == Method::kKnownPose) {
      geometry::Pose kp = options.known_pose;
      kp.t.normalize();
      model.E = geometry::EssentialFromPose(kp);
      model.F = geometry::FundamentalFromEssential(model.E, K);
      inl.assign(n, false);
      for (int i = 0; i < n; ++i)
        inl[i] = std::abs(geometry::SampsonDistance(model.F, x1[i], x2[i])) < ro.threshold;
    } else if (options.method == Method::kEssential) {
      geometry::EssentialEstimator est(x1, x2, K);
      geometry::Ransac(est, ro, &model, &inl, &rr);
    } else {
      geometry::FundamentalEstimator est(x1, x2, K);
      geometry::Ransac(est, ro, &model, &inl, &rr);
    }
    inliers = int(std::count(inl.begin(), inl.end(), true));
    if (inliers < options.min_matches)
      return Fail(Status::kTooFewMatches, std::to_string(inliers) + " of " + std::to_string(n) +
                                              " matches agree with one relative pose, at least " +
                                              std::to_string(options.min_matches) + " are needed");
    return true;
  }

  // Pure rotation: a rotation alone explains the inliers as well as the epipolar model does
  // (90th percentile of the rotation-only transfer error within max(bound, 3x that of the
  // epipolar model's Sampson distance)). Not tested for a known pose. False when it does.
  bool RejectPureRotation() {
    if (options.method == Method::kKnownPose) return true;
    std::vector<Eigen::Vector3d> b1, b2;
    std::vector<double> se;
    const Eigen::Matrix3d Ki = K.inverse();
    for (int i = 0; i < n; ++i)
      if (inl[i]) {
        b1.push_back((Ki * x1[i].homogeneous()).normalized());
        b2.push_back((Ki * x2[i].homogeneous()).normalized());
        se.push_back(std::abs(geometry::SampsonDistance(model.F, x1[i], x2[i])));
      }
    const Eigen::Matrix3d Rr = FitRotation(b1, b2);
    const Eigen::Matrix3d H = K * Rr * Ki;
    std::vector<double> re;
    for (int i = 0; i < n; ++i)
      if (inl[i]) re.push_back(((H * x1[i].homogeneous()).hnormalized() - x2[i]).norm());
    const double p90r = Percentile(re, 0.9), p90e = Percentile(se, 0.9);
    if (!(p90r < std::max(options.pure_rotation, 3 * p90e))) return true;
    res.rotation_deg = geometry::RotationAngleDeg(Rr);
    if (res.rotation_deg < 0.05)
      return Fail(Status::kNoParallax, "the frames show no parallax (a rotation of " +
                                           Fmt(res.rotation_deg) + " deg explains them to " +
                                           Fmt(p90r) + " px): the camera did not move");
    return Fail(Status::kPureRotation,
                "the camera only rotated (" + Fmt(res.rotation_deg, 2) +
                    " deg; a rotation explains the matches to " + Fmt(p90r) +
                    " px): depth needs the camera to translate between the frames");
  }

  // Planar degeneracy (TestPlane). Not tested for a known pose. False when degenerate.
  bool RejectPlane() {
    if (options.method == Method::kKnownPose) return true;
    const PlaneTest pt = TestPlane(x1, x2, inl, model.F, K, options.ransac, options.planar_margin);
    if (!pt.degenerate) return true;
    return Fail(Status::kPlanarDegenerate,
                "one homography explains " + std::to_string(pt.on_plane) + " of the " +
                    std::to_string(inliers) + " inliers to " + Fmt(pt.threshold) +
                    " px, and its two relative poses explain the " + std::to_string(pt.off_plane) +
                    " points off its plane alike (" + std::to_string(pt.only[0]) + " and " +
                    std::to_string(pt.only[1]) +
                    " that one explains and the other does not; a difference of " +
                    Fmt(pt.needed, 1) + " decides): the scene is (near-)planar, " +
                    (options.method == Method::kFundamental
                         ? std::string("the 8-point fundamental matrix is not determined")
                         : std::string("two relative poses explain it equally")) +
                    "; give the relative pose (--pose) or frames with depth variation");
  }

  // The pose with a unit translation in pose: the known one, or the decomposition of E in
  // front of both cameras (cheirality), refined when options.refine_pose; sets pose_inliers.
  void ChoosePose() {
    if (options.method == Method::kKnownPose) {
      pose = options.known_pose;
      pose.t.normalize();
    } else {
      pose = geometry::ChoosePose(model.E, x1, x2, inl, K, &res.counts.in_front);
      if (options.refine_pose) RefinePose();
    }
    res.counts.pose_inliers = inliers;
  }

  // Rounds of refinement, each followed by a new inlier set at 3 robust standard deviations of
  // the current residuals (1.4826 MAD, never above the RANSAC threshold): pairs that straddle a
  // depth edge or repeat texture are off by a few tenths of a pixel, which is inside the RANSAC
  // threshold but would tilt the rotation. Updates pose, inl and inliers.
  void RefinePose() {
    for (int round = 0; round < 3; ++round) {
      pose = geometry::RefinePose(pose, x1, x2, inl, K);
      const Eigen::Matrix3d F =
          geometry::FundamentalFromEssential(geometry::EssentialFromPose(pose), K);
      std::vector<double> r(n), ri;
      for (int i = 0; i < n; ++i) {
        r[i] = std::abs(geometry::SampsonDistance(F, x1[i], x2[i]));
        if (inl[i]) ri.push_back(r[i]);
      }
      const double sigma = 1.4826 * Percentile(ri, 0.5);
      const double bound = std::min(options.ransac.threshold, std::max(3 * sigma, 1e-3));
      for (int i = 0; i < n; ++i) inl[i] = r[i] < bound;
    }
    pose = geometry::RefinePose(pose, x1, x2, inl, K);
    inliers = int(std::count(inl.begin(), inl.end(), true));
  }

  // Scales the pose to the baseline, triangulates the inliers and keeps in res.points those
  // that pass the filters (stage "triangulate"). False when too few are kept.
  bool Triangulate() {
    res.scale = baseline;
    pose.t *= baseline;
    res.pose = pose;
    res.rotation_deg = geometry::RotationAngleDeg(pose.R);
    const geometry::Projection P = geometry::MakeProjections(K, pose);
    const Eigen::Matrix3d F =
        geometry::FundamentalFromEssential(geometry::EssentialFromPose(pose), K);
    const Eigen::Vector3d c2 = -pose.R.transpose() * pose.t;  // camera-2 centre in frame 1
    int front = 0;
    for (int i = 0; i < n; ++i) {
      if (!inl[i]) continue;
      const Eigen::Vector3d X = options.triangulation == geometry::Triangulation::kOptimal
                                    ? geometry::TriangulateOptimal(P, F, x1[i], x2[i])
                                    : geometry::TriangulateLinear(P, x1[i], x2[i]);
      const double z2 = (pose.R * X + pose.t).z();
      if (!X.allFinite() || !(X.z() > 0) || !(z2 > 0)) {
        ++res.counts.dropped_behind;
        continue;
      }
      ++front;
      double e1, e2;
      geometry::ReprojectionErrors(P, X, x1[i], x2[i], &e1, &e2);
      const double e = std::max(e1, e2);
      if (!(e <= options.max_reprojection)) {
        ++res.counts.dropped_reprojection;
        continue;
      }
      const Eigen::Vector3d r1 = X.normalized(), r2 = (X - c2).normalized();
      const double par = std::acos(std::min(1.0, std::max(-1.0, r1.dot(r2)))) * 180.0 / M_PI;
      if (par < options.min_parallax_deg) {
        ++res.counts.dropped_parallax;
        continue;
      }
      Point p;
      p.query = matches[mi[i]].query;
      p.train = matches[mi[i]].train;
      p.x1 = cv::Point2d(q1[i].x, q1[i].y);
      p.x2 = cv::Point2d(q2[i].x, q2[i].y);
      p.X = X;
      p.reprojection = e;
      p.parallax_deg = par;
      res.points.push_back(p);
    }
    if (options.method == Method::kKnownPose) res.counts.in_front = front;
    res.counts.points = int(res.points.size());
    Lap("triangulate");
    if (res.counts.points < options.min_matches)
      return Fail(Status::kTooFewMatches,
                  std::to_string(res.counts.points) + " points survived triangulation (" +
                      std::to_string(res.counts.dropped_behind) + " behind a camera, " +
                      std::to_string(res.counts.dropped_reprojection) + " reprojection, " +
                      std::to_string(res.counts.dropped_parallax) + " parallax), at least " +
                      std::to_string(options.min_matches) + " are needed");
    return true;
  }

  // The medians of the points' depth and parallax, and the final status: ok, or low parallax.
  void Summarize() {
    std::vector<double> z, par;
    for (const Point& p : res.points) {
      z.push_back(p.X.z());
      par.push_back(p.parallax_deg);
    }
    res.median_depth = Percentile(z, 0.5);
    res.median_parallax_deg = Percentile(par, 0.5);
    if (res.median_parallax_deg < options.min_median_parallax_deg) {
      res.status = Status::kLowParallax;
      res.message = "median parallax " + Fmt(res.median_parallax_deg) + " deg is below " +
                    Fmt(options.min_median_parallax_deg) +
                    " deg: depths are uncertain; use frames further apart";
    } else {
      res.status = Status::kOk;
      res.message = std::to_string(res.counts.points) + " points, median depth " +
                    Fmt(res.median_depth) + " m";
    }
  }

  const cv::Mat& img1;
  const cv::Mat& img2;
  const match::Features& f1;
  const match::Features& f2;
  const calib::Camera& camera;
  const Options& options;
  Result res;
  Clock::time_point last;  // the end of the previous lap
  double baseline = 0;     // metres (CheckInputs)
  Eigen::Matrix3d K;
  std::vector<match::Match> matches;
  std::vector<cv::Point2f> q1, q2;      // the refined pairs, measured (distorted) pixels
  std::vector<int> mi;                  // the match of each refined pair
  int n = 0;                            // refined pairs
  std::vector<Eigen::Vector2d> x1, x2;  // the refined pairs, ideal pixels of K
  geometry::EpipolarModel model;
  std::vector<bool> inl;  // the pairs that agree with the pose
  int inliers = 0;
  geometry::Pose pose;
};

}  // namespace

const char* StatusName(Status s) {
  switch (s) {
    case Status::kOk:
      return "ok";
    case Status::kLowParallax:
      return "low_parallax";
    case Status::kZeroBaseline:
      return "zero_baseline";
    case Status::kNoParallax:
      return "no_parallax";
    case Status::kPureRotation:
      return "pure_rotation";
    case Status::kTooFewMatches:
      return "too_few_matches";
    case Status::kPlanarDegenerate:
      return "planar_degenerate";
    case Status::kSizeMismatch:
      return "size_mismatch";
    case Status::kBadCalibration:
      return "bad_calibration";
    case Status::kBadInput:
      return "bad_input";
  }
  return "unknown";
}

int ExitCode(Status s) {
  switch (s) {
    case Status::kOk:
      return 0;
    case Status::kLowParallax:
      return 4;
    case Status::kSizeMismatch:
    case Status::kBadCalibration:
    case Status::kBadInput:
      return 1;
    default:
      return 3;
  }
}

std::string ToString(Method m) {
  switch (m) {
    case Method::kEssential:
      return "essential";
    case Method::kFundamental:
      return "fundamental";
    case Method::kKnownPose:
      return "known_pose";
  }
  return "unknown";
}

std::string Options::Check() const {
  std::string e = match.Check();
  if (e.empty()) e = subpixel.Check();
  if (!e.empty()) return e;
  e = ransac.Check();
  if (!e.empty()) return e;
  if (!(baseline >= 0) || !std::isfinite(baseline))
    return "baseline must be >= 0 metres, got " + Fmt(baseline);
  if (!(max_reprojection > 0)) return "maximum reprojection error must be > 0 pixels";
  if (!(min_parallax_deg >= 0) || !(min_median_parallax_deg >= 0))
    return "parallax bounds must be >= 0 degrees";
  if (min_matches < 8) return "minimum matches must be >= 8";
  if (!(planar_margin >= 0) || !std::isfinite(planar_margin))
    return "planar margin must be >= 0 points, got " + Fmt(planar_margin);
  if (method == Method::kKnownPose && (!known_pose.R.allFinite() || !known_pose.t.allFinite() ||
                                       std::abs(known_pose.R.determinant() - 1) > 1e-6))
    return "known pose must have a rotation matrix R (det 1) and a finite t";
  return {};
}

Result EstimateDepth(const cv::Mat& img1, const cv::Mat& img2, const match::Features& f1,
                     const match::Features& f2, const calib::Camera& camera,
                     const Options& options) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::invalid_argument(err);
  Estimation e(img1, img2, f1, f2, camera, options);
  if (!e.CheckInputs() || !e.MatchFeatures() || !e.RefineSubpixel() || !e.Undistort()) return e.res;
  if (!e.RelativePose() || !e.RejectPureRotation() || !e.RejectPlane()) return e.res;
  e.Lap("pose");
  e.ChoosePose();
  e.Lap("refine");
  if (!e.Triangulate()) return e.res;
  e.Summarize();
  return e.res;
}

}  // namespace kpa::depth
