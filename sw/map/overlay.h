// The AR overlay: a virtual object anchored in map coordinates (a wireframe cube standing on
// its anchor and the map's axes there: x red, y green, z blue) drawn on a frame with a pose.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sw/calib/calib.h"
#include "sw/map/map.h"

namespace kpa::map {

struct OverlayObject {
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // map coordinates, metres
  double size = 0.2;                                 // cube edge and axis length, metres
};

// The anchor at the median of the map's points, size a tenth of their median distance to the
// first keyframe's camera.
OverlayObject DefaultObject(const Map& map);

// Draws on a copy of `frame` (grey or BGR) and returns it as BGR. With valid false only the
// status text is drawn. Edges with an end behind the camera are not drawn.
cv::Mat DrawOverlay(const cv::Mat& frame, const calib::Camera& camera, const Pose& pose, bool valid,
                    const OverlayObject& object, const std::string& text);

// The 2D projections of the cube's 8 corners (order: x, y, z bits of the corner index) and
// the axes' 4 points (origin, x, y, z ends), distorted pixels; false when any is behind the
// camera.
bool ProjectObject(const calib::Camera& camera, const Pose& pose, const OverlayObject& object,
                   std::vector<cv::Point2d>* cube, std::vector<cv::Point2d>* axes);

}  // namespace kpa::map
