// The kpaccel binary as a user runs it: help on every command, the detect file, and every
// bad-input path (message, exit status, no output file and no temporary file left behind):
// images that are not regular files, cut short, corrupt or too large, and calibrate's checks;
// the outputs of detect and demo on a full or failing disk and under two racing runs; demo's
// detection options, and every detecting command refusing what a device cannot do as detect
// does (kpaccel_l4: the same program over the rtl build of 4 levels).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "golden/golden.h"
#include "sw/io/detection_yaml.h"
#include "sw/io/image_header.h"
#include "testbench/cli/flag_help.h"
#include "testbench/common/testutil.h"

namespace kpa {
namespace {

namespace fs = std::filesystem;
using testbench::FlagHelp;

struct Outcome {
  int status = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("kpaccel-cli-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `kpaccel args...` (binary_) in the test's folder; with timeout_s > 0 under timeout(1),
  // which ends it after that many seconds (status 124); `env` ("NAME=value ") goes before it.
  Outcome Run(const std::vector<std::string>& args, int timeout_s = 0,
              const std::string& env = "") {
    std::string cmd = "cd " + Quote(dir_.string()) + " && " + env +
                      (timeout_s > 0 ? "timeout " + std::to_string(timeout_s) + " " : "") +
                      Quote(binary_);
    for (const std::string& a : args) cmd += " " + Quote(a);
    cmd += " >stdout.txt 2>stderr.txt";
    const int raw = std::system(cmd.c_str());
    Outcome o;
    o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    o.out = Slurp(dir_ / "stdout.txt");
    o.err = Slurp(dir_ / "stderr.txt");
    fs::remove(dir_ / "stdout.txt");
    fs::remove(dir_ / "stderr.txt");
    return o;
  }

  // Files in the test folder (after Run removed its captures).
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  // A bad detect: the status, one line on stderr containing `message`, nothing on stdout, and
  // no file in the folder apart from `keep`.
  void ExpectRejected(const std::vector<std::string>& args, int status, const std::string& message,
                      const std::vector<std::string>& keep = {}, int timeout_s = 0,
                      const std::string& env = "") {
    std::string joined;
    for (const std::string& a : args) joined += a + " ";
    SCOPED_TRACE(env + "kpaccel " + joined);
    const Outcome o = Run(args, timeout_s, env);
    EXPECT_EQ(o.status, status);
    EXPECT_EQ(Lines(o.err), 1) << o.err;
    EXPECT_NE(o.err.find(message), std::string::npos) << "stderr: " << o.err;
    EXPECT_EQ(o.err.rfind("kpaccel", 0), 0u) << o.err;
    EXPECT_TRUE(o.out.empty()) << o.out;
    std::vector<std::string> want = keep;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(Files(), want) << "output or temporary file left behind";
  }

  std::string Graf1() const { return std::string(KPA_SAMPLE_DATA) + "/graf1.png"; }

  fs::path dir_;
  std::string binary_ = KPACCEL_BINARY;  // what Run runs
};

TEST_F(Cli, HelpOnEveryCommand) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"}, {"help"}, {"-h"}}) {
    const Outcome o = Run(args);
    EXPECT_EQ(o.status, 0);
    EXPECT_NE(o.out.find("usage: kpaccel COMMAND"), std::string::npos) << o.out;
    EXPECT_NE(o.out.find("detect"), std::string::npos);
    EXPECT_NE(o.out.find("demo"), std::string::npos);
    EXPECT_TRUE(o.err.empty());
  }
  for (const std::string command : {"detect", "demo"}) {
    for (const auto& args : std::vector<std::vector<std::string>>{
             {command, "--help"}, {"help", command}, {command, "-h"}}) {
      const Outcome o = Run(args);
      EXPECT_EQ(o.status, 0) << command;
      EXPECT_NE(o.out.find("usage: kpaccel " + command), std::string::npos) << o.out;
      EXPECT_NE(o.out.find("--help"), std::string::npos);
      EXPECT_TRUE(o.err.empty()) << o.err;
    }
  }
  const Outcome d = Run({"detect", "--help"});
  for (const char* flag : {"--levels", "--features", "--threshold", "--bins", "--backend", "--out"})
    EXPECT_NE(d.out.find(flag), std::string::npos) << flag;
  EXPECT_NE(d.out.find("golden"), std::string::npos) << "lists the backends";
  const Outcome none = Run({});
  EXPECT_EQ(none.status, 2) << "no command is a wrong command line";
  EXPECT_NE(none.out.find("usage: kpaccel"), std::string::npos);
}

TEST_F(Cli, UnknownCommand) {
  const Outcome o = Run({"detecc"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(Lines(o.err), 1);
  EXPECT_NE(o.err.find("unknown command 'detecc'"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("detect"), std::string::npos) << "names the commands";
  EXPECT_EQ(Run({"help", "nope"}).status, 2);
}

TEST_F(Cli, DetectWritesTheGoldenResult) {
  const Outcome o = Run({"detect", Graf1(), "--features", "700", "--levels", "6", "--threshold",
                         "18", "--bins", "32", "--out", "graf1.yml"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  EXPECT_NE(o.out.find("level 5"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("wrote graf1.yml"), std::string::npos) << o.out;
  ASSERT_EQ(Files(), std::vector<std::string>{"graf1.yml"});

  Params p;
  p.features = 700;
  p.levels = 6;
  p.threshold = 18;
  p.bins = 32;
  const golden::Result want = golden::Run(testutil::SampleGrey("graf1.png"), p);
  const driver::Detection got = io::ReadDetection((dir_ / "graf1.yml").string());
  EXPECT_EQ(got.width, 800);
  EXPECT_EQ(got.height, 640);
  EXPECT_EQ(got.params.features, 700);
  EXPECT_EQ(got.params.levels, 6);
  EXPECT_EQ(got.params.threshold, 18);
  EXPECT_EQ(got.params.bins, 32);
  ASSERT_EQ(got.keypoints.size(), want.kept.size());
  for (size_t i = 0; i < want.kept.size(); ++i) {
    golden::Keypoint w = want.kept[i];
    w.m10 = w.m01 = 0;  // not in the file
    ASSERT_EQ(got.keypoints[i], w) << "keypoint " << i;
  }
  EXPECT_EQ(cv::norm(got.descriptors, want.descriptors, cv::NORM_HAMMING), 0.0);

  // The raw nodes, as any OpenCV program reads them.
  cv::FileStorage fs((dir_ / "graf1.yml").string(), cv::FileStorage::READ);
  std::vector<cv::KeyPoint> kps;
  cv::read(fs["keypoints"], kps);
  ASSERT_EQ(kps.size(), want.kept.size());
  for (size_t i = 0; i < kps.size(); ++i) {
    const cv::KeyPoint w = golden::ToCvKeyPoint(want.kept[i], 32);
    ASSERT_EQ(kps[i].pt, w.pt);
    ASSERT_EQ(kps[i].octave, want.kept[i].level);
    ASSERT_EQ(kps[i].angle, want.kept[i].bin * 11.25f);
    ASSERT_EQ(kps[i].response, float(want.kept[i].score));
  }
  EXPECT_EQ(int(fs["angle_bins"]), 32);
  EXPECT_EQ(int(fs["width"]), 800);
  EXPECT_EQ(int(fs["height"]), 640);

  // The same run again gives the same bytes; so does --out=FILE with the defaults' spelling.
  ASSERT_EQ(Run({"detect", Graf1(), "--features=700", "--levels=6", "--threshold=18", "--bins=32",
                 "--backend=golden", "--out=again.yml"})
                .status,
            0);
  EXPECT_EQ(Slurp(dir_ / "graf1.yml"), Slurp(dir_ / "again.yml"));
}

// Pixels of a drawing that are not grey (the frame is grey: only the drawing has colour), and
// those of one colour.
int Coloured(const cv::Mat& bgr, const cv::Vec3b* only = nullptr) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      n += only ? p == *only : (p[0] != p[1] || p[1] != p[2]);
    }
  return n;
}

// draw keypoints: a detect file's keypoints on its frame, circles coloured by level.
TEST_F(Cli, DrawKeypointsOfADetectFile) {
  ASSERT_EQ(Run({"detect", Graf1(), "--levels", "8", "--out", "g.yml"}).status, 0);
  const Outcome o = Run({"draw", "keypoints", Graf1(), "g.yml", "--out", "k.png"});
  ASSERT_EQ(o.status, 0) << o.err;
  const driver::Detection d = io::ReadDetection((dir_ / "g.yml").string());
  EXPECT_NE(o.out.find("wrote k.png (" + std::to_string(d.keypoints.size()) + " keypoints)"),
            std::string::npos)
      << o.out;
  const cv::Mat k = cv::imread((dir_ / "k.png").string(), cv::IMREAD_COLOR);
  const cv::Mat g = testutil::SampleGrey("graf1.png");
  ASSERT_EQ(k.size(), g.size());
  const cv::Vec3b red(0, 0, 255), magenta(255, 0, 255);
  EXPECT_GT(Coloured(k, &red), 1000);    // level 0's circles
  EXPECT_GT(Coloured(k, &magenta), 10);  // level 7's
  EXPECT_GT(Coloured(k), 20000);
  // Away from the drawing, the frame's own grey levels.
  cv::Mat grey;
  cv::cvtColor(k, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey == g), g.total() / 2);
  // A frame of another size, a file that is not a detect file, a wrong output name: nothing
  // written.
  cv::imwrite((dir_ / "small.png").string(), cv::Mat(100, 120, CV_8UC1, cv::Scalar(7)));
  const std::vector<std::string> files = {"g.yml", "k.png", "small.png"};
  ExpectRejected({"draw", "keypoints", "small.png", "g.yml", "--out", "x.png"}, 1,
                 "small.png is 120x100, g.yml was detected in a 800x640 frame", files);
  ExpectRejected({"draw", "keypoints", Graf1(), "small.png", "--out", "x.png"}, 1, "small.png",
                 files);
  ExpectRejected({"draw", "keypoints", Graf1(), "g.yml", "--out", "x.jpg"}, 2,
                 "--out must name a .png file, got 'x.jpg'", files);
  ExpectRejected({"draw", "lines"}, 2,
                 "unknown subcommand 'lines'; subcommands: keypoints, matches", files);
}

TEST_F(Cli, DetectRejectsBadFiles) {
  ExpectRejected({"detect", "missing.png", "--out", "o.yml"}, 1, "missing.png: no such file");
  fs::create_directory(dir_ / "folder.png");
  ExpectRejected({"detect", "folder.png", "--out", "o.yml"}, 1, "is a folder", {"folder.png"});
  fs::remove(dir_ / "folder.png");
  std::ofstream(dir_ / "text.png") << "this is not an image\n";
  ExpectRejected({"detect", "text.png", "--out", "o.yml"}, 1, "not an image OpenCV can decode",
                 {"text.png"});
  fs::remove(dir_ / "text.png");
  std::ofstream(dir_ / "empty.png").close();
  ExpectRejected({"detect", "empty.png", "--out", "o.yml"}, 1, "is empty (0 bytes)", {"empty.png"});
  fs::remove(dir_ / "empty.png");
  // A PNG that decodes, but to a frame the accelerator does not take.
  cv::imwrite((dir_ / "tiny.png").string(), cv::Mat(20, 30, CV_8U, cv::Scalar(9)));
  ExpectRejected({"detect", "tiny.png", "--out", "o.yml"}, 1,
                 "tiny.png: frame must be 32x32 to 1920x1080, got 30x20", {"tiny.png"});
  fs::remove(dir_ / "tiny.png");
  if (::geteuid() != 0) {
    std::ofstream(dir_ / "locked.png") << "x";
    fs::permissions(dir_ / "locked.png", fs::perms::none);
    ExpectRejected({"detect", "locked.png", "--out", "o.yml"}, 1, "cannot be read", {"locked.png"});
    fs::permissions(dir_ / "locked.png", fs::perms::owner_all);
  } else {
    std::cout << "[ note     ] running as root: unreadable-file case not exercised (root reads "
                 "every file)\n";
  }
  ExpectRejected({"detect", Graf1(), "--out", "no/such/folder/o.yml"}, 1,
                 "folder 'no/such/folder' does not exist");
  // The write itself fails (the name is taken by a folder): the temporary file is removed.
  fs::create_directory(dir_ / "taken.yml");
  ExpectRejected({"detect", Graf1(), "--out", "taken.yml"}, 1, "taken.yml: cannot write",
                 {"taken.yml"});
  fs::remove(dir_ / "taken.yml");
  // Larger than the accelerator's largest frame.
  cv::imwrite((dir_ / "huge.png").string(), cv::Mat(1081, 1920, CV_8U, cv::Scalar(9)));
  ExpectRejected({"detect", "huge.png", "--out", "o.yml"}, 1,
                 "huge.png: PNG of 1920x1081 pixels, larger than the largest image read here, "
                 "1920x1080 (not decoded)",
                 {"huge.png"});
}

TEST_F(Cli, DetectRejectsBadParameters) {
  const std::string img = Graf1();
  ExpectRejected({"detect", img, "--levels", "0", "--out", "o.yml"}, 2,
                 "levels must be 1..8, got 0");
  ExpectRejected({"detect", img, "--levels", "9", "--out", "o.yml"}, 2,
                 "levels must be 1..8, got 9");
  ExpectRejected({"detect", img, "--threshold", "0", "--out", "o.yml"}, 2,
                 "threshold must be 1..255, got 0");
  ExpectRejected({"detect", img, "--threshold", "256", "--out", "o.yml"}, 2,
                 "threshold must be 1..255, got 256");
  ExpectRejected({"detect", img, "--features", "0", "--out", "o.yml"}, 2,
                 "features must be 1..65535, got 0");
  ExpectRejected({"detect", img, "--features", "65536", "--out", "o.yml"}, 2,
                 "features must be 1..65535, got 65536");
  ExpectRejected({"detect", img, "--bins", "48", "--out", "o.yml"}, 2,
                 "bins must be 32 or 64, got 48");
  ExpectRejected({"detect", img, "--levels", "abc", "--out", "o.yml"}, 2,
                 "--levels must be an integer, got 'abc'");
  ExpectRejected({"detect", img, "--features", "5x", "--out", "o.yml"}, 2,
                 "--features must be an integer, got '5x'");
  ExpectRejected({"detect", img, "--features", "99999999999", "--out", "o.yml"}, 2,
                 "--features must be an integer");
  ExpectRejected({"detect", img, "--levels"}, 2, "--levels needs a value");
  ExpectRejected({"detect", img, "--frobnicate", "1", "--out", "o.yml"}, 2,
                 "unknown option '--frobnicate'");
  ExpectRejected({"detect", img, "-x", "--out", "o.yml"}, 2, "unknown option '-x'");
  ExpectRejected({"detect", img, "--levels", "3", "--levels", "4", "--out", "o.yml"}, 2,
                 "--levels is given twice");
  ExpectRejected({"detect", img}, 2, "--out FILE.yml is required");
  ExpectRejected({"detect", img, "--out", "o.txt"}, 2, "--out must name a .yml or .yaml file");
  ExpectRejected({"detect", "--out", "o.yml"}, 2, "missing IMAGE");
  ExpectRejected({"detect", img, img, "--out", "o.yml"}, 2, "unexpected argument");
  ExpectRejected({"detect", img, "--backend", "fpga", "--out", "o.yml"}, 2,
                 "unknown backend 'fpga'; available: golden");
}

TEST_F(Cli, FailedDetectLeavesAnExistingOutputAsItWas) {
  std::ofstream(dir_ / "o.yml") << "previous\n";
  ExpectRejected({"detect", "missing.png", "--out", "o.yml"}, 1, "no such file", {"o.yml"});
  EXPECT_EQ(Slurp(dir_ / "o.yml"), "previous\n");
}

// Every file of `dir` (dot files too) with its bytes.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename()] = Slurp(e.path());
  return files;
}

// A full disk or a failing one (KPACCEL_FAIL_OUTPUT makes the writer's n-th write, fsync or
// rename fail): exit 1, one line naming the file, the earlier output byte-identical, no
// temporary left.
TEST_F(Cli, DetectOnAFullDiskLeavesTheOldFile) {
  ASSERT_EQ(Run({"detect", Graf1(), "--out", "o.yml"}).status, 0);
  const std::string good = Slurp(dir_ / "o.yml");
  ASSERT_GT(good.size(), 1000u);
  for (const auto& [fault, what] :
       std::vector<std::pair<std::string, std::string>>{{"write:1", "No space left on device"},
                                                        {"fsync:1", "Input/output error"},
                                                        {"rename:1", "Input/output error"}}) {
    ExpectRejected({"detect", Graf1(), "--features", "200", "--out", "o.yml"}, 1,
                   "kpaccel detect: o.yml: cannot write (" + what + ")", {"o.yml"}, 0,
                   "KPACCEL_FAIL_OUTPUT=" + fault + " ");
    EXPECT_TRUE(Slurp(dir_ / "o.yml") == good) << fault;
  }
}

TEST_F(Cli, DemoOnAFullDiskLeavesTheOldFolder) {
  ASSERT_EQ(Run({"demo", "--out", "d"}).status, 0);
  const auto good = Snapshot(dir_ / "d");
  ASSERT_EQ(good.size(), 6u);
  // The six files are written one after the other; whichever fails, none is replaced.
  for (const std::string fault : {"write:1", "write:6", "rename:1"}) {
    SCOPED_TRACE(fault);
    const Outcome o = Run({"demo", "--out", "d"}, 0, "KPACCEL_FAIL_OUTPUT=" + fault + " ");
    EXPECT_EQ(o.status, 1);
    EXPECT_EQ(Lines(o.err), 1) << o.err;
    EXPECT_EQ(o.err.rfind("kpaccel demo: d/", 0), 0u) << o.err;
    EXPECT_NE(o.err.find(": cannot write ("), std::string::npos) << o.err;
    EXPECT_TRUE(o.out.empty()) << o.out;
    EXPECT_TRUE(Snapshot(dir_ / "d") == good) << "files changed or a temporary left";
  }
  // Into a new folder: not even the folder is left.
  EXPECT_EQ(Run({"demo", "--out", "new"}, 0, "KPACCEL_FAIL_OUTPUT=write:2 ").status, 1);
  EXPECT_FALSE(fs::exists(dir_ / "new"));
}

// Two runs writing one output at once, 20 times: each exits 0 and the file is always the whole
// output of one of them (their temporaries are distinct), with no temporary left.
TEST_F(Cli, TwoDetectsRacingOnOneOutput) {
  cv::Mat small;
  cv::resize(cv::imread(Graf1(), cv::IMREAD_GRAYSCALE), small, cv::Size(320, 256));
  ASSERT_TRUE(cv::imwrite((dir_ / "small.png").string(), small));
  ASSERT_EQ(Run({"detect", "small.png", "--features", "100", "--out", "a.yml"}).status, 0);
  ASSERT_EQ(Run({"detect", "small.png", "--features", "200", "--out", "b.yml"}).status, 0);
  const std::string a = Slurp(dir_ / "a.yml"), b = Slurp(dir_ / "b.yml");
  ASSERT_NE(a, b);
  fs::remove(dir_ / "a.yml");
  fs::remove(dir_ / "b.yml");
  const std::string k = Quote(KPACCEL_BINARY) + " detect small.png --out o.yml";
  const std::string cmd = "cd " + Quote(dir_.string()) + " && (" + k +
                          " --features 100 >/dev/null; echo $? >s1) & (cd " + Quote(dir_.string()) +
                          " && " + k + " --features 200 >/dev/null; echo $? >s2) & wait";
  for (int round = 0; round < 20; ++round) {
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    EXPECT_EQ(Slurp(dir_ / "s1"), "0\n") << round;
    EXPECT_EQ(Slurp(dir_ / "s2"), "0\n") << round;
    fs::remove(dir_ / "s1");
    fs::remove(dir_ / "s2");
    const std::string o = Slurp(dir_ / "o.yml");
    EXPECT_TRUE(o == a || o == b) << "round " << round << ": o.yml is neither run's output";
    EXPECT_EQ(Files(), (std::vector<std::string>{"o.yml", "small.png"})) << round;
  }
}

TEST_F(Cli, DemoWritesIntoItsFolder) {
  // `kpaccel demo` is the depth pipeline on the built-in synthetic scene (sw/cli/cmd_demo.cc);
  // its accuracy is tested in testbench/depth.
  const Outcome o = Run({"demo"});
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("status ok"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("depth error against ground truth"), std::string::npos) << o.out;
  for (const char* f :
       {"frame1.png", "frame2.png", "points.csv", "points.ply", "depth.png", "summary.json"})
    EXPECT_TRUE(fs::exists(dir_ / "kpaccel-demo" / f)) << f;
  EXPECT_EQ(Run({"demo", "--out", "elsewhere"}).status, 0);
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "points.csv"));
  const Outcome bad = Run({"demo", "--backend", "nonesuch", "--out", "x"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("unknown backend 'nonesuch'"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "x"));
}

// demo takes detect's --levels, --backend and --device (its feature count is fixed): the same
// help lines, the same range checks with nothing written, and the mmio backend on the C-sim
// register model (model:DIR) writing the golden backend's frames and points.
TEST_F(Cli, DemoTakesTheDetectionOptionsOfDetect) {
  const Outcome detect = Run({"detect", "--help"});
  const Outcome demo = Run({"demo", "--help"});
  ASSERT_EQ(demo.status, 0);
  for (const std::string flag : {"--levels", "--backend", "--device"}) {
    EXPECT_FALSE(FlagHelp(detect.out, flag).empty()) << flag << "\n" << detect.out;
    EXPECT_EQ(FlagHelp(demo.out, flag), FlagHelp(detect.out, flag)) << flag << "\n" << demo.out;
  }
  EXPECT_TRUE(FlagHelp(demo.out, "--features").empty()) << "demo detects 2000 keypoints";
  EXPECT_NE(demo.out.find("2000 keypoints"), std::string::npos) << demo.out;
  ExpectRejected({"demo", "--levels", "0", "--out", "d"}, 2,
                 "kpaccel demo: levels must be 1..8, got 0\n");
  ExpectRejected({"demo", "--levels", "99", "--out", "d"}, 2,
                 "kpaccel demo: levels must be 1..8, got 99\n");
  ExpectRejected({"demo", "--device", "model:dev", "--out", "d"}, 2,
                 "kpaccel demo: --device applies to a backend with a device (mmio), not to golden");

  fs::create_directory(dir_ / "dev");
  ASSERT_EQ(Run({"demo", "--levels", "6", "--out", "g"}).status, 0);
  const Outcome m = Run({"demo", "--levels", "6", "--backend", "mmio", "--device",
                         "model:" + (dir_ / "dev").string(), "--out", "m"});
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_NE(m.out.find("(backend mmio)"), std::string::npos) << m.out;
  for (const char* f : {"frame1.png", "frame2.png", "points.csv", "points.ply", "depth.png"}) {
    const std::string golden = Slurp(dir_ / "g" / f);
    EXPECT_GT(golden.size(), 1000u) << f;
    EXPECT_TRUE(Slurp(dir_ / "m" / f) == golden) << f << " differs from the golden backend's";
  }
  // --levels reaches the detector: the default 8 levels give other points.
  ASSERT_EQ(Run({"demo", "--out", "d8"}).status, 0);
  EXPECT_FALSE(Slurp(dir_ / "d8" / "points.csv") == Slurp(dir_ / "g" / "points.csv"));
}

// What a device cannot do is refused by every command that detects as detect refuses it: the
// device's own line under the command's name, exit 1, nothing on stdout and nothing written
// (no output file, no output folder). The devices: the rtl build of 4 levels (kpaccel_l4
// --backend rtl), asked for 5 levels (and for the default 8); the mmio backend on a register
// model with 1 MiB of device memory (model:DIR:BYTES), too little for a 640x480 frame.
TEST_F(Cli, EveryCommandRefusesWhatTheDeviceCannotDo) {
  // Inputs: a short synthetic sequence, its map (golden backend), a video of two of its frames.
  ASSERT_EQ(Run({"scene", "render", "--out", "seq", "--frames", "6", "--keyframes", "2"}).status,
            0);
  const std::string f0 = "seq/frames/frame_000000.png", f5 = "seq/frames/frame_000005.png";
  std::string baseline = Slurp(dir_ / "seq" / "baseline.txt");
  baseline.erase(baseline.find_last_not_of("\n") + 1);
  const Outcome map = Run({"map", "build", f0, f5, "--calib", "seq/camera.yml", "--baseline",
                           baseline, "--out", "seq/map.yml"});
  ASSERT_EQ(map.status, 0) << map.err;
  {
    cv::VideoWriter w((dir_ / "v.avi").string(), cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 10,
                      cv::Size(640, 480), false);
    ASSERT_TRUE(w.isOpened());
    for (const std::string& f : {f0, f5})
      w.write(cv::imread((dir_ / f).string(), cv::IMREAD_GRAYSCALE));
  }
  fs::create_directory(dir_ / "dev");
  const std::vector<std::string> inputs = Files();  // dev, seq, v.avi

  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"detect", {"detect", f0, "--out", "o.yml"}},
      {"depth", {"depth", f0, f5, "--calib", "seq/camera.yml", "--baseline", "0.1", "--out", "o"}},
      {"depth",
       {"depth", "--video", "v.avi", "--calib", "seq/camera.yml", "--baseline", "0.1", "--out",
        "o"}},
      {"map",
       {"map", "build", f0, f5, "--calib", "seq/camera.yml", "--baseline", "0.1", "--out",
        "o.yml"}},
      {"localize",
       {"localize", "--map", "seq/map.yml", "--calib", "seq/camera.yml", f0, f5, "--out", "o.csv",
        "--overlay", "o"}},
      {"demo", {"demo", "--out", "o"}},
  };
  const std::vector<std::pair<const char*, std::vector<std::string>>> devices = {
      {KPACCEL_L4_BINARY, {"--backend", "rtl", "--levels", "5"}},
      {KPACCEL_BINARY,
       {"--backend", "mmio", "--device", "model:" + (dir_ / "dev").string() + ":1048576"}},
  };
  for (const auto& [binary, options] : devices) {
    binary_ = binary;
    std::string line;  // detect's, after "kpaccel detect: "
    for (const auto& [name, command] : commands) {
      std::vector<std::string> args = command;
      args.insert(args.end(), options.begin(), options.end());
      if (line.empty()) {
        const Outcome d = Run(args);
        ASSERT_EQ(d.status, 1) << d.err;
        ASSERT_EQ(d.err.rfind("kpaccel detect: ", 0), 0u) << d.err;
        line = d.err.substr(16);
        EXPECT_TRUE(line.find("on this device") != std::string::npos ||
                    line.find("device memory too small") != std::string::npos)
            << line;
      }
      ExpectRejected(args, 1, "kpaccel " + name + ": " + line, inputs);
    }
  }
  // The default 8 levels, on the build of 4.
  binary_ = KPACCEL_L4_BINARY;
  ExpectRejected({"depth", f0, f5, "--calib", "seq/camera.yml", "--baseline", "0.1", "--out", "o",
                  "--backend", "rtl"},
                 1, "kpaccel depth: levels must be 1..4 on this device, got 8\n", inputs);
}

