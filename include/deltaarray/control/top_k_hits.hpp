#pragma once
/// @file
/// The top-k hit counts that measure how often an anomaly ranking puts the true faulty deltas
/// first.

#include <algorithm>
#include <cmath>
#include <vector>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

/// How many of a task's true faulty deltas rank in the top k of an anomaly ranking.
struct TopKHits {
  int k = 0;           ///< the cut
  int truths = 0;      ///< true faulty deltas that were observed (in the ranking)
  int hits = 0;        ///< of them, those ranked in the top k
  int candidates = 0;  ///< observed deltas (the ranking's length)

  /// hits / truths; NaN without observed truths.
  double hitRate() const { return truths > 0 ? double(hits) / truths : std::nan(""); }
  /// hits / min(k, candidates): the share of the top k that is truly faulty; NaN for k = 0.
  double precision() const {
    const int top = std::min(k, candidates);
    return top > 0 ? double(hits) / top : std::nan("");
  }
  /// The hit rate of a uniformly random ranking: min(1, k / candidates); NaN without
  /// candidates.
  double chance() const {
    return candidates > 0 ? std::min(1.0, double(k) / candidates) : std::nan("");
  }
};

/// The top-@p k hits of @p ranking (observed deltas, most anomalous first) against the true
/// faulty deltas @p truth (those not in the ranking, never observed, are not counted).
/// @throws invalid_argument for a negative k.
inline TopKHits topKHits(const std::vector<int>& ranking, const std::vector<int>& truth, int k) {
  DELTAARRAY_CHECK(k >= 0, "topKHits: k must be >= 0, got " << k);
  TopKHits h;
  h.k = k;
  h.candidates = static_cast<int>(ranking.size());
  for (int t : truth) {
    const auto it = std::find(ranking.begin(), ranking.end(), t);
    if (it == ranking.end()) continue;
    ++h.truths;
    if (it - ranking.begin() < k) ++h.hits;
  }
  return h;
}

}  // namespace deltaarray
