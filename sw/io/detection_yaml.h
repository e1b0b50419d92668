// The detect file: one frame's Detection as OpenCV FileStorage YAML, the format
// `kpaccel detect --out` writes and that tests compare between backends byte for byte.
//
// Nodes: width, height, levels, threshold, features, angle_bins (the frame and parameters),
// dropped, flags (what the device reports; 0 from the golden model), keypoints (cv::write of
// std::vector<cv::KeyPoint>: pt in level-0 coordinates exactly as cv::ORB writes it, octave =
// level, angle = bin * 360 / angle_bins, response = FAST score, size = 31 * level scale),
// descriptors (N x 32 CV_8U, row i for keypoint i). Keypoints are in canonical order (level,
// then y, then x), so equal detections give equal files.
#pragma once

#include <string>

#include "sw/driver/backend.h"

namespace kpa::io {

// Writes `d` to `path` (YAML whatever the extension), encoded in memory and written through
// an OutputFile (output_file.h): `path` is either the complete new file or left as it was. Throws
// std::runtime_error naming the path when it cannot be written, and std::invalid_argument when `d`
// is inconsistent (descriptor rows != keypoints).
void WriteDetection(const std::string& path, const driver::Detection& d);

// Reads a file WriteDetection wrote. Keypoints come back with level, x, y, score and bin; the
// moments m10, m01 are not in the file and come back 0. Throws std::invalid_argument naming
// the file and what is wrong when it is not such a file.
driver::Detection ReadDetection(const std::string& path);

}  // namespace kpa::io
