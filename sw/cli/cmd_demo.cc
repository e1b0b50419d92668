// kpaccel demo: `kpaccel detect` on a sample image with default parameters, into a folder.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "golden/constants.h"
#include "sw/cli/args.h"
#include "sw/cli/commands.h"

namespace kpa::cli {
namespace {

CommandSpec DemoSpec() {
  CommandSpec spec;
  spec.name = "demo";
  const Params d;
  spec.description = "Runs `kpaccel detect` with its defaults (" + std::to_string(d.levels) +
                     " levels, " + std::to_string(d.features) + " keypoints, threshold " +
                     std::to_string(d.threshold) + ",\n" + std::to_string(d.bins) +
                     " angle bins, golden backend) on a sample image, writes the YAML into a\n"
                     "folder and prints the keypoints found per level and where the output went.";
  spec.flags = {
      {"image", "FILE", std::string("the image (default ") + KPA_SAMPLE_DATA + "/graf1.png)"},
      {"out", "DIR",
       "the folder to write IMAGE-NAME.yml into, created if missing "
       "(default ./kpaccel-demo)"},
  };
  spec.footer = "Exit status: 0 done, 1 the image or the folder failed, 2 a wrong command line.";
  return spec;
}

}  // namespace

int RunDemo(const std::vector<std::string>& raw) {
  const CommandSpec spec = DemoSpec();
  const Args args(spec, raw);
  if (args.help()) {
    std::fputs(HelpText(spec).c_str(), stdout);
    return 0;
  }
  const std::string image = args.String("image", std::string(KPA_SAMPLE_DATA) + "/graf1.png");
  const std::filesystem::path folder = args.String("out", "kpaccel-demo");
  std::filesystem::create_directories(folder);
  const std::filesystem::path out =
      folder / (std::filesystem::path(image).stem().string() + ".yml");
  const int status = RunDetect({image, "--out", out.string()});
  if (status == 0)
    std::printf("demo output: %s (OpenCV FileStorage YAML; read it with cv::FileStorage)\n",
                std::filesystem::absolute(out).string().c_str());
  return status;
}

}  // namespace kpa::cli
