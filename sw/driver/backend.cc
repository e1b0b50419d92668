// The backend registry and the golden backend.
#include "sw/driver/backend.h"
#include "sw/driver/csim_backend.h"
#include "sw/driver/mmio_backend.h"
#include "sw/driver/rtl_backend.h"

#include <functional>
#include <stdexcept>
#include <utility>

namespace kpa::driver {
namespace {

// The golden model (OpenCV) behind the Backend interface.
class GoldenBackend : public Backend {
 public:
  std::string Name() const override { return "golden"; }
  Detection Detect(const cv::Mat& grey, const Params& params) override {
    golden::Result r = golden::Run(grey, params);
    Detection d;
    d.width = r.width;
    d.height = r.height;
    d.params = r.params;
    d.keypoints = std::move(r.kept);
    d.descriptors = r.descriptors;
    return d;
  }
};

struct Entry {
  const char* name;
  bool needs_device;
  std::function<std::unique_ptr<Backend>(const BackendOptions&)> make;
};

// Every backend, in the order --help lists them. Adding one is one line here.
const std::vector<Entry>& Registry() {
  static const std::vector<Entry> backends = {
      {"golden", false, [](const BackendOptions&) { return std::make_unique<GoldenBackend>(); }},
      {"csim", false, [](const BackendOptions&) { return MakeCsimBackend(); }},
      {"mmio", true, [](const BackendOptions& o) { return MakeMmioBackend(o.device); }},
      {"rtl", true, [](const BackendOptions& o) { return MakeRtlBackend(o.device); }},
  };
  return backends;
}

}  // namespace

std::vector<std::string> BackendNames(bool with_device) {
  std::vector<std::string> names;
  for (const Entry& e : Registry())
    if (with_device || !e.needs_device) names.push_back(e.name);
  return names;
}

std::unique_ptr<Backend> MakeBackend(const std::string& name, const BackendOptions& options) {
  std::string available;
  for (const Entry& e : Registry()) {
    available += (available.empty() ? "" : ", ") + std::string(e.name);
    if (name != e.name) continue;
    if (!e.needs_device && !options.device.empty())
      throw std::invalid_argument("--device applies to a backend with a device (mmio), not to " +
                                  name);
    return e.make(options);
  }
  throw std::invalid_argument("unknown backend '" + name + "'; available: " + available);
}

}  // namespace kpa::driver
