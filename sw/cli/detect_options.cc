#include "sw/cli/detect_options.h"

#include <stdexcept>
#include <string>

#include "sw/io/frame_source.h"

namespace kpa::cli {

std::vector<Flag> DetectionOptions::Flags() const {
  const Params defaults;
  std::vector<Flag> flags = {
      {"levels", "n",
       "pyramid levels, 1.." + std::to_string(kMaxLevels) + " (default " +
           std::to_string(defaults.levels) + ")"},
  };
  if (features)
    flags.push_back({"features", "N",
                     "keypoints wanted over all levels, 1.." + std::to_string(kMaxFeatures) +
                         " (default " + std::to_string(kDefaultFeatures) + ")"});
  flags.push_back({"backend", "NAME",
                   "what computes it: " + Join(driver::BackendNames(/*with_device=*/true)) +
                       " (default golden); rtl runs the\nVerilator model of the RTL top in this "
                       "process (some 5 s for 640x480)"});
  flags.push_back({"device", "DEV",
                   "for mmio: /dev/uioN, /dev/mem:REGS:MEM:BYTES, or model:DIR (the C-sim\n"
                   "register model on files in DIR); default $KPA_DEVICE"});
  return flags;
}

Params DetectionOptions::ReadParams(const Args& args, Params params) const {
  params.levels = args.Int("levels", params.levels);
  if (features) params.features = args.Int("features", kDefaultFeatures);
  const std::string bad = params.Check();
  if (!bad.empty()) throw UsageError(bad);
  return params;
}

std::unique_ptr<driver::Backend> OpenBackend(const Args& args) {
  try {
    return driver::MakeBackend(args.String("backend", "golden"), {args.String("device", "")});
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

int CameraFlag(const Args& args) {
  if (!args.Has("camera")) return -1;
  const int n = args.Int("camera", -1);
  if (n < 0 || n > io::FrameSource::kMaxCamera)
    throw UsageError("--camera must be 0.." + std::to_string(io::FrameSource::kMaxCamera) +
                     ", got " + args.String("camera", ""));
  return n;
}

}  // namespace kpa::cli
