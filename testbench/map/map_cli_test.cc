// kpaccel map build, map filter and localize end to end on frames of the synthetic sequence
// written as PNG (and as a video), their errors for bad inputs, and a full disk under each of
// them. One CTest test: the frames are rendered once.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "sw/map/map.h"
#include "testbench/map/sequence.h"

namespace kpa::testbench {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

constexpr int kStep = 10;  // localize every 10th frame of the 300

struct Files {
  fs::path dir;
  Sequence seq;
  std::vector<int> keyframes;
  double baseline = 0;
};
Files* files = nullptr;

class MapCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (files) return;
    files = new Files;
    files->dir = fs::temp_directory_path() / ("kpa_map_cli_" + std::to_string(::getpid()));
    fs::remove_all(files->dir);
    fs::create_directories(files->dir);
    const SequenceOptions o;
    files->seq = MakeSequence(o);
    files->keyframes = KeyframeIndices(o.frames, 12);
    files->baseline =
        PoseInMap(files->seq, files->keyframes[1], files->keyframes[0]).Center().norm();
    std::vector<int> wanted = files->keyframes;
    for (int i = 0; i < o.frames; i += kStep) wanted.push_back(i);
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
    for (int i : wanted) {
      char name[32];
      std::snprintf(name, sizeof name, "f%03d.png", i);
      cv::imwrite((files->dir / name).string(), RenderFrame(files->seq, i, o));
    }
    cv::FileStorage fs((files->dir / "camera.yml").string(), cv::FileStorage::WRITE);
    fs << "image_width" << o.width << "image_height" << o.height << "camera_matrix"
       << cv::Mat(files->seq.camera.K) << "distortion_coefficients" << cv::Mat::zeros(5, 1, CV_64F);
    fs.release();
    cv::FileStorage big((files->dir / "camera_1280.yml").string(), cv::FileStorage::WRITE);
    big << "image_width" << 1280 << "image_height" << 960 << "camera_matrix"
        << cv::Mat(cv::Matx33d(1902, 0, 639.5, 0, 1902, 479.5, 0, 0, 1))
        << "distortion_coefficients" << cv::Mat::zeros(5, 1, CV_64F);
    big.release();
    std::string kf;
    for (int k : files->keyframes) {
      char name[32];
      std::snprintf(name, sizeof name, "f%03d.png ", k);
      kf += name;
    }
    char b[32];
    std::snprintf(b, sizeof b, "%.9f", files->baseline);
    Run("map build " + kf + "--calib camera.yml --baseline " + b + " --out map.yml");
  }

  static void TearDownTestSuite() {
    if (!files) return;
    std::error_code ec;
    fs::remove_all(files->dir, ec);
    delete files;
    files = nullptr;
  }

  // Runs kpaccel with `args` in the folder of the files; returns the exit status.
  // `args` may start with the binary itself, after variables to set for it.
  static int Run(const std::string& args, std::string* out = nullptr, std::string* err = nullptr) {
    const std::string command =
        args.find(KPA_BINARY) != std::string::npos ? args : "'" KPA_BINARY "' " + args;
    const std::string cmd =
        "cd '" + files->dir.string() + "' && " + command + " > out.txt 2> err.txt";
    const int rc = std::system(cmd.c_str());
    if (out) *out = Slurp(files->dir / "out.txt");
    if (err) *err = Slurp(files->dir / "err.txt");
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }

  static std::string Frames() {
    std::string s;
    for (int i = 0; i < 300; i += kStep) {
      char name[32];
      std::snprintf(name, sizeof name, "f%03d.png ", i);
      s += name;
    }
    return s;
  }

  // Median camera-centre error (metres) and the valid count of a trajectory of Frames().
  static void Score(const fs::path& csv, double* median, int* valid, int* rows) {
    const auto table = ReadCsv(csv);
    ASSERT_GE(table.size(), 2u);
    EXPECT_EQ(table[0][0], "frame");
    EXPECT_EQ(table[0][16], "cx");
    std::vector<double> e;
    *valid = 0;
    *rows = int(table.size()) - 1;
    for (size_t r = 1; r < table.size(); ++r) {
      if (table[r][2] != "1") continue;
      ++*valid;
      const int frame = std::stoi(table[r][0]) * kStep;
      const Eigen::Vector3d c(std::stod(table[r][16]), std::stod(table[r][17]),
                              std::stod(table[r][18]));
      e.push_back((c - PoseInMap(files->seq, frame, files->keyframes[0]).Center()).norm());
    }
    std::sort(e.begin(), e.end());
    *median = e.empty() ? 1e9 : e[e.size() / 2];
  }
};