// Inputs checked before use: a named pipe is refused at once (the run is under a timeout, so a
// regression fails instead of hanging), a header over the size limit before decoding, a PNG
// or JPEG cut short or with a flipped byte.
TEST_F(Cli, DetectRefusesPipesAndBrokenImages) {
  ASSERT_EQ(::mkfifo((dir_ / "pipe.png").c_str(), 0600), 0);
  ExpectRejected({"detect", "pipe.png", "--out", "o.yml"}, 1,
                 "pipe.png: is a named pipe (FIFO), expected an image file", {"pipe.png"}, 20);
  fs::remove(dir_ / "pipe.png");
  ExpectRejected({"detect", "/dev/zero", "--out", "o.yml"}, 1,
                 "/dev/zero: is a character device, expected an image file", {}, 20);

  const std::string box = std::string(KPA_SAMPLE_DATA) + "/box.png";
  const std::string png = Slurp(box);
  std::ofstream(dir_ / "half.png", std::ios::binary) << png.substr(0, png.size() / 2);
  ExpectRejected({"detect", "half.png", "--out", "o.yml"}, 1, "half.png: truncated PNG: chunk IDAT",
                 {"half.png"});
  fs::remove(dir_ / "half.png");
  std::string flipped = png;
  flipped[png.size() / 2] = char(flipped[png.size() / 2] ^ 0x10);
  std::ofstream(dir_ / "flipped.png", std::ios::binary) << flipped;
  ExpectRejected({"detect", "flipped.png", "--out", "o.yml"}, 1, "fails its CRC-32",
                 {"flipped.png"});
  fs::remove(dir_ / "flipped.png");
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::imread(box), jpeg));
  std::ofstream(dir_ / "half.jpg", std::ios::binary)
      .write(reinterpret_cast<const char*>(jpeg.data()), std::streamsize(jpeg.size() / 2));
  ExpectRejected({"detect", "half.jpg", "--out", "o.yml"}, 1,
                 "half.jpg: truncated JPEG: the file ends inside the data of scan 1", {"half.jpg"});
  fs::remove(dir_ / "half.jpg");

  // A PNG header claiming 20000x20000 over a few bytes of data: refused from the header.
  std::string huge = "\x89PNG\r\n\x1a\n";
  const auto chunk = [&](const std::string& type, const std::string& data) {
    const auto be32 = [](uint32_t v) {
      return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    const std::string body = type + data;
    huge += be32(uint32_t(data.size())) + body +
            be32(io::Crc32(reinterpret_cast<const unsigned char*>(body.data()), body.size()));
  };
  chunk("IHDR", std::string("\0\0\x4e\x20\0\0\x4e\x20\x08\x02\0\0\0", 13));
  chunk("IDAT", std::string(32, 'x'));
  chunk("IEND", "");
  std::ofstream(dir_ / "huge.png", std::ios::binary) << huge;
  ExpectRejected({"detect", "huge.png", "--out", "o.yml"}, 1,
                 "huge.png: PNG of 20000x20000 pixels, larger than the largest image read here, "
                 "1920x1080 (not decoded)",
                 {"huge.png"});
}

