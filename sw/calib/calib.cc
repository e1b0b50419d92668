// Camera files read and checked, chessboard calibration with outlier views dropped, undistortion.
#include "sw/calib/calib.h"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sw/io/image.h"
#include "sw/io/input_file.h"
#include "sw/io/output_file.h"

namespace kpa::calib {

std::string Camera::Check() const {
  if (width < 1 || height < 1) return "image_width and image_height must be positive";
  if (!(K(0, 0) > 0) || !(K(1, 1) > 0))
    return "camera_matrix must have positive focal lengths fx, fy";
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
    return "camera_matrix must be [fx s cx; 0 fy cy; 0 0 1]";
  if (!distortion.empty()) {
    const int n = int(distortion.total());
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      return "distortion_coefficients must have 4, 5, 8, 12 or 14 entries, got " +
             std::to_string(n);
    if (!cv::checkRange(distortion)) return "distortion_coefficients must be finite";
  }
  if (!cv::checkRange(cv::Mat(K))) return "camera_matrix must be finite";
  return {};
}

namespace {

constexpr size_t kMaxCameraFileBytes = size_t{1} << 20;  // a camera file is some 2 kB

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("calibration " + path + ": " + what);
}

std::string Number(double v) {
  if (std::isnan(v)) return "nan";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// What a node holds, as the messages say it.
std::string Describe(const cv::FileNode& n) {
  if (n.isInt()) return "the integer " + std::to_string(int(n));
  if (n.isReal()) return "the real number " + Number(double(n));
  if (n.isString()) return "the string '" + std::string(n) + "'";
  if (n.isSeq()) return "a sequence";
  if (n.isMap()) return "a map";
  return "nothing";
}

int ReadSize(const cv::FileStorage& fs, const std::string& path, const char* key, int lo, int hi) {
  const cv::FileNode n = fs[key];
  if (n.empty() || n.isNone()) Fail(path, std::string(key) + " missing");
  if (!n.isInt()) Fail(path, std::string(key) + " must be an integer, got " + Describe(n));
  const int v = int(n);
  if (v < lo || v > hi)
    Fail(path, std::string(key) + " must be " + std::to_string(lo) + ".." + std::to_string(hi) +
                   " (the frames the commands take), got " + std::to_string(v));
  return v;
}

// The numbers of an opencv-matrix node (rows, cols, dt, data), row by row, each checked: dt
// d or f, as many numbers as rows x cols, every one a finite number. In a ROS camera_info file
// (`ros`) a matrix is rows, cols and data without dt: its numbers are taken as they are (each
// still an integer or real, and finite).
std::vector<double> ReadMatrix(const cv::FileStorage& fs, const std::string& path,
                               const std::string& key, const std::string& if_missing, int* rows,
                               int* cols, bool ros = false) {
  const cv::FileNode n = fs[key];
  if (n.empty() || n.isNone()) Fail(path, key + " missing" + if_missing);
  if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || (!ros && !n["dt"].isString()) ||
      !n["data"].isSeq())
    Fail(path, key +
                   (ros ? " must be a matrix (rows, cols, data), got "
                        : " must be an opencv-matrix (rows, cols, dt, data), got ") +
                   Describe(n));
  *rows = int(n["rows"]);
  *cols = int(n["cols"]);
  if (*rows < 0 || *cols < 0 || *rows > 64 || *cols > 64)
    Fail(path, key + ": " + std::to_string(*rows) + "x" + std::to_string(*cols) +
                   " is no size for this matrix");
  const std::string dt = ros ? std::string("d") : std::string(n["dt"]);
  if (dt != "d" && dt != "f")
    Fail(path, key + ": dt is '" + dt +
                   "', must be d or f (floating point; other element types are converted, "
                   "500 as dt u reads 255)");
  const cv::FileNode data = n["data"];
  const size_t want = size_t(*rows) * size_t(*cols);
  if (data.size() != want)
    Fail(path, key + ": data holds " + std::to_string(data.size()) + " numbers, rows x cols is " +
                   std::to_string(want));
  std::vector<double> values;
  for (size_t i = 0; i < want; ++i) {
    const cv::FileNode e = data[int(i)];
    if (!e.isReal() && !e.isInt())
      Fail(path, key + ": data[" + std::to_string(i) + "] is " + Describe(e) + ", not a number");
    const double v = e.isInt() ? double(int(e)) : double(e);
    if (!std::isfinite(v))
      Fail(path, key + ": data[" + std::to_string(i) + "] is " + Number(v) + ", not finite");
    values.push_back(v);
  }
  return values;
}

}  // namespace

