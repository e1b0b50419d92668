// A map for camera localization: 3D points with their 256-bit descriptors, observation
// counts, reference keyframe and viewing normal, the keyframe poses and the camera, and its
// file format.
//
// Map file (OpenCV FileStorage YAML, written by WriteMap, read by ReadMap):
//   format: "kpaccel-map"          version: 1 (kMapVersion)
//   camera: image_width, image_height, camera_matrix (3x3), distortion_coefficients (1xN)
//   keyframe_names: [strings]      keyframe_poses: K x 12 CV_64F, rows R (row-major) | t
//   points: N x 3 CV_64F (metres, map frame)      normals: N x 3 CV_64F (unit)
//   descriptors: N x 32 CV_8U      observations: N x 1 CV_32S      reference: N x 1 CV_32S
//   observed_by: sum(observations) x 1 CV_32S, the keyframes of point 0, then of point 1, ...
//   checksum: FNV-1a 64 (hex) of every number above in that order (doubles as IEEE-754 bytes;
//             FileStorage writes doubles with 17 significant digits, so they read back exact).
// The map frame is the camera frame of the first keyframe; metres come from the known baseline
// of the first keyframe pair. A pose maps map points into a camera: X_cam = R X_map + t.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sw/calib/calib.h"
#include "sw/geometry/pose.h"
#include "sw/match/features.h"

namespace kpa::map {

constexpr int kMapVersion = 1;
constexpr const char* kMapFormat = "kpaccel-map";

// Map to camera: X_cam = R X + t.
using geometry::Pose;

struct Keyframe {
  std::string name;  // the image it came from
  Pose pose;
};

struct Map {
  calib::Camera camera;
  std::vector<Keyframe> keyframes;
  std::vector<Eigen::Vector3d> points;
  cv::Mat descriptors;                        // points.size() x 32, CV_8U
  std::vector<int> observations;              // keyframes that observed the point (>= 1)
  std::vector<std::vector<int>> observed_by;  // those keyframes, increasing; size observations
  std::vector<int> reference;                 // keyframe whose observation gave the descriptor
  std::vector<Eigen::Vector3d> normals;       // unit mean direction from the point to its cameras

  int size() const { return int(points.size()); }
  // Empty when consistent, else what is wrong (sizes, indices, unit normals, camera).
  std::string Check() const;
};

// FNV-1a 64 of the map's contents in the file's order (see the file format above).
uint64_t Checksum(const Map& map);

// Encodes the map in memory and writes it through an OutputFile (sw/io/output_file.h): `path`
// is the complete new map or left as it was. Throws std::runtime_error naming `path`.
void WriteMap(const std::string& path, const Map& map);

// Throws std::runtime_error with one line naming the file and what is wrong: missing,
// not a map (truncated, not YAML, wrong format), another version, missing or malformed
// nodes, a checksum mismatch (corrupt), an empty map.
Map ReadMap(const std::string& path);

}  // namespace kpa::map
