// kpaccel: the command-line front of the keypoint accelerator's host software.
// Every command is one row of kCommands and one file cmd_<name>.cc (see commands.h).
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "sw/cli/args.h"
#include "sw/cli/commands.h"

namespace kpa::cli {
namespace {

struct Command {
  const char* name;
  const char* summary;  // one line for `kpaccel --help`
  int (*run)(const std::vector<std::string>& args);
};

// The commands, in the order `kpaccel --help` lists them.
const Command kCommands[] = {
    {"detect", "keypoints and descriptors of one image, written as OpenCV YAML", RunDetect},
    {"depth", "metric depth of the keypoints matched between two frames (or a video)", RunDepth},
    {"calibrate", "camera intrinsics from chessboard views, written as OpenCV YAML", RunCalibrate},
    {"map", "build a localization map (build), merge duplicates (filter), export a PLY (export)",
     RunMap},
    {"localize", "camera pose of every frame in a map, with an AR overlay", RunLocalize},
    {"draw", "a detect file's keypoints or a depth run's matches as PNG (keypoints, matches)",
     RunDraw},
    {"scene", "render the synthetic sequence: frames, camera, exact trajectory (render)", RunScene},
    {"demo", "depth of the built-in synthetic scene, against its exact ground truth", RunDemo},
};

void PrintOverview() {
  std::printf(
      "usage: kpaccel COMMAND [arguments] [options]\n\n"
      "Host software of the kpaccel keypoint accelerator (ORB-class: multi-scale FAST-9,\n"
      "orientation, rotated BRIEF), bit-exact across its golden model and hardware models.\n\n"
      "commands:\n");
  for (const Command& c : kCommands) std::printf("  %-12s %s\n", c.name, c.summary);
  std::printf(
      "\n`kpaccel COMMAND --help` (or `kpaccel help COMMAND`) tells more about one command.\n"
      "Exit status: 0 success, 1 an input or output failed, 2 a wrong command line.\n");
}

const Command* FindCommand(const std::string& name) {
  for (const Command& c : kCommands)
    if (name == c.name) return &c;
  return nullptr;
}

int UnknownCommand(const std::string& name) {
  std::string names;
  for (const Command& c : kCommands) names += (names.empty() ? "" : ", ") + std::string(c.name);
  std::fprintf(stderr, "kpaccel: unknown command '%s'; commands: %s (see kpaccel --help)\n",
               name.c_str(), names.c_str());
  return 2;
}

int Main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" ||
      (args[0] == "help" && args.size() == 1)) {
    PrintOverview();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "help") {
    const Command* c = FindCommand(args[1]);
    return c ? c->run({"--help"}) : UnknownCommand(args[1]);
  }
  const Command* c = FindCommand(args[0]);
  if (c == nullptr) return UnknownCommand(args[0]);
  try {
    return c->run(std::vector<std::string>(args.begin() + 1, args.end()));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kpaccel %s: %s\n", c->name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kpaccel %s: %s\n", c->name, e.what());
    return 1;
  }
}

}  // namespace
}  // namespace kpa::cli

int main(int argc, char** argv) {
  return kpa::cli::Main(argc, argv);
}
