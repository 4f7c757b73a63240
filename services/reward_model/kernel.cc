#include "services/reward_model/kernel.h"

#include <cmath>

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
  return squaredExponentialFromDistances(d2, theta.signal_std);
}

Eigen::MatrixXd squaredExponentialFromDistances(const Eigen::MatrixXd& d2, double signal_std) {
  // exp(-708) is the smallest normal double; 1400 leaves room for theta0^2 down to 1e-300.
  const double s2 = signal_std * signal_std;
  return d2.unaryExpr([s2](double x) { return x < 1400.0 ? s2 * std::exp(-0.5 * x) : 0.0; });
}

}  // namespace arl
