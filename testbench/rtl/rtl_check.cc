#include "testbench/rtl/rtl_check.h"

#include <algorithm>
#include <functional>
#include <sstream>

namespace kpa::rtl {

std::string CompareRecords(const std::vector<golden::Keypoint>& want, const FrameRun& run) {
  std::ostringstream out;
  if (run.bad_records != 0) return std::to_string(run.bad_records) + " records with bits 63:48 set";
  const size_t n = std::min(want.size(), run.records.size());
  for (size_t i = 0; i < n; ++i) {
    const golden::Keypoint& w = want[i];
    const OutRecord& g = run.records[i];
    if (g.level != w.level || g.x != w.x || g.y != w.y || g.score != w.score) {
      out << "record " << i << ": rtl (level " << g.level << ", x " << g.x << ", y " << g.y
          << ", score " << g.score << "), golden (level " << w.level << ", x " << w.x << ", y "
          << w.y << ", score " << w.score << ")";
      return out.str();
    }
    if (g.last != (i + 1 == run.records.size())) {
      out << "record " << i << ": tlast is " << g.last;
      return out.str();
    }
  }
  if (want.size() != run.records.size()) {
    out << "rtl emitted " << run.records.size() << " records, golden keeps " << want.size();
    return out.str();
  }
  if (run.kept_count != want.size()) {
    out << "kept_count_o is " << run.kept_count << ", golden keeps " << want.size();
    return out.str();
  }
  return {};
}

std::string CompareWithGolden(const golden::Result& want, const FrameRun& run) {
  std::ostringstream out;
  if (!run.done) return "the frame never completed (no done_o)";
  if (run.err != 0) {
    out << "error flags 0x" << std::hex << run.err;
    return out.str();
  }
  if (run.overflow != 0 || run.cand_dropped != 0) {
    out << "candidate memory overflow 0x" << std::hex << run.overflow << ", " << std::dec
        << run.cand_dropped << " dropped";
    return out.str();
  }
  const int levels = int(want.levels.size());
  for (int k = 0; k < kMaxLevels; ++k) {
    const std::vector<uint8_t>& pixels = run.level_pixels[k];
    if (k >= levels) {
      if (!pixels.empty() || !run.candidates[k].empty())
        return "level " + std::to_string(k) + " is disabled but produced output";
      continue;
    }
    const cv::Mat& level = want.levels[k];
    if (pixels.size() != size_t(level.cols) * level.rows) {
      out << "level " << k << ": rtl streamed " << pixels.size() << " pixels, golden level is "
          << level.cols << "x" << level.rows;
      return out.str();
    }
    for (int y = 0; y < level.rows; ++y) {
      for (int x = 0; x < level.cols; ++x) {
        const int g = pixels[size_t(y) * level.cols + x];
        const int w = level.at<uint8_t>(y, x);
        if (g != w) {
          out << "level " << k << " pixel (" << x << ", " << y << "): rtl " << g << ", golden "
              << w;
          return out.str();
        }
      }
    }
    const std::vector<golden::Keypoint>& wc = want.candidates[k];
    const std::vector<Candidate>& gc = run.candidates[k];
    for (size_t i = 0; i < std::min(wc.size(), gc.size()); ++i) {
      if (gc[i].x != wc[i].x || gc[i].y != wc[i].y || gc[i].score != wc[i].score) {
        out << "level " << k << " candidate " << i << ": rtl (" << gc[i].x << ", " << gc[i].y
            << ") score " << gc[i].score << ", golden (" << wc[i].x << ", " << wc[i].y << ") score "
            << wc[i].score;
        return out.str();
      }
    }
    if (wc.size() != gc.size()) {
      out << "level " << k << ": rtl found " << gc.size() << " candidates, golden " << wc.size();
      return out.str();
    }
    // The cut-off, derived independently: 256 for n_k = 0, else the n_k-th best score when
    // there are more candidates than n_k; otherwise any value that keeps them all.
    const int n = want.features_per_level[k];
    std::vector<int> scores;
    for (const golden::Keypoint& c : wc) scores.push_back(c.score);
    std::sort(scores.begin(), scores.end(), std::greater<int>());
    const bool exact = n == 0 || int(scores.size()) > n;
    const int cut = n == 0 ? 256 : exact ? scores[n - 1] : scores.empty() ? 0 : scores.back();
    if (exact ? run.cutoff[k] != cut : run.cutoff[k] > cut) {
      out << "level " << k << ": cut-off " << run.cutoff[k] << ", want " << (exact ? "" : "<= ")
          << cut;
      return out.str();
    }
    if (run.cand_count[k] != wc.size()) {
      out << "level " << k << ": cand_count_o " << run.cand_count[k] << ", golden " << wc.size();
      return out.str();
    }
  }
  return CompareRecords(want.kept, run);
}

}  // namespace kpa::rtl
