// The map file: a written map reads back equal; truncated, corrupt, wrong-version, empty and
// missing files fail with a message naming what is wrong.
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sw/map/map.h"

namespace kpa::map {
namespace {

Map RandomMap(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Map m;
  m.camera.width = 640;
  m.camera.height = 480;
  m.camera.K = cv::Matx33d(951, 0, 319.5, 0, 951, 239.5, 0, 0, 1);
  m.camera.distortion = (cv::Mat_<double>(1, 5) << 0.01, -0.002, 0, 0, 0);
  for (int k = 0; k < 3; ++k) {
    Keyframe f;
    f.name = "frame" + std::to_string(k) + ".png";
    f.pose.t = Eigen::Vector3d(u(rng), u(rng), u(rng));
    m.keyframes.push_back(f);
  }
  m.descriptors = cv::Mat(n, 32, CV_8U);
  if (n > 0) cv::randu(m.descriptors, 0, 256);
  for (int i = 0; i < n; ++i) {
    m.points.emplace_back(u(rng), u(rng), 3 + u(rng));
    m.normals.push_back(Eigen::Vector3d(u(rng), u(rng), -2).normalized());
    // Seen by keyframes 0..c-1, c = 1..3.
    const int c = 1 + i % 3;
    m.observations.push_back(c);
    m.observed_by.emplace_back();
    for (int k = 0; k < c; ++k) m.observed_by.back().push_back(k);
    m.reference.push_back(i % 3);
  }
  return m;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("kpa_map_file_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// The message of ReadMap's exception, or "" when it read the file.
std::string ReadError(const std::string& path) {
  try {
    ReadMap(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MapFile, RoundTripIsExact) {
  Map m = RandomMap(200, 1);
  m.keyframes[0].pose.R(0, 1) = -0.0;  // written as "0.": the checksum must not tell
  m.points[5].x() = -0.0;
  const std::string path = TempPath("round.yml");
  WriteMap(path, m);
  const Map r = ReadMap(path);
  ASSERT_EQ(r.size(), m.size());
  EXPECT_EQ(Checksum(r), Checksum(m));
  for (int i = 0; i < m.size(); ++i) {
    ASSERT_EQ(r.points[i], m.points[i]) << i;  // doubles read back exactly
    ASSERT_EQ(r.normals[i], m.normals[i]) << i;
  }
  EXPECT_EQ(cv::norm(r.descriptors, m.descriptors, cv::NORM_INF), 0);
  EXPECT_EQ(r.observations, m.observations);
  EXPECT_EQ(r.reference, m.reference);
  EXPECT_EQ(r.observed_by, m.observed_by);
  ASSERT_EQ(r.keyframes.size(), 3u);
  EXPECT_EQ(r.keyframes[2].name, "frame2.png");
  EXPECT_EQ(r.keyframes[1].pose.t, m.keyframes[1].pose.t);
  EXPECT_EQ(r.camera.width, 640);
  EXPECT_EQ(cv::norm(r.camera.distortion, m.camera.distortion, cv::NORM_INF), 0);
  std::filesystem::remove(path);
}

TEST(MapFile, TruncatedFileFails) {
  const std::string path = TempPath("trunc.yml");
  WriteMap(path, RandomMap(200, 2));
  const std::string text = ReadText(path);
  // Cut at several places: inside the header, inside a matrix, before the checksum.
  for (double frac : {0.05, 0.3, 0.6, 0.97}) {
    WriteText(path, text.substr(0, size_t(text.size() * frac)));
    const std::string e = ReadError(path);
    EXPECT_NE(e, "") << "cut at " << frac;
    EXPECT_NE(e.find(path), std::string::npos) << e;
    std::printf("  cut at %.0f%%: %s\n", 100 * frac, e.c_str());
  }
  // Cut right before the checksum line: every matrix parses, the checksum is missing.
  const size_t at = text.find("checksum:");
  ASSERT_NE(at, std::string::npos);
  WriteText(path, text.substr(0, at));
  EXPECT_NE(ReadError(path).find("no checksum"), std::string::npos) << ReadError(path);
  std::filesystem::remove(path);
}

TEST(MapFile, CorruptValueFailsTheChecksum) {
  const std::string path = TempPath("corrupt.yml");
  WriteMap(path, RandomMap(50, 3));
  std::string text = ReadText(path);
  // Change one digit of the first point's data.
  const size_t points = text.find("points:");
  const size_t data = text.find("data: [", points);
  ASSERT_NE(data, std::string::npos);
  size_t d = data + 8;
  while (!std::isdigit(static_cast<unsigned char>(text[d]))) ++d;
  d += 2;  // past the leading digit and the decimal point
  text[d] = text[d] == '5' ? '6' : '5';
  WriteText(path, text);
  const std::string e = ReadError(path);
  EXPECT_NE(e.find("checksum mismatch"), std::string::npos) << e;
  std::filesystem::remove(path);
}

TEST(MapFile, WrongVersionAndFormatFail) {
  const std::string path = TempPath("version.yml");
  WriteMap(path, RandomMap(10, 4));
  std::string text = ReadText(path);
  std::string v2 = text;
  v2.replace(v2.find("version: 1"), 10, "version: 2");
  WriteText(path, v2);
  EXPECT_NE(ReadError(path).find("map version 2 is not supported"), std::string::npos)
      << ReadError(path);
  std::string other = text;
  other.replace(other.find("kpaccel-map"), 11, "other-thing");
  WriteText(path, other);
  EXPECT_NE(ReadError(path).find("not a kpaccel map"), std::string::npos) << ReadError(path);
  WriteText(path, "this is: [not, a map\n");
  EXPECT_NE(ReadError(path), "");
  std::filesystem::remove(path);
}

TEST(MapFile, EmptyMapAndMissingFileFail) {
  const std::string path = TempPath("empty.yml");
  WriteMap(path, RandomMap(0, 5));
  EXPECT_NE(ReadError(path).find("no points"), std::string::npos) << ReadError(path);
  std::filesystem::remove(path);
  EXPECT_NE(ReadError(path).find("no such map file"), std::string::npos);
}

TEST(MapFile, InvalidMapIsNotWritten) {
  Map m = RandomMap(10, 6);
  m.reference[3] = 7;
  const std::string path = TempPath("invalid.yml");
  try {
    WriteMap(path, m);
    ADD_FAILURE() << "an invalid map was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("refers to keyframe 7"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace kpa::map
