// Prints the depth accuracy table of docs/depth.md: median relative depth error of the box's
// points per (distance, baseline) for this project's pipeline and an OpenCV-only pipeline.
//   depth_table [features] [backend]   (defaults: 2000, golden; backend "orb" = cv::ORB)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "testbench/depth/thesis_scene.h"

using namespace kpa;

int main(int argc, char** argv) {
  const int features = argc > 1 ? std::atoi(argv[1]) : testbench::kTableFeatures;
  const std::string backend = argc > 2 ? argv[2] : "golden";
  const testbench::Detector detect = backend == "orb"
                                         ? testbench::OrbDetector(features)
                                         : testbench::BackendDetector(backend, features);
  depth::Options opt;
  depth::Options lin = opt;
  lin.triangulation = geometry::Triangulation::kLinear;
  depth::Options nosub = opt;
  nosub.subpixel.enabled = false;
  depth::Options eight = opt;
  eight.method = depth::Method::kFundamental;
  depth::Options thesis = eight;  // the thesis's path: 8-point F, linear, no sub-pixel
  thesis.triangulation = geometry::Triangulation::kLinear;
  thesis.subpixel.enabled = false;
  std::printf(
      "| distance m | baseline m | disparity px | ours | ours, linear | ours, no sub-pixel "
      "| ours, 8-point F | 8-point F, linear, no sub-pixel | OpenCV only |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  auto cell = [](const testbench::CellError& e) {
    static char buf[12][64];
    static int k = 0;
    char* b = buf[k++ % 12];
    if (!e.has_result)
      std::snprintf(b, 64, "%s", e.status.c_str());
    else if (e.status == "ok")
      std::snprintf(b, 64, "%.3f%%", 100 * e.median_rel_error);
    else
      std::snprintf(b, 64, "%.3f%% (%s)", 100 * e.median_rel_error, e.status.c_str());
    return b;
  };
  for (double d : testbench::TableDistances())
    for (double b : testbench::TableBaselines()) {
      if (!testbench::CellInTable(d, b)) continue;
      const testbench::CellFrames f = testbench::RenderCell(d, b);
      const auto ours = testbench::RunOurs(f, detect, opt);
      const auto ol = testbench::RunOurs(f, detect, lin);
      const auto on = testbench::RunOurs(f, detect, nosub);
      const auto e8 = testbench::RunOurs(f, detect, eight);
      const auto th = testbench::RunOurs(f, detect, thesis);
      const auto cv = testbench::RunOpenCv(f, features);
      std::printf("| %g | %g | %.1f | %s | %s | %s | %s | %s | %s |\n", d, b, f.nominal_disparity,
                  cell(ours), cell(ol), cell(on), cell(e8), cell(th), cell(cv));
      std::fflush(stdout);
    }
  return 0;
}
