#include "services/reward_model/reward_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlopt.hpp>

#include "services/reward_model/kernel.h"

namespace arl {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;
constexpr int kJitterAttempts = 8;

// Cholesky of K with the smallest jitter (from none, then 1e-10 x mean diagonal, x10 each
// attempt) that makes it positive definite. Returns false if none did.
bool factorise(Eigen::MatrixXd k, Eigen::MatrixXd* chol, double* jitter) {
  const double scale = k.diagonal().mean();
  double added = 0.0;
  for (int attempt = 0; attempt <= kJitterAttempts; ++attempt) {
    Eigen::LLT<Eigen::MatrixXd> llt(k);
    if (llt.info() == Eigen::Success) {
      *chol = llt.matrixL();
      *jitter = added;
      return true;
    }
    const double next = (added == 0.0) ? 1e-10 * scale : added * 10.0;
    k.diagonal().array() += next - added;
    added = next;
  }
  return false;
}

int parameterCount(const Hyperparameters& theta) {
  return 2 + static_cast<int>(theta.length_scales.size());
}

std::vector<double> toLog(const Hyperparameters& theta) {
  std::vector<double> x;
  x.push_back(std::log(theta.signal_std));
  for (Eigen::Index i = 0; i < theta.length_scales.size(); ++i) {
    x.push_back(std::log(theta.length_scales[i]));
  }
  x.push_back(std::log(theta.noise_std));
  return x;
}

Hyperparameters fromLog(const std::vector<double>& x) {
  Hyperparameters theta;
  theta.signal_std = std::exp(x.front());
  theta.length_scales.resize(static_cast<Eigen::Index>(x.size()) - 2);
  for (Eigen::Index i = 0; i < theta.length_scales.size(); ++i) {
    theta.length_scales[i] = std::exp(x[static_cast<std::size_t>(i) + 1]);
  }
  theta.noise_std = std::exp(x.back());
  return theta;
}

struct FitContext {
  const RewardModel* model;
  const HyperPrior* prior;
  const std::function<void(int)>* progress;
  int evaluations = 0;
  int not_positive_definite = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

double fitObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* ctx = static_cast<FitContext*>(data);
  ++ctx->evaluations;
  Eigen::VectorXd g;
  Eigen::VectorXd gp;
  const Hyperparameters theta = fromLog(x);
  const double lml = ctx->model->logMarginalLikelihood(theta, grad.empty() ? nullptr : &g);
  if (!std::isfinite(lml)) {
    // Not positive definite even with jitter: a very poor point, steer away from it. Counted,
    // so that a fit that met many of them can be told from a clean one.
    ++ctx->not_positive_definite;
    std::fill(grad.begin(), grad.end(), 0.0);
    return -1e300;
  }
  const double value = lml + ctx->prior->logDensity(theta, grad.empty() ? nullptr : &gp);
  for (std::size_t i = 0; i < grad.size(); ++i) {
    grad[i] = g[static_cast<Eigen::Index>(i)] + gp[static_cast<Eigen::Index>(i)];
  }
  if (value > ctx->best_value) {
    ctx->best_value = value;
    ctx->best_x = x;
  }
  if (*ctx->progress) (*ctx->progress)(ctx->evaluations);
  return value;
}

}  // namespace

RewardModel::RewardModel(int outcome_dim, Hyperparameters hyperparameters, PriorMean prior_mean,
                         KernelKind kernel)
    : outcome_dim_(outcome_dim),
      hyperparameters_(std::move(hyperparameters)),
      prior_mean_(prior_mean),
      kernel_(kernel),
      outcomes_(outcome_dim, 0),
      ratings_(0),
      chol_(0, 0),
      alpha_(0) {
  if (outcome_dim <= 0) {
    throw std::invalid_argument("RewardModel: outcome dimension must be > 0, got " +
                                std::to_string(outcome_dim));
  }
  hyperparameters_.validate(outcome_dim);
}

double RewardModel::priorMeanValue() const {
  if (prior_mean_ == PriorMean::kZero || ratings_.size() == 0) return 0.0;
  return ratings_.mean();
}

