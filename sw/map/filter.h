// Duplicate removal: points that are one feature seen several times (triangulated from
// different keyframe pairs, or maps merged) are merged when both their descriptor distance and
// their 3D distance are below bounds and no keyframe observed both (two keypoints of one image
// are two features, e.g. one corner detected at two pyramid levels; ORB-SLAM's fusion follows
// the same rule). Clusters grow by that relation, a cluster never holding two observations of
// one keyframe;
// a merged point is the observation-weighted mean of its cluster's positions, with the summed
// observation count, the descriptor and reference keyframe of its most observed member and the
// re-normalized weighted mean of the normals.
#pragma once

#include <string>
#include <vector>

#include "sw/map/map.h"

namespace kpa::map {

struct FilterOptions {
  int max_descriptor_distance = 40;  // Hamming bits, 0..256
  double max_distance = 0.01;        // metres
  std::string Check() const;
};

struct FilterReport {
  int before = 0, after = 0;
  int clusters_merged = 0;     // clusters of two or more points
  std::vector<int> new_index;  // for every input point, the index of its point in the output
};

Map FilterMap(const Map& map, const FilterOptions& options, FilterReport* report);

}  // namespace kpa::map
