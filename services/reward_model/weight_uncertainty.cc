#include "services/reward_model/weight_uncertainty.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "services/reward_model/sample_weights.h"

namespace arl {

namespace {

// A square root of the covariance that survives its numerical semidefiniteness (the GP's
// posterior at close outcomes is nearly singular): V diag(sqrt(max(lambda, 0))).
Eigen::MatrixXd squareRoot(const Eigen::MatrixXd& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace

WeightUncertainty::WeightUncertainty(double epsilon, double threshold)
    : epsilon_(epsilon), threshold_(threshold) {
  checkRuleParameters("WeightUncertainty", epsilon, threshold);
}

double WeightUncertainty::orderError(const Eigen::VectorXd& g, const Eigen::VectorXd& f,
                                     const Eigen::VectorXd& true_weights) {
  const Eigen::Index n = g.size();
  const double tie = 1e-12 * (g.cwiseAbs().maxCoeff() + 1e-300);
  double wrong = 0.0, contrast = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index k = j + 1; k < n; ++k) {
      const double at_stake = std::abs(true_weights[j] - true_weights[k]);
      contrast += at_stake;
      const double dg = g[j] - g[k], df = f[j] - f[k];
      if (std::abs(dg) <= tie) {
        wrong += 0.5 * at_stake;
      } else if ((dg > 0.0) != (df > 0.0)) {
        wrong += at_stake;
      }
    }
  }
  return contrast > 0.0 ? wrong / contrast : 0.0;
}

Eigen::VectorXd WeightUncertainty::value(const RewardModel& model,
                                         const Eigen::MatrixXd& batch) const {
  const Eigen::Index n = batch.cols();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);
  if (n < 2) return u;
  const JointPrediction post = model.predictJoint(batch);
  const double beta = model.hyperparameters().noiseVariance();
  const Eigen::MatrixXd root = squareRoot(post.covariance);
  // The same draws at every call: u is a function of (mu, Sigma, beta) alone.
  std::mt19937_64 rng(0x5eed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd z(n);
  for (int m = 0; m < kDraws; ++m) {
    for (Eigen::Index i = 0; i < n; ++i) z[i] = normal(rng);
    const double noise = std::sqrt(beta) * normal(rng);
    const Eigen::VectorXd f = post.mean + root * z;
    const Eigen::VectorXd truth = repsSampleWeights(f, epsilon_).weights;
    const double now = orderError(post.mean, f, truth);
    for (Eigen::Index i = 0; i < n; ++i) {
      const double gain = (f[i] + noise - post.mean[i]) / (post.covariance(i, i) + beta);
      u[i] += now - orderError(post.mean + post.covariance.col(i) * gain, f, truth);
    }
  }
  return u / kDraws;
}

}  // namespace arl
