#include "sw/map/map.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "sw/io/output_file.h"

namespace kpa::map {
namespace {

struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void Bytes(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    for (size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ull;
    }
  }
  // -0.0 as +0.0: FileStorage writes a negative zero as "0.", which reads back positive.
  void Double(double v) {
    v += 0.0;
    Bytes(&v, sizeof v);
  }
  void Int(int64_t v) { Bytes(&v, sizeof v); }
};

std::string Hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

std::string Map::Check() const {
  const std::string cam = camera.Check();
  if (!cam.empty()) return "camera: " + cam;
  const size_t n = points.size();
  if (keyframes.empty()) return "the map has no keyframe";
  if (descriptors.rows != int(n) ||
      (n > 0 && (descriptors.cols != 32 || descriptors.type() != CV_8U)))
    return "descriptors must be " + std::to_string(n) + " x 32 bytes";
  if (observations.size() != n || reference.size() != n || normals.size() != n ||
      observed_by.size() != n)
    return "observations, observed_by, reference and normals need one entry per point (" +
           std::to_string(n) + ")";
  for (size_t i = 0; i < n; ++i) {
    if (!points[i].allFinite()) return "point " + std::to_string(i) + " is not finite";
    if (observations[i] < 1) return "point " + std::to_string(i) + " has no observation";
    if (int(observed_by[i].size()) != observations[i])
      return "point " + std::to_string(i) + ": observed_by does not hold observations entries";
    for (size_t k = 0; k < observed_by[i].size(); ++k)
      if (observed_by[i][k] < 0 || observed_by[i][k] >= int(keyframes.size()) ||
          (k > 0 && observed_by[i][k] <= observed_by[i][k - 1]))
        return "point " + std::to_string(i) + ": observed_by must be increasing keyframe indices";
    if (reference[i] < 0 || reference[i] >= int(keyframes.size()))
      return "point " + std::to_string(i) + " refers to keyframe " + std::to_string(reference[i]) +
             " of " + std::to_string(keyframes.size());
    if (std::abs(normals[i].norm() - 1) > 1e-6)
      return "normal of point " + std::to_string(i) + " is not a unit vector";
  }
  return {};
}

uint64_t Checksum(const Map& m) {
  Fnv f;
  f.Int(m.camera.width);
  f.Int(m.camera.height);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f.Double(m.camera.K(r, c));
  for (int i = 0; i < int(m.camera.distortion.total()); ++i)
    f.Double(m.camera.distortion.at<double>(i));
  for (const Keyframe& k : m.keyframes) {
    f.Bytes(k.name.data(), k.name.size());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.Double(k.pose.R(r, c));
    for (int r = 0; r < 3; ++r) f.Double(k.pose.t(r));
  }
  for (const auto& p : m.points)
    for (int c = 0; c < 3; ++c) f.Double(p(c));
  for (const auto& p : m.normals)
    for (int c = 0; c < 3; ++c) f.Double(p(c));
  if (!m.descriptors.empty()) {
    const cv::Mat d = m.descriptors.isContinuous() ? m.descriptors : m.descriptors.clone();
    f.Bytes(d.data, d.total());
  }
  for (int v : m.observations) f.Int(v);
  for (int v : m.reference) f.Int(v);
  for (const auto& list : m.observed_by)
    for (int v : list) f.Int(v);
  return f.h;
}

void WriteMap(const std::string& path, const Map& m) {
  const std::string err = m.Check();
  if (!err.empty()) throw std::runtime_error(path + ": not written, the map is invalid: " + err);
  // Encoded in memory, then written through the checked path of sw/io/output_file.h.
  std::string bytes;
  {
    cv::FileStorage fs(
        ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    fs << "format" << kMapFormat << "version" << kMapVersion;
    fs << "camera"
       << "{"
       << "image_width" << m.camera.width << "image_height" << m.camera.height << "camera_matrix"
       << cv::Mat(m.camera.K) << "distortion_coefficients"
       << (m.camera.distortion.empty() ? cv::Mat(1, 0, CV_64F) : m.camera.distortion) << "}";
    fs << "keyframe_names"
       << "[";
    for (const Keyframe& k : m.keyframes) fs << k.name;
    fs << "]";
    cv::Mat poses(int(m.keyframes.size()), 12, CV_64F);
    for (int i = 0; i < poses.rows; ++i) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) poses.at<double>(i, 3 * r + c) = m.keyframes[i].pose.R(r, c);
        poses.at<double>(i, 9 + r) = m.keyframes[i].pose.t(r);
      }
    }
    fs << "keyframe_poses" << poses;
    const int n = m.size();
    cv::Mat pts(n, 3, CV_64F), nrm(n, 3, CV_64F), obs(n, 1, CV_32S), ref(n, 1, CV_32S);
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        pts.at<double>(i, c) = m.points[i](c);
        nrm.at<double>(i, c) = m.normals[i](c);
      }
      obs.at<int>(i) = m.observations[i];
      ref.at<int>(i) = m.reference[i];
    }
    fs << "points" << pts << "normals" << nrm << "descriptors" << m.descriptors << "observations"
       << obs << "reference" << ref;
    std::vector<int> flat;
    for (const auto& list : m.observed_by) flat.insert(flat.end(), list.begin(), list.end());
    fs << "observed_by" << cv::Mat(flat, true);
    fs << "checksum" << Hex(Checksum(m));
    bytes = fs.releaseAndGetString();
  }
  io::WriteOutputFile(path, bytes);
}

