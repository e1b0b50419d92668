// The thesis's depth accuracy table on synthetic scenes (testbench/depth/thesis_scene.h): every
// cell where the views overlap by at least half, the relative pose estimated from the images
// (5-point essential matrix, optimal triangulation, sub-pixel matches, golden backend).
// Required: median relative depth error of the box's points <= 1% where the box's disparity is
// >= 20 px; elsewhere <= 5% or the named status low_parallax. Baseline 0: zero_baseline.
#include <cstdio>

#include <gtest/gtest.h>

#include "testbench/depth/thesis_scene.h"

namespace kpa::testbench {
namespace {

TEST(DepthAccuracy, ThesisTableOnSyntheticScenes) {
  const Detector detect = BackendDetector("golden", kTableFeatures);
  int cells = 0, goal_met = 0;
  for (double d : TableDistances())
    for (double b : TableBaselines()) {
      if (!CellInTable(d, b)) continue;
      ++cells;
      const CellFrames f = RenderCell(d, b);
      const CellError e = RunOurs(f, detect, depth::Options{});
      std::printf(
          "distance %5.2f m baseline %.2f m disparity %6.1f px: %-12s %d box points, "
          "median error %.3f%%\n",
          d, b, f.nominal_disparity, e.status.c_str(), e.box_points, 100 * e.median_rel_error);
      if (f.nominal_disparity >= 20) {
        EXPECT_EQ(e.status, "ok") << d << " m, " << b << " m";
        EXPECT_GE(e.box_points, 50) << d << " m, " << b << " m";
        EXPECT_LE(e.median_rel_error, 0.01) << d << " m, " << b << " m";
      } else if (e.status != "low_parallax") {
        EXPECT_EQ(e.status, "ok") << d << " m, " << b << " m";
        EXPECT_GE(e.box_points, 50) << d << " m, " << b << " m";
        EXPECT_LE(e.median_rel_error, 0.05) << d << " m, " << b << " m";
      }
      const double goal = f.nominal_disparity >= 10 ? 0.01 : 0.03;
      goal_met += e.status == "ok" && e.median_rel_error <= goal;
    }
  EXPECT_EQ(cells, 35);
  std::printf("goal (<= 1%% at >= 10 px, <= 3%% elsewhere, status ok) met in %d of %d cells\n",
              goal_met, cells);
}

TEST(DepthAccuracy, LinearTriangulationIsAlsoWithinTheBound) {
  // The thesis's method on a cell with a large parallax: the same bound holds.
  depth::Options o;
  o.triangulation = geometry::Triangulation::kLinear;
  const CellError e = RunOurs(RenderCell(1.0, 0.1), BackendDetector("golden", kTableFeatures), o);
  EXPECT_EQ(e.status, "ok");
  EXPECT_LE(e.median_rel_error, 0.01);
}

TEST(DepthAccuracy, ZeroBaselineIsAStatus) {
  const CellFrames f = RenderCell(1.0, 0.1);
  const Detector detect = BackendDetector("golden", kTableFeatures);
  depth::Options o;  // baseline 0
  const depth::Result r = depth::EstimateDepth(f.image1, f.image2, detect(f.image1),
                                               detect(f.image2), ToCalib(f.camera), o);
  EXPECT_EQ(r.status, depth::Status::kZeroBaseline);
  EXPECT_TRUE(r.points.empty());
  EXPECT_NE(r.message.find("baseline"), std::string::npos);
  EXPECT_EQ(depth::ExitCode(r.status), 3);
}

}  // namespace
}  // namespace kpa::testbench
