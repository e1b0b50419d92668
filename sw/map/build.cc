#include "sw/map/build.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Geometry>

#include "sw/geometry/triangulation.h"
#include "sw/match/subpixel.h"

namespace kpa::map {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a) {
  return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
}

struct Obs {
  int kf = 0, kp = 0;
  Eigen::Vector2d uv;  // undistorted pixels
};
struct Track {
  Eigen::Vector3d X;
  std::vector<Obs> obs;
};

Eigen::Vector2d Project(const Eigen::Matrix3d& K, const Pose& p, const Eigen::Vector3d& X) {
  return (K * p.Apply(X)).hnormalized();
}

// Ceres cost of one observation: projection of the point by the camera (angle-axis, t) minus
// the measured undistorted pixel.
struct ReprojectionCost {
  ReprojectionCost(const Eigen::Vector2d& uv, const Eigen::Matrix3d& K) : uv(uv), K(K) {}
  template <class T>
  bool operator()(const T* cam, const T* X, T* r) const {
    T p[3];
    ceres::AngleAxisRotatePoint(cam, X, p);
    p[0] += cam[3];
    p[1] += cam[4];
    p[2] += cam[5];
    const T x = p[0] / p[2], y = p[1] / p[2];
    r[0] = K(0, 0) * x + K(0, 1) * y + K(0, 2) - uv.x();
    r[1] = K(1, 1) * y + K(1, 2) - uv.y();
    return true;
  }
  Eigen::Vector2d uv;
  Eigen::Matrix3d K;
};

void ErrorStats(const std::vector<Track>& tracks, const std::vector<Pose>& poses,
                const Eigen::Matrix3d& K, double* rms, double* median) {
  std::vector<double> e;
  double sum = 0;
  for (const Track& t : tracks) {
    for (const Obs& o : t.obs) {
      const double d = (Project(K, poses[o.kf], t.X) - o.uv).norm();
      e.push_back(d);
      sum += d * d;
    }
  }
  *rms = e.empty() ? 0 : std::sqrt(sum / e.size());
  if (e.empty()) {
    *median = 0;
    return;
  }
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  *median = e[e.size() / 2];
}

// Bundle adjustment of every pose but the first and every point (Huber loss, 1 pixel).
void BundleAdjust(std::vector<Track>* tracks, std::vector<Pose>* poses, const Eigen::Matrix3d& K,
                  int iterations) {
  std::vector<std::array<double, 6>> cams(poses->size());
  for (size_t k = 0; k < poses->size(); ++k) {
    ceres::RotationMatrixToAngleAxis(static_cast<const double*>((*poses)[k].R.data()),
                                     cams[k].data());
    for (int j = 0; j < 3; ++j) cams[k][3 + j] = (*poses)[k].t(j);
  }
  ceres::Problem problem;
  for (Track& t : *tracks) {
    for (const Obs& o : t.obs) {
      auto* cost =
          new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 6, 3>(new ReprojectionCost(o.uv, K));
      problem.AddResidualBlock(cost, new ceres::HuberLoss(1.0), cams[o.kf].data(), t.X.data());
    }
  }
  if (problem.NumResidualBlocks() == 0) return;
  problem.SetParameterBlockConstant(cams[0].data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  for (size_t k = 0; k < poses->size(); ++k) {
    ceres::AngleAxisToRotationMatrix(cams[k].data(), (*poses)[k].R.data());
    for (int j = 0; j < 3; ++j) (*poses)[k].t(j) = cams[k][3 + j];
  }
}

// Throws std::invalid_argument when there are fewer than two keyframes, the features or the
// names do not go one to a keyframe, or the camera is invalid or not of the keyframes' size.
void CheckKeyframes(const std::vector<cv::Mat>& images,
                    const std::vector<match::Features>& features,
                    const std::vector<std::string>& names, const calib::Camera& camera) {
  const int n = int(images.size());
  if (n < 2)
    throw std::invalid_argument("map building needs at least 2 keyframes, got " +
                                std::to_string(n));
  if (int(features.size()) != n || int(names.size()) != n)
    throw std::invalid_argument("one feature set and one name per keyframe needed");
  const std::string cam_err = camera.Check();
  if (!cam_err.empty()) throw std::invalid_argument("calibration: " + cam_err);
  for (int k = 0; k < n; ++k) {
    if (images[k].cols != camera.width || images[k].rows != camera.height)
      throw std::invalid_argument(names[k] + ": frame is " + std::to_string(images[k].cols) + "x" +
                                  std::to_string(images[k].rows) + ", the calibration is for " +
                                  std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height));
  }
}

