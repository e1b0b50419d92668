// kpaccel demo (what `make demo` runs): the built-in synthetic scene through the whole depth
// pipeline, and the depth error against the scene's exact ground truth.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "sw/cli/args.h"
#include "sw/cli/commands.h"
#include "sw/cli/detect_options.h"
#include "sw/depth/depth.h"
#include "sw/depth/output.h"
#include "sw/driver/backend.h"
#include "sw/io/output_file.h"
#include "sw/scene/scene.h"

namespace kpa::cli {
namespace {

// The demo detects a fixed number of keypoints on its fixed scene: no --features.
constexpr int kDemoFeatures = 2000;
constexpr DetectionOptions kDetection{/*features=*/false};

CommandSpec DemoSpec() {
  CommandSpec spec;
  spec.name = "demo";
  spec.description =
      "Renders the built-in synthetic scene (a textured box 2 m in front of the camera, a\n"
      "textured wall at 4 m; 640x480, fx = fy = 951 px, sensor noise sigma 2 grey levels) from\n"
      "two positions 0.1 m apart sideways, runs `kpaccel depth` on the pair (" +
      std::to_string(kDemoFeatures) +
      " keypoints,\n"
      "5-point pose, optimal triangulation, sub-pixel matches) and prints the depth error of\n"
      "the points against the scene's exact depth. Needs no file from outside the build.";
  spec.flags = kDetection.Flags();
  spec.flags.push_back(
      {"out", "DIR", "folder for the frames and the depth outputs (default ./kpaccel-demo)"});
  spec.footer =
      "Exit status: 0 done and the median depth error is below 1%, 1 the output failed or the\n"
      "error is above 1%, 2 a wrong command line.";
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
  Params params;
  params.features = kDemoFeatures;
  params = kDetection.ReadParams(args, params);
  const std::unique_ptr<driver::Backend> backend = OpenBackend(args);
  const std::string out = args.String("out", "kpaccel-demo");

  const double distance = 2.0, baseline = 0.1;
  const scene::Scene world = scene::BoxBeforeWall(distance);
  const scene::Camera camera;
  const scene::Pose p1 = scene::Pose::FromCenter(cv::Vec3d(-baseline / 2, 0, 0));
  const scene::Pose p2 = scene::Pose::FromCenter(cv::Vec3d(baseline / 2, 0, 0));
  scene::RenderOptions ro;
  ro.noise_sigma = 2;
  ro.seed = 1;
  const cv::Mat f1 = scene::Render(world, camera, p1, ro).image;
  ro.seed = 2;
  const cv::Mat f2 = scene::Render(world, camera, p2, ro).image;
  // The frames and the depth outputs are one set (sw/io/output_file.h), replaced together.
  io::OutputSet set;
  set.CreateFolder(out);
  for (const auto& [name, frame] : {std::pair{"/frame1.png", &f1}, std::pair{"/frame2.png", &f2}})
    set.Put(out + name, depth::EncodePng(out + name, *frame));

  const driver::Detection d1 = backend->Detect(f1, params), d2 = backend->Detect(f2, params);
  calib::Camera cam;
  cam.width = camera.width;
  cam.height = camera.height;
  cam.K = camera.K;
  depth::Options o;
  o.baseline = baseline;
  const depth::Result r =
      depth::EstimateDepth(f1, f2, match::FeaturesFromKeypoints(d1.keypoints, d1.descriptors),
                           match::FeaturesFromKeypoints(d2.keypoints, d2.descriptors), cam, o);
  depth::AddOutputs(&set, out, f2, r, backend->Name());
  set.Commit();

  std::vector<double> err[2];
  for (const depth::Point& p : r.points) {
    const scene::Hit h = scene::Trace(world, camera, p1, p.x1);
    if (!h.hit) continue;
    err[h.label == scene::kBoxLabel ? 0 : 1].push_back(std::abs(p.X.z() - h.depth) / h.depth);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  std::printf(
      "kpaccel demo: box at %.1f m, wall at %.1f m, camera moved %.2f m sideways "
      "(backend %s)\n",
      distance, 2 * distance, baseline, backend->Name().c_str());
  std::printf("status %s: %s\n", depth::StatusName(r.status), r.message.c_str());
  std::printf(
      "%d/%d keypoints, %d matches, %d pose inliers, %d points; rotation %.4f deg, "
      "t = (%.4f, %.4f, %.4f) m\n",
      r.counts.keypoints1, r.counts.keypoints2, r.counts.matches, r.counts.pose_inliers,
      r.counts.points, r.rotation_deg, r.pose.t.x(), r.pose.t.y(), r.pose.t.z());
  const double eb = median(err[0]), ew = median(err[1]);
  std::printf(
      "depth error against ground truth (median |Z - Z_true| / Z_true): box %.3f%% "
      "(%zu points), wall %.3f%% (%zu points)\n",
      100 * eb, err[0].size(), 100 * ew, err[1].size());
  double ms = 0;
  for (const auto& m : r.ms) ms += m.second;
  std::printf(
      "matching to triangulation: %.1f ms; wrote %s/{frame1.png, frame2.png, points.csv, "
      "points.ply, depth.png, summary.json}\n",
      ms, std::filesystem::absolute(out).string().c_str());
  return r.status == depth::Status::kOk && eb <= 0.01 && ew <= 0.01 ? 0 : 1;
}

}  // namespace kpa::cli