void RewardModel::addRating(const Outcome& outcome, double rating) {
  if (outcome.size() != outcome_dim_) {
    throw std::invalid_argument("RewardModel::addRating: outcome has " +
                                std::to_string(outcome.size()) + " values, the model expects " +
                                std::to_string(outcome_dim_));
  }
  if (!outcome.allFinite()) {
    throw std::invalid_argument("RewardModel::addRating: outcome has a non-finite value");
  }
  if (!std::isfinite(rating)) {
    throw std::invalid_argument("RewardModel::addRating: rating is not finite");
  }
  const Eigen::Index n = ratings_.size();
  const Eigen::VectorXd k = kernelMatrix(kernel_, outcomes_, outcome, hyperparameters_).col(0);
  const double kss = hyperparameters_.signal_std * hyperparameters_.signal_std +
                     hyperparameters_.noiseVariance() + jitter_;

  // [L 0; l^T d] with L l = k and d^2 = kss - |l|^2 (BayesOpt's cholesky_add_row), guarded:
  // a pivot that rounding has made tiny or negative falls back to a jittered refactorisation.
  Eigen::VectorXd l = k;
  if (n > 0) factor().triangularView<Eigen::Lower>().solveInPlace(l);
  const double d2 = kss - l.squaredNorm();

  outcomes_.conservativeResize(Eigen::NoChange, n + 1);
  outcomes_.col(n) = outcome;
  ratings_.conservativeResize(n + 1);
  ratings_[n] = rating;

  if (d2 > 1e-12 * kss) {
    if (chol_.rows() < n + 1) {
      // Grow the buffer geometrically: reallocating and copying the whole factor on every
      // rating, not the row solve, would dominate the cost of an add.
      const Eigen::Index capacity = std::max<Eigen::Index>(2 * chol_.rows(), 16);
      Eigen::MatrixXd grown(capacity, capacity);
      grown.topLeftCorner(n, n) = chol_.topLeftCorner(n, n);
      chol_.swap(grown);
    }
    chol_.row(n).head(n) = l.transpose();
    chol_.col(n).head(n).setZero();
    chol_(n, n) = std::sqrt(d2);
    solveAlpha();
  } else {
    refactorise();
  }
}

void RewardModel::replaceRating(int i, double rating) {
  if (i < 0 || i >= size()) {
    throw std::invalid_argument("RewardModel::replaceRating: no rating " + std::to_string(i) +
                                " among " + std::to_string(size()));
  }
  if (!std::isfinite(rating)) {
    throw std::invalid_argument("RewardModel::replaceRating: rating is not finite");
  }
  ratings_[i] = rating;
  solveAlpha();
}

void RewardModel::removeRating(int i) {
  if (i < 0 || i >= size()) {
    throw std::invalid_argument("RewardModel::removeRating: no rating " + std::to_string(i) +
                                " among " + std::to_string(size()));
  }
  const Eigen::Index n = ratings_.size(), tail = n - i - 1;
  outcomes_.middleCols(i, tail) = outcomes_.rightCols(tail).eval();
  outcomes_.conservativeResize(Eigen::NoChange, n - 1);
  ratings_.segment(i, tail) = ratings_.tail(tail).eval();
  ratings_.conservativeResize(n - 1);
  refactorise();
}

void RewardModel::setHyperparameters(const Hyperparameters& hyperparameters) {
  hyperparameters.validate(outcome_dim_);
  const Hyperparameters previous = hyperparameters_;
  hyperparameters_ = hyperparameters;
  try {
    refactorise();
  } catch (...) {
    hyperparameters_ = previous;
    refactorise();
    throw;
  }
}

void RewardModel::refactorise() {
  if (ratings_.size() == 0) {
    chol_.resize(0, 0);
    alpha_.resize(0);
    jitter_ = 0.0;
    return;
  }
  Eigen::MatrixXd k = kernelMatrix(kernel_, outcomes_, outcomes_, hyperparameters_);
  k.diagonal().array() += hyperparameters_.noiseVariance();
  if (!factorise(std::move(k), &chol_, &jitter_)) {
    throw std::runtime_error("RewardModel: covariance not positive definite with " +
                             hyperparameters_.toString());
  }
  solveAlpha();
}

void RewardModel::solveAlpha() {
  alpha_ = ratings_.array() - priorMeanValue();
  factor().triangularView<Eigen::Lower>().solveInPlace(alpha_);
  factor().transpose().triangularView<Eigen::Upper>().solveInPlace(alpha_);
}

