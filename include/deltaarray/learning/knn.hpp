#pragma once
/// @file
/// k-nearest-neighbour regression: the nonparametric bar a learned inverse model must reach on
/// the same data (what of a dataset's error is learnable bias, what is scatter), and a model
/// of its own where the data is dense enough.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "deltaarray/core/error.hpp"

namespace deltaarray {

/// One prediction of a KnnRegressor, with how far it reaches beyond the training data.
struct KnnPrediction {
  Eigen::VectorXd value;         ///< mean of the k nearest samples' targets
  double nearestDistance = 0.0;  ///< distance of the query to its nearest sample (input units)
  /// The query is farther from every sample than any sample is from its own nearest
  /// neighbour (KnnRegressor::coverageRadius): outside the region the data covers, so the
  /// value is the edge's, extrapolated flat. Never silently trusted: callers count or refuse it.
  bool extrapolated = false;
};

/// Held-out error of one k in KnnRegressor::crossValidate.
struct KnnFoldScore {
  int k = 0;               ///< neighbours
  double meanError = 0.0;  ///< mean Euclidean distance of prediction and held-out target
  double rmsError = 0.0;   ///< its root mean square
};

/// k-nearest-neighbour regression over points of D coordinates (Euclidean distance in the
/// units the caller chose; scale features first if their units differ): a query's value is
/// the unweighted mean of the targets of its k nearest training samples.
///
/// Bad data is refused, not averaged: non-finite inputs or targets, and duplicate samples (two
/// columns with the same input: a repeated rollout, or a dataset concatenated with itself,
/// which would weigh one sample twice and hide in every neighbourhood).
class KnnRegressor {
 public:
  KnnRegressor() = default;

  /// Stores the samples. @param inputs D x N points. @param targets M x N values.
  /// @param k neighbours averaged per query, 1 <= k <= N.
  /// @throws invalid_argument on empty or mismatched shapes, non-finite entries, a duplicate
  ///   input column ("duplicate sample"), or k outside [1, N].
  KnnRegressor(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, int k)
      : inputs_(inputs), targets_(targets), k_(k) {
    checkSamples(inputs, targets, "KnnRegressor");
    DELTAARRAY_CHECK(k >= 1 && k <= inputs.cols(),
                     "KnnRegressor: k must be in [1, " << inputs.cols() << "], got " << k);
    coverage_ = 0.0;
    if (inputs.cols() < 2) return;
    for (Eigen::Index j = 0; j < inputs.cols(); ++j) {
      double nearest = std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < inputs.cols(); ++i)
        if (i != j) nearest = std::min(nearest, (inputs.col(i) - inputs.col(j)).norm());
      coverage_ = std::max(coverage_, nearest);
    }
  }