// The matches of a keyframe to its predecessor, the keyframe's positions refined to sub-pixel.
struct Pairs {
  std::vector<match::Match> matches;         // query: the keyframe, train: its predecessor
  std::vector<cv::Point2f> prev, cur;        // the predecessor's positions and the keyframe's
  std::vector<bool> keep;                    // refined
  std::vector<Eigen::Vector2d> uprev, ucur;  // prev and cur in undistorted pixels
};

// One map build: the keyframes' poses, the tracks, and the track of every keypoint.
struct Builder {
  Builder(const std::vector<cv::Mat>& images, const std::vector<match::Features>& features,
          const std::vector<std::string>& names, const calib::Camera& camera,
          const BuildOptions& options)
      : images(images), features(features), names(names), camera(camera), options(options) {
    n = int(images.size());
    rep.keyframes = n;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K(r, c) = camera.K(r, c);
    poses.resize(n);
    track_of.resize(n);
    pos.resize(n);
    for (int k = 0; k < n; ++k) {
      track_of[k].assign(features[k].size(), -1);
      pos[k] = features[k].points;
    }
  }

  // The two-view start on keyframes 0 and 1 by the depth pipeline: poses[1] and a track for
  // each of its points. Throws std::runtime_error when the pipeline gives no depth.
  void StartTwoView() {
    depth::Options dopt = options.two_view;
    dopt.baseline = options.baseline;
    const depth::Result dr =
        depth::EstimateDepth(images[0], images[1], features[0], features[1], camera, dopt);
    if (dr.status != depth::Status::kOk && dr.status != depth::Status::kLowParallax)
      throw std::runtime_error("two-view start on " + names[0] + " and " + names[1] + " failed (" +
                               depth::StatusName(dr.status) + "): " + dr.message);
    poses[1].R = dr.pose.R;
    poses[1].t = dr.pose.t;
    std::vector<cv::Point2f> a, b;
    for (const depth::Point& p : dr.points) {
      a.emplace_back(float(p.x1.x), float(p.x1.y));
      b.emplace_back(float(p.x2.x), float(p.x2.y));
    }
    const auto ua = calib::IdealPoints(a, camera), ub = calib::IdealPoints(b, camera);
    for (size_t i = 0; i < dr.points.size(); ++i) {
      const depth::Point& p = dr.points[i];
      if (track_of[0][p.query] >= 0 || track_of[1][p.train] >= 0) continue;
      Track t;
      t.X = p.X;
      t.obs = {{0, p.query, ua[i]}, {1, p.train, ub[i]}};
      track_of[0][p.query] = track_of[1][p.train] = int(tracks.size());
      pos[1][p.train] = b[i];
      tracks.push_back(t);
    }
    rep.two_view_points = int(tracks.size());
    rep.registration_inliers = {rep.two_view_points, rep.two_view_points};
  }

  // Keyframe k's matches to keyframe k - 1, refined; returns them.
  Pairs MatchToPredecessor(int k) const {
    const int j = k - 1;
    Pairs pairs;
    pairs.matches =
        match::MatchDescriptors(features[k].descriptors, features[j].descriptors, options.match);
    for (const match::Match& m : pairs.matches) {
      pairs.prev.push_back(pos[j][m.train]);
      pairs.cur.push_back(features[k].points[m.query]);
    }
    match::RefineMatches(images[j], images[k], pairs.prev, &pairs.cur, &pairs.keep,
                         options.subpixel);
    pairs.uprev = calib::IdealPoints(pairs.prev, camera);
    pairs.ucur = calib::IdealPoints(pairs.cur, camera);
    return pairs;
  }

