// kpaccel map build, map filter, map export and localize (CSV, TUM and KITTI trajectories) end
// to end on frames of the synthetic sequence written as PNG (and as a video), their errors for
// bad inputs, a full disk under each of them, and detect's detection options on map build and
// localize (the mmio backend on the register model among them). One CTest test: the frames are
// rendered once.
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
#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "sw/map/map.h"
#include "testbench/cli/flag_help.h"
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

// The fields of a line split at single spaces (two spaces in a row give an empty field).
std::vector<std::string> SplitSpaces(const std::string& line) {
  std::vector<std::string> f;
  size_t from = 0;
  while (true) {
    const size_t at = line.find(' ', from);
    f.push_back(line.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return f;
    from = at + 1;
  }
}

std::vector<std::string> Lines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream f(p);
  std::string line;
  while (std::getline(f, line)) lines.push_back(line);
  return lines;
}

// An ASCII PLY as the test reads it back: the header's comments, its elements in order with
// their counts and property lines ("double x"), and the rows of every element.
struct Ply {
  std::vector<std::string> comments;
  std::vector<std::string> elements;
  std::map<std::string, int> count;
  std::map<std::string, std::vector<std::string>> properties;
  std::map<std::string, std::vector<std::vector<std::string>>> rows;
};

Ply ReadPly(const fs::path& p) {
  Ply ply;
  const std::vector<std::string> lines = Lines(p);
  EXPECT_GE(lines.size(), 3u);
  if (lines.size() < 3) return ply;
  EXPECT_EQ(lines[0], "ply");
  EXPECT_EQ(lines[1], "format ascii 1.0");
  size_t i = 2;
  for (; i < lines.size() && lines[i] != "end_header"; ++i) {
    const std::vector<std::string> f = SplitSpaces(lines[i]);
    if (f[0] == "comment") {
      ply.comments.push_back(lines[i].substr(8));
    } else if (f[0] == "element") {
      EXPECT_EQ(f.size(), 3u) << lines[i];
      ply.elements.push_back(f[1]);
      ply.count[f[1]] = std::stoi(f[2]);
    } else {
      EXPECT_EQ(f[0], "property") << lines[i];
      EXPECT_FALSE(ply.elements.empty()) << lines[i];
      if (!ply.elements.empty()) ply.properties[ply.elements.back()].push_back(lines[i].substr(9));
    }
  }
  EXPECT_LT(i, lines.size()) << "no end_header";
  ++i;
  for (const std::string& e : ply.elements)
    for (int k = 0; k < ply.count[e] && i < lines.size(); ++k, ++i) {
      ply.rows[e].push_back(SplitSpaces(lines[i]));
      EXPECT_EQ(ply.rows[e].back().size(), ply.properties[e].size()) << lines[i];
    }
  EXPECT_EQ(i, lines.size()) << "lines after the last element";
  return ply;
}

