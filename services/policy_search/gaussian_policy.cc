#include "services/policy_search/gaussian_policy.h"

#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace arl {

GaussianPolicy::GaussianPolicy(Eigen::VectorXd mean, Eigen::MatrixXd covariance)
    : GaussianPolicy(std::move(mean), Eigen::MatrixXd::Zero(0, 0), std::move(covariance)) {}

GaussianPolicy::GaussianPolicy(Eigen::VectorXd mean, Eigen::MatrixXd gain,
                               Eigen::MatrixXd covariance)
    : mean_(std::move(mean)), gain_(std::move(gain)), covariance_(std::move(covariance)) {
  if (gain_.size() == 0) gain_.resize(mean_.size(), 0);
  validate();
  Eigen::LLT<Eigen::MatrixXd> llt(covariance_);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("GaussianPolicy: covariance is not positive definite");
  }
  chol_ = llt.matrixL();
}

void GaussianPolicy::validate() const {
  const Eigen::Index d = mean_.size();
  if (d == 0) throw std::invalid_argument("GaussianPolicy: empty mean");
  if (covariance_.rows() != d || covariance_.cols() != d) {
    throw std::invalid_argument("GaussianPolicy: covariance must be " + std::to_string(d) + "x" +
                                std::to_string(d));
  }
  if (gain_.rows() != d) {
    throw std::invalid_argument("GaussianPolicy: gain must have " + std::to_string(d) + " rows");
  }
  if (!mean_.allFinite() || !covariance_.allFinite() || !gain_.allFinite()) {
    throw std::invalid_argument("GaussianPolicy: non-finite parameters");
  }
}

Eigen::VectorXd GaussianPolicy::meanFor(const Eigen::VectorXd& context) const {
  if (context.size() != gain_.cols()) {
    throw std::invalid_argument("GaussianPolicy: context has " + std::to_string(context.size()) +
                                " features, the policy expects " + std::to_string(gain_.cols()));
  }
  if (context.size() == 0) return mean_;
  return mean_ + gain_ * context;
}

Eigen::VectorXd GaussianPolicy::sample(const Eigen::VectorXd& context, std::mt19937_64& rng) const {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd z(mean_.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = normal(rng);
  return meanFor(context) + chol_.triangularView<Eigen::Lower>() * z;
}

double klDivergence(const GaussianPolicy& p, const GaussianPolicy& q,
                    const Eigen::MatrixXd& contexts) {
  if (p.dim() != q.dim()) throw std::invalid_argument("klDivergence: dimensions differ");
  const Eigen::Index d = p.dim();
  const Eigen::LLT<Eigen::MatrixXd> lq(q.covariance());
  const Eigen::LLT<Eigen::MatrixXd> lp(p.covariance());
  if (lq.info() != Eigen::Success || lp.info() != Eigen::Success) {
    throw std::invalid_argument("klDivergence: covariance is not positive definite");
  }
  // 1/2 [tr(Sq^-1 Sp) + (mq - mp)^T Sq^-1 (mq - mp) - d + ln det Sq - ln det Sp]
  const Eigen::MatrixXd solved = lq.solve(p.covariance());
  const double logdet_q = 2.0 * lq.matrixLLT().diagonal().array().log().sum();
  const double logdet_p = 2.0 * lp.matrixLLT().diagonal().array().log().sum();
  const double base = solved.trace() - static_cast<double>(d) + logdet_q - logdet_p;
  const Eigen::Index m = std::max<Eigen::Index>(contexts.cols(), 1);
  double mahalanobis = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::VectorXd s =
        contexts.cols() == 0 ? Eigen::VectorXd(0) : Eigen::VectorXd(contexts.col(j));
    const Eigen::VectorXd diff = q.meanFor(s) - p.meanFor(s);
    mahalanobis += diff.dot(lq.solve(diff));
  }
  return 0.5 * (base + mahalanobis / static_cast<double>(m));
}

}  // namespace arl
