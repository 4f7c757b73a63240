#include "services/policy_search/gaussian_policy.h"

#include <algorithm>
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

namespace {

bool isDiagonal(const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (i != j && m(i, j) != 0.0) return false;
    }
  }
  return true;
}

// The mean of a function of the mean difference q - p over the contexts.
template <class F>
double averageOverContexts(const GaussianPolicy& p, const GaussianPolicy& q,
                           const Eigen::MatrixXd& contexts, F f) {
  const Eigen::Index m = std::max<Eigen::Index>(contexts.cols(), 1);
  double sum = 0.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::VectorXd s =
        contexts.cols() == 0 ? Eigen::VectorXd(0) : Eigen::VectorXd(contexts.col(j));
    sum += f(q.meanFor(s) - p.meanFor(s));
  }
  return sum / static_cast<double>(m);
}

}  // namespace

double klDivergence(const GaussianPolicy& p, const GaussianPolicy& q,
                    const Eigen::MatrixXd& contexts) {
  if (p.dim() != q.dim()) throw std::invalid_argument("klDivergence: dimensions differ");
  const Eigen::Index d = p.dim();
  if (isDiagonal(p.covariance()) && isDiagonal(q.covariance())) {
    // O(d) for the diagonal policies REPS fits by default (the bounded step calls this often).
    const Eigen::ArrayXd vp = p.covariance().diagonal().array();
    const Eigen::ArrayXd vq = q.covariance().diagonal().array();
    if ((vp <= 0.0).any() || (vq <= 0.0).any()) {
      throw std::invalid_argument("klDivergence: covariance is not positive definite");
    }
    const double base = (vp / vq).sum() - static_cast<double>(d) + vq.log().sum() - vp.log().sum();
    const double mahalanobis = averageOverContexts(
        p, q, contexts,
        [&](const Eigen::VectorXd& diff) { return (diff.array().square() / vq).sum(); });
    return 0.5 * (base + mahalanobis);
  }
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
  const double mahalanobis = averageOverContexts(
      p, q, contexts, [&](const Eigen::VectorXd& diff) { return diff.dot(lq.solve(diff)); });
  return 0.5 * (base + mahalanobis);
}

}  // namespace arl
