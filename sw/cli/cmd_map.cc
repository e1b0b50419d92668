// kpaccel map build IMAGES... --calib camera.yml --baseline B --out map.yml: a localization map
// from keyframes. kpaccel map filter MAP --out OUT: the map without duplicate points.
// kpaccel map export MAP --ply OUT.ply [--cameras on]: the map as a point cloud for viewers.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "golden/constants.h"
#include "sw/calib/calib.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/cli/detect_options.h"
#include "sw/driver/backend.h"
#include "sw/io/image.h"
#include "sw/io/output_file.h"
#include "sw/map/build.h"
#include "sw/map/export.h"
#include "sw/map/filter.h"
#include "sw/map/map.h"

namespace kpa::cli {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string RequireYamlOut(const Args& args) {
  if (!args.Has("out")) throw UsageError("--out FILE.yml is required");
  const std::string out = args.String("out", "");
  if (!EndsWith(out, ".yml") && !EndsWith(out, ".yaml"))
    throw UsageError("--out must name a .yml or .yaml file, got '" + out + "'");
  const std::filesystem::path folder = std::filesystem::path(out).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw std::runtime_error(out + ": folder '" + folder.string() + "' does not exist");
  return out;
}

CommandSpec BuildSpec() {
  CommandSpec spec;
  spec.name = "map build";
  spec.positional = "IMAGES...";
  spec.min_positional = 2;
  spec.max_positional = 1000;
  spec.description =
      "Builds a localization map from keyframe images of one camera, in order: the first two\n"
      "by the two-view depth pipeline (5-point essential matrix in RANSAC, optimal\n"
      "triangulation, metric scale from --baseline, the distance the camera moved between\n"
      "them), every further one registered by P3P in RANSAC against the points its\n"
      "predecessor sees, new points triangulated with its predecessor, then a bundle\n"
      "adjustment of every pose and point (Ceres, Huber loss, first keyframe fixed). The\n"
      "map frame is the first keyframe's camera; units are metres. Prints the reprojection\n"
      "error before and after the adjustment. The map file format is described in\n"
      "sw/map/map.h (OpenCV YAML, versioned, with a checksum).";
  spec.flags = {
      {"calib", "camera.yml", "the camera (OpenCV calibration YAML; required)"},
      {"baseline", "B", "metres between the first two keyframes' cameras (required, > 0)"},
      {"out", "map.yml", "the map file to write (required)"},
  };
  const std::vector<Flag> detection = DetectionOptions{}.Flags();
  spec.flags.insert(spec.flags.end(), detection.begin(), detection.end());
  spec.footer =
      "Exit status: 0 written, 1 an input failed or the geometry did not hold (the message\n"
      "says which keyframe), 2 a wrong command line.\n"
      "example: kpaccel map build kf*.png --calib camera.yml --baseline 0.2 --out map.yml";
  return spec;
}

CommandSpec FilterSpec() {
  const map::FilterOptions d;
  CommandSpec spec;
  spec.name = "map filter";
  spec.positional = "MAP";
  spec.min_positional = spec.max_positional = 1;
  spec.description =
      "Merges map points that are one feature seen several times: descriptor distance and 3D\n"
      "distance both below the bounds, and no keyframe that observed both (two keypoints of\n"
      "one image are two features). A merged point is the observation-weighted mean of its\n"
      "cluster; observation counts add up. Prints the point counts before and after.";
  spec.flags = {
      {"out", "FILE.yml", "the filtered map to write (required)"},
      {"max-descriptor-distance", "bits",
       "Hamming bound, 0..256 (default " + std::to_string(d.max_descriptor_distance) + ")"},
      {"max-distance", "m", "3D bound, metres, > 0 (default 0.01)"},
  };
  spec.footer = "Exit status: 0 written, 1 MAP or FILE.yml failed, 2 a wrong command line.";
  return spec;
}

CommandSpec ExportSpec() {
  CommandSpec spec;
  spec.name = "map export";
  spec.positional = "MAP";
  spec.min_positional = spec.max_positional = 1;
  spec.description =
      "Writes the map's points as an ASCII PLY (format ascii 1.0) for point-cloud viewers\n"
      "(MeshLab, CloudCompare, Open3D): one vertex a point, x y z in metres in the map frame\n"
      "(the first keyframe's camera: x right, y down, z forward) with 6 decimals, its colour\n"
      "(uchar red green blue) and its observation count (uint observations). The colour\n"
      "goes by the observation count n, with M the map's largest count and\n"
      "t = (n - 2) / (M - 2) clamped to 0..1: blue (0 0 255) at t = 0, a point seen by 2\n"
      "keyframes; green (0 255 0) at t = 0.5; red (255 0 0) at t = 1, the points seen by M\n"
      "keyframes; linear in between (blue to green, then green to red). With --cameras on every\n"
      "keyframe's camera is added as a frustum: 5 vertices (its centre C = -R^T t, then the\n"
      "image corners (0,0), (w,0), (w,h), (0,h) through the camera matrix, distortion left\n"
      "out, at a depth of a tenth of the median depth of the points in their reference\n"
      "keyframes) in magenta (255 0 255) with observations 0, after the points, and 8 edges\n"
      "(element edge, int vertex1 vertex2: the centre to each corner, the corners around the\n"
      "image). The header comments give the counts, the ramp and the frustum depth.";
  spec.flags = {
      {"ply", "OUT.ply", "the PLY file to write (required)"},
      {"cameras", "on|off", "add the keyframes' cameras as frusta (default off)"},
  };
  spec.footer =
      "Exit status: 0 written, 1 MAP or OUT.ply failed, 2 a wrong command line.\n"
      "example: kpaccel map export map.yml --ply map.ply --cameras on";
  return spec;
}

int MapBuild(const std::vector<std::string>& raw) {
  const CommandSpec spec = BuildSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  if (!args.Has("calib")) throw UsageError("--calib camera.yml is required");
  if (!args.Has("baseline")) throw UsageError("--baseline B (metres) is required");
  map::BuildOptions options;
  options.baseline = args.Double("baseline", 0);
  if (!(options.baseline > 0))
    throw UsageError("--baseline must be > 0 metres, got " + args.String("baseline", ""));
  const std::string out = RequireYamlOut(args);
  const Params params = DetectionOptions{}.ReadParams(args);
  const std::unique_ptr<driver::Backend> backend = OpenBackend(args);
  const calib::Camera camera = calib::ReadCamera(args.String("calib", ""));
  std::vector<cv::Mat> images;
  std::vector<match::Features> features;
  std::vector<std::string> names;
  for (const std::string& path : args.positional()) {
    const cv::Mat grey = io::ReadGreyImage(path, cv::Size(kMaxWidth, kMaxHeight));
    if (grey.cols != camera.width || grey.rows != camera.height)
      throw std::invalid_argument(path + ": " + std::to_string(grey.cols) + "x" +
                                  std::to_string(grey.rows) + ", the calibration is for " +
                                  std::to_string(camera.width) + "x" +
                                  std::to_string(camera.height) + " images");
    const driver::Detection d = backend->Detect(grey, params);
    images.push_back(grey);
    features.push_back(match::FeaturesFromKeypoints(d.keypoints, d.descriptors));
    names.push_back(std::filesystem::path(path).filename().string());
  }
  map::BuildReport r;
  const map::Map m = map::BuildMap(images, features, names, camera, options, &r);
  map::WriteMap(out, m);
  std::printf("%d keyframes, backend %s, %d features a frame\n", r.keyframes,
              backend->Name().c_str(), params.features);
  for (size_t k = 0; k < names.size(); ++k)
    std::printf("  %-24s %s %d\n", names[k].c_str(),
                k < 2 ? "two-view points" : "registration inliers", r.registration_inliers[k]);
  std::printf(
      "%d points, %d observations\nreprojection error before bundle adjustment: RMS %.3f px, "
      "median %.3f px\nreprojection error after bundle adjustment:  RMS %.3f px, median %.3f "
      "px\n%d observations above %.1f px and %d points left with one view dropped\n",
      r.points, r.observations, r.rms_before, r.median_before, r.rms_after, r.median_after,
      r.dropped_observations, options.max_reprojection, r.dropped_points);
  for (const auto& [stage, ms] : r.ms) std::printf("  %-18s %8.1f ms\n", stage.c_str(), ms);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

int MapFilter(const std::vector<std::string>& raw) {
  const CommandSpec spec = FilterSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  map::FilterOptions o;
  o.max_descriptor_distance = args.Int("max-descriptor-distance", o.max_descriptor_distance);
  o.max_distance = args.Double("max-distance", o.max_distance);
  const std::string bad = o.Check();
  if (!bad.empty()) throw UsageError(bad);
  const std::string out = RequireYamlOut(args);
  const map::Map m = map::ReadMap(args.positional()[0]);
  map::FilterReport r;
  const map::Map f = map::FilterMap(m, o, &r);
  map::WriteMap(out, f);
  std::printf("points before %d, after %d (%d clusters of duplicates merged)\nwrote %s\n", r.before,
              r.after, r.clusters_merged, out.c_str());
  return 0;
}

int MapExport(const std::vector<std::string>& raw) {
  const CommandSpec spec = ExportSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  const std::string on = args.String("cameras", "off");
  if (on != "on" && on != "off") throw UsageError("--cameras must be on or off, got '" + on + "'");
  const bool cameras = on == "on";
  if (!args.Has("ply")) throw UsageError("--ply OUT.ply is required");
  const std::string out = args.String("ply", "");
  if (!EndsWith(out, ".ply")) throw UsageError("--ply must name a .ply file, got '" + out + "'");
  const std::filesystem::path folder = std::filesystem::path(out).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw std::runtime_error(out + ": folder '" + folder.string() + "' does not exist");
  const map::Map m = map::ReadMap(args.positional()[0]);
  map::PlyReport r;
  const std::string text = map::PlyText(m, cameras, &r);
  // Through an OutputFile (sw/io/output_file.h): OUT.ply is the whole new file or left as it was.
  io::WriteOutputFile(out, text);
  std::printf("wrote %s (%d points, %d cameras)\n", out.c_str(), r.points, r.cameras);
  return 0;
}

}  // namespace

int RunMap(const std::vector<std::string>& args) {
  const std::string usage =
      "usage: kpaccel map build IMAGES... --calib camera.yml --baseline B --out map.yml\n"
      "       kpaccel map filter MAP --out FILE.yml\n"
      "       kpaccel map export MAP --ply OUT.ply [--cameras on]\n\n"
      "subcommands:\n"
      "  build   a localization map from keyframe images\n"
      "  filter  the map without duplicate points\n"
      "  export  the map's points (and cameras) as a PLY point cloud for viewers\n\n"
      "`kpaccel map build --help`, `kpaccel map filter --help`, `kpaccel map export --help`\n"
      "tell more.\n";
  return RunSubcommand(args, usage,
                       {{"build", MapBuild}, {"filter", MapFilter}, {"export", MapExport}});
}

}  // namespace kpa::cli
