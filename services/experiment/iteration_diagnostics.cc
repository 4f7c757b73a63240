#include "services/experiment/iteration_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace arl {
namespace {

// Ranks 1..n, ties sharing the mean of the ranks they span.
Eigen::VectorXd ranks(const Eigen::VectorXd& v) {
  const Eigen::Index n = v.size();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](Eigen::Index i, Eigen::Index j) { return v[i] < v[j]; });
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n;) {
    Eigen::Index j = i;
    while (j + 1 < n &&
           v[order[static_cast<std::size_t>(j + 1)]] == v[order[static_cast<std::size_t>(i)]])
      ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (Eigen::Index k = i; k <= j; ++k) r[order[static_cast<std::size_t>(k)]] = mean_rank;
    i = j + 1;
  }
  return r;
}

}  // namespace

double spearman(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("spearman: " + std::to_string(a.size()) + " values against " +
                                std::to_string(b.size()));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (a.size() < 2) return nan;
  const Eigen::VectorXd ra = ranks(a), rb = ranks(b);
  const Eigen::VectorXd ca = ra.array() - ra.mean(), cb = rb.array() - rb.mean();
  const double denominator = ca.norm() * cb.norm();
  if (!(denominator > 0.0)) return nan;
  return ca.dot(cb) / denominator;
}

double outcomeSpread(const Eigen::MatrixXd& outcomes) {
  if (outcomes.cols() < 2) return 0.0;
  const Eigen::MatrixXd centred = outcomes.colwise() - outcomes.rowwise().mean();
  return std::sqrt(centred.colwise().squaredNorm().mean());
}

IterationDiagnostics diagnose(const AcquisitionAlgorithm& acquisition,
                              const Eigen::MatrixXd& outcomes, const Eigen::VectorXd& mu,
                              const Eigen::VectorXd& ground_truth) {
  return diagnose(acquisition.lastLoop(), acquisition.model().hyperparameters(),
                  acquisition.outcomeScale(), outcomes, mu, ground_truth);
}

IterationDiagnostics diagnose(const LoopReport& loop, const Hyperparameters& hyperparameters,
                              double outcome_scale, const Eigen::MatrixXd& outcomes,
                              const Eigen::VectorXd& mu, const Eigen::VectorXd& ground_truth) {
  IterationDiagnostics d;
  d.loop = loop;
  d.hyperparameters = hyperparameters;
  d.outcome_spread = outcomeSpread(outcomes) / outcome_scale;
  if (mu.size() > 0) d.mu_range = mu.maxCoeff() - mu.minCoeff();
  if (ground_truth.size() == mu.size()) d.rank_correlation = spearman(mu, ground_truth);
  return d;
}

}  // namespace arl