TEST_F(MapCli, BuildFilterLocalizeWithOverlay) {
  ASSERT_TRUE(fs::exists(files->dir / "map.yml")) << Slurp(files->dir / "err.txt");
  std::string out, err;
  ASSERT_EQ(Run("map filter map.yml --out filtered.yml", &out, &err), 0) << err;
  std::printf("%s", out.c_str());
  EXPECT_NE(out.find("points before"), std::string::npos);
  const map::Map m = map::ReadMap((files->dir / "filtered.yml").string());
  EXPECT_GT(m.size(), 1000);
  ASSERT_EQ(Run("localize --map filtered.yml --calib camera.yml " + Frames() +
                    "--out traj.csv --overlay overlay",
                &out, &err),
            0)
      << err;
  std::printf("%s", out.c_str());
  double median;
  int valid, rows;
  Score(files->dir / "traj.csv", &median, &valid, &rows);
  std::printf("  CLI trajectory: %d/%d valid, median camera-centre error %.2f mm\n", valid, rows,
              median * 1e3);
  EXPECT_EQ(rows, 30);
  EXPECT_GE(valid, 29);
  EXPECT_LE(median, 0.01);
  // The overlay: one PNG a frame, with the cube's yellow edges drawn on the grey frame.
  const cv::Mat img = cv::imread((files->dir / "overlay" / "frame_000015.png").string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.size(), cv::Size(640, 480));
  int yellow = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      yellow += p[0] < 80 && p[1] > 200 && p[2] > 200;
    }
  EXPECT_GT(yellow, 200);
  EXPECT_TRUE(fs::exists(files->dir / "overlay" / "frame_000029.png"));
}

TEST_F(MapCli, VideoInputAndVideoOverlay) {
  cv::VideoWriter w((files->dir / "seq.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                    10, cv::Size(640, 480), false);
  ASSERT_TRUE(w.isOpened());
  for (int i = 0; i < 300; i += kStep) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", i);
    w.write(cv::imread((files->dir / name).string(), cv::IMREAD_GRAYSCALE));
  }
  w.release();
  std::string out, err;
  ASSERT_EQ(Run("localize --map map.yml --calib camera.yml seq.avi --out video.csv --overlay "
                "overlay.avi --anchor 0,-0.2,3 --size 0.25",
                &out, &err),
            0)
      << err;
  double median;
  int valid, rows;
  Score(files->dir / "video.csv", &median, &valid, &rows);
  std::printf("  video (MJPG) trajectory: %d/%d valid, median error %.2f mm\n", valid, rows,
              median * 1e3);
  EXPECT_EQ(rows, 30);
  EXPECT_GE(valid, 27);
  EXPECT_LE(median, 0.02);  // JPEG compression moves keypoints
  cv::VideoCapture r((files->dir / "overlay.avi").string());
  ASSERT_TRUE(r.isOpened());
  EXPECT_EQ(int(r.get(cv::CAP_PROP_FRAME_COUNT)), 30);
}

// Every file of `dir` (dot files too) with its bytes.
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().filename()] = Slurp(e.path());
  return files;
}

