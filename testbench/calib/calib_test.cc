// Calibration on opencv-doc's chessboard views left01..left14 reproduces the sample's own
// result (left_intrinsics.yml) once its bent-board view is dropped as an outlier; the camera
// file round-trips; undistortion inverts distortion; every bad camera file entry, a named pipe
// as the camera file, a board out of bounds and a view given twice are refused.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sw/calib/calib.h"

namespace kpa::calib {
namespace {

namespace fs = std::filesystem;

std::string Data(const std::string& name) {
  return std::string(KPA_SAMPLE_DATA) + "/" + name;
}

std::vector<std::string> LeftImages() {
  std::vector<std::string> v;
  for (int i = 1; i <= 14; ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "left%02d.jpg", i);
    v.push_back(Data(buf));  // left10.jpg is not in opencv-doc: reported as missing
  }
  return v;
}

TEST(Calib, ReadsTheSampleCameraFile) {
  const Camera c = ReadCamera(Data("left_intrinsics.yml"));
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_NEAR(c.K(0, 0), 535.9157, 1e-3);
  EXPECT_NEAR(c.K(1, 2), 235.5708, 1e-3);
  EXPECT_EQ(c.distortion.total(), 5u);
}

TEST(Calib, ReproducesTheSampleIntrinsicsWithinOnePercent) {
  const Camera ref = ReadCamera(Data("left_intrinsics.yml"));
  CalibrateOptions o;
  o.board = cv::Size(9, 6);
  o.square = 0.025;
  const CalibrationResult r = Calibrate(LeftImages(), o);
  std::printf(
      "calibration: %zu views, RMS %.3f px (all 13: %.3f px, median view %.3f px), fx %.2f fy %.2f "
      "cx %.2f cy %.2f (sample: %.2f %.2f %.2f %.2f)\n",
      r.used.size(), r.rms, r.first_rms, r.first_median, r.camera.K(0, 0), r.camera.K(1, 1),
      r.camera.K(0, 2), r.camera.K(1, 2), ref.K(0, 0), ref.K(1, 1), ref.K(0, 2), ref.K(1, 2));
  // The board is found in 13 views; in left02.jpg it is visibly bent (not a plane), and its
  // reprojection error (1.18 px in the sample's own result, 0.19 px the median) marks it as an
  // outlier: dropped, and the camera calibrated again on the other 12.
  ASSERT_EQ(r.outliers.size(), 1u);
  EXPECT_NE(r.outliers[0].view.find("left02.jpg"), std::string::npos) << r.outliers[0].view;
  EXPECT_TRUE(r.outliers[0].dropped);
  EXPECT_GT(r.outliers[0].rms, kOutlierMinPixels);
  EXPECT_GT(r.outliers[0].rms, kOutlierFactor * r.first_median);
  EXPECT_NEAR(r.first_rms, 0.3926, 0.05) << "the sample's RMS over all 13 views";
  EXPECT_EQ(r.used.size(), 12u);
  for (const std::string& u : r.used) EXPECT_EQ(u.find("left02"), std::string::npos) << u;
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_NE(r.rejected[0].find("left10.jpg (no such file)"), std::string::npos) << r.rejected[0];
  EXPECT_LT(r.rms, 0.3);
  for (double e : r.per_view_rms) EXPECT_LT(e, kOutlierMinPixels);
  for (int k : {0, 1}) {
    EXPECT_NEAR(r.camera.K(k, k), ref.K(k, k), 0.01 * ref.K(k, k));
    EXPECT_NEAR(r.camera.K(k, 2), ref.K(k, 2), 0.01 * ref.K(k, 2));
  }
  // The file written reads back as the same camera.
  const std::string path = testing::TempDir() + "/camera.yml";
  WriteCamera(path, r, o.board, o.square);
  const Camera back = ReadCamera(path);
  EXPECT_EQ(back.width, 640);
  EXPECT_LT(cv::norm(cv::Mat(back.K), cv::Mat(r.camera.K)), 1e-9);
  EXPECT_LT(cv::norm(back.distortion, r.camera.distortion), 1e-12);
}

TEST(Calib, TooFewBoardsIsAClearError) {
  try {
    Calibrate({Data("left01.jpg"), Data("left02.jpg")}, CalibrateOptions{});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  try {
    Calibrate({Data("left01.jpg"), Data("graf1.png")}, CalibrateOptions{});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("found in 1 image(s)"), std::string::npos) << e.what();
  }
}

// The camera is the size most boards are found in: a view of another size (left04 scaled to
// 800x600, its board still found) is listed and skipped, whether it comes first or last.
TEST(Calib, ViewsOfAnotherSizeAreSkipped) {
  cv::Mat big;
  cv::resize(cv::imread(Data("left04.jpg")), big, cv::Size(800, 600), 0, 0, cv::INTER_AREA);
  const std::string path = testing::TempDir() + "/left04_800x600.png";
  ASSERT_TRUE(cv::imwrite(path, big));
  const std::vector<std::string> three = {Data("left01.jpg"), Data("left03.jpg"),
                                          Data("left05.jpg")};
  const CalibrationResult alone = Calibrate(three, CalibrateOptions{});
  for (const bool first : {true, false}) {
    std::vector<std::string> views = three;
    views.insert(first ? views.begin() : views.end(), path);
    const CalibrationResult r = Calibrate(views, CalibrateOptions{});
    EXPECT_EQ(r.camera.width, 640);
    EXPECT_EQ(r.used.size(), 3u);
    ASSERT_EQ(r.rejected.size(), 1u);
    EXPECT_EQ(r.rejected[0], path + " (800x600, the calibration is of the 3 views of 640x480)");
    EXPECT_EQ(r.camera.K, alone.camera.K);  // the same views, the same camera
  }
}

TEST(Calib, UndistortPointsInvertsProjectPoints) {
  const Camera c = ReadCamera(Data("left_intrinsics.yml"));
  std::vector<cv::Point3d> rays;
  for (double x = -0.5; x <= 0.5; x += 0.1)
    for (double y = -0.4; y <= 0.4; y += 0.1) rays.emplace_back(x, y, 1);
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K, c.distortion, distorted);
  std::vector<cv::Point2f> df(distorted.begin(), distorted.end());
  const std::vector<cv::Point2d> ideal = UndistortPoints(df, c);
  for (size_t i = 0; i < rays.size(); ++i) {
    const cv::Point2d expect(c.K(0, 0) * rays[i].x + c.K(0, 2), c.K(1, 1) * rays[i].y + c.K(1, 2));
    EXPECT_LT(cv::norm(ideal[i] - expect), 1e-3) << i;  // float input: ~1e-4 px
  }
}