  // Registers keyframe k by PnP in RANSAC against the tracks its pairs with k - 1 see: sets
  // poses[k] and adds its inlier observations to those tracks. Throws std::runtime_error with
  // too few inliers.
  void Register(int k, const Pairs& pairs) {
    const int j = k - 1;
    Correspondences c;
    std::vector<int> which;
    for (size_t i = 0; i < pairs.matches.size(); ++i) {
      if (!pairs.keep[i] || track_of[j][pairs.matches[i].train] < 0) continue;
      c.Add(tracks[track_of[j][pairs.matches[i].train]].X, pairs.ucur[i], 1.0);
      which.push_back(int(i));
    }
    Pose pose;
    std::vector<bool> inl;
    PnpReport pr;
    PnpOptions po = options.pnp;
    po.ransac.seed = options.pnp.ransac.seed + uint64_t(k);
    if (!SolvePnpRansac(c, K, po, &pose, &inl, &pr) ||
        pr.inliers < options.min_registration_inliers)
      throw std::runtime_error(
          "keyframe " + names[k] + " could not be registered: " + std::to_string(pr.inliers) +
          " inliers of " + std::to_string(c.size()) + " map matches (need " +
          std::to_string(options.min_registration_inliers) + "); give keyframes closer together");
    poses[k] = pose;
    rep.registration_inliers.push_back(pr.inliers);
    for (size_t q = 0; q < which.size(); ++q) {
      if (!inl[q]) continue;
      const match::Match& m = pairs.matches[which[q]];
      if (track_of[k][m.query] >= 0) continue;
      const int t = track_of[j][m.train];
      tracks[t].obs.push_back({k, m.query, pairs.ucur[which[q]]});
      track_of[k][m.query] = t;
      pos[k][m.query] = pairs.cur[which[q]];
    }
  }

  // New tracks from keyframe k's pairs with k - 1 that have no track yet: triangulated, in
  // front of both, within max_reprojection and with at least min_parallax_deg.
  void TriangulateNew(int k, const Pairs& pairs) {
    const int j = k - 1;
    geometry::Projection P;
    P.P1.leftCols<3>() = K * poses[j].R;
    P.P1.col(3) = K * poses[j].t;
    P.P2.leftCols<3>() = K * poses[k].R;
    P.P2.col(3) = K * poses[k].t;
    const Eigen::Vector3d Cj = poses[j].Center(), Ck = poses[k].Center();
    const std::vector<Eigen::Vector2d>& uprev = pairs.uprev;
    const std::vector<Eigen::Vector2d>& ucur = pairs.ucur;
    for (size_t i = 0; i < pairs.matches.size(); ++i) {
      const match::Match& m = pairs.matches[i];
      if (!pairs.keep[i] || track_of[j][m.train] >= 0 || track_of[k][m.query] >= 0) continue;
      const Eigen::Vector3d X = geometry::TriangulateLinear(P, uprev[i], ucur[i]);
      if (!X.allFinite() || poses[j].Apply(X).z() <= 0 || poses[k].Apply(X).z() <= 0) continue;
      if ((Project(K, poses[j], X) - uprev[i]).norm() > options.max_reprojection ||
          (Project(K, poses[k], X) - ucur[i]).norm() > options.max_reprojection)
        continue;
      const double cosp = (Cj - X).normalized().dot((Ck - X).normalized());
      if (std::acos(std::min(1.0, cosp)) * 180 / 3.14159265358979323846 < options.min_parallax_deg)
        continue;
      Track t;
      t.X = X;
      t.obs = {{j, m.train, uprev[i]}, {k, m.query, ucur[i]}};
      track_of[j][m.train] = track_of[k][m.query] = int(tracks.size());
      pos[k][m.query] = pairs.cur[i];
      tracks.push_back(t);
    }
  }

  // Bundle adjustment, outlier removal, a second adjustment, then the metric scale of the first
  // pair's baseline; the errors before and after in rep. Throws std::runtime_error when the
  // adjustment collapses the first baseline.
  void Adjust() {
    ErrorStats(tracks, poses, K, &rep.rms_before, &rep.median_before);
    BundleAdjust(&tracks, &poses, K, options.ba_iterations);
    DropOutliers();
    BundleAdjust(&tracks, &poses, K, options.ba_iterations);
    const double d01 = (poses[1].Center() - poses[0].Center()).norm();
    if (!(d01 > 0)) throw std::runtime_error("bundle adjustment collapsed the first baseline");
    const double s = options.baseline / d01;
    for (Pose& p : poses) p.t *= s;
    for (Track& t : tracks) t.X *= s;
    ErrorStats(tracks, poses, K, &rep.rms_after, &rep.median_after);
  }

  // Drops the observations behind their camera or above max_reprojection, then the tracks left
  // with fewer than two; counts both in rep.
  void DropOutliers() {
    std::vector<Track> kept;
    for (Track& t : tracks) {
      std::vector<Obs> good;
      for (const Obs& o : t.obs) {
        if (poses[o.kf].Apply(t.X).z() > 0 &&
            (Project(K, poses[o.kf], t.X) - o.uv).norm() <= options.max_reprojection)
          good.push_back(o);
      }
      rep.dropped_observations += int(t.obs.size() - good.size());
      if (good.size() < 2) {
        ++rep.dropped_points;
        continue;
      }
      t.obs = good;
      kept.push_back(t);
    }
    tracks.swap(kept);
  }