Map ReadMap(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(path + ": no such map file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception&) {
    throw std::runtime_error(path + ": not a readable map file (truncated or not YAML)");
  }
  if (!fs.isOpened())
    throw std::runtime_error(path + ": not a readable map file (truncated or not YAML)");
  auto fail = [&](const std::string& what) { throw std::runtime_error(path + ": " + what); };
  std::string format;
  if (!fs["format"].isString() || (fs["format"] >> format, format != kMapFormat))
    fail("not a kpaccel map (node format is not \"" + std::string(kMapFormat) + "\")");
  if (!fs["version"].isInt()) fail("map has no version");
  const int version = int(fs["version"]);
  if (version != kMapVersion)
    fail("map version " + std::to_string(version) + " is not supported (this build reads " +
         std::to_string(kMapVersion) + ")");
  Map m;
  const cv::FileNode cam = fs["camera"];
  if (!cam.isMap() || !cam["image_width"].isInt() || !cam["image_height"].isInt())
    fail("map has no camera (image_width, image_height)");
  m.camera.width = int(cam["image_width"]);
  m.camera.height = int(cam["image_height"]);
  cv::Mat K, dist, poses, pts, nrm, obs, ref, by;
  try {
    cam["camera_matrix"] >> K;
    cam["distortion_coefficients"] >> dist;
    fs["keyframe_poses"] >> poses;
    fs["points"] >> pts;
    fs["normals"] >> nrm;
    fs["descriptors"] >> m.descriptors;
    fs["observations"] >> obs;
    fs["reference"] >> ref;
    fs["observed_by"] >> by;
  } catch (const cv::Exception&) {
    fail("map has a malformed matrix node (corrupt file)");
  }
  if (K.rows != 3 || K.cols != 3 || K.type() != CV_64F) fail("camera_matrix must be 3x3 doubles");
  m.camera.K = cv::Matx33d(K);
  m.camera.distortion = dist.empty() ? cv::Mat() : dist.reshape(1, 1);
  if (!m.camera.distortion.empty() && m.camera.distortion.type() != CV_64F)
    fail("distortion_coefficients must be doubles");
  const cv::FileNode names = fs["keyframe_names"];
  if (!names.isSeq()) fail("map has no keyframe_names");
  if (poses.cols != 12 || poses.type() != CV_64F || poses.rows != int(names.size()))
    fail("keyframe_poses must be one row of 12 doubles per keyframe name");
  for (int i = 0; i < poses.rows; ++i) {
    Keyframe k;
    names[i] >> k.name;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) k.pose.R(r, c) = poses.at<double>(i, 3 * r + c);
      k.pose.t(r) = poses.at<double>(i, 9 + r);
    }
    m.keyframes.push_back(k);
  }
  const int n = pts.rows;
  if (n == 0) fail("the map has no points");
  if (pts.cols != 3 || pts.type() != CV_64F) fail("points must be N x 3 doubles");
  if (nrm.rows != n || nrm.cols != 3 || nrm.type() != CV_64F) fail("normals must be N x 3");
  if (obs.total() != size_t(n) || obs.type() != CV_32S || ref.total() != size_t(n) ||
      ref.type() != CV_32S)
    fail("observations and reference must be N integers");
  if (by.type() != CV_32S || by.cols > 1) fail("observed_by must be a column of integers");
  size_t used = 0;
  for (int i = 0; i < n; ++i) {
    const int count = obs.at<int>(i);
    if (count < 1 || used + size_t(count) > by.total())
      fail("observed_by holds fewer entries than the observation counts");
    m.observed_by.emplace_back(by.ptr<int>() + used, by.ptr<int>() + used + count);
    used += size_t(count);
  }
  if (used != by.total()) fail("observed_by holds more entries than the observation counts");
  for (int i = 0; i < n; ++i) {
    m.points.emplace_back(pts.at<double>(i, 0), pts.at<double>(i, 1), pts.at<double>(i, 2));
    m.normals.emplace_back(nrm.at<double>(i, 0), nrm.at<double>(i, 1), nrm.at<double>(i, 2));
    m.observations.push_back(obs.at<int>(i));
    m.reference.push_back(ref.at<int>(i));
  }
  std::string sum;
  if (!fs["checksum"].isString()) fail("map has no checksum (truncated?)");
  fs["checksum"] >> sum;
  if (sum != Hex(Checksum(m)))
    fail("checksum mismatch: the map file is corrupt (stored " + sum + ", contents give " +
         Hex(Checksum(m)) + ")");
  const std::string err = m.Check();
  if (!err.empty()) fail("invalid map: " + err);
  return m;
}

}  // namespace kpa::map
