// Localization speed: matching + PnP (RANSAC and refinement) per frame against a 1,000-point
// map, global and tracking, on one core. Frames and map from the synthetic sequence
// (sw/scene/sequence.h); the detection is done beforehand and not timed.
//   build-map/testbench/map/map_bench
#include <algorithm>
#include <memory>
#include <numeric>
#include <random>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "sw/driver/backend.h"
#include "sw/map/build.h"
#include "sw/map/localize.h"
#include "testbench/map/sequence.h"

namespace kpa::map {
namespace {

constexpr int kMapPoints = 1000;

struct Data {
  Map map;
  std::vector<match::Features> frames;  // consecutive frames, played forwards then backwards
};

const Data& GetData() {
  static const Data data = [] {
    cv::setNumThreads(1);
    Data d;
    const testbench::SequenceOptions o;
    const testbench::Sequence seq = testbench::MakeSequence(o);
    auto backend = driver::MakeBackend("golden");
    Params params;
    params.features = 1000;
    auto detect = [&](const cv::Mat& img) {
      const driver::Detection det = backend->Detect(img, params);
      return match::FeaturesFromKeypoints(det.keypoints, det.descriptors);
    };
    const std::vector<int> kf = testbench::KeyframeIndices(o.frames, 12);
    std::vector<cv::Mat> images;
    std::vector<match::Features> features;
    std::vector<std::string> names;
    for (int k : kf) {
      images.push_back(testbench::RenderFrame(seq, k, o));
      features.push_back(detect(images.back()));
      names.push_back(std::to_string(k));
    }
    BuildOptions bo;
    bo.baseline = testbench::PoseInMap(seq, kf[1], kf[0]).Center().norm();
    const Map full =
        BuildMap(images, features, names, testbench::CalibCamera(seq.camera), bo, nullptr);
    // A seeded random subset of kMapPoints points.
    std::vector<int> idx(full.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::shuffle(idx.begin(), idx.end(), std::mt19937_64(1));
    idx.resize(std::min<size_t>(idx.size(), kMapPoints));
    std::sort(idx.begin(), idx.end());
    d.map = full;
    d.map.points.clear();
    d.map.normals.clear();
    d.map.observations.clear();
    d.map.observed_by.clear();
    d.map.reference.clear();
    d.map.descriptors = cv::Mat(0, 32, CV_8U);
    for (int i : idx) {
      d.map.points.push_back(full.points[i]);
      d.map.normals.push_back(full.normals[i]);
      d.map.observations.push_back(full.observations[i]);
      d.map.observed_by.push_back(full.observed_by[i]);
      d.map.reference.push_back(full.reference[i]);
      d.map.descriptors.push_back(full.descriptors.row(i));
    }
    for (int i = 120; i < 160; ++i) d.frames.push_back(detect(testbench::RenderFrame(seq, i, o)));
    return d;
  }();
  return data;
}

void Localize(benchmark::State& state, bool tracking) {
  const Data& d = GetData();
  LocalizeOptions o;
  o.tracking = tracking;
  Localizer loc(d.map, o);
  const int n = int(d.frames.size());
  int64_t i = 0, valid = 0, inliers = 0;
  double candidates = 0;
  for (auto _ : state) {
    const int64_t k = i % (2 * n);
    const FrameResult r = loc.Process(d.frames[k < n ? k : 2 * n - 1 - k]);
    benchmark::DoNotOptimize(r.pose.t);
    valid += r.valid;
    inliers += r.inliers;
    candidates += r.candidates;
    ++i;
  }
  state.SetItemsProcessed(i);
  state.counters["fps"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
  state.counters["valid_pct"] = 100.0 * valid / std::max<int64_t>(1, i);
  state.counters["inliers"] = double(inliers) / std::max<int64_t>(1, valid);
  state.counters["map_points_matched"] = candidates / std::max<int64_t>(1, i);
  state.counters["map_points"] = d.map.size();
}

void BM_LocalizeGlobal(benchmark::State& state) {
  Localize(state, false);
}
void BM_LocalizeTracking(benchmark::State& state) {
  Localize(state, true);
}
BENCHMARK(BM_LocalizeGlobal)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_LocalizeTracking)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace kpa::map

BENCHMARK_MAIN();
