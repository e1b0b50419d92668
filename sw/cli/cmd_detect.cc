// kpaccel detect IMAGE --out FILE.yml: one frame through a backend, written as the detect YAML.
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "golden/constants.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/cli/detect_options.h"
#include "sw/driver/backend.h"
#include "sw/io/detection_yaml.h"
#include "sw/io/frame_source.h"
#include "sw/io/image.h"

namespace kpa::cli {
namespace {

CommandSpec DetectSpec() {
  const Params defaults;
  CommandSpec spec;
  spec.name = "detect";
  spec.positional = "IMAGE";
  spec.min_positional = 0;  // IMAGE or --camera N
  spec.max_positional = 1;
  spec.description =
      "Detects ORB keypoints (FAST-9 on a 1.2 pyramid, 31-pixel border, best N by score with\n"
      "ties kept, intensity-centroid angle in B bins) and their 256-bit rotated BRIEF\n"
      "descriptors in IMAGE (any format OpenCV reads; colour is converted to grey), and writes\n"
      "them as OpenCV FileStorage YAML: nodes keypoints (cv::KeyPoint: pt in image pixels,\n"
      "octave = level, angle = bin * 360 / B degrees, response = FAST score), descriptors\n"
      "(N x 32 bytes, row i for keypoint i), angle_bins, width, height and the parameters.\n"
      "Keypoints are ordered by level, then y, then x: equal results give equal files.\n"
      "Frames from " +
      std::to_string(kMinWidth) + "x" + std::to_string(kMinHeight) + " to " +
      std::to_string(kMaxWidth) + "x" + std::to_string(kMaxHeight) +
      " pixels. IMAGE must be a regular file (a\n"
      "pipe or a device is refused without being opened); its size is read from its header\n"
      "and a larger one is refused before decoding; a PNG or JPEG that is cut short or\n"
      "corrupt (a bad chunk CRC, a missing end marker) is refused.\n"
      "With --camera N instead of IMAGE: the first frame of the camera /dev/videoN (V4L2\n"
      "through OpenCV), converted to grey.";
  spec.flags = DetectionOptions{}.Flags();
  spec.flags.push_back({"camera", "N", "detect on a frame of a camera (/dev/videoN) instead of IMAGE"});
  spec.flags.push_back({"threshold", "t",
                        "FAST threshold in grey levels, " + std::to_string(kMinThreshold) + ".." +
                            std::to_string(kMaxThreshold) + " (default " +
                            std::to_string(defaults.threshold) + ")"});
  spec.flags.push_back(
      {"bins", "B", "angle bins, 32 or 64 (default " + std::to_string(defaults.bins) + ")"});
  spec.flags.push_back({"out", "FILE.yml", "the YAML file to write (required; .yml or .yaml)"});
  spec.footer =
      "The output is written to a temporary file next to FILE.yml and renamed: on any error\n"
      "FILE.yml is left as it was. Exit status: 0 written, 1 IMAGE or FILE.yml failed,\n"
      "2 a wrong command line.\n"
      "example: kpaccel detect graf1.png --features 1000 --out graf1.yml";
  return spec;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int RunDetect(const std::vector<std::string>& raw) {
  const CommandSpec spec = DetectSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  if (!args.Has("camera") && args.positional().empty())
    throw UsageError("missing IMAGE (or --camera N)");
  if (args.Has("camera") && !args.positional().empty())
    throw UsageError("give either IMAGE or --camera N, not both");
  const int camera = CameraFlag(args);
  const std::string image_path =
      camera >= 0 ? "camera " + std::to_string(camera) : args.positional()[0];
  Params params;
  params.threshold = args.Int("threshold", params.threshold);
  params.bins = args.Int("bins", params.bins);
  params = DetectionOptions{}.ReadParams(args, params);

  if (!args.Has("out")) throw UsageError("--out FILE.yml is required");
  const std::string out = args.String("out", "");
  if (!EndsWith(out, ".yml") && !EndsWith(out, ".yaml"))
    throw UsageError("--out must name a .yml or .yaml file, got '" + out + "'");
  const std::unique_ptr<driver::Backend> backend = OpenBackend(args);
  const std::filesystem::path folder = std::filesystem::path(out).parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder))
    throw std::runtime_error(out + ": folder '" + folder.string() + "' does not exist");

  cv::Mat grey;
  if (camera >= 0) {
    const std::unique_ptr<io::FrameSource> cam = io::FrameSource::Camera(camera);
    if (!cam->Read(&grey)) throw std::runtime_error(image_path + ": gave no frame");
  } else {
    grey = io::ReadGreyImage(image_path, cv::Size(kMaxWidth, kMaxHeight));
  }
  const std::string size_error = CheckFrameSize(grey.cols, grey.rows);
  if (!size_error.empty()) throw std::invalid_argument(image_path + ": " + size_error);

  const driver::Detection d = backend->Detect(grey, params);
  io::WriteDetection(out, d);

  std::vector<int> per_level(params.levels, 0);
  for (const golden::Keypoint& k : d.keypoints) ++per_level[k.level];
  std::printf("%s: %dx%d, backend %s, %d levels, threshold %d, %d bins\n", image_path.c_str(),
              d.width, d.height, backend->Name().c_str(), params.levels, params.threshold,
              params.bins);
  for (int k = 0; k < params.levels; ++k)
    std::printf("  level %d  %4dx%-4d  %5d keypoints\n", k, LevelExtent(d.width, k),
                LevelExtent(d.height, k), per_level[k]);
  std::printf("  total %zu keypoints (%d wanted)", d.keypoints.size(), params.features);
  if (d.dropped > 0 || d.flags != 0)
    std::printf(", device dropped %lld, flags 0x%x", static_cast<long long>(d.dropped),
                static_cast<unsigned>(d.flags));
  std::printf("\nwrote %s\n", out.c_str());
  return 0;
}

}  // namespace kpa::cli
