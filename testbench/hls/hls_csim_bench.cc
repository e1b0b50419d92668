// C-simulation speed of the HLS top (kpa_accel) on seeded random scenes, for users of the csim
// backend: `cmake --build build --target benchmarks && build/testbench/hls/hls_csim_bench`.
#include <benchmark/benchmark.h>

#include "testbench/common/testutil.h"
#include "testbench/hls/hls_run.h"

namespace {

void BM_CsimFrame(benchmark::State& state) {
  const int w = int(state.range(0)), h = int(state.range(1));
  const cv::Mat scene = kpa::testutil::RandomScene(w, h, 7);
  kpa::Params p;
  p.features = 2000;
  size_t keypoints = 0;
  for (auto _ : state) {
    const kpa::hls::test::RunOutput out = kpa::hls::test::RunKernel(scene, p);
    keypoints = out.records.size();
    benchmark::DoNotOptimize(keypoints);
  }
  state.counters["keypoints"] = double(keypoints);
  state.counters["pixels/s"] =
      benchmark::Counter(double(w) * h, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_CsimFrame)->Args({640, 480})->Args({1920, 1080})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
