// The depth commands end to end: kpaccel depth (two frames, known pose, statuses and exit codes,
// video with poses, detect's detection options, the mmio backend on the register model),
// kpaccel calibrate, and kpaccel demo on every backend giving one points.csv; and what their
// outputs guarantee: a full or failing disk, a failed run or a video
// without depth leave earlier results byte-identical, an interrupted video keeps complete rows.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "sw/driver/backend.h"
#include "testbench/cli/flag_help.h"
#include "testbench/depth/thesis_scene.h"

namespace kpa::testbench {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Every file of `dir` (dot files too) with its bytes.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename()] = Slurp(e.path());
  return files;
}

int Lines(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}

// `text` without its lines that contain one of `drop`.
std::string Without(const std::string& text, const std::vector<std::string>& drop) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    bool keep = true;
    for (const std::string& d : drop) keep = keep && line.find(d) == std::string::npos;
    if (keep) out += line + "\n";
  }
  return out;
}

// A CSV without its last column.
std::string WithoutLastColumn(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

class DepthCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("kpa_depth_cli_" + std::to_string(::getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs kpaccel with `args` in the test's folder; returns the exit status, output in out_.
  // `env` ("NAME=value") is set for the run.
  int Run(const std::string& args, const std::string& env = "") {
    const std::string cmd = "cd '" + dir_.string() + "' && " + env + " '" KPA_BINARY "' " + args +
                            " > out.txt 2> err.txt";
    const int rc = std::system(cmd.c_str());
    out_ = Slurp(dir_ / "out.txt");
    err_ = Slurp(dir_ / "err.txt");
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }

  void WriteCell(double d, double b) {
    const CellFrames f = RenderCell(d, b);
    cv::imwrite((dir_ / "a.png").string(), f.image1);
    cv::imwrite((dir_ / "b.png").string(), f.image2);
    WriteCamera(f.camera.K);
  }

  // The camera file `name` of a camera of matrix K for width x height frames, no distortion.
  void WriteCamera(const cv::Matx33d& K, const std::string& name = "camera.yml", int width = 640,
                   int height = 480) {
    cv::FileStorage fs((dir_ / name).string(), cv::FileStorage::WRITE);
    fs << "image_width" << width << "image_height" << height << "camera_matrix" << cv::Mat(K)
       << "distortion_coefficients" << cv::Mat::zeros(5, 1, CV_64F);
  }

  // A video of `frames` frames of the box before the wall, the camera 0.05 m further right
  // every other frame (positions 0, 0.05, 0, 0.05, ...), or never with `still`; and its camera.
  void WriteVideo(int frames, bool still = false) {
    const cv::Mat at[2] = {BoxFrame(0, 10), BoxFrame(0.05, 11)};
    cv::VideoWriter w((dir_ / "v.avi").string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
                      cv::Size(640, 480), false);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < frames; ++i) w.write(at[still ? 0 : i % 2]);
    w.release();
    WriteCamera(scene::Camera().K);
  }

  // A video of `frames` frames of the box before the wall, the camera `step` m further right
  // every frame (frame i with the noise of seed `seed` + i), the frames' poses in poses.txt (a
  // line of 12 a frame: R = I, t = (step i, 0, 0)), and its camera.
  void WriteMovingVideo(int frames, double step, int seed) {
    cv::VideoWriter w((dir_ / "v.avi").string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
                      cv::Size(640, 480), false);
    ASSERT_TRUE(w.isOpened());
    std::ofstream poses(dir_ / "poses.txt");
    for (int i = 0; i < frames; ++i) {
      w.write(BoxFrame(step * i, seed + i));
      poses << "1 0 0 " << step * i << " 0 1 0 0 0 0 1 0\n";
    }
    w.release();
    poses.close();
    WriteCamera(scene::Camera().K);
  }

  // A frame of the box before the wall at 2 m from the default camera at (x, 0, 0), with sensor
  // noise of sigma 2 from `seed`.
  static cv::Mat BoxFrame(double x, int seed) {
    scene::RenderOptions ro;
    ro.noise_sigma = 2;
    ro.seed = seed;
    const scene::Pose pose = scene::Pose::FromCenter(cv::Vec3d(x, 0, 0));
    return scene::Render(scene::BoxBeforeWall(2.0), scene::Camera(), pose, ro).image;
  }

  fs::path dir_;
  std::string out_, err_;
};

TEST_F(DepthCli, TwoFramesWriteTheFourFiles) {
  WriteCell(2.5, 0.1);
  ASSERT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --out o"), 0) << err_;
  const std::string summary = Slurp(dir_ / "o" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"scale_m\": 0.1"), std::string::npos) << summary;
  const std::string csv = Slurp(dir_ / "o" / "points.csv");
  EXPECT_EQ(csv.rfind("u1,v1,u2,v2,X,Y,Z,reprojection_px\n", 0), 0u);
  const std::string ply = Slurp(dir_ / "o" / "points.ply");
  EXPECT_EQ(ply.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  const cv::Mat png = cv::imread((dir_ / "o" / "depth.png").string());
  EXPECT_EQ(png.rows, 480);
  EXPECT_GT(png.cols, 640);  // the colour bar
  // The median depth of the points lies between the box (2.5 m) and the wall (5 m).
  const size_t at = summary.find("\"median_depth_m\": ");
  ASSERT_NE(at, std::string::npos);
  const double median = std::atof(summary.c_str() + at + 18);
  EXPECT_GT(median, 2.4);
  EXPECT_LT(median, 5.1);
  // Linear triangulation and the 8-point path run too.
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --triangulation linear "
                "--method fundamental --out o2"),
            0)
      << err_;
  EXPECT_NE(Slurp(dir_ / "o2" / "summary.json").find("\"method\": \"fundamental\""),
            std::string::npos);
}

