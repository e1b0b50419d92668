#include "sw/map/filter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "sw/match/match.h"

namespace kpa::map {
namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

std::string FilterOptions::Check() const {
  if (max_descriptor_distance < 0 || max_descriptor_distance > 256)
    return "filter: max descriptor distance must be 0..256 bits";
  if (!(max_distance > 0)) return "filter: max distance must be > 0 metres";
  return {};
}

Map FilterMap(const Map& map, const FilterOptions& options, FilterReport* report) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::invalid_argument(err);
  const int n = map.size();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  // Spatial hash with cells of max_distance: candidates are in the 27 neighbouring cells.
  const double cell = options.max_distance;
  auto key = [](int64_t x, int64_t y, int64_t z) {
    return (x * 73856093) ^ (y * 19349663) ^ (z * 83492791);
  };
  std::unordered_map<int64_t, std::vector<int>> grid;
  std::vector<std::array<int64_t, 3>> cells(n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) cells[i][c] = int64_t(std::floor(map.points[i](c) / cell));
    grid[key(cells[i][0], cells[i][1], cells[i][2])].push_back(i);
  }
  const double d2max = options.max_distance * options.max_distance;
  std::vector<std::vector<int>> by = map.observed_by;  // per cluster root
  for (int i = 0; i < n; ++i) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = grid.find(key(cells[i][0] + dx, cells[i][1] + dy, cells[i][2] + dz));
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (j <= i) continue;
            if ((map.points[i] - map.points[j]).squaredNorm() > d2max) continue;
            if (match::Hamming256(map.descriptors.ptr<uint8_t>(i),
                                  map.descriptors.ptr<uint8_t>(j)) >
                options.max_descriptor_distance)
              continue;
            const int a = Find(parent, i), b = Find(parent, j);
            if (a == b) continue;
            std::vector<int> both;
            std::set_intersection(by[a].begin(), by[a].end(), by[b].begin(), by[b].end(),
                                  std::back_inserter(both));
            if (!both.empty()) continue;  // one keyframe saw both: two features
            std::vector<int> merged;
            std::set_union(by[a].begin(), by[a].end(), by[b].begin(), by[b].end(),
                           std::back_inserter(merged));
            parent[a] = b;
            by[b] = merged;
          }
        }
  }
  FilterReport rep;
  rep.before = n;
  rep.new_index.assign(n, -1);
  std::vector<std::vector<int>> members;
  std::vector<int> cluster_of_root(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = Find(parent, i);
    if (cluster_of_root[r] < 0) {
      cluster_of_root[r] = int(members.size());
      members.emplace_back();
    }
    members[cluster_of_root[r]].push_back(i);
    rep.new_index[i] = cluster_of_root[r];
  }
  Map out;
  out.camera = map.camera;
  out.keyframes = map.keyframes;
  out.descriptors = cv::Mat(int(members.size()), 32, CV_8U);
  for (size_t c = 0; c < members.size(); ++c) {
    const std::vector<int>& m = members[c];
    if (m.size() > 1) ++rep.clusters_merged;
    Eigen::Vector3d X = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
    int obs = 0, best = m[0];
    for (int i : m) {
      X += map.observations[i] * map.points[i];
      normal += map.observations[i] * map.normals[i];
      obs += map.observations[i];
      if (map.observations[i] > map.observations[best]) best = i;
    }
    out.points.push_back(X / obs);
    out.normals.push_back(normal.norm() > 0 ? normal.normalized() : map.normals[best]);
    out.observations.push_back(obs);
    out.observed_by.push_back(by[Find(parent, m[0])]);
    out.reference.push_back(map.reference[best]);
    map.descriptors.row(best).copyTo(out.descriptors.row(int(c)));
  }
  rep.after = out.size();
  if (report) *report = rep;
  return out;
}

}  // namespace kpa::map
