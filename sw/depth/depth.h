// Two-view metric depth: two frames of one moving camera -> the 3D points of their matched
// keypoints in metres, in the frame of camera 1.
//
// Stages: matching (kpa::match) -> sub-pixel refinement of the pairs -> undistortion of the
// points -> checks for no motion and pure rotation -> relative pose (5-point essential matrix
// in RANSAC, or normalized 8-point fundamental matrix in RANSAC then E = K^T F K, or a known
// pose) -> cheirality -> refinement of the pose on the inliers -> triangulation (linear or
// optimal) -> filters (behind a camera, reprojection error, parallax) -> metric scale from
// the baseline. Degenerate input ends in a named Status, never in numbers that look valid.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "golden/constants.h"
#include "golden/golden.h"
#include "sw/calib/calib.h"
#include "sw/geometry/ransac.h"
#include "sw/geometry/triangulation.h"
#include "sw/geometry/two_view.h"
#include "sw/match/features.h"
#include "sw/match/match.h"
#include "sw/match/subpixel.h"

namespace kpa::depth {

enum class Status {
  kOk,
  kLowParallax,       // results written, but the median parallax is below the bound
  kZeroBaseline,      // baseline (or the known pose's translation) is 0: no metric scale
  kNoParallax,        // the frames show no motion
  kPureRotation,      // the motion is a rotation: nothing to triangulate
  kTooFewMatches,     // too few matches (or surviving points) for the pose or the depth
  kPlanarDegenerate,  // (near-)planar scene: F not determined (8-point path), two poses
                      // equally good (5-point path)
  kSizeMismatch,      // the two frames differ in size
  kBadCalibration,    // calibration unreadable, invalid or for another image size
  kBadInput,          // unreadable frame, invalid options
};

const char* StatusName(Status s);
// Exit code of the kpaccel depth command: 0 ok; 1 an input failed (frames, calibration,
// sizes); 3 geometry degenerate (zero baseline, no parallax, pure rotation, too few matches,
// planar); 4 low parallax (results written, flagged). 2 is kpaccel's wrong command line.
int ExitCode(Status s);

enum class Method { kEssential, kFundamental, kKnownPose };
std::string ToString(Method m);

struct Options {
  match::MatchOptions match;
  match::SubpixelOptions subpixel;
  Method method = Method::kEssential;
  geometry::Triangulation triangulation = geometry::Triangulation::kOptimal;
  // RANSAC of the relative pose: threshold on the Sampson distance in pixels.
  geometry::RansacOptions ransac = geometry::RansacOptions::With(1.0, 0.999, 5, 5000);
  bool refine_pose = true;  // non-linear refinement of (R, t) on the inliers
  // Metres the camera moved between the frames. With a known pose, > 0 rescales its t to this
  // length and 0 takes |t| as the baseline.
  double baseline = 0;
  geometry::Pose known_pose;             // used when method == kKnownPose (t in metres)
  double max_reprojection = 1.0;         // pixels, in either image
  double min_parallax_deg = 0.02;        // a point's angle between its two rays
  double min_median_parallax_deg = 0.1;  // below: status low_parallax
  int min_matches = 15;                  // for the pose, and points for the depth
  double min_motion = 0.5;               // pixels of median match displacement: below, no parallax
  // Pure rotation when the 90th percentile of a rotation-only fit's transfer error is below
  // max(pure_rotation, 3x that of the epipolar model's Sampson distance), pixels.
  double pure_rotation = 0.3;
  // Planar degenerate when the points off a dominant plane tell the two poses of its
  // homography apart by fewer than max(planar_margin, 3 sqrt(n)) points (depth.cc).
  double planar_margin = 10;
  std::string Check() const;  // empty when valid, else what is wrong
};

struct Point {
  int query = 0, train = 0;  // keypoint indices in frames 1 and 2
  cv::Point2d x1, x2;        // image points as measured (distorted pixels; x2 refined)
  Eigen::Vector3d X;         // metres, camera-1 frame (Z = depth)
  double reprojection = 0;   // pixels, the larger of the two images
  double parallax_deg = 0;
};

struct Counts {
  int keypoints1 = 0, keypoints2 = 0;
  int matches = 0;
  int refined = 0;  // after sub-pixel refinement (= matches when off)
  int pose_inliers = 0;
  int in_front = 0;  // inliers in front of both cameras for the chosen pose
  int dropped_behind = 0;
  int dropped_reprojection = 0;
  int dropped_parallax = 0;
  int points = 0;  // written
};

struct Result {
  Status status = Status::kOk;
  std::string message;  // one line: what happened, and what to do when not ok
  Counts counts;
  match::MatchReport match_report;
  match::SubpixelReport subpixel_report;
  Method method = Method::kEssential;
  geometry::Triangulation triangulation = geometry::Triangulation::kOptimal;
  geometry::Pose pose;          // t in metres (unit length times the scale)
  double scale = 0;             // metres per unit of the estimated translation
  double median_depth = 0;      // metres
  double median_disparity = 0;  // pixels, |x2 - x1| over the matches
  double median_parallax_deg = 0;
  double rotation_deg = 0;
  std::vector<Point> points;
  std::vector<std::pair<std::string, double>> ms;  // milliseconds per stage, in order
};

// Runs the stages after detection. img1, img2: the frames (CV_8UC1) the features came from.
// Never throws for degenerate geometry (see Status); throws std::invalid_argument for
// options that fail Check().
Result EstimateDepth(const cv::Mat& img1, const cv::Mat& img2, const match::Features& f1,
                     const match::Features& f2, const calib::Camera& camera,
                     const Options& options);

}  // namespace kpa::depth