// draw matches: a depth run's point pairs across its two frames, coloured by depth.
TEST_F(DepthCli, DrawMatchesOfADepthRun) {
  WriteCell(2.5, 0.1);
  ASSERT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --out o"), 0) << err_;
  const int points = Lines(Slurp(dir_ / "o" / "points.csv")) - 1;
  ASSERT_GT(points, 100);
  ASSERT_EQ(Run("draw matches a.png b.png o/points.csv --out m.png"), 0) << err_;
  EXPECT_NE(out_.find("wrote m.png (" + std::to_string(points) + " point pairs, depth "),
            std::string::npos)
      << out_;
  const cv::Mat m = cv::imread((dir_ / "m.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(m.size(), cv::Size(1280, 480));
  int coloured = 0;
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) {
      const cv::Vec3b p = m.at<cv::Vec3b>(y, x);
      coloured += p[0] != p[1] || p[1] != p[2];
    }
  EXPECT_GT(coloured, 20 * points);
  std::ofstream(dir_ / "bad.csv") << "u1,v1,u2,v2,X,Y,Z,reprojection_px\n1,2,3\n";
  EXPECT_EQ(Run("draw matches a.png b.png bad.csv --out x.png"), 1);
  EXPECT_NE(err_.find("bad.csv: row 2 is not 7 numbers"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(DepthCli, KnownPoseFile) {
  WriteCell(2.5, 0.1);
  {
    cv::FileStorage fs((dir_ / "pose.yml").string(), cv::FileStorage::WRITE);
    fs << "R" << cv::Mat::eye(3, 3, CV_64F) << "t" << cv::Mat(cv::Vec3d(-0.1, 0, 0));
  }
  ASSERT_EQ(Run("depth a.png b.png --calib camera.yml --pose pose.yml --out o"), 0) << err_;
  EXPECT_NE(Slurp(dir_ / "o" / "summary.json").find("\"method\": \"known_pose\""),
            std::string::npos);
}

TEST_F(DepthCli, StatusesAndExitCodes) {
  WriteCell(2.5, 0.1);
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0 --out z"), 3);
  EXPECT_NE(Slurp(dir_ / "z" / "summary.json").find("\"status\": \"zero_baseline\""),
            std::string::npos);
  EXPECT_NE(err_.find("zero_baseline"), std::string::npos) << err_;
  EXPECT_EQ(Run("depth a.png a.png --calib camera.yml --baseline 0.1 --out n"), 3);
  EXPECT_NE(Slurp(dir_ / "n" / "summary.json").find("no_parallax"), std::string::npos);
  std::ofstream(dir_ / "broken.yml") << "not: [a camera";
  EXPECT_EQ(Run("depth a.png b.png --calib broken.yml --baseline 0.1 --out c"), 1);
  EXPECT_NE(Slurp(dir_ / "c" / "summary.json").find("bad_calibration"), std::string::npos);
  cv::imwrite((dir_ / "small.png").string(), cv::Mat(240, 320, CV_8UC1, cv::Scalar(9)));
  EXPECT_EQ(Run("depth a.png small.png --calib camera.yml --baseline 0.1 --out s"), 1);
  EXPECT_NE(Slurp(dir_ / "s" / "summary.json").find("size_mismatch"), std::string::npos);
  EXPECT_EQ(Run("depth a.png missing.png --calib camera.yml --baseline 0.1 --out m"), 1);
  EXPECT_NE(Slurp(dir_ / "m" / "summary.json").find("bad_input"), std::string::npos);
  // Wrong command lines.
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --out o"), 2);
  EXPECT_NE(err_.find("--baseline"), std::string::npos) << err_;
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline x --out o"), 2);
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --method sfm --out o"), 2);
  EXPECT_EQ(Run("depth --help"), 0);
  EXPECT_NE(out_.find("Exit status"), std::string::npos);
}

TEST_F(DepthCli, VideoWithPoses) {
  // Four frames moving 0.05 m right a frame, in front of the box at 2 m.
  ASSERT_NO_FATAL_FAILURE(WriteMovingVideo(4, 0.05, 10));
  ASSERT_EQ(Run("depth --video v.avi --calib camera.yml --poses poses.txt --out o"), 0) << err_;
  const std::string rows = Slurp(dir_ / "o" / "pairs.csv");
  std::istringstream in(rows);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("frame1,frame2,status,points,median_depth_m", 0), 0u);
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
  }
  EXPECT_EQ(n, 3);
  EXPECT_NE(err_.find("3/3 pairs"), std::string::npos) << err_;
  // Estimated poses with a per-frame baseline work too.
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.05 --out e"), 0) << err_;
}

// A full disk or a failing one (KPACCEL_FAIL_OUTPUT: the writer's n-th write, fsync or rename
// fails) at each of the four files: exit 1, one line naming the file, the four files of the
// earlier run byte-identical, no temporary left.
TEST_F(DepthCli, FullDiskLeavesTheFourFilesAsTheyWere) {
  WriteCell(2.5, 0.1);
  ASSERT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --out o"), 0) << err_;
  const auto good = Snapshot(dir_ / "o");
  ASSERT_EQ(good.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> faults = {
      {"write:1", "o/points.csv: cannot write (No space left on device)"},
      {"write:3", "o/depth.png: cannot write (No space left on device)"},
      {"fsync:4", "o/summary.json: cannot write (Input/output error)"},
      {"rename:1", "o/points.csv: cannot write (Input/output error)"}};
  for (const auto& [fault, message] : faults) {
    SCOPED_TRACE(fault);
    EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.12 --out o",
                  "KPACCEL_FAIL_OUTPUT=" + fault),
              1);
    EXPECT_EQ(err_, "kpaccel depth: " + message + "\n");
    EXPECT_TRUE(out_.empty()) << out_;
    EXPECT_TRUE(Snapshot(dir_ / "o") == good) << "a file changed or a temporary is left";
  }
}

// A run that fails never replaces the results of an earlier one; into a new folder it still
// writes its summary (StatusesAndExitCodes).
TEST_F(DepthCli, FailedRunLeavesEarlierResultsAsTheyWere) {
  WriteCell(2.5, 0.1);
  ASSERT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --out o"), 0) << err_;
  const auto good = Snapshot(dir_ / "o");
  ASSERT_EQ(good.size(), 4u);
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0 --out o"), 3);
  EXPECT_NE(err_.find("zero_baseline"), std::string::npos) << err_;
  EXPECT_NE(err_.find("o left as it was"), std::string::npos) << err_;
  EXPECT_NE(out_.find("nothing written"), std::string::npos) << out_;
  EXPECT_TRUE(Snapshot(dir_ / "o") == good);
  EXPECT_EQ(Run("depth a.png missing.png --calib camera.yml --baseline 0.1 --out o"), 1);
  EXPECT_TRUE(Snapshot(dir_ / "o") == good);
  std::ofstream(dir_ / "broken.yml") << "not: [a camera";
  EXPECT_EQ(Run("depth a.png b.png --calib broken.yml --baseline 0.1 --out o"), 1);
  EXPECT_TRUE(Snapshot(dir_ / "o") == good);
  // A successful run replaces them.
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.2 --out o"), 0) << err_;
  EXPECT_NE(Slurp(dir_ / "o" / "summary.json").find("\"scale_m\": 0.2"), std::string::npos);
}

TEST_F(DepthCli, VideoWithoutDepthExitsNonZero) {
  WriteVideo(4, /*still=*/true);
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.05 --out n"), 3);
  EXPECT_NE(err_.find("kpaccel depth: video v.avi: 0 of 3 pairs gave depth ("), std::string::npos)
      << err_;
  EXPECT_NE(err_.find("n/pairs.csv written"), std::string::npos) << err_;
  EXPECT_EQ(Lines(Slurp(dir_ / "n" / "pairs.csv")), 4);  // into a new folder: the reasons
  // Over an earlier pairs.csv: left as it was.
  std::ofstream(dir_ / "n" / "pairs.csv") << "earlier\n";
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.05 --out n"), 3);
  EXPECT_NE(err_.find("n/pairs.csv left as it was"), std::string::npos) << err_;
  EXPECT_EQ(Slurp(dir_ / "n" / "pairs.csv"), "earlier\n");
  EXPECT_EQ(Snapshot(dir_ / "n").size(), 1u);
}

// --stride N pairs frames N apart: on a camera moving 0.02 m a frame, the pairs of --stride 3
// are (0, 3) and (3, 6) and their median disparity is three times that of consecutive frames
// (disparity is proportional to the baseline); --points on writes each pair's points.
TEST_F(DepthCli, VideoStrideAndPoints) {
  ASSERT_NO_FATAL_FAILURE(WriteMovingVideo(7, 0.02, 20));
  // Rows of pairs.csv: frame1, frame2, status, points, median_depth_m, median_disparity_px, ...
  auto rows = [&](const fs::path& csv) {
    std::vector<std::vector<std::string>> out;
    std::istringstream in(Slurp(csv));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      out.push_back(cells);
    }
    return out;
  };
  ASSERT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.02 --out one"), 0) << err_;
  const auto one = rows(dir_ / "one" / "pairs.csv");
  ASSERT_EQ(one.size(), 6u);
  ASSERT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.06 --stride 3 --points on "
                "--out three"),
            0)
      << err_;
  const auto three = rows(dir_ / "three" / "pairs.csv");
  ASSERT_EQ(three.size(), 2u);
  EXPECT_EQ(three[0][0] + "," + three[0][1], "0,3");
  EXPECT_EQ(three[1][0] + "," + three[1][1], "3,6");
  EXPECT_NE(err_.find("2/2 pairs"), std::string::npos) << err_;
  double d1 = 0, d3 = 0;
  for (const auto& r : one) d1 += std::stod(r[5]) / one.size();
  for (const auto& r : three) d3 += std::stod(r[5]) / three.size();
  EXPECT_NEAR(d3 / d1, 3.0, 0.3) << d1 << " px, " << d3 << " px";
  for (const auto& r : three) {
    ASSERT_EQ(r[2], "ok");
    char name[64];
    std::snprintf(name, sizeof name, "points_%06d_%06d.csv", std::stoi(r[0]), std::stoi(r[1]));
    const std::string pts = Slurp(dir_ / "three" / name);
    EXPECT_EQ(pts.rfind("u1,v1,u2,v2,X,Y,Z,reprojection_px\n", 0), 0u) << name;
    EXPECT_EQ(Lines(pts), std::stoi(r[3]) + 1) << name;  // a row a point, and the header
  }
  EXPECT_EQ(Snapshot(dir_ / "three").size(), 3u);  // pairs.csv and the two points files
  // With poses, the pair's relative pose is that of frames 0 and 3, 3 and 6.
  ASSERT_EQ(Run("depth --video v.avi --calib camera.yml --poses poses.txt --stride 3 --out p"), 0)
      << err_;
  for (const auto& r : rows(dir_ / "p" / "pairs.csv")) {
    EXPECT_EQ(r[2], "ok");
    EXPECT_NEAR(std::stod(r[7]), -0.06, 1e-6);  // tx of X2 = R X1 + t: the camera moved +x
  }
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.06 --stride 0 --out x"), 2);
  EXPECT_NE(err_.find("--stride must be 1..10000"), std::string::npos) << err_;
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.06 --points yes --out x"), 2);
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.06 --stride 2 --out x"), 2);
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.06 --stride 7 --out x"), 1);
  EXPECT_NE(err_.find("fewer than 8 frames"), std::string::npos) << err_;
}

