#include "services/policy_search/reps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <nlopt.hpp>

namespace arl {
namespace {

struct DualProblem {
  const Eigen::VectorXd* rewards;
  const Eigen::MatrixXd* features;
  double epsilon;
  int evaluations = 0;
};

// x = [log eta, v]: optimising log eta keeps eta > 0 without a bound at zero.
double dualObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* p = static_cast<DualProblem*>(data);
  ++p->evaluations;
  const double eta = std::exp(x[0]);
  const Eigen::Index c = p->features->cols();
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x.data() + 1, c);
  const RepsDual g = repsDual(eta, v, *p->rewards, *p->features, p->epsilon);
  if (!grad.empty()) {
    grad[0] = eta * g.d_eta;
    for (Eigen::Index i = 0; i < c; ++i) grad[static_cast<std::size_t>(i) + 1] = g.d_v[i];
  }
  return g.value;
}

Eigen::VectorXd softmaxWeights(double eta, const Eigen::VectorXd& v, const Eigen::VectorXd& rewards,
                               const Eigen::MatrixXd& features) {
  Eigen::VectorXd z = rewards;
  if (features.cols() > 0) z.noalias() -= features * v;
  z /= eta;
  const Eigen::ArrayXd e = (z.array() - z.maxCoeff()).exp();
  return (e / e.sum()).matrix();
}

// Clamps the eigenvalues of a symmetric matrix from below.
Eigen::MatrixXd floorEigenvalues(const Eigen::MatrixXd& s, double min_variance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (s + s.transpose()));
  const Eigen::VectorXd values = eig.eigenvalues().cwiseMax(min_variance);
  return eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
}

GaussianPolicy interpolate(const GaussianPolicy& from, const GaussianPolicy& to, double t) {
  return GaussianPolicy((1.0 - t) * from.mean() + t * to.mean(),
                        (1.0 - t) * from.gain() + t * to.gain(),
                        (1.0 - t) * from.covariance() + t * to.covariance());
}

}  // namespace

RepsDual repsDual(double eta, const Eigen::VectorXd& v, const Eigen::VectorXd& rewards,
                  const Eigen::MatrixXd& features, double epsilon) {
  const Eigen::Index n = rewards.size();
  const Eigen::Index c = features.cols();
  Eigen::VectorXd delta = rewards;  // Bellman errors R_i - V(s_i)
  Eigen::VectorXd phi_hat = Eigen::VectorXd::Zero(c);
  if (c > 0) {
    delta.noalias() -= features * v;
    phi_hat = features.colwise().mean().transpose();
  }
  const Eigen::ArrayXd z = delta.array() / eta;
  const double zmax = z.maxCoeff();
  const Eigen::ArrayXd e = (z - zmax).exp();
  const double sum = e.sum();
  const double lse = zmax + std::log(sum) - std::log(static_cast<double>(n));
  const Eigen::VectorXd w = (e / sum).matrix();

  RepsDual g;
  g.value = eta * epsilon + (c > 0 ? v.dot(phi_hat) : 0.0) + eta * lse;
  g.d_eta = epsilon + lse - w.dot(delta) / eta;
  g.d_v = phi_hat;
  if (c > 0) g.d_v.noalias() -= features.transpose() * w;
  return g;
}

Reps::Reps(GaussianPolicy initial, RepsOptions options)
    : policy_(std::move(initial)), options_(options) {
  if (!(options_.epsilon > 0.0)) {
    throw std::invalid_argument("REPS: epsilon must be > 0, got " +
                                std::to_string(options_.epsilon));
  }
  if (!(options_.min_std > 0.0)) throw std::invalid_argument("REPS: min_std must be > 0");
}

