// The synthetic sequence of `kpaccel scene render`, the localization tests, the benchmark and
// the trajectory plot: three textured boxes about 3 m in front of a camera that moves on an arc
// around them (40 degrees of azimuth, with a vertical bob), a textured wall behind, 300 frames
// of 640x480 at fx = 951 rendered by kpa::scene with exact poses. Keyframes are evenly spaced
// frames.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "sw/geometry/pose.h"
#include "sw/scene/scene.h"

namespace kpa::scene {

struct SequenceOptions {
  int frames = 300;
  int width = 640, height = 480;
  double fx = 951;
  double radius = 3.0;       // metres from the camera to the pivot (the middle box)
  double sweep_deg = 40;     // azimuth covered, centred on the pivot's axis
  double bob = 0.15;         // metres of vertical motion (one sine period over the sequence)
  double noise_sigma = 1.0;  // sensor noise, grey levels
  cv::Vec<double, 5> distortion = cv::Vec<double, 5>(0, 0, 0, 0, 0);  // k1, k2, p1, p2, k3
  uint64_t seed = 11;
};

struct Sequence {
  Scene scene;
  Camera camera;
  std::vector<Pose> poses;  // world -> camera of every frame
};

// The scene and the poses (no rendering).
Sequence MakeSequence(const SequenceOptions& options = {});

// Renders frame i (seeded per frame).
cv::Mat RenderFrame(const Sequence& s, int i, const SequenceOptions& options = {});

// A scene that shares nothing with the sequence's (other textures, other layout) seen from the
// sequence's first pose.
cv::Mat RenderUnrelatedFrame(const SequenceOptions& options = {});

// `count` frame indices spread evenly over [0, frames - 1], first and last included.
std::vector<int> KeyframeIndices(int frames, int count);

// The pose of frame i in the coordinates of a map whose origin is the camera of frame
// `origin` (the first keyframe): X_cam_i = R X_map + t.
geometry::Pose PoseInMap(const Sequence& s, int i, int origin);

}  // namespace kpa::scene