Prediction RewardModel::predict(const Eigen::MatrixXd& outcomes) const {
  if (outcomes.rows() != outcome_dim_) {
    throw std::invalid_argument("RewardModel::predict: outcomes have " +
                                std::to_string(outcomes.rows()) + " rows, the model expects " +
                                std::to_string(outcome_dim_));
  }
  const double prior_variance = hyperparameters_.signal_std * hyperparameters_.signal_std;
  Prediction p;
  p.mean = Eigen::VectorXd::Constant(outcomes.cols(), priorMeanValue());
  p.variance = Eigen::VectorXd::Constant(outcomes.cols(), prior_variance);
  if (ratings_.size() == 0) return p;
  Eigen::MatrixXd ks = kernelMatrix(kernel_, outcomes_, outcomes, hyperparameters_);  // n x m
  p.mean.noalias() += ks.transpose() * alpha_;
  factor().triangularView<Eigen::Lower>().solveInPlace(ks);  // V = L^-1 k
  p.variance.array() -= ks.colwise().squaredNorm().transpose().array();
  p.variance = p.variance.cwiseMax(0.0);
  return p;
}

JointPrediction RewardModel::predictJoint(const Eigen::MatrixXd& outcomes) const {
  if (outcomes.rows() != outcome_dim_) {
    throw std::invalid_argument("RewardModel::predictJoint: outcomes have " +
                                std::to_string(outcomes.rows()) + " rows, the model expects " +
                                std::to_string(outcome_dim_));
  }
  JointPrediction p;
  p.mean = Eigen::VectorXd::Constant(outcomes.cols(), priorMeanValue());
  p.covariance = kernelMatrix(kernel_, outcomes, outcomes, hyperparameters_);
  if (ratings_.size() == 0) return p;
  Eigen::MatrixXd ks = kernelMatrix(kernel_, outcomes_, outcomes, hyperparameters_);  // n x m
  p.mean.noalias() += ks.transpose() * alpha_;
  factor().triangularView<Eigen::Lower>().solveInPlace(ks);
  p.covariance.noalias() -= ks.transpose() * ks;
  return p;
}

double RewardModel::logMarginalLikelihood() const {
  if (ratings_.size() == 0) return 0.0;
  const Eigen::VectorXd centred = ratings_.array() - priorMeanValue();
  return -0.5 * centred.dot(alpha_) - factor().diagonal().array().log().sum() -
         0.5 * static_cast<double>(ratings_.size()) * kLog2Pi;
}

double RewardModel::logMarginalLikelihood(const Hyperparameters& theta,
                                          Eigen::VectorXd* gradient) const {
  const Eigen::Index n = ratings_.size();
  if (gradient) gradient->setZero(parameterCount(theta));
  if (n == 0) return 0.0;

  const Eigen::MatrixXd scaled = scaleByLengths(outcomes_, theta);
  const Eigen::MatrixXd d2 = squaredDistances(scaled, scaled);
  const Eigen::MatrixXd kf = kernelFromDistances(kernel_, d2, theta.signal_std);
  Eigen::MatrixXd k = kf;
  k.diagonal().array() += theta.noiseVariance();
  Eigen::MatrixXd chol;
  double jitter = 0.0;
  if (!factorise(std::move(k), &chol, &jitter)) return -std::numeric_limits<double>::infinity();

  const Eigen::VectorXd centred = ratings_.array() - priorMeanValue();
  Eigen::VectorXd alpha = centred;
  chol.triangularView<Eigen::Lower>().solveInPlace(alpha);
  chol.triangularView<Eigen::Lower>().transpose().solveInPlace(alpha);
  const double lml = -0.5 * centred.dot(alpha) - chol.diagonal().array().log().sum() -
                     0.5 * static_cast<double>(n) * kLog2Pi;
  if (!gradient) return lml;

  // d lml / d p = 1/2 tr((alpha alpha^T - K^-1) dK/dp) = 1/2 sum(W .* dK/dp).
  Eigen::MatrixXd linv = Eigen::MatrixXd::Identity(n, n);
  chol.triangularView<Eigen::Lower>().solveInPlace(linv);
  Eigen::MatrixXd w = alpha * alpha.transpose();
  // K^-1 = L^-T L^-1 as a symmetric rank-n update: half the flops of the general product.
  Eigen::MatrixXd kinv = Eigen::MatrixXd::Zero(n, n);
  kinv.selfadjointView<Eigen::Lower>().rankUpdate(linv.transpose());
  w -= kinv.selfadjointView<Eigen::Lower>();

  Eigen::VectorXd& g = *gradient;
  const Eigen::MatrixXd wk = w.cwiseProduct(kf);
  g[0] = wk.sum();  // dK/dlog(theta0) = 2 Kf, for either kernel
  // dK/dlog(theta1_j) = G .* r_j^2 (kernel.h): for the squared exponential G = Kf.
  const Eigen::MatrixXd wg =
      kernel_ == KernelKind::kSquaredExponential
          ? wk
          : w.cwiseProduct(lengthGradientFactor(kernel_, d2, kf, theta.signal_std));
  if (theta.isotropic()) {
    g[1] = 0.5 * wg.cwiseProduct(d2).sum();
  } else {
    for (int j = 0; j < outcome_dim_; ++j) {
      const Eigen::VectorXd row = scaled.row(j).transpose();
      const Eigen::MatrixXd dj = squaredDistances(row.transpose(), row.transpose());
      g[1 + j] = 0.5 * wg.cwiseProduct(dj).sum();
    }
  }
  g[g.size() - 1] = theta.noiseVariance() * w.trace();  // dK/dlog(sqrt(beta)) = 2 beta I
  return lml;
}

