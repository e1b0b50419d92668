// Duplicate filtering on a map with known duplicates.
#include <random>

#include <gtest/gtest.h>

#include "sw/map/filter.h"

namespace kpa::map {
namespace {

TEST(MapFilter, MergesInjectedDuplicatesOnly) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Map m;
  m.camera.width = 640;
  m.camera.height = 480;
  m.keyframes.resize(8);
  const int n = 500;
  m.descriptors = cv::Mat(n, 32, CV_8U);
  cv::randu(m.descriptors, 0, 256);
  for (int i = 0; i < n; ++i) {
    // On a 5 cm grid: distinct points are at least 5 cm apart.
    m.points.emplace_back(0.05 * (i % 10), 0.05 * ((i / 10) % 10), 3 + 0.05 * (i / 100));
    m.normals.push_back(Eigen::Vector3d(0, 0, -1));
    m.observations.push_back(1 + i % 4);
    m.observed_by.emplace_back();
    for (int k = 0; k < 1 + i % 4; ++k) m.observed_by.back().push_back(k);  // keyframes 0..3
    m.reference.push_back(0);
  }
  // Every third point gets a duplicate: 3 mm away, 10 descriptor bits flipped.
  Map d = m;
  std::vector<int> source;
  for (int i = 0; i < n; i += 3) {
    Eigen::Vector3d off(u(rng), u(rng), u(rng));
    d.points.push_back(m.points[i] + 0.003 * off.normalized());
    cv::Mat row = m.descriptors.row(i).clone();
    for (int b = 0; b < 10; ++b) row.at<uint8_t>(0, b * 3) ^= uint8_t(1 << (b % 8));
    d.descriptors.push_back(row);
    d.normals.push_back(Eigen::Vector3d(0, 0, -1));
    d.observations.push_back(2);
    d.observed_by.push_back({5, 6});  // triangulated again from another keyframe pair
    d.reference.push_back(5);
    source.push_back(i);
  }
  // A point at the same place as point 1 but another descriptor is a different feature.
  d.points.push_back(m.points[1] + Eigen::Vector3d(0.001, 0, 0));
  cv::Mat other(1, 32, CV_8U);
  cv::randu(other, 0, 256);
  d.descriptors.push_back(other);
  d.normals.push_back(Eigen::Vector3d(0, 0, -1));
  d.observations.push_back(1);
  d.observed_by.push_back({7});
  d.reference.push_back(7);
  // A point at the same place and with the same descriptor as point 2, seen by keyframe 0 as
  // point 2 is: two keypoints of one image, so two features (e.g. two pyramid levels).
  d.points.push_back(m.points[2] + Eigen::Vector3d(0, 0.001, 0));
  d.descriptors.push_back(m.descriptors.row(2).clone());
  d.normals.push_back(Eigen::Vector3d(0, 0, -1));
  d.observations.push_back(1);
  d.observed_by.push_back({0});
  d.reference.push_back(0);
  ASSERT_EQ(d.Check(), "");

  FilterReport rep;
  const Map f = FilterMap(d, FilterOptions(), &rep);
  std::printf("  points before %d, after %d, clusters merged %d\n", rep.before, rep.after,
              rep.clusters_merged);
  EXPECT_EQ(rep.before, n + int(source.size()) + 2);
  EXPECT_EQ(rep.after, n + 2);
  EXPECT_EQ(rep.clusters_merged, int(source.size()));
  for (size_t k = 0; k < source.size(); ++k)
    EXPECT_EQ(rep.new_index[n + k], rep.new_index[source[k]]);
  EXPECT_NE(rep.new_index[n + source.size()], rep.new_index[1]);
  EXPECT_NE(rep.new_index[n + source.size() + 1], rep.new_index[2]);
  // The merged point is the observation-weighted mean; counts add up.
  const int i0 = rep.new_index[0];
  const Eigen::Vector3d expect =
      (m.observations[0] * m.points[0] + 2 * d.points[n]) / (m.observations[0] + 2);
  EXPECT_LT((f.points[i0] - expect).norm(), 1e-12);
  EXPECT_EQ(f.observations[i0], m.observations[0] + 2);
  EXPECT_EQ(f.observed_by[i0], (std::vector<int>{0, 5, 6}));
  EXPECT_EQ(f.Check(), "");
}

TEST(MapFilter, BadOptionsThrow) {
  Map m;
  FilterOptions o;
  o.max_distance = 0;
  EXPECT_THROW(FilterMap(m, o, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace kpa::map
