#include "sw/map/overlay.h"

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace kpa::map {

OverlayObject DefaultObject(const Map& map) {
  OverlayObject o;
  if (map.points.empty()) return o;
  std::vector<double> c[3], dist;
  for (const auto& p : map.points) {
    for (int k = 0; k < 3; ++k) c[k].push_back(p(k));
    dist.push_back((p - map.keyframes[0].pose.Center()).norm());
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  o.anchor = {median(c[0]), median(c[1]), median(c[2])};
  o.size = median(dist) / 10;
  return o;
}

bool ProjectObject(const calib::Camera& camera, const Pose& pose, const OverlayObject& o,
                   std::vector<cv::Point2d>* cube, std::vector<cv::Point2d>* axes) {
  std::vector<cv::Point3d> pts;
  const double s = o.size;
  // The cube stands on the anchor: it extends along +x, +z and -y (up in a y-down frame).
  for (int i = 0; i < 8; ++i)
    pts.emplace_back(o.anchor.x() + ((i & 1) ? s : 0), o.anchor.y() - ((i & 2) ? s : 0),
                     o.anchor.z() + ((i & 4) ? s : 0));
  pts.emplace_back(o.anchor.x(), o.anchor.y(), o.anchor.z());
  pts.emplace_back(o.anchor.x() + 1.5 * s, o.anchor.y(), o.anchor.z());
  pts.emplace_back(o.anchor.x(), o.anchor.y() + 1.5 * s, o.anchor.z());
  pts.emplace_back(o.anchor.x(), o.anchor.y(), o.anchor.z() + 1.5 * s);
  for (const auto& p : pts)
    if (pose.Apply({p.x, p.y, p.z}).z() <= 1e-6) return false;
  cv::Mat R, t;
  cv::eigen2cv(pose.R, R);
  cv::eigen2cv(pose.t, t);
  cv::Mat rvec;
  cv::Rodrigues(R, rvec);
  std::vector<cv::Point2d> img;
  cv::projectPoints(pts, rvec, t, cv::Mat(camera.K),
                    camera.distortion.empty() ? cv::Mat() : camera.distortion, img);
  cube->assign(img.begin(), img.begin() + 8);
  axes->assign(img.begin() + 8, img.end());
  return true;
}

cv::Mat DrawOverlay(const cv::Mat& frame, const calib::Camera& camera, const Pose& pose, bool valid,
                    const OverlayObject& object, const std::string& text) {
  cv::Mat out;
  if (frame.channels() == 1)
    cv::cvtColor(frame, out, cv::COLOR_GRAY2BGR);
  else
    out = frame.clone();
  std::vector<cv::Point2d> cube, axes;
  if (valid && ProjectObject(camera, pose, object, &cube, &axes)) {
    const int shift = 4;  // sub-pixel drawing
    auto P = [&](const cv::Point2d& p) {
      return cv::Point(cvRound(p.x * (1 << shift)), cvRound(p.y * (1 << shift)));
    };
    for (int a = 0; a < 8; ++a)
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int b = a | bit;
        if (b == a) continue;
        cv::line(out, P(cube[a]), P(cube[b]), cv::Scalar(0, 255, 255), 2, cv::LINE_AA, shift);
      }
    const cv::Scalar colour[3] = {{0, 0, 255}, {0, 255, 0}, {255, 0, 0}};
    for (int k = 0; k < 3; ++k)
      cv::line(out, P(axes[0]), P(axes[1 + k]), colour[k], 3, cv::LINE_AA, shift);
  }
  cv::putText(out, text, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              valid ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  return out;
}

}  // namespace kpa::map