// --frames limits what is read of a video (and of a camera, which has no end); --camera N opens
// /dev/videoN through the reader a video has (io::FrameSource): a camera that is not there is
// an input error naming the device, and --video with --camera a wrong command line.
TEST_F(DepthCli, VideoFramesLimitAndCamera) {
  ASSERT_NO_FATAL_FAILURE(WriteMovingVideo(7, 0.02, 20));
  ASSERT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.02 --frames 4 --out four"), 0)
      << err_;
  EXPECT_EQ(Lines(Slurp(dir_ / "four" / "pairs.csv")), 1 + 3);  // header, pairs 0-1, 1-2, 2-3
  EXPECT_NE(err_.find("3/3 pairs"), std::string::npos) << err_;
  EXPECT_EQ(Run("depth --camera 63 --calib camera.yml --baseline 0.02 --out cam"), 1);
  EXPECT_NE(err_.find("camera 63 (/dev/video63): no such device"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(dir_ / "cam" / "pairs.csv"));
  EXPECT_EQ(Run("depth --video v.avi --camera 0 --calib camera.yml --baseline 0.02 --out x"), 2);
  EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.02 --frames 1 --out x"), 2);
  EXPECT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.02 --frames 4 --out x"), 2);
  EXPECT_EQ(Run("depth --camera 64 --calib camera.yml --baseline 0.02 --out x"), 2);
}

// Frames larger than the accelerator's limit: refused with a hint, or with --fit on scaled
// to 1920x1080 with the camera. The result equals a run on the frames scaled by hand
// (cv::resize, INTER_AREA) with the camera scaled by hand: f by 0.75, c' = (c + 0.5) 0.75 - 0.5.
TEST_F(DepthCli, FitScalesLargeFramesAndTheCamera) {
  const scene::Scene sc = scene::BoxBeforeWall(2.5);
  scene::Camera big;
  big.width = 2560;
  big.height = 1440;
  big.K = cv::Matx33d(2000, 0, 1279.5, 0, 2000, 719.5, 0, 0, 1);
  cv::Mat frames[2];
  for (int i = 0; i < 2; ++i) {
    scene::RenderOptions ro;
    ro.noise_sigma = 2;
    ro.seed = 30 + i;
    frames[i] = scene::Render(sc, big, scene::Pose::FromCenter(cv::Vec3d(0.1 * i, 0, 0)), ro).image;
    ASSERT_TRUE(cv::imwrite((dir_ / ("big" + std::to_string(i) + ".png")).string(), frames[i]));
    cv::Mat small;
    cv::resize(frames[i], small, cv::Size(1920, 1080), 0, 0, cv::INTER_AREA);
    ASSERT_TRUE(cv::imwrite((dir_ / ("small" + std::to_string(i) + ".png")).string(), small));
  }
  WriteCamera(big.K, "big.yml", 2560, 1440);
  WriteCamera(cv::Matx33d(1500, 0, (1279.5 + 0.5) * 0.75 - 0.5, 0, 1500, (719.5 + 0.5) * 0.75 - 0.5,
                          0, 0, 1),
              "small.yml", 1920, 1080);
  EXPECT_EQ(Run("depth big0.png big1.png --calib big.yml --baseline 0.1 --out n"), 1);
  EXPECT_NE(Slurp(dir_ / "n" / "summary.json").find("--fit on scales larger frames down"),
            std::string::npos)
      << Slurp(dir_ / "n" / "summary.json");
  ASSERT_EQ(Run("depth big0.png big1.png --calib big.yml --baseline 0.1 --fit on --out f"), 0)
      << err_;
  EXPECT_NE(out_.find("fit: frames of 2560x1440 scaled to 1920x1080"), std::string::npos) << out_;
  ASSERT_EQ(Run("depth small0.png small1.png --calib small.yml --baseline 0.1 --out s"), 0) << err_;
  const std::string fitted = Slurp(dir_ / "f" / "points.csv");
  EXPECT_GT(Lines(fitted), 100);
  EXPECT_TRUE(fitted == Slurp(dir_ / "s" / "points.csv"));
  EXPECT_EQ(Run("depth big0.png big1.png --calib big.yml --baseline 0.1 --fit yes --out x"), 2);
}

// A named pipe given as the video is refused at once (OpenCV's open would wait for a writer).
TEST_F(DepthCli, VideoThatIsANamedPipeIsRefused) {
  WriteCell(1.0, 0.1);
  ASSERT_EQ(::mkfifo((dir_ / "pipe.avi").c_str(), 0600), 0);
  EXPECT_EQ(Run("depth --video pipe.avi --calib camera.yml --baseline 0.05 --out p", "timeout 20"),
            1);
  EXPECT_NE(err_.find("pipe.avi: is a named pipe (FIFO), expected a video file"), std::string::npos)
      << err_;
  EXPECT_FALSE(fs::exists(dir_ / "p" / "pairs.csv"));
}

TEST_F(DepthCli, VideoOnAFullDiskLeavesPairsCsv) {
  WriteVideo(3);
  ASSERT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.05 --out o"), 0) << err_;
  const auto good = Snapshot(dir_ / "o");
  ASSERT_EQ(good.size(), 1u);
  ASSERT_EQ(Lines(good.at("pairs.csv")), 3);
  for (const std::string fault : {"write:1", "write:3", "fsync:1", "rename:1"}) {
    SCOPED_TRACE(fault);
    EXPECT_EQ(Run("depth --video v.avi --calib camera.yml --baseline 0.06 --out o",
                  "KPACCEL_FAIL_OUTPUT=" + fault),
              1);
    EXPECT_NE(err_.find("kpaccel depth: o/pairs.csv: cannot write ("), std::string::npos) << err_;
    EXPECT_TRUE(Snapshot(dir_ / "o") == good);
  }
}

// SIGINT once the first rows are done: the run ends by the signal, pairs.csv holds the header
// and the complete rows computed so far, and no temporary is left.
TEST_F(DepthCli, InterruptedVideoKeepsTheCompleteRows) {
  WriteVideo(40);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (::chdir(dir_.c_str()) != 0) ::_exit(127);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(KPA_BINARY, KPA_BINARY, "depth", "--video", "v.avi", "--calib", "camera.yml",
            "--baseline", "0.05", "--out", "o", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait for a temporary in o/ with two complete rows.
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir_ / "o", ec))
      if (e.path().filename().string()[0] == '.' && Lines(Slurp(e.path())) >= 3) started = true;
    if (!started) ::usleep(50000);
  }
  ASSERT_TRUE(started) << "no rows within 60 s";
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  const auto files = Snapshot(dir_ / "o");
  ASSERT_EQ(files.size(), 1u) << "a temporary is left";
  const std::string csv = files.begin()->second;
  EXPECT_EQ(files.begin()->first, "pairs.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("frame1,frame2,status,points", 0), 0u);
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 10) << line;
    EXPECT_EQ(line.rfind(std::to_string(rows) + "," + std::to_string(rows + 1) + ",", 0), 0u)
        << line;
    ++rows;
  }
  EXPECT_GE(rows, 2);
  EXPECT_LT(rows, 39) << "the run was meant to be interrupted";
}