// The documented ramp of map export (kpaccel map export --help), written out again here:
// t = (n - 2) / (max - 2) clamped to 0..1; blue at 0, green at 0.5, red at 1, linear between.
cv::Vec3i RampColour(int n, int max) {
  const double t = max > 2 ? std::min(1.0, std::max(0.0, double(n - 2) / (max - 2))) : 0;
  if (t <= 0.5) {
    const int g = int(std::lround(510 * t));
    return {0, g, 255 - g};
  }
  const int r = int(std::lround(510 * t - 255));
  return {r, 255 - r, 0};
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
  // --frames: the first 12 frames only, the rows of the run above.
  ASSERT_EQ(Run("localize --map map.yml --calib camera.yml seq.avi --out twelve.csv --frames 12",
                &out, &err),
            0)
      << err;
  const std::string all = Slurp(files->dir / "video.csv"), first = Slurp(files->dir / "twelve.csv");
  EXPECT_EQ(std::count(first.begin(), first.end(), '\n'), 13);  // the header and 12 rows
  // The same rows but their last five columns (the four times in milliseconds, the reason).
  auto no_ms = [](const std::string& csv, int rows) {
    std::istringstream in(csv);
    std::string line, outs;
    for (int i = 0; i <= rows && std::getline(in, line); ++i) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string c;
      while (std::getline(ss, c, ',')) cells.push_back(c);
      for (size_t k = 0; k + 5 < cells.size(); ++k) outs += cells[k] + ",";
      outs += "\n";
    }
    return outs;
  };
  EXPECT_EQ(no_ms(first, 12), no_ms(all, 12));
  // A camera that is not there: an input error naming the device; INPUT and --camera: usage.
  EXPECT_EQ(Run("localize --map map.yml --calib camera.yml --camera 63 --out cam.csv", &out, &err),
            1);
  EXPECT_NE(err.find("camera 63 (/dev/video63): no such device"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(files->dir / "cam.csv"));
  EXPECT_EQ(Run("localize --map map.yml --calib camera.yml seq.avi --camera 0 --out x.csv"), 2);
  EXPECT_EQ(Run("localize --map map.yml --calib camera.yml --out x.csv"), 2);
  EXPECT_EQ(Run("localize --map map.yml --calib camera.yml seq.avi --frames 0 --out x.csv"), 2);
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

// Starts kpaccel with `args`, waits until a temporary whose name holds `name` has `lines`
// complete lines, sends SIGINT and expects the process to die of it.
void InterruptWhenTemporaryHas(const std::vector<std::string>& args, const std::string& name,
                               int lines) {
  const pid_t pid = Spawn(args);
  ASSERT_GT(pid, 0);
  bool started = false;
  for (int i = 0; i < 1200 && !started; ++i) {
    for (const std::string& t : Temporaries(files->dir))
      if (t.find(name) != std::string::npos) {
        const std::string text = Slurp(files->dir / t);
        started = std::count(text.begin(), text.end(), '\n') >= lines;
      }
    if (!started) ::usleep(50000);
  }
  ASSERT_TRUE(started) << "no " << lines << " lines in " << name << " within 60 s";
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGINT);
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

// SIGINT during localize --format kitti: the poses and their frame list keep the same complete
// lines, and no temporary is left.
TEST_F(MapCli, InterruptedKittiKeepsPosesAndFramesTogether) {
  std::vector<std::string> args{"localize", "--map", "map.yml", "--calib",  "camera.yml",
                                "--format", "kitti", "--out",   "sig.kitti"};
  for (int i = 0; i < 300; i += kStep) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png", i);
    args.push_back(name);
  }
  ASSERT_NO_FATAL_FAILURE(InterruptWhenTemporaryHas(args, "sig.kitti.frames", 2));
  EXPECT_TRUE(Temporaries(files->dir).empty());
  const std::vector<std::string> poses = Lines(files->dir / "sig.kitti");
  const std::vector<std::string> frames = Lines(files->dir / "sig.kitti.frames");
  EXPECT_GE(frames.size(), 2u);
  EXPECT_LT(frames.size(), 30u) << "the run was meant to be interrupted";
  EXPECT_EQ(poses.size(), frames.size());
  for (const std::string& p : poses) EXPECT_EQ(SplitSpaces(p).size(), 12u) << p;
  for (size_t j = 1; j < frames.size(); ++j)
    EXPECT_GT(std::stoi(frames[j]), std::stoi(frames[j - 1]));
  const std::string text = Slurp(files->dir / "sig.kitti");
  EXPECT_TRUE(!text.empty() && text.back() == '\n');
  std::error_code ec;
  fs::remove(files->dir / "sig.kitti", ec);
  fs::remove(files->dir / "sig.kitti.frames", ec);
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
  ASSERT_NO_FATAL_FAILURE(InterruptWhenTemporaryHas(args, "sig.csv", 3));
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
  // The overlay frame of a row is written after the row: the last row may lack it.
  const int rows = int(table.size()) - 1;
  EXPECT_GE(frames, rows - 1);
  EXPECT_LE(frames, rows);
  fs::remove_all(files->dir / "sig_ov", ec);
  fs::remove(files->dir / "sig.csv", ec);
}

// kpaccel scene render, then the two commands it writes (run by sh as a user would, kpaccel on
// the PATH): the map is built from its keyframes and every frame localized; the TUM trajectory
// matches the ground truth it wrote, frame by frame, to within 1 cm.
TEST_F(MapCli, SceneRenderThenTheCommandsItGives) {
  std::string out, err;
  ASSERT_EQ(Run("scene render --out seq --frames 40 --keyframes 6", &out, &err), 0) << err;
  EXPECT_NE(out.find("wrote seq: 40 frames, 6 keyframes"), std::string::npos) << out;
  const fs::path seq = files->dir / "seq";
  int frames = 0;
  for (const auto& e : fs::directory_iterator(seq / "frames")) {
    EXPECT_EQ(cv::imread(e.path().string(), cv::IMREAD_GRAYSCALE).size(), cv::Size(640, 480));
    ++frames;
  }
  EXPECT_EQ(frames, 40);
  const std::string keyframes = Slurp(seq / "keyframes.txt");
  EXPECT_EQ(std::count(keyframes.begin(), keyframes.end(), '\n'), 6);
  const std::string bin = fs::path(KPA_BINARY).parent_path().string();
  // (The binary's path as sh's unused $1 tells Run not to put it in front.)
  ASSERT_EQ(Run("PATH='" + bin + "':\"$PATH\" sh seq/commands.txt '" KPA_BINARY "'", &out, &err), 0)
      << err;
  // Both files: "timestamp tx ty tz qx qy qz qw" lines after '#' comments.
  auto read = [](const fs::path& p) {
    std::map<std::string, Eigen::Vector3d> rows;
    std::istringstream in(Slurp(p));
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      std::string stamp;
      Eigen::Vector3d c;
      ls >> stamp >> c.x() >> c.y() >> c.z();
      rows[stamp] = c;
    }
    return rows;
  };
  const auto truth = read(seq / "groundtruth.txt");
  const auto traj = read(seq / "trajectory.txt");
  EXPECT_EQ(truth.size(), 40u);
  EXPECT_GE(traj.size(), 38u);
  std::vector<double> e;
  for (const auto& [stamp, c] : traj) {
    ASSERT_TRUE(truth.count(stamp)) << stamp;
    e.push_back((c - truth.at(stamp)).norm());
  }
  std::sort(e.begin(), e.end());
  ASSERT_FALSE(e.empty());
  std::printf("  scene render: %zu/40 frames localized, median error %.2f mm, worst %.2f mm\n",
              e.size(), e[e.size() / 2] * 1e3, e.back() * 1e3);
  EXPECT_LE(e[e.size() / 2], 0.01);
  EXPECT_LE(e.back(), 0.03);
  EXPECT_EQ(Run("scene render --frames 40", &out, &err), 2);
  EXPECT_NE(err.find("--out DIR is required"), std::string::npos) << err;
  EXPECT_EQ(Run("scene render --out x --frames 1", &out, &err), 2);
  EXPECT_EQ(Run("scene render --out x --frames 10 --keyframes 11", &out, &err), 2);
  EXPECT_EQ(Run("scene paint", &out, &err), 2);
  EXPECT_FALSE(fs::exists(files->dir / "x"));
  std::error_code ec;
  fs::remove_all(seq, ec);
}

