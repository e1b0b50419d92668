// The files of `kpaccel depth --out DIR`: points.csv, points.ply, depth.png, summary.json.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "sw/depth/depth.h"

namespace kpa::depth {

// CSV header: u1,v1,u2,v2,X,Y,Z,reprojection_px (pixels as measured, metres in camera 1).
void WriteCsv(const std::string& path, const Result& r);
// ASCII PLY of the points (float x y z, uchar red green blue coloured by depth).
void WritePly(const std::string& path, const Result& r);
// Frame 2 with each point a disc coloured by its depth (turbo colour map) and a colour bar
// labelled in metres.
cv::Mat RenderDepthOverlay(const cv::Mat& frame2, const Result& r);
// The summary: status, message, counts at each stage, R, t, scale, medians, ms per stage.
std::string SummaryJson(const Result& r, const std::string& backend);
// Writes all four files into `dir` (created if missing). Throws std::runtime_error on failure.
void WriteOutputs(const std::string& dir, const cv::Mat& frame2, const Result& r,
                  const std::string& backend);

}  // namespace kpa::depth