// kpaccel calibrate: the board is bounded, a view given twice is refused, and the sample's
// bent-board view (left02.jpg) is reported as an outlier and dropped.
TEST_F(Cli, CalibrateChecksItsViews) {
  std::vector<std::string> views;
  for (int i : {1, 2, 3, 4, 5, 6, 7, 8, 9, 11, 12, 13, 14}) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "/left%02d.jpg", i);
    views.push_back(std::string(KPA_SAMPLE_DATA) + buf);
  }
  const auto with = [&](std::vector<std::string> images, const std::vector<std::string>& flags) {
    images.insert(images.begin(), "calibrate");
    images.insert(images.end(), flags.begin(), flags.end());
    return images;
  };
  ExpectRejected(with(views, {"--board", "200x6", "--out", "c.yml"}), 2,
                 "board must have 2x2 to 159x159 inner corners (columns x rows), got 200x6");
  ExpectRejected(with(views, {"--board", "9x1", "--out", "c.yml"}), 2,
                 "board must have 2x2 to 159x159 inner corners (columns x rows), got 9x1");
  ExpectRejected(with(views, {"--board", "99999999999x6", "--out", "c.yml"}), 2,
                 "--board must be COLUMNSxROWS of inner corners, e.g. 9x6, got '99999999999x6'");
  ExpectRejected(with(views, {"--square", "inf", "--out", "c.yml"}), 2, "--square");
  std::vector<std::string> twice = views;
  twice.push_back(views[3]);
  ExpectRejected(with(twice, {"--out", "c.yml"}), 1,
                 views[3] + " is the same file as " + views[3] + "; give each view once");
  fs::copy_file(views[3], dir_ / "copy.jpg");
  std::vector<std::string> copied = views;
  copied.push_back("copy.jpg");
  ExpectRejected(with(copied, {"--out", "c.yml"}), 1,
                 "copy.jpg has the same pixels as " + views[3] + "; give each view once",
                 {"copy.jpg"});
  fs::remove(dir_ / "copy.jpg");

  // A view of another size (left03 scaled to 800x600, its board still found) is listed and
  // skipped: the camera is the size most boards are found in.
  cv::Mat big;
  cv::resize(cv::imread(views[2]), big, cv::Size(800, 600), 0, 0, cv::INTER_AREA);
  ASSERT_TRUE(cv::imwrite((dir_ / "big.png").string(), big));
  std::vector<std::string> sizes = views;
  sizes.insert(sizes.begin(), "big.png");
  const Outcome s = Run(with(sizes, {"--out", "s.yml"}));
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.out.find("skipped big.png (800x600, the calibration is of the 13 views of 640x480)"),
            std::string::npos)
      << s.out;
  EXPECT_NE(s.out.find("12 views, 640x480"), std::string::npos) << s.out;
  fs::remove(dir_ / "big.png");

  const Outcome o = Run(with(views, {"--out", "c.yml"}));
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_TRUE(o.err.empty()) << o.err;
  EXPECT_NE(o.out.find("outlier " + views[1] + ": RMS reprojection error "), std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("over 3x the median"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("dropped, calibrated again without it"), std::string::npos) << o.out;
  EXPECT_EQ(o.out.find("outlier " + views[0]), std::string::npos) << "one outlier only: " << o.out;
  EXPECT_NE(o.out.find("12 views, 640x480"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("wrote c.yml"), std::string::npos) << o.out;
  EXPECT_TRUE(fs::exists(dir_ / "c.yml"));

  const Outcome help = Run({"calibrate", "--help"});
  EXPECT_EQ(help.status, 0);
  for (const char* says : {"named pipe", "truncated or corrupt", "larger than 1920x1080",
                           "The same view given twice", "2..159 a side", "dropped"})
    EXPECT_NE(help.out.find(says), std::string::npos) << says << "\n" << help.out;
}

}  // namespace
}  // namespace kpa