// Progress of localize: in a log (stderr a file), a line every KPACCEL_PROGRESS_SECONDS (here
// 0: every frame) with the count, the rate and the time left, and a last line with the time
// taken; on a terminal (a pty from script(1)), one line redrawn in place.
TEST_F(MapCli, ProgressInALogAndOnATerminal) {
  std::string out, err;
  ASSERT_EQ(Run("KPACCEL_PROGRESS_SECONDS=0 '" KPA_BINARY "' localize --map map.yml --calib "
                "camera.yml " +
                    Frames() + "--out p.csv",
                &out, &err),
            0)
      << err;
  std::istringstream in(err);
  std::string line;
  int lines = 0, with_time_left = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++lines;
    last = line;
    EXPECT_EQ(line.find('\r'), std::string::npos) << line;
    EXPECT_NE(line.find("/30 frames, "), std::string::npos) << line;
    EXPECT_NE(line.find(" a second, "), std::string::npos) << line;
    with_time_left += line.find(" left, ") != std::string::npos;
  }
  EXPECT_EQ(lines, 31);  // a line a frame, and the last one
  EXPECT_EQ(with_time_left, 29);
  EXPECT_EQ(last.rfind("30/30 frames, ", 0), 0u) << last;
  EXPECT_NE(last.find(" valid"), std::string::npos) << last;
  // The default interval (5 s) writes the last line at least, never a line a frame.
  ASSERT_EQ(
      Run("localize --map map.yml --calib camera.yml " + Frames() + "--out p.csv", &out, &err), 0);
  EXPECT_LT(std::count(err.begin(), err.end(), '\n'), 10);
  EXPECT_NE(err.find("30/30 frames, "), std::string::npos) << err;
  // On a terminal: redrawn with carriage returns, a bar, one newline at the end.
  ASSERT_EQ(Run("script -qec \"'" KPA_BINARY "' localize --map map.yml --calib camera.yml " +
                    Frames() + "--out p.csv\" /dev/null",
                &out, &err),
            0)
      << err;
  EXPECT_NE(out.find("\r["), std::string::npos);
  EXPECT_NE(out.find("] 30/30 frames, "), std::string::npos);
  fs::remove(files->dir / "p.csv");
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