Camera ScaleCamera(const Camera& camera, const cv::Size& size) {
  Camera c = camera;
  const double sx = double(size.width) / camera.width, sy = double(size.height) / camera.height;
  c.width = size.width;
  c.height = size.height;
  c.K(0, 0) *= sx;
  c.K(0, 1) *= sx;
  c.K(0, 2) = (camera.K(0, 2) + 0.5) * sx - 0.5;
  c.K(1, 1) *= sy;
  c.K(1, 2) = (camera.K(1, 2) + 0.5) * sy - 0.5;
  c.distortion = camera.distortion.clone();
  return c;
}

Camera ReadCamera(const std::string& path, const cv::Size& max_size) {
  std::vector<unsigned char> bytes;
  const std::string read_error =
      io::ReadInputFile(path, kMaxCameraFileBytes, "a camera file", &bytes);
  if (!read_error.empty()) Fail(path, read_error);
  if (bytes.empty()) Fail(path, "is empty (0 bytes), expected a camera file");
  // A ROS camera_info file (camera_calibration's ost.yaml, camera_info_manager) is plain
  // YAML without OpenCV's "%YAML:1.0" directive, which cv::FileStorage needs to tell YAML.
  std::string text(bytes.begin(), bytes.end());
  const size_t first = text.find_first_not_of(" \t\r\n");
  const bool directive = first != std::string::npos && (text.compare(first, 5, "%YAML") == 0 ||
                                                        text[first] == '<' || text[first] == '{');
  if (!directive) text = "%YAML:1.0\n---\n" + text;
  cv::FileStorage fs;
  try {
    fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception&) {
    Fail(path, "not a readable OpenCV YAML/XML file");
  }
  if (!fs.isOpened())
    Fail(path,
         "cannot be parsed (need an OpenCV YAML file with image_width, image_height, "
         "camera_matrix, distortion_coefficients)");
  Camera c;
  int rows = 0, cols = 0;
  std::vector<double> k, d;
  try {
    c.width = ReadSize(fs, path, "image_width", kMinWidth, std::max(kMaxWidth, max_size.width));
    c.height =
        ReadSize(fs, path, "image_height", kMinHeight, std::max(kMaxHeight, max_size.height));
    // ROS's layout: distortion_model names the coefficients' model; camera_matrix and
    // distortion_coefficients are rows, cols, data in OpenCV's order for plumb_bob (k1 k2 p1
    // p2 k3) and rational_polynomial (k1 k2 p1 p2 k3 k4 k5 k6).
    const cv::FileNode model = fs["distortion_model"];
    const bool ros = !model.empty() && !model.isNone();
    if (ros) {
      if (!model.isString())
        Fail(path, "distortion_model must be a string, got " + Describe(model));
      const std::string m = std::string(model);
      if (m != "plumb_bob" && m != "rational_polynomial")
        Fail(path, "distortion_model '" + m +
                       "' is not one this camera model has (plumb_bob, rational_polynomial)");
    }
    k = ReadMatrix(fs, path, "camera_matrix", "", &rows, &cols, ros);
    if (rows != 3 || cols != 3)
      Fail(path,
           "camera_matrix must be 3x3, got " + std::to_string(rows) + "x" + std::to_string(cols));
    d = ReadMatrix(fs, path, "distortion_coefficients",
                   " (a camera without distortion has five zeros)", &rows, &cols, ros);
    if (ros && std::string(model) == "plumb_bob" && d.size() != 5)
      Fail(path, "distortion_coefficients: plumb_bob has 5, got " + std::to_string(d.size()));
    if (ros && std::string(model) == "rational_polynomial" && d.size() != 8)
      Fail(path,
           "distortion_coefficients: rational_polynomial has 8, got " + std::to_string(d.size()));
    if (rows != 1 && cols != 1)
      Fail(path, "distortion_coefficients must be one row or one column, got " +
                     std::to_string(rows) + "x" + std::to_string(cols));
  } catch (const cv::Exception&) {
    Fail(path, "malformed entries");
  }
  c.K = cv::Matx33d(k.data());
  const double fx = c.K(0, 0), fy = c.K(1, 1), cx = c.K(0, 2), cy = c.K(1, 2);
  if (!(fx > 0) || !(fy > 0))
    Fail(path, "camera_matrix: fx and fy must be > 0, got fx " + Number(fx) + ", fy " + Number(fy));
  if (c.K(1, 0) != 0 || c.K(2, 0) != 0 || c.K(2, 1) != 0 || c.K(2, 2) != 1)
    Fail(path, "camera_matrix must be [fx s cx; 0 fy cy; 0 0 1]");
  if (cx < 0 || cx > c.width || cy < 0 || cy > c.height)
    Fail(path, "camera_matrix: the principal point (" + Number(cx) + ", " + Number(cy) +
                   ") is outside the " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                   " image");
  const size_t n = d.size();
  if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
    Fail(path,
         "distortion_coefficients must have 4, 5, 8, 12 or 14 entries, got " + std::to_string(n));
  for (size_t i = 0; i < n; ++i)
    if (std::abs(d[i]) > kMaxDistortionCoefficient)
      Fail(path, "distortion_coefficients: entry " + std::to_string(i) + " is " + Number(d[i]) +
                     ", beyond +-" + Number(kMaxDistortionCoefficient) + " (no lens has it)");
  c.distortion = cv::Mat(d, true).reshape(1, 1);
  const std::string err = c.Check();
  if (!err.empty()) Fail(path, err);
  return c;
}

