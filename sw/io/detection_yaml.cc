#include "sw/io/detection_yaml.h"

#include <cstdint>
#include <stdexcept>

#include <opencv2/core/persistence.hpp>

#include "sw/io/output_file.h"

namespace kpa::io {
namespace {

int ReadInt(const cv::FileStorage& fs, const std::string& path, const char* node) {
  const cv::FileNode n = fs[node];
  if (n.empty() || !n.isInt())
    throw std::invalid_argument(path + ": not a kpaccel detect file (no integer '" + node +
                                "' node)");
  return static_cast<int>(n);
}

}  // namespace

void WriteDetection(const std::string& path, const driver::Detection& d) {
  const int n = static_cast<int>(d.keypoints.size());
  if (d.descriptors.rows != n ||
      (n > 0 && (d.descriptors.cols != kDescriptorBytes || d.descriptors.type() != CV_8U)))
    throw std::invalid_argument("detection has " + std::to_string(n) + " keypoints but " +
                                std::to_string(d.descriptors.rows) + " descriptor rows");
  std::vector<cv::KeyPoint> keypoints;
  keypoints.reserve(n);
  for (const golden::Keypoint& k : d.keypoints)
    keypoints.push_back(golden::ToCvKeyPoint(k, d.params.bins));
  const cv::Mat descriptors = n > 0 ? d.descriptors : cv::Mat(0, kDescriptorBytes, CV_8U);

  // Encoded in memory, then written through the checked path of output_file.h.
  std::string bytes;
  try {
    cv::FileStorage fs(
        ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
    fs << "width" << d.width << "height" << d.height;
    fs << "levels" << d.params.levels << "threshold" << d.params.threshold << "features"
       << d.params.features << "angle_bins" << d.params.bins;
    // FileStorage holds 32-bit integers; a frame has fewer than 2^31 candidates to drop.
    if (d.dropped < 0 || d.dropped > INT32_MAX) throw std::runtime_error("dropped count overflow");
    fs << "dropped" << static_cast<int>(d.dropped) << "flags" << static_cast<int>(d.flags);
    cv::write(fs, "keypoints", keypoints);
    fs << "descriptors" << descriptors;
    bytes = fs.releaseAndGetString();
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write (" + e.what() + ")");
  }
  WriteOutputFile(path, bytes);
}

driver::Detection ReadDetection(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception&) {
    throw std::invalid_argument(path + ": not a readable YAML file");
  }
  if (!fs.isOpened()) throw std::invalid_argument(path + ": cannot be opened");
  driver::Detection d;
  d.width = ReadInt(fs, path, "width");
  d.height = ReadInt(fs, path, "height");
  d.params.levels = ReadInt(fs, path, "levels");
  d.params.threshold = ReadInt(fs, path, "threshold");
  d.params.features = ReadInt(fs, path, "features");
  d.params.bins = ReadInt(fs, path, "angle_bins");
  d.flags = static_cast<uint32_t>(ReadInt(fs, path, "flags"));
  d.dropped = ReadInt(fs, path, "dropped");
  const std::string bad = d.params.Check();
  if (!bad.empty()) throw std::invalid_argument(path + ": " + bad);

  std::vector<cv::KeyPoint> keypoints;
  const cv::FileNode kp_node = fs["keypoints"];
  if (kp_node.empty())
    throw std::invalid_argument(path + ": not a kpaccel detect file (no 'keypoints' node)");
  cv::read(kp_node, keypoints);
  fs["descriptors"] >> d.descriptors;
  if (d.descriptors.empty()) d.descriptors = cv::Mat(0, kDescriptorBytes, CV_8U);
  if (d.descriptors.rows != static_cast<int>(keypoints.size()) ||
      d.descriptors.cols != kDescriptorBytes || d.descriptors.type() != CV_8U)
    throw std::invalid_argument(path + ": 'descriptors' must be " +
                                std::to_string(keypoints.size()) + " x 32 CV_8U");
  const float bin_degrees = 360.0f / static_cast<float>(d.params.bins);
  for (const cv::KeyPoint& c : keypoints) {
    if (c.octave < 0 || c.octave >= d.params.levels)
      throw std::invalid_argument(path + ": keypoint octave " + std::to_string(c.octave) +
                                  " outside 0.." + std::to_string(d.params.levels - 1));
    golden::Keypoint k;
    k.level = c.octave;
    const float inv_scale = 1.0f / LevelScale(k.level);
    k.x = cvRound(c.pt.x * inv_scale);
    k.y = cvRound(c.pt.y * inv_scale);
    k.score = cvRound(c.response);
    k.bin = cvRound(c.angle / bin_degrees) % d.params.bins;
    d.keypoints.push_back(k);
  }
  return d;
}

}  // namespace kpa::io
