// The covariance of the reward model. The paper's (§II-A) is the squared exponential,
//   k(o, o') = theta0^2 exp(-r^2 / 2),  r = |o - o'| / theta1,
// with an optional length scale per outcome dimension. Matern 5/2 (issue 17, a departure from the
// paper named in docs/DESIGN.md) is twice differentiable instead of infinitely: it can follow a
// peaked (cone-shaped) reward such as 1000 - 100 |p - g| near its top, where the squared
// exponential's fit flattens,
//   k(o, o') = theta0^2 (1 + sqrt5 r + 5 r^2 / 3) exp(-sqrt5 r).
#pragma once

#include <Eigen/Core>

#include "services/reward_model/hyperparameters.h"

namespace arl {

enum class KernelKind { kSquaredExponential, kMatern52 };
const char* toString(KernelKind kind);

// k(A_i, B_j) for the columns of A (d x n) and B (d x m), for either kernel.
Eigen::MatrixXd kernelMatrix(KernelKind kind, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const Hyperparameters& theta);
// k from squared scaled distances r^2 (entries that would be subnormal are zero).
Eigen::MatrixXd kernelFromDistances(KernelKind kind, const Eigen::MatrixXd& d2, double signal_std);
// G with dk / dlog(theta1_j) = G .* r_j^2, r_j the scaled distance along dimension j (isotropic:
// dk / dlog(theta1) = G .* r^2), given k = kernelFromDistances(kind, d2, signal_std). The squared
// exponential's G is k itself; Matern 5/2's is (5/3) theta0^2 (1 + sqrt5 r) exp(-sqrt5 r).
Eigen::MatrixXd lengthGradientFactor(KernelKind kind, const Eigen::MatrixXd& d2,
                                     const Eigen::MatrixXd& k, double signal_std);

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
