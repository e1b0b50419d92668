// The files of `kpaccel depth --out DIR`: points.csv, points.ply, depth.png, summary.json,
// encoded in memory and written through sw/io/output_file.h as one set: a folder holds the four
// files of one run, never a mix of two, and a failed write leaves the earlier files as they were.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "sw/depth/depth.h"
#include "sw/io/output_file.h"

namespace kpa::depth {

// CSV header: u1,v1,u2,v2,X,Y,Z,reprojection_px (pixels as measured, metres in camera 1).
std::string CsvText(const Result& r);
void WriteCsv(const std::string& path, const Result& r);
// ASCII PLY of the points (float x y z, uchar red green blue coloured by depth).
std::string PlyText(const Result& r);
void WritePly(const std::string& path, const Result& r);
// `image` as PNG bytes; throws std::runtime_error naming `path` when it cannot be encoded.
std::string EncodePng(const std::string& path, const cv::Mat& image);
// Frame 2 with each point a disc coloured by its depth (turbo colour map) and a colour bar
// labelled in metres.
cv::Mat RenderDepthOverlay(const cv::Mat& frame2, const Result& r);
// The summary: status, message, counts at each stage, R, t, scale, medians, ms per stage.
std::string SummaryJson(const Result& r, const std::string& backend);
// Adds the four files, complete at their temporary names, to `set` (`dir` is created if
// missing); nothing in `dir` changes until the set is committed.
void AddOutputs(io::OutputSet* set, const std::string& dir, const cv::Mat& frame2, const Result& r,
                const std::string& backend);
// AddOutputs and commit: all four files replaced, or (on an error, thrown as
// std::runtime_error naming the file) none.
void WriteOutputs(const std::string& dir, const cv::Mat& frame2, const Result& r,
                  const std::string& backend);

}  // namespace kpa::depth
