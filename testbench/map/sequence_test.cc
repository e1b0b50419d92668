// Localization on the 300-frame synthetic sequence (sw/scene/sequence.h): the map built
// from 12 of its keyframes with the golden backend, then every frame localized. Registered as
// one CTest test: the frames are rendered and detected once for all the cases here.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "sw/driver/backend.h"
#include "sw/map/build.h"
#include "sw/map/filter.h"
#include "sw/map/localize.h"
#include "testbench/map/sequence.h"

namespace kpa::map {
namespace {

constexpr int kKeyframes = 12;

struct Data {
  testbench::SequenceOptions options;
  testbench::Sequence seq;
  std::vector<cv::Mat> images;
  std::vector<match::Features> features;
  std::vector<int> keyframes;
  Map map;
  BuildReport report;
  Params params;
};
Data* data = nullptr;

match::Features Detect(const cv::Mat& grey, const Params& params) {
  static std::unique_ptr<driver::Backend> backend = driver::MakeBackend("golden");
  const driver::Detection d = backend->Detect(grey, params);
  return match::FeaturesFromKeypoints(d.keypoints, d.descriptors);
}

struct RunFigures {
  int frames = 0, valid = 0;
  double median_t = 0, median_r = 0, p90_t = 0;
  double candidates = 0, comparisons = 0, matches = 0, inliers = 0;  // means per frame
  double ms = 0;  // mean matching + PnP per frame (informative; speed is in the benchmark)
};

double Median(std::vector<double> v) {
  if (v.empty()) return 1e9;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Localizes every frame; with flow_interval > 0, only every flow_interval-th frame is
// detected and the others are followed by optical flow.
RunFigures Localize(const Map& map, const LocalizeOptions& options, const char* label,
                    int flow_interval = 0) {
  Localizer loc(map, options);
  RunFigures f;
  std::vector<double> te, re;
  const int n = int(data->images.size());
  for (int i = 0; i < n; ++i) {
    const FrameResult r = (flow_interval > 0 && i % flow_interval != 0)
                              ? loc.ProcessFlow(data->images[i])
                              : loc.Process(data->features[i], data->images[i]);
    ++f.frames;
    f.candidates += r.candidates;
    f.comparisons += r.comparisons;
    f.matches += r.matches;
    for (const auto& s : r.ms) f.ms += s.second;
    if (!r.valid) continue;
    ++f.valid;
    f.inliers += r.inliers;
    double t, a;
    testbench::PoseError(r.pose, testbench::PoseInMap(data->seq, i, data->keyframes[0]), &t, &a);
    te.push_back(t);
    re.push_back(a);
  }
  f.median_t = Median(te);
  f.median_r = Median(re);
  std::sort(te.begin(), te.end());
  f.p90_t = te.empty() ? 1e9 : te[te.size() * 9 / 10];
  f.candidates /= n;
  f.comparisons /= n;
  f.matches /= n;
  f.inliers /= std::max(1, f.valid);
  f.ms /= n;
  std::printf(
      "  %-22s valid %3d/%d (%.1f%%), median error %.2f mm %.4f deg (p90 %.2f mm); per frame: "
      "%.0f map points matched against, %.0f descriptor comparisons, %.0f matches, %.0f "
      "inliers, %.2f ms\n",
      label, f.valid, f.frames, 100.0 * f.valid / f.frames, f.median_t * 1e3, f.median_r,
      f.p90_t * 1e3, f.candidates, f.comparisons, f.matches, f.inliers, f.ms);
  return f;
}

class Sequence : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (data) return;
    data = new Data;
    data->seq = testbench::MakeSequence(data->options);
    data->params.features = 1000;
    for (int i = 0; i < data->options.frames; ++i) {
      data->images.push_back(testbench::RenderFrame(data->seq, i, data->options));
      data->features.push_back(Detect(data->images.back(), data->params));
    }
    data->keyframes = testbench::KeyframeIndices(data->options.frames, kKeyframes);
    std::vector<cv::Mat> images;
    std::vector<match::Features> features;
    std::vector<std::string> names;
    for (int k : data->keyframes) {
      images.push_back(data->images[k]);
      features.push_back(data->features[k]);
      names.push_back("frame" + std::to_string(k));
    }
    BuildOptions bo;
    // The known baseline of the first pair: the distance between the true camera centres.
    bo.baseline =
        testbench::PoseInMap(data->seq, data->keyframes[1], data->keyframes[0]).Center().norm();
    data->map = BuildMap(images, features, names, testbench::CalibCamera(data->seq.camera), bo,
                         &data->report);
  }
};

TEST_F(Sequence, MapFromTwelveKeyframes) {
  const BuildReport& r = data->report;
  std::printf(
      "  map: %d keyframes, %d points (%d from the two-view start), %d observations; "
      "reprojection RMS %.3f px -> %.3f px after bundle adjustment (median %.3f -> %.3f), "
      "%d observations and %d points dropped\n",
      r.keyframes, r.points, r.two_view_points, r.observations, r.rms_before, r.rms_after,
      r.median_before, r.median_after, r.dropped_observations, r.dropped_points);
  EXPECT_EQ(r.keyframes, kKeyframes);
  EXPECT_GE(r.points, 1000);
  EXPECT_LT(r.rms_after, r.rms_before);
  EXPECT_LT(r.rms_after, 0.5);
  EXPECT_EQ(data->map.Check(), "");
  // Keyframe poses against the truth: the metric scale comes from the first baseline alone.
  double worst_t = 0, worst_r = 0;
  for (int k = 0; k < kKeyframes; ++k) {
    double t, a;
    testbench::PoseError(data->map.keyframes[k].pose,
                         testbench::PoseInMap(data->seq, data->keyframes[k], data->keyframes[0]),
                         &t, &a);
    worst_t = std::max(worst_t, t);
    worst_r = std::max(worst_r, a);
  }
  std::printf("  keyframe poses: worst %.2f mm, %.4f deg\n", worst_t * 1e3, worst_r);
  EXPECT_LT(worst_t, 0.01);
  EXPECT_LT(worst_r, 0.2);
}

TEST_F(Sequence, LocalizesThreeHundredFrames) {
  const RunFigures f = Localize(data->map, LocalizeOptions(), "tracking (default):");
  EXPECT_GE(f.frames, 300);
  EXPECT_LE(f.median_t, 0.01);
  EXPECT_LE(f.median_r, 0.2);
  EXPECT_GE(f.valid, 0.98 * f.frames);
}

TEST_F(Sequence, TrackingMatchesFewerPointsAndIsAsPrecise) {
  LocalizeOptions global;
  global.tracking = false;
  const RunFigures g = Localize(data->map, global, "global on every frame:");
  const RunFigures t = Localize(data->map, LocalizeOptions(), "tracking:");
  EXPECT_LT(t.candidates, g.candidates);
  EXPECT_LT(t.comparisons, 0.2 * g.comparisons);
  EXPECT_GE(t.valid, g.valid);
  // "At least as precise": the median error no more than 5 % above global's (the two differ
  // by well under a millimetre; the margin keeps the test from hanging on rounding).
  EXPECT_LE(t.median_t, 1.05 * g.median_t);
  EXPECT_LE(t.median_r, 1.05 * g.median_r);
}

TEST_F(Sequence, FilteringRemovesInjectedDuplicates) {
  // The built map first: where a track was lost and its point triangulated again from a later
  // keyframe pair, the map holds the feature twice (seen by disjoint keyframes).
  FilterReport own;
  const Map clean = FilterMap(data->map, FilterOptions(), &own);
  std::printf("  filter, the built map: %d -> %d points (%d clusters merged)\n", own.before,
              own.after, own.clusters_merged);
  EXPECT_LT(own.after, own.before);
  // Every fourth point of the filtered map gets a duplicate 2 mm away with 8 descriptor bits
  // flipped, seen by a keyframe that did not see the point.
  Map dup = clean;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> bit(0, 255);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::pair<int, int>> injected;  // (duplicate, source)
  for (int i = 0; i < clean.size(); i += 4) {
    const std::vector<int>& by = clean.observed_by[i];
    int other = -1;
    for (int k = 0; k < kKeyframes && other < 0; ++k)
      if (!std::binary_search(by.begin(), by.end(), (by.back() + 1 + k) % kKeyframes))
        other = (by.back() + 1 + k) % kKeyframes;
    if (other < 0) continue;
    dup.points.push_back(clean.points[i] +
                         0.002 * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
    cv::Mat row = clean.descriptors.row(i).clone();
    for (int b = 0; b < 8; ++b) {
      const int k = bit(rng);
      row.at<uint8_t>(0, k / 8) ^= uint8_t(1 << (k % 8));
    }
    dup.descriptors.push_back(row);
    dup.normals.push_back(clean.normals[i]);
    dup.observations.push_back(1);
    dup.observed_by.push_back({other});
    dup.reference.push_back(other);
    injected.emplace_back(dup.size() - 1, i);
  }
  ASSERT_EQ(dup.Check(), "");
  FilterReport rep;
  const Map filtered = FilterMap(dup, FilterOptions(), &rep);
  std::vector<int> cluster_size(rep.after, 0);
  for (int c : rep.new_index) ++cluster_size[c];
  int with_source = 0, kept = 0;
  for (const auto& [d, s] : injected) {
    kept += cluster_size[rep.new_index[d]] < 2;
    with_source += rep.new_index[d] == rep.new_index[s];
  }
  std::printf(
      "  filter, with duplicates: %d points (%d + %zu injected) -> %d; %d injected merged with "
      "their source, %d kept\n",
      rep.before, clean.size(), injected.size(), rep.after, with_source, kept);
  EXPECT_EQ(kept, 0);
  EXPECT_GE(with_source, 0.95 * injected.size());  // the others joined a neighbour
  EXPECT_LE(rep.after, clean.size());
  LocalizeOptions global;
  global.tracking = false;
  const RunFigures o = Localize(data->map, global, "global, built map:");
  const RunFigures c = Localize(clean, global, "global, built, filtered:");
  const RunFigures d = Localize(dup, global, "global, duplicates:");
  const RunFigures f = Localize(filtered, global, "global, dups filtered:");
  EXPECT_GE(f.valid, d.valid);
  EXPECT_GE(f.inliers, d.inliers);
  // Not worse: within 5 % of the map without the duplicates and of the map with them.
  EXPECT_LE(f.median_t, 1.05 * d.median_t);
  EXPECT_LE(f.median_t, 1.05 * c.median_t);
  EXPECT_LE(f.median_r, 1.05 * c.median_r);
  EXPECT_LE(c.median_t, 1.05 * o.median_t);
  const RunFigures t = Localize(filtered, LocalizeOptions(), "tracking, dups filtered:");
  EXPECT_LE(t.median_t, 0.01);
}

TEST_F(Sequence, UnrelatedFrameIsInvalid) {
  const match::Features other =
      Detect(testbench::RenderUnrelatedFrame(data->options), data->params);
  Localizer loc(data->map, LocalizeOptions());
  FrameResult r = loc.Process(other);
  std::printf("  unrelated frame, global: %d matches, %d inliers: %s\n", r.matches, r.inliers,
              r.reason.c_str());
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.mode, Mode::kGlobal);
  EXPECT_FALSE(r.reason.empty());
  // After a valid frame the localizer tracks; two unrelated frames in a row send it back to
  // global matching, where the sequence's next frame is found again.
  ASSERT_TRUE(loc.Process(data->features[10]).valid);
  r = loc.Process(other);
  EXPECT_EQ(r.mode, Mode::kTracking);
  EXPECT_FALSE(r.valid);
  std::printf("  unrelated frame, tracking: %d matches, %d inliers: %s\n", r.matches, r.inliers,
              r.reason.c_str());
  r = loc.Process(other);
  EXPECT_EQ(r.mode, Mode::kTracking);
  EXPECT_FALSE(r.valid);
  r = loc.Process(data->features[12]);
  EXPECT_EQ(r.mode, Mode::kGlobal);
  EXPECT_TRUE(r.valid);
}

// The camera jumps ahead along its path (a dropped stretch of video, a cut): tracking
// predicts the pose from the frames before the jump, so its search windows are in the wrong
// place. The first frames after the jump are either accurate or invalid, never wrong.
TEST_F(Sequence, SuddenJumpIsAccurateOrInvalid) {
  const int n = int(data->images.size());
  int jumps = 0;
  for (const int jump : {4, 8, 16, 32, 64, 128}) {
    Localizer loc(data->map, LocalizeOptions());
    const int before = 60, after = before + jump;
    for (int i = before - 3; i <= before; ++i) ASSERT_TRUE(loc.Process(data->features[i]).valid);
    int valid = 0;
    for (int i = after; i < std::min(n, after + 6); ++i) {
      const FrameResult r = loc.Process(data->features[i], data->images[i]);
      double t, a;
      testbench::PoseError(r.pose, testbench::PoseInMap(data->seq, i, data->keyframes[0]), &t, &a);
      std::printf("  jump %3d frame %3d %-8s %-5s %3d inliers, error %7.2f mm %.3f deg %s\n", jump,
                  i, ModeName(r.mode), r.valid ? "valid" : "-", r.inliers, t * 1e3, a,
                  r.reason.c_str());
      if (!r.valid) continue;
      ++valid;
      EXPECT_LE(t, 0.01) << "jump " << jump << ", frame " << i;
    }
    EXPECT_GE(valid, 3) << "jump " << jump;
    ++jumps;
  }
  EXPECT_EQ(jumps, 6);
}

TEST_F(Sequence, OpticalFlowBetweenDetections) {
  const RunFigures f = Localize(data->map, LocalizeOptions(), "detect every 3rd, flow:", 3);
  EXPECT_GE(f.valid, 0.98 * f.frames);
  EXPECT_LE(f.median_t, 0.01);
  EXPECT_LE(f.median_r, 0.2);
}

TEST_F(Sequence, EpnpSolver) {
  LocalizeOptions o;
  o.pnp.solver = PnpSolver::kEPnP;
  const RunFigures f = Localize(data->map, o, "tracking, EPnP:");
  EXPECT_GE(f.valid, 0.98 * f.frames);
  EXPECT_LE(f.median_t, 0.01);
  EXPECT_LE(f.median_r, 0.2);
}

TEST_F(Sequence, BadInputs) {
  // A frame of another size than the map's camera.
  Localizer loc(data->map, LocalizeOptions());
  cv::Mat small(240, 320, CV_8U, cv::Scalar(0));
  try {
    loc.Process(Detect(data->images[0](cv::Rect(0, 0, 320, 240)).clone(), data->params), small);
    ADD_FAILURE() << "a 320x240 frame was accepted by a 640x480 map";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
  // A calibration of another image size.
  calib::Camera other = data->map.camera;
  other.width = 1280;
  other.height = 960;
  const std::string why = CompareCameras(data->map.camera, other);
  EXPECT_NE(why.find("1280x960"), std::string::npos) << why;
  EXPECT_EQ(CompareCameras(data->map.camera, data->map.camera), "");
  // An empty map.
  Map empty = data->map;
  empty.points.clear();
  empty.normals.clear();
  empty.observations.clear();
  empty.observed_by.clear();
  empty.reference.clear();
  empty.descriptors = cv::Mat(0, 32, CV_8U);
  try {
    Localizer bad(empty, LocalizeOptions());
    ADD_FAILURE() << "an empty map was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no points"), std::string::npos) << e.what();
  }
}

