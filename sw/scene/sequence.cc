#include "sw/scene/sequence.h"

#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/core/eigen.hpp>

namespace kpa::scene {

Sequence MakeSequence(const SequenceOptions& o) {
  Sequence s;
  s.camera.width = o.width;
  s.camera.height = o.height;
  s.camera.K = cv::Matx33d(o.fx, 0, (o.width - 1) / 2.0, 0, o.fx, (o.height - 1) / 2.0, 0, 0, 1);
  s.camera.distortion = o.distortion;
  // About one texel an image pixel at 3 m (boxes) and 4.6 m (wall) for fx = 951.
  const double box_texels = 1.1 * o.fx / o.radius;
  const cv::Vec3d pivot(0, 0, o.radius);
  s.scene.AddBox(pivot + cv::Vec3d(0, 0.1, 0), cv::Vec3d(0.5, 0.5, 0.5), box_texels, o.seed, 1);
  s.scene.AddBox(pivot + cv::Vec3d(-0.65, -0.15, 0.45), cv::Vec3d(0.4, 0.7, 0.4), box_texels,
                 o.seed + 10, 2);
  s.scene.AddBox(pivot + cv::Vec3d(0.6, 0.2, -0.3), cv::Vec3d(0.35, 0.35, 0.35), box_texels,
                 o.seed + 20, 3);
  const double wall_z = o.radius + 1.6;
  s.scene.AddWall(wall_z, 0, 0, 7.0, 4.5, 1.1 * o.fx / wall_z, o.seed + 30, 4);
  s.poses.reserve(o.frames);
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < o.frames; ++i) {
    const double u = o.frames > 1 ? double(i) / (o.frames - 1) : 0.0;  // 0..1
    const double az = (u - 0.5) * o.sweep_deg * pi / 180;
    const cv::Vec3d center =
        pivot +
        cv::Vec3d(o.radius * std::sin(az), o.bob * std::sin(2 * pi * u), -o.radius * std::cos(az));
    // Look at the pivot, y down.
    cv::Vec3d z = pivot - center;
    z /= cv::norm(z);
    cv::Vec3d x = cv::Vec3d(0, 1, 0).cross(z);
    x /= cv::norm(x);
    const cv::Vec3d y = z.cross(x);
    const cv::Matx33d R_wc(x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]);
    s.poses.push_back(Pose::FromCenter(center, R_wc));
  }
  return s;
}

cv::Mat RenderFrame(const Sequence& s, int i, const SequenceOptions& o) {
  RenderOptions ro;
  ro.supersample = 1;
  ro.noise_sigma = o.noise_sigma;
  ro.seed = o.seed * 1000 + uint64_t(i);
  return Render(s.scene, s.camera, s.poses[i], ro).image;
}

cv::Mat RenderUnrelatedFrame(const SequenceOptions& o) {
  Sequence s = MakeSequence(o);
  Scene other;
  other.AddBox(cv::Vec3d(0.3, -0.2, 2.2), cv::Vec3d(0.8, 0.6, 0.5), 1.1 * o.fx / 2.2, o.seed + 777,
               1);
  other.AddWall(3.5, 0, 0, 7.0, 4.5, 1.1 * o.fx / 3.5, o.seed + 999, 2);
  RenderOptions ro;
  ro.noise_sigma = o.noise_sigma;
  return Render(other, s.camera, s.poses[0], ro).image;
}

std::vector<int> KeyframeIndices(int frames, int count) {
  std::vector<int> out;
  for (int k = 0; k < count; ++k)
    out.push_back(count > 1 ? int(std::lround(double(k) * (frames - 1) / (count - 1))) : 0);
  return out;
}

geometry::Pose PoseInMap(const Sequence& s, int i, int origin) {
  Eigen::Matrix3d Ri, R0;
  Eigen::Vector3d ti, t0;
  cv::cv2eigen(s.poses[i].R, Ri);
  cv::cv2eigen(s.poses[origin].R, R0);
  cv::cv2eigen(s.poses[i].t, ti);
  cv::cv2eigen(s.poses[origin].t, t0);
  // X_i = Ri Xw + ti, X_0 = R0 Xw + t0 -> Xw = R0^T (X_0 - t0).
  geometry::Pose p;
  p.R = Ri * R0.transpose();
  p.t = ti - p.R * t0;
  return p;
}

}  // namespace kpa::scene
