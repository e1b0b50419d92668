// The csim backend (the HLS top behind the driver's Backend interface) against the golden
// backend: equal Detections, the same one-line errors for bad input, and `kpaccel detect
// --backend csim` writing the same YAML file as `--backend golden`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sw/driver/backend.h"
#include "testbench/common/testutil.h"

namespace kpa::driver {
namespace {

namespace fs = std::filesystem;

void ExpectSameDetection(const Detection& c, const Detection& g, const std::string& what) {
  EXPECT_EQ(c.width, g.width) << what;
  EXPECT_EQ(c.height, g.height) << what;
  EXPECT_EQ(c.dropped, 0) << what;
  EXPECT_EQ(c.flags, 0u) << what;
  ASSERT_EQ(c.keypoints.size(), g.keypoints.size()) << what;
  for (size_t i = 0; i < c.keypoints.size(); ++i)
    ASSERT_TRUE(c.keypoints[i] == g.keypoints[i]) << what << ": keypoint " << i;
  ASSERT_EQ(c.descriptors.size(), g.descriptors.size()) << what;
  ASSERT_EQ(c.descriptors.type(), CV_8U) << what;
  for (int r = 0; r < c.descriptors.rows; ++r)
    for (int b = 0; b < c.descriptors.cols; ++b)
      ASSERT_EQ(c.descriptors.at<uint8_t>(r, b), g.descriptors.at<uint8_t>(r, b))
          << what << ": keypoint " << r << " byte " << b;
}

TEST(CsimBackend, IsRegisteredAndEqualsGolden) {
  const std::vector<std::string> names = BackendNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "csim"), names.end());
  auto csim = MakeBackend("csim");
  auto golden = MakeBackend("golden");
  EXPECT_EQ(csim->Name(), "csim");
  Params p;
  const cv::Mat graf = testutil::SampleGrey("graf1.png");
  ExpectSameDetection(csim->Detect(graf, p), golden->Detect(graf, p), "graf1.png defaults");
  p.bins = 32;
  p.levels = 3;
  p.threshold = 9;
  p.features = 1500;
  const cv::Mat scene = testutil::RandomScene(500, 375, 61);
  ExpectSameDetection(csim->Detect(scene, p), golden->Detect(scene, p), "scene 500x375");
}

TEST(CsimBackend, BadInputGetsTheContractsMessage) {
  auto csim = MakeBackend("csim");
  Params bad;
  bad.levels = 9;
  try {
    csim->Detect(testutil::RandomScene(64, 64, 1), bad);
    ADD_FAILURE() << "accepted 9 levels";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), bad.Check());
  }
  try {
    csim->Detect(cv::Mat(20, 64, CV_8UC1, cv::Scalar(0)), Params{});
    ADD_FAILURE() << "accepted a 64x20 frame";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), CheckFrameSize(64, 20));
  }
  EXPECT_THROW(csim->Detect(cv::Mat(64, 64, CV_8UC3, cv::Scalar::all(0)), Params{}),
               std::invalid_argument);
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(CsimBackend, CliWritesTheSameYamlAsGolden) {
  const fs::path dir = fs::temp_directory_path() / ("kpa-csim-cli-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string image = std::string(KPA_SAMPLE_DATA) + "/box_in_scene.png";
  std::string files[2];
  const char* backends[2] = {"golden", "csim"};
  for (int i = 0; i < 2; ++i) {
    const fs::path out = dir / (std::string(backends[i]) + ".yml");
    const std::string cmd = std::string(KPACCEL_BINARY) + " detect " + image + " --out " +
                            out.string() + " --backend " + backends[i] + " > " +
                            (dir / "log.txt").string() + " 2>&1";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << cmd << "\n" << Slurp(dir / "log.txt");
    files[i] = Slurp(out);
  }
  ASSERT_GT(files[0].size(), 1000u);
  EXPECT_NE(files[0].find("keypoints:"), std::string::npos);
  EXPECT_TRUE(files[0] == files[1]) << "the csim YAML differs from the golden YAML";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace kpa::driver
