// Synthetic reward-model data shared by the GP benchmarks (gp_bench.cc, gp_compare.cc) and
// mirrored in sklearn_gp_compare.py: outcomes o ~ U[-1, 1]^5 and
//   R(o) = 1000 - 100 |A o - p| + N(0, 20^2),
// a linear "forward kinematics" A (2 x 5) to a planar point, as in the five-link task's reward.
// gp_bench.cc draws from std::mt19937_64; gp_compare.cc reads the CSVs the Python script writes
// (numpy's generator), so the comparison with scikit-learn uses exactly the same numbers.
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace arl::bench {

constexpr int kOutcomeDim = 5;
constexpr double kNoiseStd = 20.0;

inline Eigen::Matrix<double, 2, kOutcomeDim> syntheticA() {
  Eigen::Matrix<double, 2, kOutcomeDim> a;
  a << 1.0, 0.8, 0.6, 0.4, 0.2,  //
      0.2, 0.4, 0.6, 0.8, 1.0;
  return a;
}
inline Eigen::Vector2d syntheticTarget() { return Eigen::Vector2d(0.5, -0.3); }

// The noise-free reward of one outcome.
inline double syntheticReward(const Eigen::VectorXd& o) {
  return 1000.0 - 100.0 * (syntheticA() * o - syntheticTarget()).norm();
}

struct SyntheticData {
  Eigen::MatrixXd outcomes;  // d x n
  Eigen::VectorXd ratings;   // n
};

// n rated outcomes (ratings with noise), or, with noise_std = 0, noise-free rewards.
inline SyntheticData makeSyntheticData(int n, std::uint64_t seed, double noise_std = kNoiseStd) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  SyntheticData data;
  data.outcomes.resize(kOutcomeDim, n);
  data.ratings.resize(n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < kOutcomeDim; ++i) data.outcomes(i, j) = uniform(rng);
    data.ratings[j] = syntheticReward(data.outcomes.col(j)) + noise_std * normal(rng);
  }
  return data;
}

}  // namespace arl::bench

#include "services/reward_model/hyperparameters.h"

namespace arl::bench {

// The fit set-up shared with sklearn_gp_compare.py: the start theta (scikit-learn's defaults
// ConstantKernel(1) * RBF(1) + WhiteKernel(1)) and the box, in natural std units (scikit-learn
// gets the squares for ConstantKernel and WhiteKernel, which are variances).
inline Hyperparameters fitStart() {
  Hyperparameters theta;
  theta.signal_std = 1.0;
  theta.length_scales = Eigen::VectorXd::Constant(1, 1.0);  // isotropic, as in the paper
  theta.noise_std = 1.0;
  return theta;
}

inline HyperparameterBounds fitBounds() {
  HyperparameterBounds b;
  b.min_signal_std = 1e-1;
  b.max_signal_std = 1e4;
  b.min_length_scale = 1e-2;
  b.max_length_scale = 1e2;
  b.min_noise_std = 1e-1;
  b.max_noise_std = 1e3;
  return b;
}

}  // namespace arl::bench
