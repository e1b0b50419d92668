// The detection options of every command that runs the detector (detect, depth, map build,
// localize, demo): --levels, --features, --backend and --device, declared once with one help
// text each, and read into the driver's Params and a backend with one set of checks and
// messages.
#pragma once

#include <memory>
#include <vector>

#include "golden/constants.h"
#include "sw/cli/args.h"
#include "sw/driver/backend.h"

namespace kpa::cli {

struct DetectionOptions {
  // --features N, with kDefaultFeatures as its default; false for a command that detects a
  // fixed number of keypoints and has no --features (demo).
  bool features = true;

  // --levels, --features (when taken), --backend, --device, in the order --help lists them.
  std::vector<Flag> Flags() const;

  // `params` (the command's own fields set: detect's threshold and bins, demo's features) with
  // --levels and --features read onto it and checked: UsageError for a value that is not an
  // integer ("--levels must be an integer, got 'x'") or out of range (Params::Check's line,
  // "levels must be 1..8, got 9").
  Params ReadParams(const Args& args, Params params = {}) const;
};

// The backend --backend (default golden) names, given --device: UsageError for an unknown
// name, a device missing or given to a backend without one (driver::MakeBackend's line);
// std::runtime_error when the device cannot be opened or is busy. What the device refuses
// when it detects (more levels than its MAX_LEVELS, a frame over its MAX_FRAME, device memory
// too small) is the std::invalid_argument of Backend::Detect: main prints its one line and
// exits 1, before the command has written anything.
std::unique_ptr<driver::Backend> OpenBackend(const Args& args);

// --camera N of the commands that take frames from a camera: -1 when not given; UsageError
// when N is not a camera number (0..io::FrameSource::kMaxCamera).
int CameraFlag(const Args& args);

}  // namespace kpa::cli