TEST(DistortedSequence, LensDistortionIsModelled) {
  // 60 frames over 10 degrees of a camera with barrel distortion (k1 = -0.15, k2 = 0.05, a
  // little tangential): the map from 6 keyframes and every frame localized.
  testbench::SequenceOptions o;
  o.frames = 60;
  o.sweep_deg = 10;
  o.distortion = cv::Vec<double, 5>(-0.15, 0.05, 0.001, -0.0005, 0);
  const testbench::Sequence seq = testbench::MakeSequence(o);
  const calib::Camera camera = testbench::CalibCamera(seq.camera);
  ASSERT_TRUE(camera.HasDistortion());
  Params params;
  params.features = 1000;
  std::vector<cv::Mat> images;
  std::vector<match::Features> features;
  for (int i = 0; i < o.frames; ++i) {
    images.push_back(testbench::RenderFrame(seq, i, o));
    features.push_back(Detect(images.back(), params));
  }
  const std::vector<int> kf = testbench::KeyframeIndices(o.frames, 6);
  std::vector<cv::Mat> ki;
  std::vector<match::Features> kfeat;
  std::vector<std::string> names;
  for (int k : kf) {
    ki.push_back(images[k]);
    kfeat.push_back(features[k]);
    names.push_back(std::to_string(k));
  }
  BuildOptions bo;
  bo.baseline = testbench::PoseInMap(seq, kf[1], kf[0]).Center().norm();
  BuildReport br;
  const Map m = BuildMap(ki, kfeat, names, camera, bo, &br);
  Localizer loc(m, LocalizeOptions());
  std::vector<double> te, re;
  for (int i = 0; i < o.frames; ++i) {
    const FrameResult r = loc.Process(features[i]);
    if (!r.valid) continue;
    double t, a;
    testbench::PoseError(r.pose, testbench::PoseInMap(seq, i, kf[0]), &t, &a);
    te.push_back(t);
    re.push_back(a);
  }
  std::printf(
      "  distorted camera: map %d points, RMS %.3f -> %.3f px; %zu/%d valid, median error %.2f "
      "mm %.4f deg\n",
      br.points, br.rms_before, br.rms_after, te.size(), o.frames, Median(te) * 1e3, Median(re));
  EXPECT_GE(int(te.size()), int(0.98 * o.frames));
  EXPECT_LE(Median(te), 0.01);
  EXPECT_LE(Median(re), 0.2);
}

}  // namespace
}  // namespace kpa::map
