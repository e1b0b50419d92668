// Camera calibration from chessboard views (Z. Zhang, "A flexible new technique for camera
// calibration", PAMI 2000, as cv::calibrateCamera implements it), the camera file in the YAML
// layout of OpenCV's calibration sample (image_width, image_height, camera_matrix,
// distortion_coefficients), and undistortion of points and images.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "golden/constants.h"

namespace kpa::calib {

struct Camera {
  int width = 0, height = 0;
  cv::Matx33d K = cv::Matx33d::eye();
  cv::Mat distortion;         // 1 x N CV_64F (N = 0, 4, 5, 8, 12 or 14), OpenCV's order
  std::string Check() const;  // empty when valid, else what is wrong
  bool HasDistortion() const { return !distortion.empty() && cv::countNonZero(distortion) > 0; }
};

// The largest magnitude a distortion coefficient of a camera file may have. The coefficients
// multiply powers of the normalized image coordinates (|x|, |y| about 1 at the corner of a
// 90-degree view): lenses calibrated with OpenCV's models give |k| of a few tenths to some tens
// (the rational model's k1..k6 grow together, numerator and denominator, to a few hundred at
// most); 1e3 keeps all of those, and refuses values that only a wrong or corrupt file holds.
constexpr double kMaxDistortionCoefficient = 1e3;

// Reads a camera file (the YAML of OpenCV's calibration sample; XML and JSON as
// cv::FileStorage reads them) and checks every entry before use. The file must be a regular
// file (a named pipe, a device or a folder is refused without being opened) of at most 1 MiB;
// it is read whole once and parsed from memory. Its entries:
// - image_width, image_height: integers (not strings, not reals) within the frames the
//   commands take, kMinWidth..kMaxWidth x kMinHeight..kMaxHeight (golden/constants.h), or up
//   to `max_size` when a command scales larger frames down to those (depth --fit);
// - camera_matrix: an opencv-matrix (rows, cols, dt, data) of 3x3 floating-point numbers
//   (dt d or f: another element type would be converted, fx = 500 read as dt u becoming 255),
//   all finite, [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0 and the principal point (cx, cy)
//   inside the image, 0..image_width x 0..image_height;
// - distortion_coefficients: present (a camera without distortion has five zeros), an
//   opencv-matrix of one row or one column of 4, 5, 8, 12 or 14 finite floating-point numbers,
//   each within +-kMaxDistortionCoefficient.
// A ROS camera_info YAML file (camera_calibration's ost.yaml: plain YAML, image_width,
// image_height, camera_matrix and distortion_coefficients as rows, cols, data without dt,
// distortion_model plumb_bob with 5 or rational_polynomial with 8 coefficients, in OpenCV's
// order) is read the same way, with the same checks; its other keys are ignored.
// Throws std::runtime_error with one line naming the file and the key and what is wrong:
// "calibration camera.yml: camera_matrix: dt is 'u', must be d or f (floating point)".
Camera ReadCamera(const std::string& path,
                  const cv::Size& max_size = cv::Size(kMaxWidth, kMaxHeight));

// The camera of its images scaled to `size` (cv::resize of the whole image): fx, skew and cx
// by sx = size.width / width, fy and cy by sy, about pixel centres (c' = (c + 0.5) s - 0.5, as
// pixel i covers [i - 0.5, i + 0.5]); the distortion, in normalized coordinates, is unchanged.
Camera ScaleCamera(const Camera& camera, const cv::Size& size);

// A view is an outlier when its RMS reprojection error is above kOutlierFactor times the median
// over all views and above kOutlierMinPixels: a board found with a corner misplaced, or a view
// blurred by motion. Below a pixel no view is singled out, whatever the ratio.
constexpr double kOutlierFactor = 3.0;
constexpr double kOutlierMinPixels = 1.0;

struct Outlier {
  std::string view;      // the image
  double rms = 0;        // its RMS reprojection error in the first calibration, pixels
  bool dropped = false;  // left out of the final calibration
};

struct CalibrationResult {
  Camera camera;
  double rms = 0;                     // RMS reprojection error over all corners, pixels
  std::vector<std::string> used;      // images in the calibration (board found, not dropped)
  std::vector<std::string> rejected;  // images without a complete board (or unreadable)
  std::vector<double> per_view_rms;   // per used image, pixels
  // The first calibration, over every image whose board was found: its RMS, the median of its
  // per-view RMS, and the views far above the rest (kOutlierFactor, kOutlierMinPixels). These
  // are dropped and the camera calibrated again without them (once, not repeated), unless
  // fewer than 3 views would remain: then they are kept, and listed with dropped = false.
  double first_rms = 0, first_median = 0;
  std::vector<Outlier> outliers;
};

// Writes the camera and the calibration's figures through an OutputFile (sw/io/output_file.h):
// `path` is the complete new file or left as it was. Throws std::runtime_error naming `path`.
void WriteCamera(const std::string& path, const CalibrationResult& result, const cv::Size& board,
                 double square);

// Boards of 2 to kMaxBoardCorners inner corners a side. cornerSubPix refines each corner in a
// 23x23 window (winSize 11x11), so squares narrower than kMinSquarePixels put one corner's
// window over the next; the widest frame the commands take (kMaxWidth) holds kMaxWidth /
// kMinSquarePixels such squares, one inner corner fewer. Either side may lie along the width.
constexpr int kMinSquarePixels = 12;
constexpr int kMinBoardCorners = 2;
constexpr int kMaxBoardCorners = kMaxWidth / kMinSquarePixels - 1;  // 159

struct CalibrateOptions {
  cv::Size board = cv::Size(9, 6);  // inner corners, columns x rows
  double square = 0.025;            // metres
  bool fix_aspect_ratio = true;     // fx = fy (CALIB_FIX_ASPECT_RATIO, as the sample's flags 2)
  std::string Check() const;        // board within the bounds above, square finite and > 0
};

// Parses "9x6" (columns x rows, decimal digits only) into a board size; false when malformed
// or a side has more than 9 digits. The bounds are CalibrateOptions::Check's.
bool ParseBoard(const std::string& s, cv::Size* board);

// Reads every image (kpa::io::ReadGreyImage, at most kMaxWidth x kMaxHeight: the camera is for
// the frames the commands take), finds the board (sub-pixel corners) and calibrates
// (CalibrateViews). The camera is the image size most boards were found in (the earliest such
// size on a tie). Images that cannot be read, those without a complete board and those of
// another size are listed in `rejected` with the reason and skipped. Throws std::runtime_error
// when an image is given twice (the same file under any name, or another file with the same
// pixels), or when fewer than 3 images of the camera's size show the board.
CalibrationResult Calibrate(const std::vector<std::string>& images,
                            const CalibrateOptions& options = {});

// One view of the board: its name and its options.board.area() corners in image pixels, row by
// row as cv::findChessboardCorners orders them.
struct BoardView {
  std::string name;
  std::vector<cv::Point2f> corners;
};

// Calibrates from views whose corners are found (cv::calibrateCamera), then drops the outliers
// and calibrates again as CalibrationResult describes. `used` and `per_view_rms` are those of
// the final calibration; `rejected` is left empty. Throws std::runtime_error for fewer than 3
// views or a view whose corner count is not the board's.
CalibrationResult CalibrateViews(const std::vector<BoardView>& views, const cv::Size& image_size,
                                 const CalibrateOptions& options = {});

// Distorted pixel coordinates -> undistorted ("ideal") pixel coordinates of the same K.
std::vector<cv::Point2d> UndistortPoints(const std::vector<cv::Point2f>& pts, const Camera& cam);
// The same as Eigen vectors, the form the geometry code takes.
std::vector<Eigen::Vector2d> IdealPoints(const std::vector<cv::Point2f>& pts, const Camera& cam);

// The whole image resampled as the undistorted camera (same K) sees it.
cv::Mat UndistortImage(const cv::Mat& image, const Camera& cam);

}  // namespace kpa::calib