TEST_F(DepthCli, CalibrateWritesTheSampleLayout) {
  std::string images;
  for (int i : {1, 2, 3, 4, 5, 6}) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " %s/left%02d.jpg", KPA_SAMPLE_DATA, i);
    images += buf;
  }
  ASSERT_EQ(Run("calibrate" + images + " --board 9x6 --square 0.025 --out cam.yml"), 0) << err_;
  EXPECT_NE(out_.find("RMS reprojection error"), std::string::npos) << out_;
  cv::FileStorage fs((dir_ / "cam.yml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  EXPECT_EQ(int(fs["image_width"]), 640);
  EXPECT_EQ(int(fs["image_height"]), 480);
  cv::Mat K, D;
  fs["camera_matrix"] >> K;
  fs["distortion_coefficients"] >> D;
  EXPECT_EQ(K.size(), cv::Size(3, 3));
  EXPECT_EQ(D.total(), 5u);
  EXPECT_EQ(Run("calibrate" + images + " --board 9by6 --out cam.yml"), 2);
  // A full disk: exit 1, one line naming the file, the camera file byte-identical.
  const std::string good = Slurp(dir_ / "cam.yml");
  EXPECT_EQ(Run("calibrate" + images + " --board 9x6 --square 0.03 --out cam.yml",
                "KPACCEL_FAIL_OUTPUT=write:1"),
            1);
  EXPECT_EQ(err_, "kpaccel calibrate: cam.yml: cannot write (No space left on device)\n");
  EXPECT_TRUE(Slurp(dir_ / "cam.yml") == good);
}

// depth takes detect's --levels, --features, --backend and --device: the same help lines, and
// --levels out of range refused as detect refuses it (exit 2, one line, nothing written), with
// two frames and with a video.
TEST_F(DepthCli, TakesTheDetectionOptionsOfDetect) {
  ASSERT_EQ(Run("detect --help"), 0);
  const std::string detect = out_;
  ASSERT_EQ(Run("depth --help"), 0);
  for (const std::string flag : {"--levels", "--features", "--backend", "--device"}) {
    EXPECT_FALSE(FlagHelp(detect, flag).empty()) << flag << "\n" << detect;
    EXPECT_EQ(FlagHelp(out_, flag), FlagHelp(detect, flag)) << flag << "\n" << out_;
  }
  WriteCell(2.5, 0.1);
  WriteVideo(3);
  for (const std::string levels : {"0", "99"})
    for (const std::string input : {"a.png b.png", "--video v.avi"}) {
      SCOPED_TRACE(input + " --levels " + levels);
      EXPECT_EQ(Run("depth " + input + " --calib camera.yml --baseline 0.1 --levels " + levels +
                    " --out o"),
                2);
      EXPECT_EQ(err_, "kpaccel depth: levels must be 1..8, got " + levels + "\n");
      EXPECT_TRUE(out_.empty()) << out_;
      EXPECT_FALSE(fs::exists(dir_ / "o"));
    }
}

// The mmio backend on the C-sim register model (model:DIR) gives the golden backend's depth at
// the same --levels and --features: points.csv, points.ply and depth.png byte-identical,
// summary.json but for the backend's name and the milliseconds; with a video, pairs.csv but for
// its milliseconds column. The options reach the detector: the defaults give other points.
TEST_F(DepthCli, MmioBackendGivesTheGoldenDepth) {
  WriteCell(2.5, 0.1);
  fs::create_directory(dir_ / "dev");
  const std::string mmio = " --backend mmio --device 'model:" + (dir_ / "dev").string() + "'";
  const std::string pair =
      "depth a.png b.png --calib camera.yml --baseline 0.1 --levels 5 --features 1500";
  ASSERT_EQ(Run(pair + " --out g"), 0) << err_;
  ASSERT_EQ(Run(pair + mmio + " --out m"), 0) << err_;
  for (const char* f : {"points.csv", "points.ply", "depth.png"}) {
    const std::string golden = Slurp(dir_ / "g" / f);
    EXPECT_GT(golden.size(), 1000u) << f;
    EXPECT_TRUE(Slurp(dir_ / "m" / f) == golden) << f << " differs from the golden backend's";
  }
  const std::string summary = Slurp(dir_ / "m" / "summary.json");
  EXPECT_NE(summary.find("\"backend\": \"mmio\""), std::string::npos) << summary;
  EXPECT_EQ(Without(summary, {"\"backend\":", "\"ms\":"}),
            Without(Slurp(dir_ / "g" / "summary.json"), {"\"backend\":", "\"ms\":"}));
  ASSERT_EQ(Run("depth a.png b.png --calib camera.yml --baseline 0.1 --out d"), 0) << err_;
  EXPECT_FALSE(Slurp(dir_ / "d" / "points.csv") == Slurp(dir_ / "g" / "points.csv"));

  WriteVideo(3);
  const std::string video = "depth --video v.avi --calib camera.yml --baseline 0.05 --levels 5";
  ASSERT_EQ(Run(video + " --out vg"), 0) << err_;
  ASSERT_EQ(Run(video + mmio + " --out vm"), 0) << err_;
  const std::string pairs = Slurp(dir_ / "vg" / "pairs.csv");
  ASSERT_EQ(Lines(pairs), 3) << pairs;
  EXPECT_EQ(WithoutLastColumn(Slurp(dir_ / "vm" / "pairs.csv")), WithoutLastColumn(pairs));
}

TEST_F(DepthCli, EveryBackendGivesTheSamePointsCsv) {
  std::string first;
  for (const std::string& b : driver::BackendNames()) {
    ASSERT_EQ(Run("demo --backend " + b + " --out d_" + b), 0) << b << ": " << err_;
    const std::string csv = Slurp(dir_ / ("d_" + b) / "points.csv");
    EXPECT_GT(csv.size(), 1000u) << b;
    if (first.empty())
      first = csv;
    else
      EXPECT_TRUE(csv == first) << "backend " << b << " differs from " << driver::BackendNames()[0];
  }
  // Runs are repeatable.
  ASSERT_EQ(Run("demo --out again"), 0);
  EXPECT_TRUE(Slurp(dir_ / "again" / "points.csv") == first);
}

}  // namespace
}  // namespace kpa::testbench
