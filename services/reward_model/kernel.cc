#include "services/reward_model/kernel.h"

namespace arl {

Eigen::MatrixXd scaleByLengths(const Eigen::MatrixXd& x, const Hyperparameters& theta) {
  if (theta.isotropic()) return x / theta.length_scales[0];
  return theta.length_scales.cwiseInverse().asDiagonal() * x;
}

Eigen::MatrixXd squaredDistances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  // |a|^2 + |b|^2 - 2 a.b, clamped: rounding can make a zero distance slightly negative.
  const Eigen::VectorXd an = a.colwise().squaredNorm().transpose();
  const Eigen::RowVectorXd bn = b.colwise().squaredNorm();
  Eigen::MatrixXd d2 = -2.0 * (a.transpose() * b);
  d2.colwise() += an;
  d2.rowwise() += bn;
  return d2.cwiseMax(0.0);
}

Eigen::MatrixXd squaredExponential(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                   const Hyperparameters& theta) {
  const Eigen::MatrixXd d2 = squaredDistances(scaleByLengths(a, theta), scaleByLengths(b, theta));
  return (theta.signal_std * theta.signal_std) * (-0.5 * d2.array()).exp().matrix();
}

}  // namespace arl
