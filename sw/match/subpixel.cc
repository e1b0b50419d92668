#include "sw/match/subpixel.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/video/tracking.hpp>

namespace kpa::match {

std::string SubpixelOptions::Check() const {
  if (window < 5 || window > 63 || window % 2 == 0)
    return "subpixel: window must be odd, 5..63, got " + std::to_string(window);
  if (pyramid_levels < 0 || pyramid_levels > 6)
    return "subpixel: pyramid levels must be 0..6, got " + std::to_string(pyramid_levels);
  if (iterations < 1) return "subpixel: iterations must be >= 1";
  if (fallback_below < 0) return "subpixel: fallback_below must be >= 0";
  if (!(max_shift > 0) || !(max_fb_error > 0))
    return "subpixel: max shift and max forward-backward error must be > 0";
  return {};
}

void RefineMatches(const cv::Mat& img1, const cv::Mat& img2, const std::vector<cv::Point2f>& pts1,
                   std::vector<cv::Point2f>* pts2, std::vector<bool>* keep,
                   const SubpixelOptions& options, SubpixelReport* report) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::invalid_argument(err);
  if (pts1.size() != pts2->size()) throw std::invalid_argument("subpixel: point lists differ");
  SubpixelReport rep;
  rep.pairs = int(pts1.size());
  keep->assign(pts1.size(), true);
  if (!options.enabled || pts1.empty()) {
    rep.kept = rep.pairs;
    if (report) *report = rep;
    return;
  }
  if (img1.type() != CV_8UC1 || img2.type() != CV_8UC1 || img1.size() != img2.size())
    throw std::invalid_argument("subpixel: images must be CV_8UC1 of one size");
  const cv::Size win(options.window, options.window);
  const cv::TermCriteria crit(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, options.iterations,
                              1e-4);
  std::vector<cv::Point2f> fwd = *pts2, back = pts1;
  std::vector<uint8_t> st1, st2;
  std::vector<float> e1, e2;
  // One pyramid an image serves both directions.
  std::vector<cv::Mat> pyr1, pyr2;
  const int levels1 = cv::buildOpticalFlowPyramid(img1, pyr1, win, options.pyramid_levels);
  const int levels2 = cv::buildOpticalFlowPyramid(img2, pyr2, win, options.pyramid_levels);
  const int levels = std::min(levels1, levels2);
  cv::calcOpticalFlowPyrLK(pyr1, pyr2, pts1, fwd, st1, e1, win, levels, crit,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  cv::calcOpticalFlowPyrLK(pyr2, pyr1, fwd, back, st2, e2, win, levels, crit,
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  std::vector<bool> aligned(pts1.size(), false);
  for (size_t i = 0; i < pts1.size(); ++i) {
    if (!st1[i] || !st2[i])
      ++rep.failed;
    else if (std::hypot(fwd[i].x - (*pts2)[i].x, fwd[i].y - (*pts2)[i].y) > options.max_shift)
      ++rep.moved_far;
    else if (std::hypot(back[i].x - pts1[i].x, back[i].y - pts1[i].y) > options.max_fb_error)
      ++rep.fb_failed;
    else
      aligned[i] = true;
    rep.kept += aligned[i];
  }
  // A failed alignment is also evidence against the match (a mismatch rarely aligns), so the
  // failed pairs go unless too few pairs align; then they all stay at their keypoints.
  const bool fall_back = options.fallback && rep.kept < options.fallback_below;
  for (size_t i = 0; i < pts1.size(); ++i) {
    if (aligned[i]) {
      (*pts2)[i] = fwd[i];
    } else if (fall_back) {
      ++rep.fell_back;  // pts2[i] stays the matched keypoint
    } else {
      (*keep)[i] = false;
      ++rep.dropped;
    }
  }
  if (report) *report = rep;
}

}  // namespace kpa::match
