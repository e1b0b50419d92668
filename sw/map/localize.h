// Camera localization in a map: each frame's keypoints are matched either against the whole
// map (global mode) or, once a pose is known, only against the map points visible from the
// predicted pose, each searched near its projection (tracking mode); the pose is solved by P3P
// (or EPnP) in RANSAC and refined, and is valid only with at least `min_inliers` inliers.
// After `max_invalid` invalid frames in a row the localizer returns to global matching; a
// tracked pose with far fewer inliers than the last frame's (a jump of the camera) is checked
// by matching that frame globally.
// Optionally the inliers of the last valid frame are followed by pyramidal optical flow on
// frames without detection (flow mode).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "sw/map/map.h"
#include "sw/map/pnp.h"
#include "sw/match/match.h"

namespace kpa::map {

enum class Mode { kGlobal, kTracking, kFlow };
const char* ModeName(Mode m);

struct LocalizeOptions {
  PnpOptions pnp;                  // threshold 1.5 pixels (of the keypoint's level)
  int min_inliers = 30;            // a pose is valid with at least this many inliers
  bool tracking = true;            // false: global matching on every frame
  int max_invalid = 2;             // invalid frames in a row before returning to global
  match::MatchOptions global;      // global matching (ratio 0.8, cross-check, <= 64 bits)
  int track_max_distance = 64;     // tracking: Hamming bits
  double track_ratio = 0.8;        // tracking: best < ratio * second best in the window
  double search_radius = 12;       // tracking: pixels around the predicted projection
  double max_view_angle_deg = 70;  // tracking: angle between a point's normal and the ray
  double image_margin = 4;         // tracking: projections this far outside are not visible
  // Tracking: a pose with fewer inliers than this share of the last valid frame's is not
  // trusted; the frame is matched against the whole map instead (FrameResult::relocalized).
  double verify_ratio = 0.5;
  LocalizeOptions();
  std::string Check() const;
};

struct FrameResult {
  bool valid = false;
  Pose pose;  // map -> camera; meaningful when valid
  Mode mode = Mode::kGlobal;
  bool relocalized = false;  // tracked with too few inliers, then matched globally (mode global)
  int keypoints = 0;         // of the frame (flow: points followed)
  int candidates = 0;        // map points the frame was matched against
  int comparisons = 0;       // descriptor comparisons
  int matches = 0;           // 2D-3D correspondences given to PnP
  int inliers = 0;
  double rms = 0;                                  // of the inliers, level pixels
  std::string reason;                              // why not valid
  std::vector<std::pair<std::string, double>> ms;  // milliseconds per stage
};

// Empty when `calib` describes the camera the map was built with (same image size, camera
// matrix within 0.1 % and distortion within 1e-6), else one line saying what differs.
std::string CompareCameras(const calib::Camera& map_camera, const calib::Camera& calib);

class Localizer {
 public:
  // Throws std::invalid_argument when the map is empty or invalid, or the options are.
  Localizer(const Map& map, const LocalizeOptions& options);

  // One frame with its detection. `grey` is only kept for optical flow (may be empty when
  // flow is not used). Throws std::invalid_argument when the frame size is not the map's.
  FrameResult Process(const match::Features& features, const cv::Mat& grey = cv::Mat());

  // One frame without detection: the last frame's inliers followed by optical flow, then PnP.
  // Invalid (and counted as such) when there is no previous valid frame with its image.
  FrameResult ProcessFlow(const cv::Mat& grey);

  void Reset();
  const Map& map() const { return map_; }

 private:
  // A pose from correspondences, the localizer unchanged; Commit makes it the last frame's.
  struct Attempt {
    FrameResult r;
    std::vector<bool> inl;
  };
  Attempt SolvePose(const Correspondences& c, FrameResult r) const;
  FrameResult Commit(const Attempt& a, const Correspondences& c,
                     const std::vector<cv::Point2f>& measured, const cv::Mat& grey);
  void GlobalMatch(const match::Features& f, const std::vector<Eigen::Vector2d>& ideal,
                   Correspondences* c, std::vector<int>* kp, FrameResult* r) const;
  void TrackMatch(const match::Features& f, const std::vector<Eigen::Vector2d>& ideal,
                  const Pose& predicted, Correspondences* c, std::vector<int>* kp,
                  FrameResult* r) const;

  Map map_;
  LocalizeOptions options_;
  Eigen::Matrix3d K_;
  bool has_pose_ = false;
  Pose last_, before_last_;
  int last_inliers_ = 0;
  bool last_two_valid_ = false;
  int invalid_run_ = 0;
  int frame_ = 0;
  // For optical flow: the last valid frame's inliers.
  cv::Mat last_grey_;
  std::vector<cv::Point2f> last_points_;  // distorted pixels
  std::vector<Eigen::Vector3d> last_X_;
  std::vector<double> last_scale_;
};

}  // namespace kpa::map