void WriteCamera(const std::string& path, const CalibrationResult& r, const cv::Size& board,
                 double square) {
  // Encoded in memory, then written through the checked path of sw/io/output_file.h.
  cv::FileStorage fs(
      ".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs << "nframes" << int(r.used.size());
  fs << "image_width" << r.camera.width;
  fs << "image_height" << r.camera.height;
  fs << "board_width" << board.width;
  fs << "board_height" << board.height;
  fs << "square_size" << square;
  fs << "camera_matrix" << cv::Mat(r.camera.K);
  fs << "distortion_coefficients"
     << r.camera.distortion.reshape(1, int(r.camera.distortion.total()));
  fs << "avg_reprojection_error" << r.rms;
  fs << "per_view_reprojection_errors" << cv::Mat(r.per_view_rms);
  io::WriteOutputFile(path, fs.releaseAndGetString());
}

std::string CalibrateOptions::Check() const {
  const auto within = [](int v) { return v >= kMinBoardCorners && v <= kMaxBoardCorners; };
  if (!within(board.width) || !within(board.height))
    return "board must have " + std::to_string(kMinBoardCorners) + "x" +
           std::to_string(kMinBoardCorners) + " to " + std::to_string(kMaxBoardCorners) + "x" +
           std::to_string(kMaxBoardCorners) + " inner corners (columns x rows), got " +
           std::to_string(board.width) + "x" + std::to_string(board.height) +
           "; count the corners where 4 squares meet, e.g. 9x6 on a board of 10x7 squares";
  if (!std::isfinite(square) || !(square > 0)) return "square size must be > 0 metres";
  return {};
}

bool ParseBoard(const std::string& s, cv::Size* board) {
  const size_t x = s.find_first_of("xX");
  if (x == std::string::npos) return false;
  const auto side = [](const std::string& digits, int* v) {
    if (digits.empty() || digits.size() > 9) return false;
    *v = 0;
    for (char c : digits) {
      if (c < '0' || c > '9') return false;
      *v = *v * 10 + (c - '0');
    }
    return true;
  };
  int w = 0, h = 0;
  if (!side(s.substr(0, x), &w) || !side(s.substr(x + 1), &h)) return false;
  *board = cv::Size(w, h);
  return true;
}

namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One cv::calibrateCamera over `views`; fills camera, rms, used and per_view_rms.
void CalibrateOnce(const std::vector<BoardView>& views, const cv::Size& image_size,
                   const CalibrateOptions& options, CalibrationResult* res) {
  std::vector<cv::Point3f> board_points;
  for (int r = 0; r < options.board.height; ++r)
    for (int c = 0; c < options.board.width; ++c)
      board_points.emplace_back(float(c * options.square), float(r * options.square), 0.f);
  std::vector<std::vector<cv::Point2f>> corners;
  for (const BoardView& v : views) corners.push_back(v.corners);
  std::vector<std::vector<cv::Point3f>> objects(corners.size(), board_points);
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F), D;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = options.fix_aspect_ratio ? cv::CALIB_FIX_ASPECT_RATIO : 0;
  cv::Mat std_in, std_ex, per_view;
  res->rms = cv::calibrateCamera(objects, corners, image_size, K, D, rvecs, tvecs, std_in, std_ex,
                                 per_view, flags);
  res->camera.width = image_size.width;
  res->camera.height = image_size.height;
  res->camera.K = cv::Matx33d(K);
  res->camera.distortion = D.reshape(1, 1).clone();
  res->used.clear();
  res->per_view_rms.clear();
  for (int i = 0; i < per_view.rows; ++i) {
    res->used.push_back(views[size_t(i)].name);
    res->per_view_rms.push_back(per_view.at<double>(i));
  }
}