// A full disk or a failing one (KPACCEL_FAIL_OUTPUT: the writer's n-th write, fsync or rename
// fails) under map build, map filter and localize: exit 1, one line naming the file, the earlier
// map, trajectory and overlay byte-identical, no temporary left.
TEST_F(MapCli, FullDiskLeavesMapsAndTrajectoriesAsTheyWere) {
  ASSERT_TRUE(fs::exists(files->dir / "map.yml"));
  std::string out, err;
  ASSERT_EQ(Run("map filter map.yml --out kept.yml", &out, &err), 0) << err;
  const auto before = Snapshot(files->dir);
  ASSERT_EQ(Run("KPACCEL_FAIL_OUTPUT=write:1 '" KPA_BINARY "' map filter map.yml --out kept.yml",
                &out, &err),
            1);
  EXPECT_EQ(err, "kpaccel map: kept.yml: cannot write (No space left on device)\n");
  std::string kf;
  for (int k : files->keyframes) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png ", k);
    kf += name;
  }
  EXPECT_EQ(Run("KPACCEL_FAIL_OUTPUT=fsync:1 '" KPA_BINARY "' map build " + kf +
                    "--calib camera.yml --baseline 0.5 --out map.yml",
                &out, &err),
            1);
  EXPECT_NE(err.find("map.yml: cannot write (Input/output error)"), std::string::npos) << err;
  // Localize: the CSV and the overlay frames are one set.
  const std::string localize =
      "localize --map map.yml --calib camera.yml f000.png f010.png f020.png --out full.csv "
      "--overlay full_ov";
  ASSERT_EQ(Run(localize, &out, &err), 0) << err;
  const auto csv = Snapshot(files->dir), overlay = Snapshot(files->dir / "full_ov");
  ASSERT_EQ(overlay.size(), 3u);
  for (const std::string fault : {"write:1", "write:3", "write:6", "fsync:4", "rename:2"}) {
    SCOPED_TRACE(fault);
    EXPECT_EQ(Run("KPACCEL_FAIL_OUTPUT=" + fault + " '" KPA_BINARY "' " + localize + " --size 0.3",
                  &out, &err),
              1);
    EXPECT_NE(err.find(": cannot write ("), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(Snapshot(files->dir / "full_ov") == overlay) << "an overlay frame changed";
    auto now = Snapshot(files->dir);
    for (const char* capture : {"out.txt", "err.txt"}) now.erase(capture);
    auto want = csv;
    for (const char* capture : {"out.txt", "err.txt"}) want.erase(capture);
    EXPECT_TRUE(now == want) << "a file changed or a temporary is left";
  }
  auto now = Snapshot(files->dir);
  for (const auto& [name, bytes] : before) {
    if (name == "out.txt" || name == "err.txt" || name == "full.csv") continue;
    EXPECT_TRUE(now.count(name) && now[name] == bytes) << name << " changed";
  }
  std::error_code ec;
  for (const char* name : {"kept.yml", "full.csv", "full_ov"})
    fs::remove_all(files->dir / name, ec);
}

// Starts kpaccel with `args` in the folder of the files, output to /dev/null.
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (::chdir(files->dir.c_str()) != 0) ::_exit(127);
  std::freopen("/dev/null", "w", stdout);
  std::freopen("/dev/null", "w", stderr);
  std::vector<char*> argv{const_cast<char*>(KPA_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(KPA_BINARY, argv.data());
  ::_exit(127);
}

// Names of the dot files (the writer's temporaries) in `dir`.
std::vector<std::string> Temporaries(const fs::path& dir) {
  std::vector<std::string> t;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string()[0] == '.') t.push_back(e.path().filename().string());
  return t;
}

// SIGINT at several moments of map build: either the build finished first (its map reads
// back) or it was interrupted, and then the earlier map is byte-identical and no temporary is
// left.
TEST_F(MapCli, InterruptedBuildLeavesTheMapAsItWas) {
  const std::string before = Slurp(files->dir / "map.yml");
  ASSERT_FALSE(before.empty());
  std::vector<std::string> args{"map", "build"};
  for (int k : files->keyframes) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", k);
    args.push_back(name);
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.9f", files->baseline / 2);  // another map than map.yml
  args.insert(args.end(), {"--calib", "camera.yml", "--baseline", b, "--out", "map.yml"});
  int interrupted = 0;
  for (const int delay_ms : {100, 250, 400, 550, 700, 850}) {
    SCOPED_TRACE(delay_ms);
    const pid_t pid = Spawn(args);
    ASSERT_GT(pid, 0);
    ::usleep(useconds_t(delay_ms) * 1000);
    ::kill(pid, SIGINT);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(Temporaries(files->dir).empty());
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      EXPECT_GT(map::ReadMap((files->dir / "map.yml").string()).size(), 1000);
      std::ofstream(files->dir / "map.yml", std::ios::binary) << before;  // as the others expect
      continue;
    }
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
    EXPECT_EQ(WTERMSIG(status), SIGINT);
    EXPECT_TRUE(Slurp(files->dir / "map.yml") == before) << "the map changed";
    ++interrupted;
  }
  std::printf("  %d of 6 builds interrupted, the others finished first\n", interrupted);
  EXPECT_GE(interrupted, 1);
}

