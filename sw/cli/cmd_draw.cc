// kpaccel draw: pictures of what the other commands wrote. `draw keypoints IMAGE DETECT.yml`
// draws a detect file's keypoints on its frame; `draw matches IMAGE1 IMAGE2 POINTS.csv` draws
// a depth run's point pairs across its two frames. PNG, through the output writer.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "golden/golden.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/depth/output.h"
#include "sw/io/detection_yaml.h"
#include "sw/io/image.h"
#include "sw/io/input_file.h"
#include "sw/io/output_file.h"

namespace kpa::cli {
namespace {

CommandSpec KeypointsSpec() {
  CommandSpec spec;
  spec.name = "draw keypoints";
  spec.positional = "IMAGE DETECT.yml";
  spec.min_positional = spec.max_positional = 2;
  spec.description =
      "Draws the keypoints of a detect file (`kpaccel detect --out`) on the frame they were\n"
      "detected in: each keypoint a circle of its size (31 pixels times its level's scale) with\n"
      "a radius towards its angle, coloured by pyramid level (level 0 red, then orange,\n"
      "yellow, green, cyan, blue, violet, magenta). The frame must have the file's size.";
  spec.flags = {{"out", "OUT.png", "the PNG to write (required)"}};
  spec.footer =
      "Exit status: 0 written, 1 an input or the output failed, 2 a wrong command line.\n"
      "example: kpaccel draw keypoints graf1.png graf1.yml --out graf1-keypoints.png";
  return spec;
}

CommandSpec MatchesSpec() {
  CommandSpec spec;
  spec.name = "draw matches";
  spec.positional = "IMAGE1 IMAGE2 POINTS.csv";
  spec.min_positional = spec.max_positional = 3;
  spec.description =
      "Draws the point pairs of a depth run (`kpaccel depth --out DIR`: DIR/points.csv, or a\n"
      "video's points_F1_F2.csv) across its two frames side by side: a line from (u1, v1) in\n"
      "frame 1 to (u2, v2) in frame 2, coloured by the point's depth Z (turbo colour map, from\n"
      "the nearest point, blue, to the farthest, red). The frames must be of one size.";
  spec.flags = {{"out", "OUT.png", "the PNG to write (required)"}};
  spec.footer =
      "Exit status: 0 written, 1 an input or the output failed, 2 a wrong command line.\n"
      "example: kpaccel draw matches a.png b.png ab/points.csv --out ab-matches.png";
  return spec;
}

std::string RequirePngOut(const Args& args) {
  if (!args.Has("out")) throw UsageError("--out OUT.png is required");
  const std::string out = args.String("out", "");
  if (out.size() < 4 || out.compare(out.size() - 4, 4, ".png") != 0)
    throw UsageError("--out must name a .png file, got '" + out + "'");
  return out;
}

cv::Mat ToColour(const cv::Mat& grey) {
  cv::Mat c;
  cv::cvtColor(grey, c, cv::COLOR_GRAY2BGR);
  return c;
}

int DrawKeypoints(const std::vector<std::string>& raw) {
  const CommandSpec spec = KeypointsSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  const std::string out = RequirePngOut(args);
  const cv::Mat grey = io::ReadGreyImage(args.positional()[0]);
  const driver::Detection d = io::ReadDetection(args.positional()[1]);
  if (grey.cols != d.width || grey.rows != d.height)
    throw std::invalid_argument(args.positional()[0] + " is " + std::to_string(grey.cols) + "x" +
                                std::to_string(grey.rows) + ", " + args.positional()[1] +
                                " was detected in a " + std::to_string(d.width) + "x" +
                                std::to_string(d.height) + " frame");
  // BGR, one a level.
  const cv::Scalar colours[8] = {{0, 0, 255},   {0, 128, 255}, {0, 255, 255}, {0, 255, 0},
                                 {255, 255, 0}, {255, 0, 0},   {255, 0, 128}, {255, 0, 255}};
  cv::Mat img = ToColour(grey);
  // The highest level first: the smaller circles of the lower levels stay on top.
  for (auto it = d.keypoints.rbegin(); it != d.keypoints.rend(); ++it) {
    const golden::Keypoint& k = *it;
    const cv::KeyPoint c = golden::ToCvKeyPoint(k, d.params.bins);
    const cv::Scalar& colour = colours[std::min(7, std::max(0, k.level))];
    const double r = c.size / 2, a = c.angle * CV_PI / 180;
    // Not anti-aliased: every drawn pixel has its level's colour exactly.
    cv::circle(img, c.pt, int(std::lround(r)), colour, 1, cv::LINE_8);
    cv::line(img, c.pt, c.pt + cv::Point2f(float(r * std::cos(a)), float(r * std::sin(a))), colour,
             1, cv::LINE_8);
  }
  io::WriteOutputFile(out, depth::EncodePng(out, img));
  std::printf("wrote %s (%zu keypoints)\n", out.c_str(), d.keypoints.size());
  return 0;
}

struct PointPair {
  cv::Point2f p1, p2;
  double z = 0;
};

// The rows of a points.csv: u1,v1,u2,v2,X,Y,Z,reprojection_px after its header.
std::vector<PointPair> ReadPointsCsv(const std::string& path) {
  std::vector<unsigned char> bytes;
  const std::string bad = io::ReadInputFile(path, size_t(1) << 30, "a points CSV file", &bytes);
  if (!bad.empty()) throw std::invalid_argument(path + ": " + bad);
  std::istringstream in(std::string(bytes.begin(), bytes.end()));
  std::string line;
  if (!std::getline(in, line) || line.rfind("u1,v1,u2,v2,X,Y,Z", 0) != 0)
    throw std::invalid_argument(path + ": not a points CSV of kpaccel depth (its header is not " +
                                "u1,v1,u2,v2,X,Y,Z,...)");
  std::vector<PointPair> pairs;
  for (int row = 2; std::getline(in, line); ++row) {
    double v[7];
    char* at = line.data();
    for (double& x : v) {
      char* end = nullptr;
      x = std::strtod(at, &end);
      if (end == at || !std::isfinite(x) || (*end != ',' && *end != '\0'))
        throw std::invalid_argument(path + ": row " + std::to_string(row) +
                                    " is not 7 numbers and a reprojection error");
      at = *end == ',' ? end + 1 : end;
    }
    pairs.push_back(
        {cv::Point2f(float(v[0]), float(v[1])), cv::Point2f(float(v[2]), float(v[3])), v[6]});
  }
  return pairs;
}

int DrawMatches(const std::vector<std::string>& raw) {
  const CommandSpec spec = MatchesSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  const std::string out = RequirePngOut(args);
  const cv::Mat a = io::ReadGreyImage(args.positional()[0]);
  const cv::Mat b = io::ReadGreyImage(args.positional()[1]);
  if (a.size() != b.size())
    throw std::invalid_argument(args.positional()[0] + " and " + args.positional()[1] +
                                " differ in size");
  const std::vector<PointPair> pairs = ReadPointsCsv(args.positional()[2]);
  cv::Mat img(a.rows, 2 * a.cols, CV_8UC3);
  ToColour(a).copyTo(img(cv::Rect(0, 0, a.cols, a.rows)));
  ToColour(b).copyTo(img(cv::Rect(a.cols, 0, a.cols, a.rows)));
  double zmin = 0, zmax = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    zmin = i == 0 ? pairs[i].z : std::min(zmin, pairs[i].z);
    zmax = i == 0 ? pairs[i].z : std::max(zmax, pairs[i].z);
  }
  cv::Mat ramp(1, 256, CV_8UC1), turbo;
  for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = uint8_t(i);
  cv::applyColorMap(ramp, turbo, cv::COLORMAP_TURBO);
  const cv::Point2f shift(float(a.cols), 0);
  for (const PointPair& p : pairs) {
    const int k = zmax > zmin ? int(std::lround(255 * (p.z - zmin) / (zmax - zmin))) : 128;
    const cv::Vec3b c = turbo.at<cv::Vec3b>(0, k);
    const cv::Scalar colour(c[0], c[1], c[2]);
    cv::line(img, p.p1, p.p2 + shift, colour, 1, cv::LINE_AA);
    cv::circle(img, p.p1, 2, colour, -1, cv::LINE_AA);
    cv::circle(img, p.p2 + shift, 2, colour, -1, cv::LINE_AA);
  }
  io::WriteOutputFile(out, depth::EncodePng(out, img));
  std::printf("wrote %s (%zu point pairs, depth %.3f..%.3f m)\n", out.c_str(), pairs.size(), zmin,
              zmax);
  return 0;
}

}  // namespace

int RunDraw(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: kpaccel draw keypoints IMAGE DETECT.yml --out OUT.png\n"
      "       kpaccel draw matches IMAGE1 IMAGE2 POINTS.csv --out OUT.png\n\n"
      "subcommands:\n"
      "  keypoints  a detect file's keypoints on its frame\n"
      "  matches    a depth run's point pairs across its two frames\n\n"
      "`kpaccel draw keypoints --help`, `kpaccel draw matches --help` tell more.\n";
  return RunSubcommand(args, usage, {{"keypoints", DrawKeypoints}, {"matches", DrawMatches}});
}

}  // namespace kpa::cli
