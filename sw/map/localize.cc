#include "sw/map/localize.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/video/tracking.hpp>

#include "golden/constants.h"

namespace kpa::map {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a) {
  return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
}

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::vector<cv::Point2f> Measured(const match::Features& f, const std::vector<int>& kp) {
  std::vector<cv::Point2f> m;
  for (int i : kp) m.push_back(f.points[i]);
  return m;
}

}  // namespace

const char* ModeName(Mode m) {
  switch (m) {
    case Mode::kGlobal:
      return "global";
    case Mode::kTracking:
      return "tracking";
    case Mode::kFlow:
      return "flow";
  }
  return "?";
}

std::string CompareCameras(const calib::Camera& m, const calib::Camera& c) {
  auto size = [](const calib::Camera& x) {
    return std::to_string(x.width) + "x" + std::to_string(x.height);
  };
  if (m.width != c.width || m.height != c.height)
    return "the calibration is for " + size(c) + " images, the map was built from " + size(m) +
           " images";
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      if (std::abs(m.K(r, k) - c.K(r, k)) > 1e-3 * std::max(1.0, std::abs(m.K(r, k))))
        return "the calibration's camera matrix differs from the map's";
  const int nm = int(m.distortion.total()), nc = int(c.distortion.total());
  for (int i = 0; i < std::max(nm, nc); ++i) {
    const double a = i < nm ? m.distortion.at<double>(i) : 0;
    const double b = i < nc ? c.distortion.at<double>(i) : 0;
    if (std::abs(a - b) > 1e-6) return "the calibration's distortion differs from the map's";
  }
  return {};
}

LocalizeOptions::LocalizeOptions() {
  global.ratio = 0.8;
  global.max_distance = 64;
  global.cross_check = true;
}

std::string LocalizeOptions::Check() const {
  std::string e = pnp.Check();
  if (e.empty()) e = global.Check();
  if (!e.empty()) return e;
  if (min_inliers < 4) return "min inliers must be >= 4";
  if (max_invalid < 1) return "max invalid frames in a row must be >= 1";
  if (track_max_distance < 0 || track_max_distance > 256)
    return "tracking max descriptor distance must be 0..256 bits";
  if (!(track_ratio > 0 && track_ratio <= 1)) return "tracking ratio must be in (0, 1]";
  if (!(search_radius > 0)) return "search radius must be > 0 pixels";
  if (!(max_view_angle_deg > 0 && max_view_angle_deg <= 180))
    return "max view angle must be in (0, 180] degrees";
  if (!(verify_ratio >= 0 && verify_ratio <= 1)) return "verify ratio must be in [0, 1]";
  return {};
}

Localizer::Localizer(const Map& map, const LocalizeOptions& options)
    : map_(map), options_(options) {
  const std::string e = options.Check();
  if (!e.empty()) throw std::invalid_argument(e);
  if (map.size() == 0) throw std::invalid_argument("the map has no points: nothing to localize in");
  const std::string me = map.Check();
  if (!me.empty()) throw std::invalid_argument("invalid map: " + me);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K_(r, c) = map.camera.K(r, c);
}

void Localizer::Reset() {
  has_pose_ = false;
  last_inliers_ = 0;
  last_two_valid_ = false;
  invalid_run_ = 0;
  last_grey_.release();
  last_points_.clear();
  last_X_.clear();
  last_scale_.clear();
}

void Localizer::GlobalMatch(const match::Features& f, const std::vector<Eigen::Vector2d>& ideal,
                            Correspondences* c, std::vector<int>* kp, FrameResult* r) const {
  const std::vector<match::Match> m =
      match::MatchDescriptors(f.descriptors, map_.descriptors, options_.global);
  r->candidates = map_.size();
  r->comparisons = f.size() * map_.size() * (options_.global.cross_check ? 2 : 1);
  for (const match::Match& x : m) {
    c->Add(map_.points[x.train], ideal[x.query], LevelScale(f.levels[x.query]));
    kp->push_back(x.query);
  }
}

