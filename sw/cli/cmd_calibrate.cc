// kpaccel calibrate IMAGES... --board 9x6 --square 0.025 --out camera.yml (sw/calib).
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sw/calib/calib.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"

namespace kpa::cli {
namespace {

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
      "`kpaccel depth --calib` reads. Images without a complete board are listed and skipped.";
  spec.flags = {
      {"board", "WxH", "inner corners of the board, columns x rows (default 9x6)"},
      {"square", "METERS", "side of a square (default 0.025)"},
      {"out", "FILE.yml", "camera file to write (required)"},
  };
  spec.footer =
      "Exit status: 0 written, 1 fewer than 3 usable views or the file failed, 2 a wrong\n"
      "command line.\n"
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
  const std::string sq = args.String("square", "0.025");
  char* end = nullptr;
  o.square = std::strtod(sq.c_str(), &end);
  if (sq.empty() || *end != '\0') throw UsageError("--square must be a number, got '" + sq + "'");
  const std::string bad = o.Check();
  if (!bad.empty()) throw UsageError(bad);
  if (!args.Has("out")) throw UsageError("--out FILE.yml is required");
  const std::string out = args.String("out", "");

  const calib::CalibrationResult r = calib::Calibrate(args.positional(), o);
  for (const std::string& s : r.rejected) std::printf("skipped %s\n", s.c_str());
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
