// Reading frames from image files, the one way every command and test turns a file into the
// 8-bit grey frame the accelerator takes.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace kpa::io {

// Reads `path` as an 8-bit single-channel frame: decoded with cv::imread(IMREAD_COLOR) and
// converted with cv::cvtColor(COLOR_BGR2GRAY), as cv::ORB converts colour input (grey files
// come back unchanged). Throws std::invalid_argument with one line naming the file and what is
// wrong (missing, a folder, unreadable, empty, not an image OpenCV can decode).
cv::Mat ReadGreyImage(const std::string& path);

}  // namespace kpa::io
