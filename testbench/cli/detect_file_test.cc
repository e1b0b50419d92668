// The golden backend and the detect YAML: Detection == golden::Run, the registry rejects unknown
// names, and WriteDetection / ReadDetection round-trip a detection exactly (bar the moments,
// which the file does not carry), deterministically and atomically.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "golden/golden.h"
#include "sw/driver/backend.h"
#include "sw/io/detection_yaml.h"
#include "sw/io/image.h"
#include "testbench/common/testutil.h"

namespace kpa {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(GoldenBackend, RegistryAndDetection) {
  const std::vector<std::string> names = driver::BackendNames();
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names[0], "golden");
  try {
    driver::MakeBackend("nope");
    ADD_FAILURE() << "accepted an unknown backend";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("available: golden"), std::string::npos) << e.what();
  }
  auto backend = driver::MakeBackend("golden");
  EXPECT_EQ(backend->Name(), "golden");
  const cv::Mat frame = testutil::RandomScene(641, 479, 21);
  Params p;
  p.features = 900;
  const driver::Detection d = backend->Detect(frame, p);
  const golden::Result r = golden::Run(frame, p);
  EXPECT_EQ(d.width, 641);
  EXPECT_EQ(d.height, 479);
  EXPECT_EQ(d.keypoints, r.kept);
  EXPECT_EQ(cv::norm(d.descriptors, r.descriptors, cv::NORM_HAMMING), 0.0);
  EXPECT_EQ(d.dropped, 0);
  EXPECT_EQ(d.flags, 0u);
  EXPECT_THROW(backend->Detect(cv::Mat(10, 10, CV_8U), p), std::invalid_argument);
}

TEST(DetectYaml, RoundTripsExactly) {
  const fs::path dir = TempDir("kpa-detect-yaml");
  auto backend = driver::MakeBackend("golden");
  for (int bins : {64, 32}) {
    Params p;
    p.bins = bins;
    p.levels = 7;
    p.features = 1200;
    driver::Detection d = backend->Detect(testutil::SampleGrey("box_in_scene.png"), p);
    d.dropped = 17;  // device fields survive the round trip too
    d.flags = 0x80000005u;
    const fs::path file = dir / ("d" + std::to_string(bins) + ".yml");
    io::WriteDetection(file.string(), d);
    const driver::Detection back = io::ReadDetection(file.string());
    EXPECT_EQ(back.width, d.width);
    EXPECT_EQ(back.height, d.height);
    EXPECT_EQ(back.params.levels, 7);
    EXPECT_EQ(back.params.features, 1200);
    EXPECT_EQ(back.params.threshold, p.threshold);
    EXPECT_EQ(back.params.bins, bins);
    EXPECT_EQ(back.dropped, 17);
    EXPECT_EQ(back.flags, 0x80000005u);
    ASSERT_EQ(back.keypoints.size(), d.keypoints.size());
    for (size_t i = 0; i < d.keypoints.size(); ++i) {
      golden::Keypoint want = d.keypoints[i];
      want.m10 = want.m01 = 0;
      ASSERT_EQ(back.keypoints[i], want) << i;
    }
    EXPECT_EQ(cv::norm(back.descriptors, d.descriptors, cv::NORM_HAMMING), 0.0);
    // Writing what was read gives the same bytes: the file depends on the detection only.
    io::WriteDetection((dir / "again.yml").string(), back);
    EXPECT_EQ(Slurp(file), Slurp(dir / "again.yml"));
  }
  // No keypoints at all (a flat frame) is a valid, readable file.
  const driver::Detection none = backend->Detect(cv::Mat(100, 100, CV_8U, cv::Scalar(7)), Params{});
  ASSERT_TRUE(none.keypoints.empty());
  io::WriteDetection((dir / "none.yml").string(), none);
  const driver::Detection back = io::ReadDetection((dir / "none.yml").string());
  EXPECT_TRUE(back.keypoints.empty());
  EXPECT_EQ(back.descriptors.rows, 0);
  // Only the files written are there: no temporary left.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    ++files;
  }
  EXPECT_EQ(files, 4);
  fs::remove_all(dir);
}

TEST(DetectYaml, RejectsWhatItCannotUse) {
  const fs::path dir = TempDir("kpa-detect-yaml-bad");
  driver::Detection d =
      driver::MakeBackend("golden")->Detect(testutil::RandomScene(200, 150, 5), Params{});
  ASSERT_FALSE(d.keypoints.empty());
  d.descriptors = d.descriptors.rowRange(1, d.descriptors.rows).clone();
  EXPECT_THROW(io::WriteDetection((dir / "x.yml").string(), d), std::invalid_argument);
  EXPECT_THROW(io::WriteDetection((dir / "missing" / "x.yml").string(), driver::Detection{}),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "x.yml"));
  std::ofstream(dir / "other.yml") << "%YAML:1.0\n---\nsomething: 3\n";
  EXPECT_THROW(io::ReadDetection((dir / "other.yml").string()), std::invalid_argument);
  EXPECT_THROW(io::ReadDetection((dir / "absent.yml").string()), std::invalid_argument);
  EXPECT_THROW(io::ReadGreyImage((dir / "absent.png").string()), std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kpa