// FNV-1a over the pixels: a cheap key under which views with identical pixels meet.
uint64_t PixelHash(const cv::Mat& grey) {
  uint64_t h = 1469598103934665603ull;
  for (int r = 0; r < grey.rows; ++r) {
    const uchar* p = grey.ptr<uchar>(r);
    for (int c = 0; c < grey.cols; ++c) h = (h ^ p[c]) * 1099511628211ull;
  }
  return h ^ (uint64_t(grey.cols) << 32 | uint64_t(grey.rows));
}

}  // namespace

CalibrationResult CalibrateViews(const std::vector<BoardView>& views, const cv::Size& image_size,
                                 const CalibrateOptions& options) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::runtime_error(err);
  if (views.size() < 3)
    throw std::runtime_error("the board (" + std::to_string(options.board.width) + "x" +
                             std::to_string(options.board.height) +
                             " inner corners) was found in " + std::to_string(views.size()) +
                             " image(s); at least 3 are needed");
  for (const BoardView& v : views)
    if (int(v.corners.size()) != options.board.area())
      throw std::runtime_error(v.name + " has " + std::to_string(v.corners.size()) +
                               " corners, the board " + std::to_string(options.board.area()));
  CalibrationResult res;
  CalibrateOnce(views, image_size, options, &res);
  res.first_rms = res.rms;
  res.first_median = Median(res.per_view_rms);
  std::vector<BoardView> kept;
  for (size_t i = 0; i < views.size(); ++i) {
    const double e = res.per_view_rms[i];
    if (e > kOutlierFactor * res.first_median && e > kOutlierMinPixels)
      res.outliers.push_back({views[i].name, e, false});
    else
      kept.push_back(views[i]);
  }
  if (!res.outliers.empty() && kept.size() >= 3) {
    for (Outlier& o : res.outliers) o.dropped = true;
    CalibrateOnce(kept, image_size, options, &res);
  }
  return res;
}

