#include "services/reward_model/kernel.h"

#include <cmath>
#include <limits>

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
  // Entries that would be subnormal (below DBL_MIN) are set to zero: subnormal arithmetic is
  // ~100x slower and the values are meaningless next to the diagonal. theta0^2 exp(-x / 2) <
  // DBL_MIN exactly when x > 2 (log theta0^2 - log DBL_MIN), so the cutoff moves with theta0.
  const double s2 = signal_std * signal_std;
  const double cutoff = 2.0 * (std::log(s2) - std::log(std::numeric_limits<double>::min()));
  return d2.unaryExpr([s2, cutoff](double x) {
    if (!(x < cutoff)) return 0.0;
    const double k = s2 * std::exp(-0.5 * x);
    return k >= std::numeric_limits<double>::min() ? k : 0.0;  // rounding at the cutoff
  });
}

const char* toString(KernelKind kind) {
  return kind == KernelKind::kMatern52 ? "Matern 5/2" : "squared exponential";
}

Eigen::MatrixXd kernelMatrix(KernelKind kind, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                             const Hyperparameters& theta) {
  if (kind == KernelKind::kSquaredExponential) return squaredExponential(a, b, theta);
  const Eigen::MatrixXd d2 = squaredDistances(scaleByLengths(a, theta), scaleByLengths(b, theta));
  return kernelFromDistances(kind, d2, theta.signal_std);
}

Eigen::MatrixXd kernelFromDistances(KernelKind kind, const Eigen::MatrixXd& d2, double signal_std) {
  if (kind == KernelKind::kSquaredExponential) {
    return squaredExponentialFromDistances(d2, signal_std);
  }
  const double s2 = signal_std * signal_std;
  const double sqrt5 = std::sqrt(5.0);
  return d2.unaryExpr([s2, sqrt5](double x) {
    const double r = std::sqrt(x);
    const double k = s2 * (1.0 + sqrt5 * r + 5.0 / 3.0 * x) * std::exp(-sqrt5 * r);
    return k >= std::numeric_limits<double>::min() ? k : 0.0;
  });
}

Eigen::MatrixXd lengthGradientFactor(KernelKind kind, const Eigen::MatrixXd& d2,
                                     const Eigen::MatrixXd& k, double signal_std) {
  if (kind == KernelKind::kSquaredExponential) return k;
  const double s2 = signal_std * signal_std;
  const double sqrt5 = std::sqrt(5.0);
  return d2.unaryExpr([s2, sqrt5](double x) {
    const double r = std::sqrt(x);
    const double g = 5.0 / 3.0 * s2 * (1.0 + sqrt5 * r) * std::exp(-sqrt5 * r);
    return g >= std::numeric_limits<double>::min() ? g : 0.0;
  });
}

}  // namespace arl