  // The map of the keyframes and the tracks, each point with the medoid of its observations'
  // descriptors; adds the observations to rep.
  Map MakeMap() {
    Map map;
    map.camera = camera;
    for (int k = 0; k < n; ++k) map.keyframes.push_back({names[k], poses[k]});
    map.descriptors = cv::Mat(int(tracks.size()), 32, CV_8U);
    for (size_t i = 0; i < tracks.size(); ++i) {
      const Track& t = tracks[i];
      const size_t best = Medoid(t);
      features[t.obs[best].kf].descriptors.row(t.obs[best].kp).copyTo(map.descriptors.row(int(i)));
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      for (const Obs& o : t.obs) normal += (poses[o.kf].Center() - t.X).normalized();
      map.points.push_back(t.X);
      map.normals.push_back(normal.normalized());
      map.observations.push_back(int(t.obs.size()));
      std::vector<int> by;
      for (const Obs& o : t.obs) by.push_back(o.kf);
      std::sort(by.begin(), by.end());
      map.observed_by.push_back(by);
      map.reference.push_back(t.obs[best].kf);
      rep.observations += int(t.obs.size());
    }
    return map;
  }

  // The observation of t whose descriptor has the smallest summed Hamming distance to those of
  // the others (the first of equals); returns its index in t.obs.
  size_t Medoid(const Track& t) const {
    size_t best = 0;
    long best_sum = -1;
    for (size_t a = 0; a < t.obs.size(); ++a) {
      long sum = 0;
      for (size_t b = 0; b < t.obs.size(); ++b)
        sum += match::Hamming256(features[t.obs[a].kf].descriptors.ptr<uint8_t>(t.obs[a].kp),
                                 features[t.obs[b].kf].descriptors.ptr<uint8_t>(t.obs[b].kp));
      if (best_sum < 0 || sum < best_sum) {
        best_sum = sum;
        best = a;
      }
    }
    return best;
  }

  const std::vector<cv::Mat>& images;
  const std::vector<match::Features>& features;
  const std::vector<std::string>& names;
  const calib::Camera& camera;
  const BuildOptions& options;
  int n = 0;  // keyframes
  Eigen::Matrix3d K;
  BuildReport rep;
  std::vector<Pose> poses;
  std::vector<std::vector<int>> track_of;     // per keyframe and keypoint: its track or -1
  std::vector<std::vector<cv::Point2f>> pos;  // keypoint positions, refined where matched
  std::vector<Track> tracks;
};

}  // namespace

BuildOptions::BuildOptions() {
  match.ratio = 0.8;
  match.max_distance = 64;
  two_view.match = match;
  pnp.ransac.threshold = 2.0;
}

std::string BuildOptions::Check() const {
  if (!(baseline > 0)) return "the baseline of the first keyframe pair must be > 0 metres";
  std::string e = match.Check();
  if (e.empty()) e = subpixel.Check();
  if (e.empty()) e = pnp.Check();
  if (!e.empty()) return e;
  if (min_registration_inliers < 6) return "min registration inliers must be >= 6";
  if (!(max_reprojection > 0)) return "max reprojection must be > 0 pixels";
  if (!(min_parallax_deg >= 0)) return "min parallax must be >= 0 degrees";
  if (ba_iterations < 0) return "bundle adjustment iterations must be >= 0";
  return {};
}

Map BuildMap(const std::vector<cv::Mat>& images, const std::vector<match::Features>& features,
             const std::vector<std::string>& names, const calib::Camera& camera,
             const BuildOptions& options, BuildReport* report) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::invalid_argument(err);
  CheckKeyframes(images, features, names, camera);
  Builder b(images, features, names, camera, options);
  auto t0 = Clock::now();
  b.StartTwoView();
  b.rep.ms.emplace_back("two_view", Ms(t0));
  t0 = Clock::now();
  for (int k = 2; k < b.n; ++k) {
    const Pairs pairs = b.MatchToPredecessor(k);
    b.Register(k, pairs);
    b.TriangulateNew(k, pairs);
  }
  b.rep.ms.emplace_back("registration", Ms(t0));
  t0 = Clock::now();
  b.Adjust();
  b.rep.ms.emplace_back("bundle_adjustment", Ms(t0));
  Map map = b.MakeMap();
  b.rep.points = map.size();
  if (report) *report = b.rep;
  return map;
}

}  // namespace kpa::map