CalibrationResult Calibrate(const std::vector<std::string>& images,
                            const CalibrateOptions& options) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::runtime_error(err);
  const cv::Size max_size(kMaxWidth, kMaxHeight);
  std::vector<std::string> rejected;
  std::vector<BoardView> views;
  std::vector<cv::Size> sizes;  // of views[i]
  // The same file twice (under any name: stat() follows links), before anything is read.
  struct Seen {
    std::string path, normal;  // as given, and lexically normal ("a/./b" -> "a/b")
    bool stat_ok = false;
    dev_t dev = 0;
    ino_t ino = 0;
    bool read = false;  // decoded, with `hash` its pixels' hash
    uint64_t hash = 0;
  };
  std::vector<Seen> seen;
  for (const std::string& path : images) {
    Seen s;
    s.path = path;
    s.normal = std::filesystem::path(path).lexically_normal().string();
    struct stat st {};
    s.stat_ok = ::stat(path.c_str(), &st) == 0;
    s.dev = st.st_dev;
    s.ino = st.st_ino;
    for (const Seen& o : seen)
      if ((s.stat_ok && o.stat_ok && s.dev == o.dev && s.ino == o.ino) || s.normal == o.normal)
        throw std::runtime_error(path + " is the same file as " + o.path + "; give each view once");
    seen.push_back(s);
  }
  for (size_t k = 0; k < images.size(); ++k) {
    const std::string& path = images[k];
    cv::Mat img;
    try {
      img = io::ReadGreyImage(path, max_size);
    } catch (const std::invalid_argument& e) {
      std::string why = e.what();
      if (why.rfind(path + ": ", 0) == 0) why = why.substr(path.size() + 2);
      rejected.push_back(path + " (" + why + ")");
      continue;
    }
    // Another file with the same pixels (a copy): the same view twice. Equal hashes are
    // confirmed pixel by pixel on the earlier view, read again.
    seen[k].read = true;
    seen[k].hash = PixelHash(img);
    for (size_t i = 0; i < k; ++i) {
      if (!seen[i].read || seen[i].hash != seen[k].hash) continue;
      const cv::Mat other = io::ReadGreyImage(seen[i].path, max_size);
      if (other.size() == img.size() && cv::countNonZero(other != img) == 0)
        throw std::runtime_error(path + " has the same pixels as " + seen[i].path +
                                 "; give each view once");
    }
    std::vector<cv::Point2f> c;
    const bool found = cv::findChessboardCorners(
        img, options.board, c, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    if (!found) {
      rejected.push_back(path + " (no complete board)");
      continue;
    }
    cv::cornerSubPix(img, c, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.01));
    views.push_back({path, c});
    sizes.push_back(img.size());
  }
  // The camera is the size most boards were found in (the earliest such size on a tie); the
  // views of other sizes are another camera or another mode of it, listed and skipped.
  cv::Size size;
  int best = 0;
  for (const cv::Size& s : sizes) {
    const int n = int(std::count(sizes.begin(), sizes.end(), s));
    if (n > best) {
      best = n;
      size = s;
    }
  }
  std::vector<BoardView> kept;
  for (size_t i = 0; i < views.size(); ++i) {
    if (sizes[i] == size) {
      kept.push_back(views[i]);
      continue;
    }
    rejected.push_back(views[i].name + " (" + std::to_string(sizes[i].width) + "x" +
                       std::to_string(sizes[i].height) + ", the calibration is of the " +
                       std::to_string(best) + " views of " + std::to_string(size.width) + "x" +
                       std::to_string(size.height) + ")");
  }
  CalibrationResult res = CalibrateViews(kept, size, options);
  res.rejected = rejected;
  return res;
}

std::vector<cv::Point2d> UndistortPoints(const std::vector<cv::Point2f>& pts, const Camera& cam) {
  std::vector<cv::Point2d> out(pts.size());
  if (pts.empty()) return out;
  if (!cam.HasDistortion()) {
    for (size_t i = 0; i < pts.size(); ++i) out[i] = cv::Point2d(pts[i].x, pts[i].y);
    return out;
  }
  std::vector<cv::Point2d> in(pts.begin(), pts.end());
  cv::undistortPoints(in, out, cam.K, cam.distortion, cv::noArray(), cam.K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-10));
  return out;
}

std::vector<Eigen::Vector2d> IdealPoints(const std::vector<cv::Point2f>& pts, const Camera& cam) {
  const std::vector<cv::Point2d> u = UndistortPoints(pts, cam);
  std::vector<Eigen::Vector2d> out(u.size());
  for (size_t i = 0; i < u.size(); ++i) out[i] = {u[i].x, u[i].y};
  return out;
}

cv::Mat UndistortImage(const cv::Mat& image, const Camera& cam) {
  if (!cam.HasDistortion()) return image.clone();
  cv::Mat out;
  cv::undistort(image, out, cam.K, cam.distortion, cam.K);
  return out;
}

}  // namespace kpa::calib