UpdateReport Reps::update(const std::vector<Sample>& samples) {
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  const int dim = policy_.dim();
  const int c = policy_.contextDim();
  if (n < 2) throw std::invalid_argument("REPS: an update needs at least 2 samples");
  Eigen::VectorXd rewards(n);
  Eigen::MatrixXd omegas(n, dim);
  Eigen::MatrixXd features(n, c);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Sample& s = samples[static_cast<std::size_t>(i)];
    if (s.omega.size() != dim || s.context.size() != c || !std::isfinite(s.reward) ||
        !s.omega.allFinite() || !s.context.allFinite()) {
      throw std::invalid_argument("REPS: sample " + std::to_string(i) +
                                  " does not fit the policy (omega " + std::to_string(dim) +
                                  ", context " + std::to_string(c) + ", finite reward)");
    }
    rewards[i] = s.reward;
    omegas.row(i) = s.omega.transpose();
    if (c > 0) features.row(i) = s.context.transpose();
  }

  // The weights are invariant to shifting and scaling R (eta scales along), so the dual is
  // solved on rewards in [-1, 0], where eta's scale is known.
  // Halves first: finite rewards near +-DBL_MAX must not overflow into an infinite range (halving
  // is exact, so the values are those of (R - max) / (max - min)).
  const double rmax = rewards.maxCoeff();
  const double half_range = 0.5 * rmax - 0.5 * rewards.minCoeff();
  const double half_scale = half_range > 0.0 ? half_range : 0.5;
  const double scale = 2.0 * half_scale;  // for reporting eta in the rewards' units
  const Eigen::VectorXd normalised = (0.5 * rewards.array() - 0.5 * rmax) / half_scale;

  DualProblem problem{&normalised, &features, options_.epsilon, 0};
  std::vector<double> x(static_cast<std::size_t>(1 + c), 0.0);
  std::vector<double> lower(x.size(), -std::numeric_limits<double>::infinity());
  std::vector<double> upper(x.size(), std::numeric_limits<double>::infinity());
  lower[0] = std::log(1e-8);
  upper[0] = std::log(1e8);
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(x.size()));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(dualObjective, &problem);
  opt.set_ftol_rel(1e-12);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(1000);
  double value = 0.0;
  UpdateReport report;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // Converged to within round-off: x holds the last point, which is what we want.
  } catch (const std::exception& e) {
    // Any other failure (NLopt's generic failure, invalid arguments, a forced stop, no memory):
    // x is not a solution of the dual, so no step is taken from it.
    report.failure = std::string("REPS: the dual optimisation failed (") + e.what() +
                     "); the policy is unchanged";
    report.evaluations = problem.evaluations;
    report.step = 0.0;
    return report;
  }
  const double eta = std::exp(x[0]);
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x.data() + 1, c);
  weights_ = softmaxWeights(eta, v, normalised, features);
  if (!weights_.allFinite() || !std::isfinite(eta)) {
    report.failure = "REPS: the dual's solution is not finite (eta " + std::to_string(eta) +
                     "); the policy is unchanged";
    report.evaluations = problem.evaluations;
    report.step = 0.0;
    return report;
  }

  report.eta = eta * scale;
  report.evaluations = problem.evaluations;
  report.effective_samples = 1.0 / weights_.squaredNorm();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (weights_[i] > 0.0) {
      report.sample_kl += weights_[i] * std::log(static_cast<double>(n) * weights_[i]);
    }
  }

  // Weighted maximum likelihood: regress omega on [1, phi(s)], then the weighted residual
  // covariance with the unbiased normaliser 1 - sum w^2.
  Eigen::MatrixXd design(n, 1 + c);
  design.col(0).setOnes();
  if (c > 0) design.rightCols(c) = features;
  Eigen::MatrixXd gram = design.transpose() * weights_.asDiagonal() * design;
  if (c > 0) gram.diagonal().tail(c).array() += options_.ridge;
  const Eigen::MatrixXd coef =
      gram.ldlt().solve(design.transpose() * weights_.asDiagonal() * omegas);  // (1+c) x dim
  const Eigen::MatrixXd residual = omegas - design * coef;
  const double denom = std::max(1.0 - weights_.squaredNorm(), 1e-10);
  Eigen::MatrixXd cov = residual.transpose() * weights_.asDiagonal() * residual / denom;
  const double min_var = options_.min_std * options_.min_std;
  if (options_.diagonal_covariance) {
    cov = Eigen::MatrixXd(cov.diagonal().cwiseMax(min_var).asDiagonal());
  } else {
    cov = floorEigenvalues(cov, min_var);
  }
  const Eigen::VectorXd mean = coef.row(0).transpose();
  const Eigen::MatrixXd gain =
      c > 0 ? Eigen::MatrixXd(coef.bottomRows(c).transpose()) : Eigen::MatrixXd(dim, 0);
  const GaussianPolicy fitted(mean, gain, cov);

  // A non-contextual policy has one mean: one (empty) context, not n identical ones.
  const Eigen::MatrixXd contexts =
      c > 0 ? Eigen::MatrixXd(features.transpose()) : Eigen::MatrixXd(0, 1);
  report.unbounded_policy_kl = klDivergence(fitted, policy_, contexts);
  GaussianPolicy next = fitted;
  report.policy_kl = report.unbounded_policy_kl;
  if (options_.bounded_step && report.unbounded_policy_kl > options_.epsilon) {
    // KL(interpolated || old) grows with t: bisect for the largest t within epsilon.
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (klDivergence(interpolate(policy_, fitted, mid), policy_, contexts) <= options_.epsilon) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    report.step = lo;
    next = interpolate(policy_, fitted, lo);
    report.policy_kl = klDivergence(next, policy_, contexts);
  }
  policy_ = std::move(next);
  return report;
}

}  // namespace arl