TEST(Calib, RejectsInvalidCameraFiles) {
  const std::string path = testing::TempDir() + "/bad_camera.yml";
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "image_width" << 640 << "image_height" << 480;
    fs << "camera_matrix" << cv::Mat(cv::Matx33d(-1, 0, 320, 0, 500, 240, 0, 0, 1));
  }
  EXPECT_THROW(ReadCamera(path), std::runtime_error);
  cv::Size b;
  EXPECT_TRUE(ParseBoard("9x6", &b));
  EXPECT_EQ(b, cv::Size(9, 6));
  EXPECT_FALSE(ParseBoard("9by6", &b));
  EXPECT_FALSE(ParseBoard("9x6x", &b));
}

// ---- Camera files: each entry checked, each failure one line naming the file and the key -------

class CameraFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("kpa-camera-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  // The message ReadCamera throws for `path`, or "(accepted)".
  static std::string Message(const std::string& path) {
    try {
      ReadCamera(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(accepted)";
  }

  fs::path dir_;
};

// A valid camera file in the layout of OpenCV's calibration sample.
const std::string kGoodCamera =
    "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
    "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
    "   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n"
    "   data: [ -0.1, 0.01, 0., 0., 0. ]\n";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST_F(CameraFile, GoodFilesLoad) {
  const Camera c = ReadCamera(Write("good.yml", kGoodCamera));
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  EXPECT_EQ(c.K, cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1));
  ASSERT_EQ(c.distortion.size(), cv::Size(5, 1));
  EXPECT_EQ(c.distortion.type(), CV_64F);
  EXPECT_EQ(c.distortion.at<double>(0), -0.1);
  // Floats (dt f), integers in the data, a row of coefficients, every allowed count.
  const std::string f =
      Replace(Replace(kGoodCamera, "dt: d\n   data: [ 500.", "dt: f\n   data: [ 500."),
              "[ 500., 0., 320.", "[ 500, 0, 320");
  EXPECT_EQ(ReadCamera(Write("float.yml", f)).K(0, 2), 320);
  for (int n : {4, 5, 8, 12, 14}) {
    std::string data;
    for (int i = 0; i < n; ++i) data += (i ? ", " : "") + std::string(i == 0 ? "0.05" : "0.");
    const std::string text = Replace(
        Replace(kGoodCamera, "rows: 5\n   cols: 1", "rows: 1\n   cols: " + std::to_string(n)),
        "[ -0.1, 0.01, 0., 0., 0. ]", "[ " + data + " ]");
    const Camera d = ReadCamera(Write("d" + std::to_string(n) + ".yml", text));
    EXPECT_EQ(int(d.distortion.total()), n);
    EXPECT_EQ(d.distortion.at<double>(0), 0.05);
  }
  // XML and JSON as cv::FileStorage writes them.
  for (const char* ext : {".xml", ".json"}) {
    const std::string path = (dir_ / (std::string("camera") + ext)).string();
    {
      cv::FileStorage out(path, cv::FileStorage::WRITE);
      out << "image_width" << 1280 << "image_height" << 720 << "camera_matrix"
          << cv::Mat(cv::Matx33d(900, 0, 640, 0, 900, 360, 0, 0, 1)) << "distortion_coefficients"
          << cv::Mat::zeros(5, 1, CV_64F);
    }
    const Camera x = ReadCamera(path);
    EXPECT_EQ(x.width, 1280) << ext;
    EXPECT_EQ(x.K(1, 2), 360) << ext;
    EXPECT_FALSE(x.HasDistortion()) << ext;
  }
}

// A ROS camera_info file as camera_calibration writes it (ost.yaml: plain YAML, no OpenCV
// directive, matrices without dt, distortion_model) reads as the same camera as the OpenCV
// file with those numbers; its models and counts are checked.
const std::string kRosCamera =
    "image_width: 640\nimage_height: 480\ncamera_name: narrow_stereo\ncamera_matrix:\n"
    "  rows: 3\n  cols: 3\n  data: [500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0]\n"
    "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: 5\n"
    "  data: [-0.1, 0.01, 0.0, 0.0, 0.0]\nrectification_matrix:\n  rows: 3\n  cols: 3\n"
    "  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]\nprojection_matrix:\n  rows: 3\n"
    "  cols: 4\n  data: [500.0, 0.0, 320.0, 0.0, 0.0, 500.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0]\n";

TEST_F(CameraFile, RosCameraInfoLoads) {
  const Camera want = ReadCamera(Write("good.yml", kGoodCamera));
  const Camera ros = ReadCamera(Write("ost.yaml", kRosCamera));
  EXPECT_EQ(ros.width, want.width);
  EXPECT_EQ(ros.height, want.height);
  EXPECT_EQ(ros.K, want.K);
  ASSERT_EQ(ros.distortion.total(), 5u);
  EXPECT_EQ(cv::norm(ros.distortion, want.distortion.reshape(1, 1)), 0);
  // rational_polynomial: 8 coefficients, OpenCV's order.
  const std::string rational = Replace(
      Replace(Replace(kRosCamera, "plumb_bob", "rational_polynomial"), "cols: 5", "cols: 8"),
      "[-0.1, 0.01, 0.0, 0.0, 0.0]", "[-0.1, 0.01, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0]");
  EXPECT_EQ(ReadCamera(Write("rational.yaml", rational)).distortion.at<double>(5), 0.2);
  EXPECT_NE(Message(Write("fisheye.yaml", Replace(kRosCamera, "plumb_bob", "equidistant")))
                .find("distortion_model 'equidistant' is not one this camera model has"),
            std::string::npos);
  EXPECT_NE(Message(Write("four.yaml", Replace(Replace(kRosCamera, "cols: 5", "cols: 4"),
                                               "0.0, 0.0, 0.0]\nrect", "0.0, 0.0]\nrect")))
                .find("plumb_bob has 5, got 4"),
            std::string::npos);
  EXPECT_NE(
      Message(Write("fx.yaml", Replace(kRosCamera, "[500.0, 0.0, 320.0", "[-5.0, 0.0, 320.0")))
          .find("fx and fy must be > 0"),
      std::string::npos);
}

TEST_F(CameraFile, EachBadEntryIsRefusedNamingItsKey) {
  struct Case {
    const char* name;
    std::string text;
    std::string message;
  };
  const std::string& g = kGoodCamera;
  const std::string k = "[ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]";
  const std::string d = "[ -0.1, 0.01, 0., 0., 0. ]";
  const std::vector<Case> cases = {
      {"dt_u", Replace(g, "dt: d\n   data: [ 500.", "dt: u\n   data: [ 500."),
       "camera_matrix: dt is 'u', must be d or f"},
      {"dt_i", Replace(g, "dt: d\n   data: [ -0.1", "dt: i\n   data: [ -0.1"),
       "distortion_coefficients: dt is 'i', must be d or f"},
      {"k_nan", Replace(g, k, "[ .nan, 0., 320., 0., 500., 240., 0., 0., 1. ]"),
       "camera_matrix: data[0] is nan, not finite"},
      {"k_inf", Replace(g, k, "[ 500., 0., .inf, 0., 500., 240., 0., 0., 1. ]"),
       "camera_matrix: data[2] is inf, not finite"},
      {"k_string", Replace(g, k, "[ 500., 0., 320., 0., x, 240., 0., 0., 1. ]"),
       "camera_matrix: data[4] is the string 'x', not a number"},
      {"fx_zero", Replace(g, k, "[ 0., 0., 320., 0., 500., 240., 0., 0., 1. ]"),
       "camera_matrix: fx and fy must be > 0, got fx 0, fy 500"},
      {"fy_negative", Replace(g, k, "[ 500., 0., 320., 0., -500., 240., 0., 0., 1. ]"),
       "camera_matrix: fx and fy must be > 0, got fx 500, fy -500"},
      {"cx_outside", Replace(g, k, "[ 500., 0., 700., 0., 500., 240., 0., 0., 1. ]"),
       "camera_matrix: the principal point (700, 240) is outside the 640x480 image"},
      {"cy_negative", Replace(g, k, "[ 500., 0., 320., 0., 500., -1., 0., 0., 1. ]"),
       "camera_matrix: the principal point (320, -1) is outside the 640x480 image"},
      {"k_last_row", Replace(g, k, "[ 500., 0., 320., 0., 500., 240., 0., 0., 2. ]"),
       "camera_matrix must be [fx s cx; 0 fy cy; 0 0 1]"},
      {"k_short", Replace(g, k, "[ 500., 0., 320., 0., 500., 240., 0., 0. ]"),
       "camera_matrix: data holds 8 numbers, rows x cols is 9"},
      {"k_2x3", Replace(Replace(g, "rows: 3", "rows: 2"), k, "[ 500., 0., 320., 0., 500., 240. ]"),
       "camera_matrix must be 3x3, got 2x3"},
      {"k_plain",
       Replace(g, "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: " + k,
               "camera_matrix: [ 500., 0., 320. ]"),
       "camera_matrix must be an opencv-matrix (rows, cols, dt, data), got a sequence"},
      {"no_k",
       Replace(
           g,
           "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: " + k + "\n",
           ""),
       "camera_matrix missing"},
      {"no_distortion", g.substr(0, g.find("distortion_coefficients")),
       "distortion_coefficients missing (a camera without distortion has five zeros)"},
      {"three_coefficients", Replace(Replace(g, "rows: 5", "rows: 3"), d, "[ -0.1, 0.01, 0. ]"),
       "distortion_coefficients must have 4, 5, 8, 12 or 14 entries, got 3"},
      {"absurd_coefficient", Replace(g, d, "[ 1e9, 0.01, 0., 0., 0. ]"),
       "distortion_coefficients: entry 0 is 1000000000, beyond +-1000"},
      {"coefficient_nan", Replace(g, d, "[ -0.1, .nan, 0., 0., 0. ]"),
       "distortion_coefficients: data[1] is nan, not finite"},
      {"coefficients_2x5",
       Replace(Replace(g, "rows: 5\n   cols: 1", "rows: 2\n   cols: 5"), d,
               "[ 0., 0., 0., 0., 0., 0., 0., 0., 0., 0. ]"),
       "distortion_coefficients must be one row or one column, got 2x5"},
      {"width_abc", Replace(g, "image_width: 640", "image_width: abc"),
       "image_width must be an integer, got the string 'abc'"},
      {"width_real", Replace(g, "image_width: 640", "image_width: 640.5"),
       "image_width must be an integer, got the real number 640.5"},
      {"width_large", Replace(g, "image_width: 640", "image_width: 4000"),
       "image_width must be 32..1920 (the frames the commands take), got 4000"},
      {"height_zero", Replace(g, "image_height: 480", "image_height: 0"),
       "image_height must be 32..1080 (the frames the commands take), got 0"},
      {"no_height", Replace(g, "image_height: 480\n", ""), "image_height missing"},
      {"not_yaml", "this is: [not a camera\n", "not a readable OpenCV YAML/XML file"},
      {"empty", "", "is empty (0 bytes), expected a camera file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = Write(std::string(c.name) + ".yml", c.text);
    const std::string m = Message(path);
    EXPECT_EQ(m.rfind("calibration " + path + ": ", 0), 0u) << m;
    EXPECT_NE(m.find(c.message), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// A named pipe (or a device, or a folder) given as the camera file: refused at once, never
// opened (a cv::FileStorage on a FIFO waits for a writer forever). The read runs in a child
// that SIGALRM ends after 5 s, so that a regression fails the test instead of hanging it.
TEST_F(CameraFile, NamedPipeIsRefusedWithoutBlocking) {
  const std::string fifo = (dir_ / "camera.yml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(5);
    const std::string m = Message(fifo);
    if (::write(fds[1], m.data(), m.size()) < 0) ::_exit(2);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string m;
  char buf[512];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) m.append(buf, size_t(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the read blocked (killed by signal " << WTERMSIG(status)
                                 << ")";
  EXPECT_EQ(m, "calibration " + fifo + ": is a named pipe (FIFO), expected a camera file");
  EXPECT_EQ(Message("/dev/null"),
            "calibration /dev/null: is a character device, expected a camera file");
  EXPECT_EQ(Message(dir_.string()),
            "calibration " + dir_.string() + ": is a folder, expected a camera file");
  EXPECT_EQ(Message((dir_ / "missing.yml").string()),
            "calibration " + (dir_ / "missing.yml").string() + ": no such file");
}

// ---- Calibration: board bounds, a view given twice, outlier views -------------------------------

TEST(Calib, BoardSizeIsBounded) {
  cv::Size b;
  for (const char* bad : {"9by6", "9x6x", "x6", "9x", "-9x6", "9x+6", "99999999999x6", "9 x6"})
    EXPECT_FALSE(ParseBoard(bad, &b)) << bad;
  CalibrateOptions o;
  for (const cv::Size ok : {cv::Size(2, 2), cv::Size(9, 6), cv::Size(159, 159), cv::Size(6, 9)}) {
    o.board = ok;
    EXPECT_EQ(o.Check(), "") << ok;
  }
  EXPECT_EQ(kMaxBoardCorners, 159);
  for (const cv::Size bad : {cv::Size(1, 6), cv::Size(9, 0), cv::Size(160, 6), cv::Size(9, 1000)}) {
    o.board = bad;
    const std::string e = o.Check();
    EXPECT_EQ(e.rfind("board must have 2x2 to 159x159 inner corners (columns x rows), got " +
                          std::to_string(bad.width) + "x" + std::to_string(bad.height),
                      0),
              0u)
        << e;
    EXPECT_THROW(Calibrate({Data("left01.jpg")}, o), std::runtime_error);
  }
  o.board = cv::Size(9, 6);
  o.square = std::numeric_limits<double>::infinity();
  EXPECT_NE(o.Check(), "");
}

TEST(Calib, TheSameViewTwiceIsRefused) {
  const fs::path dir =
      fs::temp_directory_path() / ("kpa-calib-twice-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string a = Data("left01.jpg"), b = Data("left03.jpg"), c = Data("left04.jpg");
  const auto message = [](const std::vector<std::string>& images) {
    try {
      Calibrate(images, CalibrateOptions{});
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  // The same path twice, and the same file under another name (a symbolic link).
  EXPECT_EQ(message({a, b, c, a}), a + " is the same file as " + a + "; give each view once");
  const std::string link = (dir / "link.jpg").string();
  fs::create_symlink(a, link);
  EXPECT_EQ(message({a, b, link, c}), link + " is the same file as " + a + "; give each view once");
  // Another file with identical pixels: a copy, and the same pixels written as PNG.
  const std::string copy = (dir / "copy.jpg").string();
  fs::copy_file(a, copy);
  EXPECT_EQ(message({a, b, c, copy}),
            copy + " has the same pixels as " + a + "; give each view once");
  const std::string png = (dir / "same.png").string();
  ASSERT_TRUE(cv::imwrite(png, cv::imread(b, cv::IMREAD_GRAYSCALE)));
  EXPECT_EQ(message({a, b, c, png}),
            png + " has the same pixels as " + b + "; give each view once");
  // A view cut short is skipped with the reason, never used.
  const std::string cut = (dir / "cut.jpg").string();
  {
    std::ifstream in(c, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const CalibrationResult r = Calibrate({a, b, c, Data("left05.jpg"), cut}, CalibrateOptions{});
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].rfind(cut + " (truncated JPEG: the file ends inside the data of scan", 0),
            0u)
      << r.rejected[0];
  EXPECT_EQ(r.used.size(), 4u);
  fs::remove_all(dir);
}

// Views rendered from a known camera (cv::projectPoints of the board at several poses), corners
// with 0.1 px noise; one view with 4 px noise stands out.
std::vector<BoardView> SyntheticViews(int views, int noisy, uint64_t seed) {
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0, 0, 0);
  std::vector<cv::Point3f> board;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 9; ++c) board.emplace_back(c * 0.025f, r * 0.025f, 0.f);
  cv::RNG rng(seed);
  std::vector<BoardView> out;
  for (int v = 0; v < views; ++v) {
    const double ax = 0.35 * std::sin(1.7 * v + 0.3), ay = 0.35 * std::cos(1.3 * v);
    const cv::Vec3d rvec(ax, ay, 0.1 * v), tvec(-0.1, -0.06, 0.45 + 0.03 * v);
    std::vector<cv::Point2f> px;
    cv::projectPoints(board, rvec, tvec, K, D, px);
    const double sigma = v == noisy ? 4.0 : 0.1;
    for (cv::Point2f& p : px)
      p += cv::Point2f(float(rng.gaussian(sigma)), float(rng.gaussian(sigma)));
    out.push_back({"view" + std::to_string(v), px});
  }
  return out;
}

TEST(Calib, AnOutlierViewIsReportedAndDropped) {
  const std::vector<BoardView> views = SyntheticViews(8, 5, 1);
  const CalibrationResult r = CalibrateViews(views, cv::Size(640, 480));
  ASSERT_EQ(r.outliers.size(), 1u);
  EXPECT_EQ(r.outliers[0].view, "view5");
  EXPECT_TRUE(r.outliers[0].dropped);
  EXPECT_GT(r.outliers[0].rms, 2.0);
  EXPECT_LT(r.first_median, 0.5);
  EXPECT_EQ(r.used.size(), 7u);
  EXPECT_EQ(std::count(r.used.begin(), r.used.end(), "view5"), 0);
  EXPECT_LT(r.rms, 0.2);
  EXPECT_LT(r.rms, r.first_rms);
  EXPECT_NEAR(r.camera.K(0, 0), 500, 5);
  EXPECT_NEAR(r.camera.K(0, 2), 320, 5);
  // Without the noisy view, nothing stands out.
  const CalibrationResult clean = CalibrateViews(SyntheticViews(8, -1, 1), cv::Size(640, 480));
  EXPECT_TRUE(clean.outliers.empty());
  EXPECT_EQ(clean.used.size(), 8u);
  EXPECT_EQ(clean.rms, clean.first_rms);
  // With 3 views, dropping one would leave too few: kept, and still reported.
  const CalibrationResult three = CalibrateViews(SyntheticViews(3, 1, 2), cv::Size(640, 480));
  ASSERT_EQ(three.outliers.size(), 1u);
  EXPECT_EQ(three.outliers[0].view, "view1");
  EXPECT_FALSE(three.outliers[0].dropped);
  EXPECT_EQ(three.used.size(), 3u);
  // A view with the wrong corner count is an error.
  std::vector<BoardView> wrong = views;
  wrong[2].corners.pop_back();
  EXPECT_THROW(CalibrateViews(wrong, cv::Size(640, 480)), std::runtime_error);
}

}  // namespace
}  // namespace kpa::calib