void Localizer::TrackMatch(const match::Features& f, const std::vector<Eigen::Vector2d>& ideal,
                           const Pose& predicted, Correspondences* c, std::vector<int>* kp,
                           FrameResult* r) const {
  // Keypoints in a grid of cells of the search radius.
  const double cell = options_.search_radius;
  const int gw = int(std::ceil(map_.camera.width / cell)) + 1;
  const int gh = int(std::ceil(map_.camera.height / cell)) + 1;
  std::vector<std::vector<int>> grid(size_t(gw) * gh);
  auto cell_of = [&](double v, int n) { return std::clamp(int(std::floor(v / cell)), 0, n - 1); };
  for (int i = 0; i < f.size(); ++i)
    grid[size_t(cell_of(ideal[i].y(), gh)) * gw + cell_of(ideal[i].x(), gw)].push_back(i);
  const Eigen::Vector3d C = predicted.Center();
  const double cos_max = std::cos(options_.max_view_angle_deg * 3.14159265358979323846 / 180);
  const double r2 = cell * cell, m = options_.image_margin;
  std::vector<int> best_point(f.size(), -1), best_dist(f.size(), 257);
  for (int p = 0; p < map_.size(); ++p) {
    const Eigen::Vector3d Xc = predicted.Apply(map_.points[p]);
    if (Xc.z() <= 0) continue;
    const Eigen::Vector2d u = (K_ * Xc).hnormalized();
    if (u.x() < -m || u.y() < -m || u.x() > map_.camera.width - 1 + m ||
        u.y() > map_.camera.height - 1 + m)
      continue;
    if ((C - map_.points[p]).normalized().dot(map_.normals[p]) < cos_max) continue;
    ++r->candidates;
    const int cx = cell_of(u.x(), gw), cy = cell_of(u.y(), gh);
    int best = 257, second = 257, best_i = -1;
    for (int y = std::max(0, cy - 1); y <= std::min(gh - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(gw - 1, cx + 1); ++x)
        for (int i : grid[size_t(y) * gw + x]) {
          if ((ideal[i] - u).squaredNorm() > r2) continue;
          ++r->comparisons;
          const int d =
              match::Hamming256(f.descriptors.ptr<uint8_t>(i), map_.descriptors.ptr<uint8_t>(p));
          if (d < best) {
            second = best;
            best = d;
            best_i = i;
          } else if (d < second) {
            second = d;
          }
        }
    if (best_i < 0 || best > options_.track_max_distance) continue;
    if (second <= 256 && !(best < options_.track_ratio * second)) continue;
    // One to one: a keypoint keeps the closest map point.
    if (best < best_dist[best_i]) {
      best_dist[best_i] = best;
      best_point[best_i] = p;
    }
  }
  for (int i = 0; i < f.size(); ++i) {
    if (best_point[i] < 0) continue;
    c->Add(map_.points[best_point[i]], ideal[i], LevelScale(f.levels[i]));
    kp->push_back(i);
  }
}

Localizer::Attempt Localizer::SolvePose(const Correspondences& c, FrameResult r) const {
  const auto t0 = Clock::now();
  Attempt a;
  r.matches = c.size();
  PnpReport pr;
  PnpOptions po = options_.pnp;
  po.ransac.seed = options_.pnp.ransac.seed + uint64_t(frame_);
  const bool solved = SolvePnpRansac(c, K_, po, &r.pose, &a.inl, &pr);
  r.ms.emplace_back("pnp", Ms(t0));
  r.inliers = solved ? pr.inliers : 0;
  r.rms = pr.rms;
  r.valid = solved && pr.inliers >= options_.min_inliers;
  if (!r.valid) {
    r.pose = Pose();
    r.reason = !solved ? "no pose: " + std::to_string(c.size()) + " correspondences"
                       : std::to_string(pr.inliers) + " inliers, below the minimum of " +
                             std::to_string(options_.min_inliers);
  }
  a.r = std::move(r);
  return a;
}

FrameResult Localizer::Commit(const Attempt& a, const Correspondences& c,
                              const std::vector<cv::Point2f>& measured, const cv::Mat& grey) {
  ++frame_;
  const FrameResult& r = a.r;
  if (!r.valid) {
    ++invalid_run_;
    last_two_valid_ = false;
    if (r.mode == Mode::kFlow || invalid_run_ >= options_.max_invalid) last_grey_.release();
    return r;
  }
  last_two_valid_ = has_pose_ && invalid_run_ == 0;
  before_last_ = last_;
  last_ = r.pose;
  last_inliers_ = r.inliers;
  has_pose_ = true;
  invalid_run_ = 0;
  last_grey_ = grey;
  last_points_.clear();
  last_X_.clear();
  last_scale_.clear();
  if (!grey.empty()) {
    for (int i = 0; i < c.size(); ++i) {
      if (!a.inl[i]) continue;
      last_points_.push_back(measured[i]);
      last_X_.push_back(c.X[i]);
      last_scale_.push_back(c.scale[i]);
    }
  }
  return r;
}

FrameResult Localizer::Process(const match::Features& f, const cv::Mat& grey) {
  if (!grey.empty() && (grey.cols != map_.camera.width || grey.rows != map_.camera.height))
    throw std::invalid_argument("frame is " + std::to_string(grey.cols) + "x" +
                                std::to_string(grey.rows) + ", the map's camera is " +
                                std::to_string(map_.camera.width) + "x" +
                                std::to_string(map_.camera.height));
  if (int(f.levels.size()) != f.size() || f.descriptors.rows != f.size())
    throw std::invalid_argument("frame features need one level and one descriptor a point");
  FrameResult r;
  r.keypoints = f.size();
  const bool track = options_.tracking && has_pose_ && invalid_run_ < options_.max_invalid;
  r.mode = track ? Mode::kTracking : Mode::kGlobal;
  const auto t0 = Clock::now();
  const std::vector<Eigen::Vector2d> ideal = calib::IdealPoints(f.points, map_.camera);
  Correspondences c;
  std::vector<int> kp;
  if (!track) {
    GlobalMatch(f, ideal, &c, &kp, &r);
    r.ms.emplace_back("match", Ms(t0));
    return Commit(SolvePose(c, r), c, Measured(f, kp), grey);
  }
  Pose predicted = last_;
  if (last_two_valid_) {
    const Eigen::Matrix3d Rd = last_.R * before_last_.R.transpose();
    predicted.R = Rd * last_.R;
    predicted.t = Rd * last_.t + (last_.t - Rd * before_last_.t);
  }
  TrackMatch(f, ideal, predicted, &c, &kp, &r);
  r.ms.emplace_back("match", Ms(t0));
  Attempt tracked = SolvePose(c, r);
  if (!tracked.r.valid || tracked.r.inliers >= options_.verify_ratio * last_inliers_)
    return Commit(tracked, c, Measured(f, kp), grey);
  // Far fewer inliers than the last frame had: the camera may have jumped away from the
  // prediction, and the search windows matched what happened to lie in them. The frame is
  // matched against the whole map instead.
  const auto t1 = Clock::now();
  FrameResult g;
  g.keypoints = r.keypoints;
  g.mode = Mode::kGlobal;
  g.relocalized = true;
  g.ms = tracked.r.ms;
  Correspondences gc;
  std::vector<int> gkp;
  GlobalMatch(f, ideal, &gc, &gkp, &g);
  g.ms.emplace_back("match", Ms(t1));
  Attempt global = SolvePose(gc, g);
  if (!global.r.valid)
    global.r.reason = "tracking found " + std::to_string(tracked.r.inliers) +
                      " inliers, fewer than " + Fmt(options_.verify_ratio) + " of the last " +
                      "frame's " + std::to_string(last_inliers_) + ", and global matching " +
                      global.r.reason;
  return Commit(global, gc, Measured(f, gkp), grey);
}

FrameResult Localizer::ProcessFlow(const cv::Mat& grey) {
  FrameResult r;
  r.mode = Mode::kFlow;
  if (last_grey_.empty() || last_points_.empty()) {
    r.reason = "no previous valid frame to follow";
    ++invalid_run_;
    ++frame_;
    return r;
  }
  if (grey.size() != last_grey_.size())
    throw std::invalid_argument("frame size changed during the sequence");
  const auto t0 = Clock::now();
  std::vector<cv::Point2f> next;
  std::vector<uint8_t> status;
  std::vector<float> error;
  cv::calcOpticalFlowPyrLK(last_grey_, grey, last_points_, next, status, error, cv::Size(21, 21),
                           3);
  r.keypoints = int(last_points_.size());
  std::vector<cv::Point2f> kept;
  std::vector<Eigen::Vector3d> X;
  std::vector<double> scale;
  for (size_t i = 0; i < next.size(); ++i) {
    if (!status[i]) continue;
    kept.push_back(next[i]);
    X.push_back(last_X_[i]);
    scale.push_back(last_scale_[i]);
  }
  const std::vector<Eigen::Vector2d> ideal = calib::IdealPoints(kept, map_.camera);
  Correspondences c;
  for (size_t i = 0; i < kept.size(); ++i) c.Add(X[i], ideal[i], scale[i]);
  r.candidates = int(last_points_.size());
  r.ms.emplace_back("flow", Ms(t0));
  return Commit(SolvePose(c, r), c, kept, grey);
}

}  // namespace kpa::map