// map export --ply: the points of the map with their observation counts and ramp colours, the
// keyframes' frusta with --cameras, wrong command lines and bad maps, and a full disk.
TEST_F(MapCli, ExportPlyHoldsThePointsAndTheCameras) {
  ASSERT_TRUE(fs::exists(files->dir / "map.yml"));
  const map::Map m = map::ReadMap((files->dir / "map.yml").string());
  int max_obs = 0, min_obs = 1 << 30;
  for (int n : m.observations) max_obs = std::max(max_obs, n), min_obs = std::min(min_obs, n);
  std::printf("  map: %d points, %d keyframes, %d..%d observations a point\n", m.size(),
              int(m.keyframes.size()), min_obs, max_obs);
  ASSERT_GT(max_obs, 2) << "the ramp needs points seen more than twice";
  const std::vector<std::string> point_properties = {
      "double x",    "double y",   "double z",         "uchar red",
      "uchar green", "uchar blue", "uint observations"};
  std::string out, err;

  // Points only.
  ASSERT_EQ(Run("map export map.yml --ply map.ply", &out, &err), 0) << err;
  EXPECT_EQ(out, "wrote map.ply (" + std::to_string(m.size()) + " points, 0 cameras)\n");
  {
    const Ply ply = ReadPly(files->dir / "map.ply");
    ASSERT_EQ(ply.elements, std::vector<std::string>{"vertex"});
    EXPECT_EQ(ply.count.at("vertex"), m.size());
    EXPECT_EQ(ply.properties.at("vertex"), point_properties);
    ASSERT_FALSE(ply.comments.empty());
    EXPECT_EQ(ply.comments[0], "generated by kpaccel map export");
    bool counted = false;
    for (const std::string& c : ply.comments)
      counted |= c.find(std::to_string(m.size()) + " map points") != std::string::npos;
    EXPECT_TRUE(counted) << "no comment with the point count";
    const auto& rows = ply.rows.at("vertex");
    ASSERT_EQ(int(rows.size()), m.size());
    std::map<int, int> checked;  // observation count -> points of it checked
    for (int i = 0; i < m.size(); ++i) {
      const auto& f = rows[i];
      ASSERT_EQ(f.size(), 7u) << "vertex " << i;
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(std::stod(f[k]), m.points[i](k), 5.1e-7)
            << "vertex " << i << " coordinate " << k;
      ASSERT_EQ(std::stoi(f[6]), m.observations[i]) << "vertex " << i;
      const cv::Vec3i want = RampColour(m.observations[i], max_obs);
      ASSERT_EQ(cv::Vec3i(std::stoi(f[3]), std::stoi(f[4]), std::stoi(f[5])), want)
          << "vertex " << i << " with " << m.observations[i] << " observations";
      ++checked[m.observations[i]];
    }
    // The ends of the ramp, written out: 2 observations blue, the most red.
    for (int i = 0; i < m.size(); ++i) {
      const std::string rgb = rows[i][3] + " " + rows[i][4] + " " + rows[i][5];
      if (m.observations[i] == 2) {
        EXPECT_EQ(rgb, "0 0 255") << "vertex " << i;
      }
      if (m.observations[i] == max_obs) {
        EXPECT_EQ(rgb, "255 0 0") << "vertex " << i;
      }
      if (max_obs % 2 == 0 && m.observations[i] == (max_obs + 2) / 2) {
        EXPECT_EQ(rgb, "0 255 0") << "vertex " << i;
      }
    }
    EXPECT_GT(checked[2], 0);
    EXPECT_GT(checked[max_obs], 0);
  }

  // With the cameras: 5 vertices (centre, four image corners) and 8 edges a keyframe.
  ASSERT_EQ(Run("map export map.yml --cameras on --ply cams.ply", &out, &err), 0) << err;
  const int K = int(m.keyframes.size()), N = m.size();
  EXPECT_EQ(out, "wrote cams.ply (" + std::to_string(N) + " points, " + std::to_string(K) +
                     " cameras)\n");
  {
    const Ply ply = ReadPly(files->dir / "cams.ply");
    ASSERT_EQ(ply.elements, (std::vector<std::string>{"vertex", "edge"}));
    EXPECT_EQ(ply.count.at("vertex"), N + 5 * K);
    EXPECT_EQ(ply.count.at("edge"), 8 * K);
    EXPECT_EQ(ply.properties.at("vertex"), point_properties);
    EXPECT_EQ(ply.properties.at("edge"), (std::vector<std::string>{"int vertex1", "int vertex2"}));
    const auto& v = ply.rows.at("vertex");
    const auto& e = ply.rows.at("edge");
    ASSERT_EQ(int(v.size()), N + 5 * K);
    ASSERT_EQ(int(e.size()), 8 * K);
    // The points come first, as without --cameras.
    for (int i = 0; i < N; ++i) ASSERT_EQ(std::stoi(v[i][6]), m.observations[i]) << i;
    // The documented frustum depth: a tenth of the points' median depth in their reference
    // keyframes.
    std::vector<double> z;
    for (int i = 0; i < N; ++i)
      z.push_back(m.keyframes[m.reference[i]].pose.Apply(m.points[i]).z());
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    const double depth = z[z.size() / 2] / 10;
    EXPECT_GT(depth, 0.1);
    const cv::Matx33d& Km = m.camera.K;
    const double w = m.camera.width, h = m.camera.height;
    const double corner[4][2] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    double worst_centre = 0;
    for (int k = 0; k < K; ++k) {
      SCOPED_TRACE("keyframe " + std::to_string(k));
      const map::Pose& pose = m.keyframes[k].pose;
      const int c = N + 5 * k;
      for (int j = 0; j < 5; ++j) {
        EXPECT_EQ(v[c + j][3] + " " + v[c + j][4] + " " + v[c + j][5], "255 0 255");
        EXPECT_EQ(v[c + j][6], "0");
      }
      const Eigen::Vector3d C(std::stod(v[c][0]), std::stod(v[c][1]), std::stod(v[c][2]));
      EXPECT_LT((C - (-pose.R.transpose() * pose.t)).norm(), 1e-6);
      worst_centre = std::max(
          worst_centre,
          (C - PoseInMap(files->seq, files->keyframes[k], files->keyframes[0]).Center()).norm());
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector3d X(std::stod(v[c + 1 + j][0]), std::stod(v[c + 1 + j][1]),
                                std::stod(v[c + 1 + j][2]));
        const Eigen::Vector3d Xc = pose.Apply(X);
        EXPECT_NEAR(Xc.z(), depth, 2e-6) << "corner " << j;
        const double u = (Km(0, 0) * Xc.x() + Km(0, 1) * Xc.y()) / Xc.z() + Km(0, 2);
        const double vv = Km(1, 1) * Xc.y() / Xc.z() + Km(1, 2);
        EXPECT_NEAR(u, corner[j][0], 0.02) << "corner " << j;
        EXPECT_NEAR(vv, corner[j][1], 0.02) << "corner " << j;
      }
      const int want[8][2] = {{c, c + 1},     {c, c + 2},     {c, c + 3},     {c, c + 4},
                              {c + 1, c + 2}, {c + 2, c + 3}, {c + 3, c + 4}, {c + 4, c + 1}};
      for (int j = 0; j < 8; ++j) {
        EXPECT_EQ(std::stoi(e[8 * k + j][0]), want[j][0]) << "edge " << j;
        EXPECT_EQ(std::stoi(e[8 * k + j][1]), want[j][1]) << "edge " << j;
      }
    }
    std::printf(
        "  PLY: %d points, %d frusta at %.3f m; worst keyframe centre %.2f mm from the "
        "ground truth\n",
        N, K, depth, worst_centre * 1e3);
    EXPECT_LT(worst_centre, 0.01);
  }

  // Help texts.
  ASSERT_EQ(Run("map --help", &out, &err), 0);
  EXPECT_NE(out.find("kpaccel map export MAP --ply OUT.ply [--cameras on]"), std::string::npos);
  ASSERT_EQ(Run("map export --help", &out, &err), 0);
  for (const char* s : {"blue (0 0 255)", "green (0 255 0)", "red (255 0 0)", "magenta (255 0 255)",
                        "--cameras", "--ply OUT.ply"})
    EXPECT_NE(out.find(s), std::string::npos) << s;

  // Wrong command lines (exit 2), missing and corrupt maps and a missing folder (exit 1); none
  // writes a file.
  std::ofstream(files->dir / "export_corrupt.yml") << [&] {
    std::string text = Slurp(files->dir / "map.yml");
    size_t d = text.find("data: [", text.find("points:")) + 8;
    while (!std::isdigit(static_cast<unsigned char>(text[d]))) ++d;
    d += 2;
    text[d] = text[d] == '3' ? '4' : '3';
    return text;
  }();
  const struct {
    const char* args;
    int status;
    const char* message;
  } bad[] = {
      {"map export", 2, "kpaccel map: missing MAP; usage: kpaccel map export MAP [options]\n"},
      {"map export map.yml", 2, "kpaccel map: --ply OUT.ply is required\n"},
      {"map export map.yml --ply", 2, "kpaccel map: --ply needs a value (OUT.ply)\n"},
      {"map export map.yml --ply bad.ply --points 3", 2,
       "kpaccel map: unknown option '--points'; options: --ply, --cameras, --help\n"},
      {"map export map.yml --ply bad.txt", 2,
       "kpaccel map: --ply must name a .ply file, got 'bad.txt'\n"},
      {"map export map.yml --ply bad.ply --cameras on --cameras on", 2,
       "kpaccel map: --cameras is given twice\n"},
      {"map export map.yml --ply bad.ply --cameras=yes", 2,
       "kpaccel map: --cameras must be on or off, got 'yes'\n"},
      {"map export map.yml other.yml --ply bad.ply", 2,
       "kpaccel map: unexpected argument 'other.yml'; usage: kpaccel map export MAP [options]\n"},
      {"map export nomap.yml --ply bad.ply", 1, "kpaccel map: nomap.yml: no such map file\n"},
      {"map export map.yml --ply nofolder/bad.ply", 1,
       "kpaccel map: nofolder/bad.ply: folder 'nofolder' does not exist\n"},
  };
  for (const auto& b : bad) {
    SCOPED_TRACE(b.args);
    EXPECT_EQ(Run(b.args, &out, &err), b.status);
    EXPECT_EQ(err, b.message);
    EXPECT_EQ(out, "");
  }
  EXPECT_EQ(Run("map export export_corrupt.yml --ply bad.ply", &out, &err), 1);
  EXPECT_EQ(err.rfind("kpaccel map: export_corrupt.yml: checksum mismatch", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(files->dir / "bad.ply"));
  EXPECT_FALSE(fs::exists(files->dir / "bad.txt"));

  // A full or failing disk: the earlier PLY byte-identical, exit 1, one line, no temporary.
  const auto before = Snapshot(files->dir);
  for (const std::string fault : {"write:1", "fsync:1", "rename:1"}) {
    SCOPED_TRACE(fault);
    EXPECT_EQ(Run("KPACCEL_FAIL_OUTPUT=" + fault +
                      " '" KPA_BINARY "' map export map.yml --ply map.ply --cameras on",
                  &out, &err),
              1);
    if (fault == "write:1") {
      EXPECT_EQ(err, "kpaccel map: map.ply: cannot write (No space left on device)\n");
    } else {
      EXPECT_EQ(err.rfind("kpaccel map: map.ply: cannot write (", 0), 0u) << err;
    }
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_EQ(out, "") << "reported written before the commit";
    auto now = Snapshot(files->dir), want = before;
    for (const char* capture : {"out.txt", "err.txt"}) now.erase(capture), want.erase(capture);
    EXPECT_TRUE(now == want) << "a file changed or a temporary is left";
  }
  std::error_code ec;
  for (const char* name : {"map.ply", "cams.ply", "export_corrupt.yml"})
    fs::remove(files->dir / name, ec);
}