// SIGINT during localize: the trajectory keeps its complete rows, the overlay the frames
// written, and no temporary is left.
TEST_F(MapCli, InterruptedLocalizeKeepsTheCompleteRows) {
  std::vector<std::string> args{"localize", "--map", "map.yml", "--calib", "camera.yml"};
  for (int i = 0; i < 300; i += kStep) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", i);
    args.push_back(name);
  }
  for (const char* a : {"--out", "sig.csv", "--overlay", "sig_ov"}) args.push_back(a);
  std::error_code ec;
  fs::remove_all(files->dir / "sig_ov", ec);
  const pid_t pid = Spawn(args);
  ASSERT_GT(pid, 0);
  // Wait for the trajectory's temporary with two complete rows.
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    for (const std::string& t : Temporaries(files->dir))
      if (t.find("sig.csv") != std::string::npos) {
        const std::string text = Slurp(files->dir / t);
        started = std::count(text.begin(), text.end(), '\n') >= 3;
      }
    if (!started) ::usleep(50000);
  }
  ASSERT_TRUE(started) << "no rows within 60 s";
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGINT);
  EXPECT_TRUE(Temporaries(files->dir).empty());
  EXPECT_TRUE(Temporaries(files->dir / "sig_ov").empty());
  const std::string csv = Slurp(files->dir / "sig.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const auto table = ReadCsv(files->dir / "sig.csv");
  ASSERT_GE(table.size(), 3u);
  EXPECT_LT(table.size(), 31u) << "the run was meant to be interrupted";
  for (size_t r = 0; r < table.size(); ++r) {
    EXPECT_EQ(table[r].size(), table[0].size()) << "row " << r;
    if (r > 0) {
      EXPECT_EQ(table[r][0], std::to_string(r - 1));
    }
  }
  // Every overlay frame kept is a whole PNG; the frames of the rows are there.
  int frames = 0;
  for (const auto& e : fs::directory_iterator(files->dir / "sig_ov")) {
    EXPECT_FALSE(cv::imread(e.path().string()).empty()) << e.path();
    ++frames;
  }
  EXPECT_GE(frames, int(table.size()) - 1);
  EXPECT_LE(frames, int(table.size()));
  fs::remove_all(files->dir / "sig_ov", ec);
  fs::remove(files->dir / "sig.csv", ec);
}