double RewardModel::logPosterior(const HyperPrior& prior) const {
  return logMarginalLikelihood() + prior.logDensity(hyperparameters_, nullptr);
}

RewardModel::FitResult RewardModel::fitHyperparameters(const HyperparameterBounds& bounds,
                                                       int restarts, std::uint64_t seed,
                                                       const HyperPrior& prior,
                                                       const std::function<void(int)>& progress) {
  if (prior.enabled) prior.validate();
  FitResult result;
  if (ratings_.size() == 0) return result;
  const int np = parameterCount(hyperparameters_);
  std::vector<double> lower(static_cast<std::size_t>(np)), upper(static_cast<std::size_t>(np));
  lower.front() = std::log(bounds.min_signal_std);
  upper.front() = std::log(bounds.max_signal_std);
  for (int i = 1; i < np - 1; ++i) {
    lower[static_cast<std::size_t>(i)] = std::log(bounds.min_length_scale);
    upper[static_cast<std::size_t>(i)] = std::log(bounds.max_length_scale);
  }
  lower.back() = std::log(bounds.min_noise_std);
  upper.back() = std::log(bounds.max_noise_std);
  for (int i = 0; i < np; ++i) {
    if (!(lower[static_cast<std::size_t>(i)] < upper[static_cast<std::size_t>(i)])) {
      throw std::invalid_argument("fitHyperparameters: empty bounds for parameter " +
                                  std::to_string(i));
    }
  }

  FitContext ctx;
  ctx.model = this;
  ctx.prior = &prior;
  ctx.progress = &progress;
  std::mt19937_64 rng(seed);
  for (int r = 0; r <= restarts; ++r) {
    std::vector<double> x = toLog(hyperparameters_);
    if (r > 0) {
      for (int i = 0; i < np; ++i) {
        std::uniform_real_distribution<double> u(lower[static_cast<std::size_t>(i)],
                                                 upper[static_cast<std::size_t>(i)]);
        x[static_cast<std::size_t>(i)] = u(rng);
      }
    }
    for (int i = 0; i < np; ++i) {
      auto& xi = x[static_cast<std::size_t>(i)];
      xi = std::min(std::max(xi, lower[static_cast<std::size_t>(i)]),
                    upper[static_cast<std::size_t>(i)]);
    }
    nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(np));
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_max_objective(fitObjective, &ctx);
    opt.set_ftol_rel(1e-9);
    opt.set_xtol_rel(1e-7);
    opt.set_maxeval(200);
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const std::exception&) {
      // Round-off or a forced stop: the best point seen is kept by fitObjective.
    }
  }
  result.evaluations = ctx.evaluations;
  result.not_positive_definite = ctx.not_positive_definite;
  result.restarts = restarts;
  if (!ctx.best_x.empty() && ctx.best_value > logPosterior(prior)) {
    setHyperparameters(fromLog(ctx.best_x));
  }
  result.log_marginal_likelihood = logMarginalLikelihood();
  result.log_posterior = logPosterior(prior);
  return result;
}

}  // namespace arl
