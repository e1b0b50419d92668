// Sub-pixel refinement of matched point pairs by local patch alignment.
//
// Method: the point in the first image stays where it is (a keypoint position); the point in
// the second image is moved to where a square patch around the first point aligns best in the
// least-squares sense, by iterative Lucas-Kanade translation estimation over an image pyramid
// (J.-Y. Bouguet, "Pyramidal implementation of the Lucas Kanade feature tracker", 2000; run
// with cv::calcOpticalFlowPyrLK, the matched keypoint as the initial estimate). The alignment
// of a pair fails, and is counted by its reason, when the tracker loses it, moves the point
// further than `max_shift` from the matched keypoint, or does not come back to the first point
// within `max_fb_error` when aligned backwards (forward-backward check: occlusion edges,
// repeated texture, and the rotation or scale change of a wide baseline, which a translation
// cannot follow, fail it). A failed alignment is also evidence against the match, so such
// pairs are dropped, unless fewer than `fallback_below` pairs align (`fallback`, the default):
// then every failed pair keeps its matched keypoint position, and refinement leaves no fewer
// pairs than no refinement would. The report says which happened.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace kpa::match {

struct SubpixelOptions {
  bool enabled = true;
  int window = 15;         // patch side, pixels (odd, 5..63)
  int pyramid_levels = 2;  // levels above the full image
  int iterations = 40;
  double max_shift = 6;       // pixels from the matched keypoint
  double max_fb_error = 0.2;  // pixels
  // Fewer than fallback_below aligned pairs: the failed ones keep their keypoint positions.
  bool fallback = true;
  int fallback_below = 15;
  std::string Check() const;
};

// pairs = kept + fell_back + dropped; failed + moved_far + fb_failed = fell_back + dropped.
struct SubpixelReport {
  int pairs = 0;
  int failed = 0;     // alignment failed (flat patch, left the image)
  int moved_far = 0;  // further than max_shift
  int fb_failed = 0;  // forward-backward check
  int kept = 0;       // refined
  int fell_back = 0;  // alignment failed, kept at the matched keypoint (too few aligned)
  int dropped = 0;    // alignment failed, dropped (no fallback)
};

// Refines pts2[i] (a match of pts1[i]) in place; keep[i] tells whether pair i survived (every
// pair when the report's fell_back is non-zero; pts2[i] is then unchanged where the alignment
// failed).
// img1, img2: CV_8UC1 of one size. With options.enabled false every pair is kept unchanged.
void RefineMatches(const cv::Mat& img1, const cv::Mat& img2, const std::vector<cv::Point2f>& pts1,
                   std::vector<cv::Point2f>* pts2, std::vector<bool>* keep,
                   const SubpixelOptions& options = {}, SubpixelReport* report = nullptr);

}  // namespace kpa::match
