// Sub-pixel refinement of matched point pairs by local patch alignment.
//
// Method: the point in the first image stays where it is (a keypoint position); the point in
// the second image is moved to where a square patch around the first point aligns best in the
// least-squares sense, by iterative Lucas-Kanade translation estimation over an image pyramid
// (J.-Y. Bouguet, "Pyramidal implementation of the Lucas Kanade feature tracker", 2000; run
// with cv::calcOpticalFlowPyrLK, the matched keypoint as the initial estimate). A pair is
// dropped, and counted, when the alignment fails, moves the point further than `max_shift`
// from the matched keypoint, or does not come back to the first point within `max_fb_error`
// when aligned backwards (forward-backward check: occlusion edges and repeated texture fail it).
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
  std::string Check() const;
};

struct SubpixelReport {
  int pairs = 0;
  int failed = 0;     // alignment failed (flat patch, left the image)
  int moved_far = 0;  // further than max_shift
  int fb_failed = 0;  // forward-backward check
  int kept = 0;
};

// Refines pts2[i] (a match of pts1[i]) in place; keep[i] tells whether pair i survived.
// img1, img2: CV_8UC1 of one size. With options.enabled false every pair is kept unchanged.
void RefineMatches(const cv::Mat& img1, const cv::Mat& img2, const std::vector<cv::Point2f>& pts1,
                   std::vector<cv::Point2f>* pts2, std::vector<bool>* keep,
                   const SubpixelOptions& options = {}, SubpixelReport* report = nullptr);

}  // namespace kpa::match
