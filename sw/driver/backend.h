// The backends that compute a frame's keypoints and descriptors: golden (OpenCV), csim (the
// HLS C++), rtl (Verilator model) and mmio (a board). Every backend returns the same
// Detection for the same frame and parameters, bit for bit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "golden/constants.h"
#include "golden/golden.h"

namespace kpa::driver {

// What a backend returns for one frame.
struct Detection {
  int width = 0, height = 0;
  Params params;
  std::vector<golden::Keypoint> keypoints;  // canonical order (level, y, x)
  cv::Mat descriptors;                      // keypoints.size() x 32, CV_8U
  int64_t dropped = 0;  // keypoints the output buffer had no room for (never silent)
  uint32_t flags = 0;   // device status flags (0 on the golden backend)
};

class Backend {
 public:
  virtual ~Backend() = default;
  virtual std::string Name() const = 0;
  // Throws std::invalid_argument for a frame or parameters outside the contract, and
  // std::runtime_error for a device failure; never returns a partial result silently.
  virtual Detection Detect(const cv::Mat& grey, const Params& params) = 0;
};

// The names MakeBackend accepts, in the order --help lists them: by default those that need
// no BackendOptions::device (golden, csim); with `with_device` also those that do (mmio), for
// commands that take --device.
std::vector<std::string> BackendNames(bool with_device = false);

// What a backend may need beyond its name.
struct BackendOptions {
  // The device of the register-level backends (mmio): see OpenBus in sw/driver/mapped_bus.h.
  // Empty: the environment variable KPA_DEVICE, if set.
  std::string device;
};

// Throws std::invalid_argument naming the backends available when `name` is not one, or when
// the backend needs an option it was not given or is given one it does not use (a device for
// golden or csim); std::runtime_error when its device cannot be opened.
std::unique_ptr<Backend> MakeBackend(const std::string& name, const BackendOptions& options = {});

}  // namespace kpa::driver
