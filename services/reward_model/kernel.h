// The squared-exponential covariance of §II-A, k(o, o') = theta0^2 exp(-|o - o'|^2 / (2 theta1^2)),
// with an optional length scale per outcome dimension.
#pragma once

#include <Eigen/Core>

#include "services/reward_model/hyperparameters.h"

namespace arl {

// k(A_i, B_j) for the columns of A (d x n) and B (d x m).
Eigen::MatrixXd squaredExponential(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                   const Hyperparameters& theta);

// The columns of `x` divided by the length scales (isotropic: by the one scale).
Eigen::MatrixXd scaleByLengths(const Eigen::MatrixXd& x, const Hyperparameters& theta);

// theta0^2 exp(-d2 / 2) for squared scaled distances, with entries that would underflow set to
// zero: subnormal results make a kernel evaluation several times slower.
Eigen::MatrixXd squaredExponentialFromDistances(const Eigen::MatrixXd& d2, double signal_std);

// |a_i - b_j|^2 for scaled columns.
Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace arl