TEST_F(MapCli, BadInputsGiveClearErrors) {
  std::string out, err;
  const std::string frames = "f000.png f010.png ";
  // A corrupt map: one digit of a point changed.
  std::string text = Slurp(files->dir / "map.yml");
  const size_t at = text.find("data: [", text.find("points:"));
  ASSERT_NE(at, std::string::npos);
  size_t d = at + 8;
  while (!std::isdigit(static_cast<unsigned char>(text[d]))) ++d;
  d += 2;
  text[d] = text[d] == '3' ? '4' : '3';
  std::ofstream(files->dir / "corrupt.yml") << text;
  EXPECT_EQ(
      Run("localize --map corrupt.yml --calib camera.yml " + frames + "--out t.csv", &out, &err),
      1);
  EXPECT_NE(err.find("checksum mismatch"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(files->dir / "t.csv"));
  // A truncated map.
  std::ofstream(files->dir / "truncated.yml") << text.substr(0, text.size() / 2);
  EXPECT_EQ(
      Run("localize --map truncated.yml --calib camera.yml " + frames + "--out t.csv", &out, &err),
      1);
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
  // An empty file.
  std::ofstream(files->dir / "empty.yml").flush();
  EXPECT_EQ(
      Run("localize --map empty.yml --calib camera.yml " + frames + "--out t.csv", &out, &err), 1);
  EXPECT_NE(err.find("empty.yml"), std::string::npos) << err;
  {
    // A well-formed map with no points.
    std::string t = Slurp(files->dir / "map.yml");
    const size_t p = t.find("points:");
    std::ofstream(files->dir / "nopoints.yml")
        << t.substr(0, p) << "points: !!opencv-matrix\n   rows: 0\n   cols: 3\n   dt: d\n   "
        << "data: []\n";
  }
  EXPECT_EQ(
      Run("localize --map nopoints.yml --calib camera.yml " + frames + "--out t.csv", &out, &err),
      1);
  EXPECT_NE(err.find("no points"), std::string::npos) << err;
  // Map and calibration of different image sizes.
  EXPECT_EQ(
      Run("localize --map map.yml --calib camera_1280.yml " + frames + "--out t.csv", &out, &err),
      1);
  EXPECT_NE(err.find("1280x960"), std::string::npos) << err;
  EXPECT_NE(err.find("640x480"), std::string::npos) << err;
  // Unreadable frames: not an image, and missing.
  std::ofstream(files->dir / "bad.png") << "not a png";
  EXPECT_EQ(
      Run("localize --map map.yml --calib camera.yml f000.png bad.png --out t.csv", &out, &err), 1);
  EXPECT_NE(err.find("bad.png"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(files->dir / "t.csv"));
  EXPECT_EQ(Run("localize --map map.yml --calib camera.yml missing.png --out t.csv", &out, &err),
            1);
  EXPECT_NE(err.find("missing.png"), std::string::npos) << err;
  EXPECT_EQ(
      Run("map build f000.png bad.png --calib camera.yml --baseline 0.2 --out m.yml", &out, &err),
      1);
  EXPECT_NE(err.find("bad.png"), std::string::npos) << err;
  // A frame of an unrelated scene is a row with valid 0, not a pose.
  cv::imwrite((files->dir / "other.png").string(), RenderUnrelatedFrame());
  ASSERT_EQ(
      Run("localize --map map.yml --calib camera.yml other.png f000.png --out u.csv", &out, &err),
      0)
      << err;
  const auto rows = ReadCsv(files->dir / "u.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1][2], "0");
  EXPECT_EQ(rows[2][2], "1");
  // Wrong command lines.
  EXPECT_EQ(
      Run("map build f000.png f010.png --calib camera.yml --baseline 0 --out m.yml", &out, &err),
      2);
  EXPECT_NE(err.find("--baseline"), std::string::npos) << err;
  EXPECT_EQ(
      Run("localize --map map.yml --calib camera.yml f000.png --out t.csv --mode x", &out, &err),
      2);
  EXPECT_EQ(Run("localize --map map.yml --calib camera.yml f000.png --out t.csv --overlay o "
                "--anchor 1,2",
                &out, &err),
            2);
  EXPECT_NE(err.find("--anchor must be x,y,z"), std::string::npos) << err;
  EXPECT_EQ(Run("map frobnicate", &out, &err), 2);
  EXPECT_NE(err.find("build, filter"), std::string::npos) << err;
  // A named pipe given as the video: refused at once, not opened.
  ASSERT_EQ(::mkfifo((files->dir / "pipe.avi").c_str(), 0600), 0);
  EXPECT_EQ(Run("timeout 20 '" KPA_BINARY "' localize --map map.yml --calib camera.yml pipe.avi "
                "--out t.csv",
                &out, &err),
            1);
  EXPECT_NE(err.find("pipe.avi: is a named pipe (FIFO), expected a video file"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(files->dir / "t.csv"));
  fs::remove(files->dir / "pipe.avi");
}

}  // namespace
}  // namespace kpa::testbench