// A CSV trajectory row of a valid frame, as the test reads it.
struct CsvPose {
  int frame;
  Eigen::Quaterniond q;  // map -> camera
  Eigen::Vector3d t, c;  // map -> camera translation; camera centre
};

std::vector<CsvPose> ValidCsvPoses(const fs::path& csv) {
  std::vector<CsvPose> poses;
  const auto table = ReadCsv(csv);
  EXPECT_GE(table.size(), 2u);
  for (size_t r = 1; r < table.size(); ++r) {
    if (table[r][2] != "1") continue;
    auto d = [&](int col) { return std::stod(table[r][col]); };
    CsvPose p;
    p.frame = std::stoi(table[r][0]);
    p.t = {d(9), d(10), d(11)};
    p.q = Eigen::Quaterniond(d(12), d(13), d(14), d(15)).normalized();
    p.c = {d(16), d(17), d(18)};
    poses.push_back(p);
  }
  return poses;
}

// localize --format tum and --format kitti on the frames of the CSV test, line for line against
// the CSV of the same frames (the localizer is deterministic: seeded RANSAC): the camera-to-map
// pose of every valid frame and of no invalid one, timestamps, the KITTI frame list; the default
// CSV is --format csv; a bad --format or --fps is a usage error.
TEST_F(MapCli, LocalizeWritesTumAndKittiTrajectories) {
  const std::string localize = "localize --map map.yml --calib camera.yml " + Frames();
  std::string out, err;
  ASSERT_EQ(Run(localize + "--out fmt.csv", &out, &err), 0) << err;
  ASSERT_EQ(Run(localize + "--out fmt_csv.csv --format csv", &out, &err), 0) << err;
  ASSERT_EQ(Run(localize + "--out fmt.tum --format tum", &out, &err), 0) << err;
  ASSERT_EQ(Run(localize + "--out fmt.kitti --format kitti", &out, &err), 0) << err;
  EXPECT_NE(out.find("wrote fmt.kitti\nwrote fmt.kitti.frames\n"), std::string::npos) << out;

  // --format csv is the default: the same rows but for the milliseconds (columns 19..22).
  {
    auto a = ReadCsv(files->dir / "fmt.csv"), b = ReadCsv(files->dir / "fmt_csv.csv");
    ASSERT_EQ(a.size(), b.size());
    for (size_t r = 0; r < a.size(); ++r) {
      if (r > 0)
        for (auto* t : {&a[r], &b[r]})
          if (t->size() > 22) t->erase(t->begin() + 19, t->begin() + 23);
      EXPECT_EQ(a[r], b[r]) << "row " << r;
    }
  }
  const std::vector<CsvPose> csv = ValidCsvPoses(files->dir / "fmt.csv");
  ASSERT_GE(csv.size(), 29u);

  // TUM: a '#' line, then "timestamp tx ty tz qx qy qz qw" of the valid frames, the
  // camera-to-map pose: t the camera centre, q the inverse rotation; timestamp frame / 30.
  const std::vector<std::string> tum = Lines(files->dir / "fmt.tum");
  ASSERT_GE(tum.size(), 1u);
  EXPECT_EQ(tum[0][0], '#');
  ASSERT_EQ(tum.size() - 1, csv.size());
  std::vector<double> errors;
  for (size_t j = 0; j < csv.size(); ++j) {
    SCOPED_TRACE("TUM line " + std::to_string(j + 1));
    const std::vector<std::string> f = SplitSpaces(tum[j + 1]);
    ASSERT_EQ(f.size(), 8u) << tum[j + 1];
    std::vector<double> d;
    for (const std::string& s : f) d.push_back(std::stod(s));
    EXPECT_NEAR(d[0], csv[j].frame / 30.0, 1e-6);
    const Eigen::Vector3d t(d[1], d[2], d[3]);
    EXPECT_LT((t - csv[j].c).norm(), 1e-6);
    const Eigen::Quaterniond q(d[7], d[4], d[5], d[6]);  // w, x, y, z
    EXPECT_NEAR(q.norm(), 1, 1e-6);
    const Eigen::Matrix3d R_tum = q.normalized().toRotationMatrix();
    const Eigen::Matrix3d R_csv = csv[j].q.toRotationMatrix();
    EXPECT_LT((R_tum - R_csv.transpose()).cwiseAbs().maxCoeff(), 1e-6);
    // The pose maps camera to map: the camera centre is t, and R_tum^T (0 - t) is the CSV's t.
    EXPECT_LT((-R_tum.transpose() * t - csv[j].t).norm(), 1e-5);
    const int frame = int(std::lround(d[0] * 30)) * kStep;
    errors.push_back((t - PoseInMap(files->seq, frame, files->keyframes[0]).Center()).norm());
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  std::printf("  TUM trajectory: %zu poses, median camera-centre error %.2f mm\n", errors.size(),
              median * 1e3);
  EXPECT_LE(median, 0.01);

  // KITTI: 12 numbers a line, [R^T | C] row-major; fmt.kitti.frames the frame of each line.
  const std::vector<std::string> kitti = Lines(files->dir / "fmt.kitti");
  const std::vector<std::string> frames = Lines(files->dir / "fmt.kitti.frames");
  ASSERT_EQ(kitti.size(), csv.size());
  ASSERT_EQ(frames.size(), csv.size());
  for (size_t j = 0; j < csv.size(); ++j) {
    SCOPED_TRACE("KITTI line " + std::to_string(j + 1));
    EXPECT_EQ(frames[j], std::to_string(csv[j].frame));
    const std::vector<std::string> f = SplitSpaces(kitti[j]);
    ASSERT_EQ(f.size(), 12u) << kitti[j];
    Eigen::Matrix<double, 3, 4> P;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) P(r, c) = std::stod(f[4 * r + c]);
    EXPECT_LT((P.col(3) - csv[j].c).norm(), 1e-6);
    EXPECT_LT((P.leftCols<3>() - csv[j].q.toRotationMatrix().transpose()).cwiseAbs().maxCoeff(),
              1e-6);
  }

  // An invalid frame is no line: a frame of an unrelated scene, then frame 0.
  cv::imwrite((files->dir / "unrelated.png").string(), RenderUnrelatedFrame());
  const std::string two = "localize --map map.yml --calib camera.yml unrelated.png f000.png ";
  ASSERT_EQ(Run(two + "--out inv.csv", &out, &err), 0) << err;
  const auto inv = ReadCsv(files->dir / "inv.csv");
  ASSERT_EQ(inv.size(), 3u);
  ASSERT_EQ(inv[1][2], "0");
  ASSERT_EQ(inv[2][2], "1");
  ASSERT_EQ(Run(two + "--out inv.tum --format tum --fps 25", &out, &err), 0) << err;
  const std::vector<std::string> inv_tum = Lines(files->dir / "inv.tum");
  ASSERT_EQ(inv_tum.size(), 2u);
  EXPECT_EQ(SplitSpaces(inv_tum[1])[0], "0.040000");  // frame 1 at 25 frames a second
  ASSERT_EQ(Run(two + "--out inv.kitti --format kitti", &out, &err), 0) << err;
  EXPECT_EQ(Lines(files->dir / "inv.kitti").size(), 1u);
  EXPECT_EQ(Slurp(files->dir / "inv.kitti.frames"), "1\n");
  // A full or failing disk under kitti: the poses and their frame list are one set, both left
  // as they were, no temporary.
  {
    const auto before = Snapshot(files->dir);
    for (const std::string fault : {"write:1", "write:2", "fsync:2", "rename:2"}) {
      SCOPED_TRACE(fault);
      EXPECT_EQ(Run("KPACCEL_FAIL_OUTPUT=" + fault + " '" KPA_BINARY "' " + two +
                        "--out inv.kitti --format kitti",
                    &out, &err),
                1);
      EXPECT_NE(err.find(": cannot write ("), std::string::npos) << err;
      auto now = Snapshot(files->dir), want = before;
      for (const char* capture : {"out.txt", "err.txt"}) now.erase(capture), want.erase(capture);
      EXPECT_TRUE(now == want) << "a file changed or a temporary is left";
    }
  }

  // A video: the timestamps are the video's (10 frames a second), whatever --fps says.
  {
    cv::VideoWriter w((files->dir / "fmt.avi").string(),
                      cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(640, 480), false);
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 50; i += kStep) {
      char name[32];
      std::snprintf(name, sizeof name, "f%03d.png", i);
      w.write(cv::imread((files->dir / name).string(), cv::IMREAD_GRAYSCALE));
    }
  }
  ASSERT_EQ(Run("localize --map map.yml --calib camera.yml fmt.avi --out video.tum --format tum "
                "--fps 25",
                &out, &err),
            0)
      << err;
  const std::vector<std::string> video = Lines(files->dir / "video.tum");
  ASSERT_EQ(video.size(), 6u);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(std::stod(SplitSpaces(video[j + 1])[0]), 0.1 * j, 1e-6);

  // Wrong command lines: exit 2, nothing written.
  const struct {
    std::string args, message;
  } bad[] = {
      {"--format tum2", "kpaccel localize: --format must be csv, tum or kitti, got 'tum2'\n"},
      {"--format CSV", "kpaccel localize: --format must be csv, tum or kitti, got 'CSV'\n"},
      {"--format tum --fps 0", "kpaccel localize: --fps must be > 0, got 0\n"},
      {"--format tum --fps x", "kpaccel localize: --fps must be a number, got 'x'\n"},
      {"--format kitti --fps 25",
       "kpaccel localize: --fps sets the timestamps of --format tum only\n"},
      {"--fps 25", "kpaccel localize: --fps sets the timestamps of --format tum only\n"},
  };
  for (const auto& b : bad) {
    SCOPED_TRACE(b.args);
    EXPECT_EQ(Run("localize --map map.yml --calib camera.yml f000.png --out nofmt.txt " + b.args,
                  &out, &err),
              2);
    EXPECT_EQ(err, b.message);
    EXPECT_FALSE(fs::exists(files->dir / "nofmt.txt"));
    EXPECT_FALSE(fs::exists(files->dir / "nofmt.txt.frames"));
  }
  std::error_code ec;
  for (const char* name :
       {"fmt.csv", "fmt_csv.csv", "fmt.tum", "fmt.kitti", "fmt.kitti.frames", "inv.csv", "inv.tum",
        "inv.kitti", "inv.kitti.frames", "fmt.avi", "video.tum", "unrelated.png"})
    fs::remove(files->dir / name, ec);
}

