#include "services/reward_model/sample_weights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace arl {

namespace {

Eigen::VectorXd softmax(const Eigen::VectorXd& rewards, double eta) {
  const Eigen::ArrayXd e = ((rewards.array() - rewards.maxCoeff()) / eta).exp();
  return (e / e.sum()).matrix();
}

double klToUniform(const Eigen::VectorXd& w) {
  const double n = static_cast<double>(w.size());
  double kl = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w[i] > 0.0) kl += w[i] * std::log(n * w[i]);
  }
  return kl;
}

}  // namespace

SampleWeights repsSampleWeights(const Eigen::VectorXd& rewards, double epsilon) {
  if (rewards.size() == 0) throw std::invalid_argument("repsSampleWeights: no samples");
  if (!rewards.allFinite())
    throw std::invalid_argument("repsSampleWeights: a reward is not finite");
  if (!(epsilon > 0.0)) {
    throw std::invalid_argument("repsSampleWeights: epsilon must be > 0, got " +
                                std::to_string(epsilon));
  }
  const double range = rewards.maxCoeff() - rewards.minCoeff();
  const Eigen::Index n = rewards.size();
  SampleWeights out;
  if (!(range > 0.0)) {  // all equal: nothing to prefer
    out.weights = Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n));
    out.eta = std::numeric_limits<double>::infinity();
    return out;
  }
  // The most the weights can diverge: all mass shared by the best samples.
  const Eigen::Index best = (rewards.array() == rewards.maxCoeff()).count();
  if (epsilon >= std::log(static_cast<double>(n) / static_cast<double>(best))) {
    out.weights =
        (rewards.array() == rewards.maxCoeff()).cast<double>().matrix() / static_cast<double>(best);
    return out;
  }
  // KL(eta) falls from log(N / best) at eta -> 0 to 0 as eta -> inf.
  double lo = std::log(range) - 30.0, hi = std::log(range) + 30.0;
  for (int i = 0; i < 50; ++i) {  // the bracket shrinks to 60 / 2^50 in log eta
    const double mid = 0.5 * (lo + hi);
    if (klToUniform(softmax(rewards, std::exp(mid))) > epsilon) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  out.eta = std::exp(0.5 * (lo + hi));
  out.weights = softmax(rewards, out.eta);
  return out;
}

double klDivergence(const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
  if (p.size() != q.size()) throw std::invalid_argument("klDivergence: sizes differ");
  double kl = 0.0;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    // A weight that underflowed to 0 stays finite: the divergence is then merely very large.
    if (p[i] > 0.0) kl += p[i] * std::log(p[i] / std::max(q[i], 1e-300));
  }
  return kl;
}

}  // namespace arl