  /// The samples' k chosen by @p folds-fold cross-validation among @p candidates (the
  /// smallest held-out mean error; ties to the smaller k). Sample j is held out in fold
  /// j mod folds, so the split is deterministic (shuffle the columns first if their order is
  /// not random). @param scores if not null, receives every candidate's held-out error.
  /// @throws invalid_argument as the constructor, for folds < 2 or > N, no candidate, or a
  ///   candidate outside [1, N - ceil(N / folds)] (every training fold must hold k samples).
  static KnnRegressor crossValidate(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                    const std::vector<int>& candidates, int folds,
                                    std::vector<KnnFoldScore>* scores = nullptr) {
    checkSamples(inputs, targets, "KnnRegressor::crossValidate");
    const Eigen::Index n = inputs.cols();
    DELTAARRAY_CHECK(folds >= 2 && folds <= n, "KnnRegressor::crossValidate: folds must be in [2, "
                                                   << n << "], got " << folds);
    DELTAARRAY_CHECK(!candidates.empty(), "KnnRegressor::crossValidate: no candidate k");
    const Eigen::Index smallestTrain = n - (n + folds - 1) / folds;
    for (int k : candidates)
      DELTAARRAY_CHECK(k >= 1 && k <= smallestTrain, "KnnRegressor::crossValidate: candidate k "
                                                         << "must be in [1, " << smallestTrain
                                                         << "] (the smallest training fold), got "
                                                         << k);
    std::vector<KnnFoldScore> s(candidates.size());
    for (std::size_t c = 0; c < candidates.size(); ++c)
      s[c].k = candidates[c];
    for (int f = 0; f < folds; ++f) {
      std::vector<Eigen::Index> train;
      std::vector<Eigen::Index> test;
      for (Eigen::Index j = 0; j < n; ++j)
        (j % folds == f ? test : train).push_back(j);
      const Eigen::MatrixXd trainIn = inputs(Eigen::all, train);
      const Eigen::MatrixXd trainOut = targets(Eigen::all, train);
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        const KnnRegressor model(trainIn, trainOut, candidates[c]);
        for (Eigen::Index j : test) {
          const double e = (model.predict(inputs.col(j)).value - targets.col(j)).norm();
          s[c].meanError += e;
          s[c].rmsError += e * e;
        }
      }
    }
    std::size_t best = 0;
    for (std::size_t c = 0; c < s.size(); ++c) {
      s[c].meanError /= static_cast<double>(n);
      s[c].rmsError = std::sqrt(s[c].rmsError / static_cast<double>(n));
      if (s[c].meanError < s[best].meanError ||
          (s[c].meanError == s[best].meanError && s[c].k < s[best].k))
        best = c;
    }
    if (scores != nullptr) *scores = s;
    return KnnRegressor(inputs, targets, s[best].k);
  }

  /// The mean target of the k samples nearest @p query (D), with its extrapolation flag.
  /// Allocates (a distance per sample): not for a control loop's hot path.
  /// @throws invalid_argument for an unfitted model, a query of the wrong size or a non-finite
  ///   one.
  KnnPrediction predict(const Eigen::Ref<const Eigen::VectorXd>& query) const {
    DELTAARRAY_CHECK(k_ >= 1, "KnnRegressor::predict: the model holds no samples");
    DELTAARRAY_CHECK(query.size() == inputs_.rows(), "KnnRegressor::predict: query must have "
                                                         << inputs_.rows() << " coordinates, got "
                                                         << query.size());
    checkAllFinite(query, "KnnRegressor::predict", "query");
    std::vector<std::pair<double, Eigen::Index>> d(static_cast<std::size_t>(inputs_.cols()));
    for (Eigen::Index j = 0; j < inputs_.cols(); ++j)
      d[static_cast<std::size_t>(j)] = {(inputs_.col(j) - query).squaredNorm(), j};
    // Ties broken by index: the same query always averages the same samples.
    std::partial_sort(d.begin(), d.begin() + k_, d.end());
    KnnPrediction p;
    p.value.setZero(targets_.rows());
    for (int i = 0; i < k_; ++i)
      p.value += targets_.col(d[static_cast<std::size_t>(i)].second);
    p.value /= static_cast<double>(k_);
    p.nearestDistance = std::sqrt(d.front().first);
    p.extrapolated = inputs_.cols() >= 2 && p.nearestDistance > coverage_;
    return p;
  }

  /// Neighbours averaged per query (0 for a default-constructed model).
  int k() const { return k_; }
  /// Samples held.
  Eigen::Index size() const { return inputs_.cols(); }
  /// The largest distance of a sample to its nearest other sample (input units): queries
  /// farther than this from every sample are flagged KnnPrediction::extrapolated.
  double coverageRadius() const { return coverage_; }

 private:
  static void checkSamples(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                           const char* where) {
    DELTAARRAY_CHECK(inputs.rows() >= 1 && inputs.cols() >= 1 && targets.rows() >= 1 &&
                         targets.cols() == inputs.cols(),
                     where << ": expected D x N inputs and M x N targets with D, M, N >= 1, got "
                           << inputs.rows() << " x " << inputs.cols() << " inputs and "
                           << targets.rows() << " x " << targets.cols() << " targets");
    checkAllFinite(inputs, where, "inputs");
    checkAllFinite(targets, where, "targets");
    // Duplicates: sort the columns lexicographically, compare neighbours.
    std::vector<Eigen::Index> order(static_cast<std::size_t>(inputs.cols()));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    auto less = [&](Eigen::Index a, Eigen::Index b) {
      for (Eigen::Index r = 0; r < inputs.rows(); ++r)
        if (inputs(r, a) != inputs(r, b)) return inputs(r, a) < inputs(r, b);
      return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t i = 1; i < order.size(); ++i)
      DELTAARRAY_CHECK(inputs.col(order[i - 1]) != inputs.col(order[i]),
                       where << ": duplicate sample: columns " << order[i - 1] << " and "
                             << order[i] << " have the same input; remove repeated samples");
  }

  Eigen::MatrixXd inputs_;
  Eigen::MatrixXd targets_;
  int k_ = 0;
  double coverage_ = 0.0;
};

}  // namespace deltaarray