// map build and localize take detect's --levels, --features, --backend and --device (map filter
// detects nothing and takes none): the same help lines, and --levels out of range refused as
// detect refuses it (exit 2, one line, nothing written).
TEST_F(MapCli, BuildAndLocalizeTakeTheDetectionOptionsOfDetect) {
  std::string detect, out, err;
  ASSERT_EQ(Run("detect --help", &detect), 0);
  for (const std::string command : {"map build", "localize"}) {
    ASSERT_EQ(Run(command + " --help", &out), 0);
    for (const std::string flag : {"--levels", "--features", "--backend", "--device"}) {
      EXPECT_FALSE(FlagHelp(detect, flag).empty()) << flag << "\n" << detect;
      EXPECT_EQ(FlagHelp(out, flag), FlagHelp(detect, flag)) << command << " " << flag << "\n"
                                                             << out;
    }
  }
  ASSERT_EQ(Run("map filter --help", &out), 0);
  EXPECT_TRUE(FlagHelp(out, "--backend").empty()) << out;
  for (const std::string levels : {"0", "99"}) {
    SCOPED_TRACE("--levels " + levels);
    EXPECT_EQ(Run("map build f000.png f010.png --calib camera.yml --baseline 0.2 --levels " +
                      levels + " --out levels.yml",
                  &out, &err),
              2);
    EXPECT_EQ(err, "kpaccel map: levels must be 1..8, got " + levels + "\n");
    EXPECT_TRUE(out.empty()) << out;
    EXPECT_FALSE(fs::exists(files->dir / "levels.yml"));
    EXPECT_EQ(Run("localize --map map.yml --calib camera.yml f000.png --levels " + levels +
                      " --out levels.csv --overlay levels",
                  &out, &err),
              2);
    EXPECT_EQ(err, "kpaccel localize: levels must be 1..8, got " + levels + "\n");
    EXPECT_TRUE(out.empty()) << out;
    EXPECT_FALSE(fs::exists(files->dir / "levels.csv"));
    EXPECT_FALSE(fs::exists(files->dir / "levels"));
  }
}

