// Brute-force matching of 256-bit binary descriptors by Hamming distance (popcount on 64-bit
// words), with the filters of ARCHITECTURE section 6, each switchable: Lowe's ratio test, an
// absolute distance cut, cross-check and one-to-one enforcement.
//
// With ratio off, max_distance off and cross_check on, the result equals
// cv::BFMatcher(cv::NORM_HAMMING, true).match(query, train); with cross_check and one_to_one
// off it equals cv::BFMatcher(cv::NORM_HAMMING, false).match(query, train) (ties: the lowest
// index wins, as in OpenCV).
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace kpa::match {

struct MatchOptions {
  bool cross_check = true;    // keep q->t only when t's best query is q
  double ratio = 0;           // keep when best < ratio * second best (0 = off, else (0, 1])
  int max_distance = 256;     // keep when distance <= max_distance (0..256; 256 = off)
  bool one_to_one = true;     // when several queries keep one train point, keep the closest
  std::string Check() const;  // empty when valid, else what is wrong and what is allowed
};

struct Match {
  int query = 0, train = 0;
  int distance = 0;  // Hamming distance, bits
  bool operator==(const Match& o) const {
    return query == o.query && train == o.train && distance == o.distance;
  }
};

// How many pairs each stage kept, in the order the stages run.
struct MatchReport {
  int queries = 0;  // query descriptors
  int nearest = 0;  // queries with a nearest train descriptor
  int after_ratio = 0;
  int after_distance = 0;
  int after_cross_check = 0;
  int after_one_to_one = 0;  // = matches returned
};

// query, train: N x 32 CV_8U (one descriptor a row); either may be empty. Returns matches in
// increasing query order. Throws std::invalid_argument for other shapes or invalid options.
std::vector<Match> MatchDescriptors(const cv::Mat& query, const cv::Mat& train,
                                    const MatchOptions& options = {},
                                    MatchReport* report = nullptr);

// Hamming distance of two 32-byte descriptors.
int Hamming256(const uint8_t* a, const uint8_t* b);

}  // namespace kpa::match
