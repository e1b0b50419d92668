// kpaccel calibrate IMAGES... --board 9x6 --square 0.025 --out camera.yml (sw/calib).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "golden/constants.h"
#include "sw/calib/calib.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"

namespace kpa::cli {
namespace {

std::string Fixed(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

CommandSpec CalibrateSpec() {
  CommandSpec spec;
  spec.name = "calibrate";
  spec.positional = "IMAGES...";
  spec.min_positional = 1;
  spec.max_positional = 100000;
  spec.description =
      "Calibrates a camera from views of a chessboard (Zhang's method, cv::calibrateCamera,\n"
      "fx = fy as OpenCV's calibration sample does with its flag 2): finds the inner corners\n"
      "in every image (refined to sub-pixel), prints the RMS reprojection error and the\n"
      "intrinsics, and writes them in the layout of OpenCV's calibration sample\n"
      "(image_width, image_height, camera_matrix, distortion_coefficients, ...), the file\n"
      "`kpaccel depth --calib` reads. The camera is the image size most boards are found in;\n"
      "images of another size are listed and skipped, as are images without a complete board\n"
      "and images that cannot be used: not a regular file (a named pipe or a device is\n"
      "refused without being opened), truncated or corrupt (a PNG with a bad chunk CRC or no\n"
      "IEND, a JPEG without its end marker), or larger than " +
      std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight) +
      " (the frames the commands\n"
      "take; checked in the header, before decoding). The same view given twice (the same\n"
      "file under any name, or two files with identical pixels) is refused.\n"
      "A view whose RMS reprojection error is above " +
      Fixed(calib::kOutlierFactor, 0) + "x the median of all views and above " +
      Fixed(calib::kOutlierMinPixels, 0) +
      " px\n"
      "is reported, dropped, and the camera calibrated again without it (once), unless fewer\n"
      "than 3 views would remain: then it is kept and reported.";
  spec.flags = {
      {"board", "WxH",
       "inner corners of the board, columns x rows, " + std::to_string(calib::kMinBoardCorners) +
           ".." + std::to_string(calib::kMaxBoardCorners) + " a side (default 9x6)"},
      {"square", "METERS", "side of a square, > 0 (default 0.025)"},
      {"out", "FILE.yml", "camera file to write (required)"},
  };
  spec.footer =
      "Exit status: 0 written, 1 fewer than 3 usable views, a view given twice, or the file\n"
      "failed; 2 a wrong command line.\n"
      "example: kpaccel calibrate left*.jpg --board 9x6 --square 0.025 --out camera.yml";
  return spec;
}

}  // namespace

int RunCalibrate(const std::vector<std::string>& raw) {
  const CommandSpec spec = CalibrateSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  calib::CalibrateOptions o;
  const std::string board = args.String("board", "9x6");
  if (!calib::ParseBoard(board, &o.board))
    throw UsageError("--board must be COLUMNSxROWS of inner corners, e.g. 9x6, got '" + board +
                     "'");
  o.square = args.Double("square", 0.025);
  const std::string bad = o.Check();
  if (!bad.empty()) throw UsageError(bad);
  if (!args.Has("out")) throw UsageError("--out FILE.yml is required");
  const std::string out = args.String("out", "");

  const calib::CalibrationResult r = calib::Calibrate(args.positional(), o);
  for (const std::string& s : r.rejected) std::printf("skipped %s\n", s.c_str());
  for (const calib::Outlier& v : r.outliers)
    std::printf("outlier %s: RMS reprojection error %.3f px, over %.0fx the median %.3f px: %s\n",
                v.view.c_str(), v.rms, calib::kOutlierFactor, r.first_median,
                v.dropped ? "dropped, calibrated again without it"
                          : "kept (fewer than 3 views would remain)");
  if (!r.outliers.empty() && r.outliers[0].dropped)
    std::printf("RMS reprojection error with every view %.4f px\n", r.first_rms);
  const cv::Matx33d& K = r.camera.K;
  std::printf("%zu views, %dx%d, RMS reprojection error %.4f px\n", r.used.size(), r.camera.width,
              r.camera.height, r.rms);
  std::printf("fx %.3f fy %.3f cx %.3f cy %.3f\ndistortion", K(0, 0), K(1, 1), K(0, 2), K(1, 2));
  for (size_t i = 0; i < r.camera.distortion.total(); ++i)
    std::printf(" %.6g", r.camera.distortion.at<double>(int(i)));
  std::printf(" (k1 k2 p1 p2 k3)\n");
  calib::WriteCamera(out, r, o.board, o.square);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace kpa::cli