// The mmio backend on the C-sim register model (model:DIR) gives the golden backend's map and
// trajectory: map build of the first three keyframes writes the same map file, localize of three
// frames the same TUM trajectory, byte for byte.
TEST_F(MapCli, MmioBackendGivesTheGoldenMapAndTrajectory) {
  const fs::path dev = files->dir / "mmio_dev";
  fs::create_directory(dev);
  const std::string mmio = " --backend mmio --device 'model:" + dev.string() + "'";
  std::string kf;
  for (int k = 0; k < 3; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "f%03d.png ", files->keyframes[k]);
    kf += name;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.9f", files->baseline);
  const std::string build = "map build " + kf + "--calib camera.yml --baseline " + b;
  std::string out, err;
  ASSERT_EQ(Run(build + " --out mmio_golden.yml", &out, &err), 0) << err;
  ASSERT_EQ(Run(build + mmio + " --out mmio.yml", &out, &err), 0) << err;
  EXPECT_NE(out.find("backend mmio"), std::string::npos) << out;
  const std::string map = Slurp(files->dir / "mmio_golden.yml");
  EXPECT_GT(map.size(), 1000u);
  EXPECT_TRUE(Slurp(files->dir / "mmio.yml") == map) << "the maps differ";

  const std::string localize =
      "localize --map map.yml --calib camera.yml f000.png f010.png f020.png --format tum";
  ASSERT_EQ(Run(localize + " --out mmio_golden.tum", &out, &err), 0) << err;
  ASSERT_EQ(Run(localize + mmio + " --out mmio.tum", &out, &err), 0) << err;
  EXPECT_NE(out.find("(backend mmio)"), std::string::npos) << out;
  const std::vector<std::string> golden = Lines(files->dir / "mmio_golden.tum");
  EXPECT_EQ(golden.size(), 4u) << "a header and the three frames, valid";
  EXPECT_EQ(Lines(files->dir / "mmio.tum"), golden);
  std::error_code ec;
  fs::remove_all(dev, ec);
  for (const char* name : {"mmio_golden.yml", "mmio.yml", "mmio_golden.tum", "mmio.tum"})
    fs::remove(files->dir / name, ec);
}

}  // namespace
}  // namespace kpa::testbench
