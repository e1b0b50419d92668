#include "sw/match/match.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace kpa::match {
namespace {

struct Words {
  uint64_t w[4];
};

std::vector<Words> Pack(const cv::Mat& d) {
  std::vector<Words> out(d.rows);
  for (int i = 0; i < d.rows; ++i) std::memcpy(out[i].w, d.ptr<uint8_t>(i), 32);
  return out;
}

inline int Distance(const Words& a, const Words& b) {
  return __builtin_popcountll(a.w[0] ^ b.w[0]) + __builtin_popcountll(a.w[1] ^ b.w[1]) +
         __builtin_popcountll(a.w[2] ^ b.w[2]) + __builtin_popcountll(a.w[3] ^ b.w[3]);
}

// Kernels of the matcher, built twice (AVX2 and baseline x86-64) and picked at load time by
// the CPU (GCC target_clones); both give the same integers.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define KPA_MATCH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define KPA_MATCH_CLONES
#endif

void DistanceRowPlain(const Words& q, const Words* t, int n, int* row) {
  for (int j = 0; j < n; ++j) row[j] = Distance(q, t[j]);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
// The same loop where the CPU has AVX-512 VPOPCNTDQ (vectorized by the compiler).
__attribute__((target("avx2,avx512f,avx512vl,avx512bw,avx512dq,avx512vpopcntdq"))) void
DistanceRow512(const Words& q, const Words* t, int n, int* row) {
  for (int j = 0; j < n; ++j) row[j] = Distance(q, t[j]);
}
#endif

void DistanceRow(const Words& q, const Words* t, int n, int* row) {
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  static const bool vpopcnt =
      __builtin_cpu_supports("avx512vpopcntdq") && __builtin_cpu_supports("avx512vl") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  if (vpopcnt) return DistanceRow512(q, t, n, row);
#endif
  DistanceRowPlain(q, t, n, row);
}

// Minimum of row[from..to), 1 << 20 when empty.
KPA_MATCH_CLONES int RowMin(const int* row, int from, int to) {
  int m = 1 << 20;
  for (int j = from; j < to; ++j) m = row[j] < m ? row[j] : m;
  return m;
}

// Train point j's best query becomes `query` where the row is strictly closer.
KPA_MATCH_CLONES void UpdateTrainBest(const int* row, int n, int query, int* best_d, int* best) {
  for (int j = 0; j < n; ++j) {
    const bool closer = row[j] < best_d[j];
    best_d[j] = closer ? row[j] : best_d[j];
    best[j] = closer ? query : best[j];
  }
}

void CheckDescriptors(const cv::Mat& d, const char* which) {
  if (d.empty()) return;
  if (d.type() != CV_8UC1 || d.cols != 32)
    throw std::invalid_argument(std::string("match: ") + which +
                                " descriptors must be N x 32 CV_8U (256 bits a row)");
}

}  // namespace

std::string MatchOptions::Check() const {
  if (!(ratio == 0 || (ratio > 0 && ratio <= 1)))
    return "match: ratio must be 0 (off) or in (0, 1], got " + std::to_string(ratio);
  if (max_distance < 0 || max_distance > 256)
    return "match: max distance must be 0..256 bits, got " + std::to_string(max_distance);
  return {};
}

int Hamming256(const uint8_t* a, const uint8_t* b) {
  Words x, y;
  std::memcpy(x.w, a, 32);
  std::memcpy(y.w, b, 32);
  return Distance(x, y);
}

std::vector<Match> MatchDescriptors(const cv::Mat& query, const cv::Mat& train,
                                    const MatchOptions& options, MatchReport* report) {
  const std::string err = options.Check();
  if (!err.empty()) throw std::invalid_argument(err);
  CheckDescriptors(query, "query");
  CheckDescriptors(train, "train");
  MatchReport rep;
  rep.queries = query.rows;
  std::vector<Match> out;
  if (query.empty() || train.empty()) {
    if (report) *report = rep;
    return out;
  }
  const std::vector<Words> q = Pack(query), t = Pack(train);
  const int nq = int(q.size()), nt = int(t.size());
  std::vector<int> best(nq), best_d(nq, 1 << 20), second_d(nq, 1 << 20);
  std::vector<int> train_best(nt, -1), train_best_d(nt, 1 << 20);
  // One row of the distance matrix at a time, then the best and second best of the row and
  // the running best query of every train point, each a loop the compiler vectorizes (see
  // the kernels above). Ties go to the lowest index, as in cv::BFMatcher.
  std::vector<int> row(nt);
  for (int i = 0; i < nq; ++i) {
    DistanceRow(q[i], t.data(), nt, row.data());
    const int bd = RowMin(row.data(), 0, nt);
    int b = 0;
    while (row[b] != bd) ++b;
    const int sd = std::min(RowMin(row.data(), 0, b), RowMin(row.data(), b + 1, nt));
    UpdateTrainBest(row.data(), nt, i, train_best_d.data(), train_best.data());
    best[i] = b;
    best_d[i] = bd;
    second_d[i] = sd;
  }
  rep.nearest = nq;
  std::vector<Match> kept;
  kept.reserve(nq);
  for (int i = 0; i < nq; ++i) {
    // Ratio test: without a second train point there is nothing to compare with; keep.
    if (options.ratio > 0 && nt > 1 && !(best_d[i] < options.ratio * second_d[i])) continue;
    ++rep.after_ratio;
    if (best_d[i] > options.max_distance) continue;
    ++rep.after_distance;
    if (options.cross_check && train_best[best[i]] != i) continue;
    ++rep.after_cross_check;
    kept.push_back({i, best[i], best_d[i]});
  }
  if (options.one_to_one) {
    // Per train point, the closest query among those kept (the lowest query on a tie).
    std::vector<int> owner(nt, -1);
    for (size_t k = 0; k < kept.size(); ++k) {
      int& o = owner[kept[k].train];
      if (o < 0 || kept[k].distance < kept[o].distance) o = int(k);
    }
    for (size_t k = 0; k < kept.size(); ++k)
      if (owner[kept[k].train] == int(k)) out.push_back(kept[k]);
  } else {
    out = std::move(kept);
  }
  rep.after_one_to_one = int(out.size());
  if (report) *report = rep;
  return out;
}

}  // namespace kpa::match
