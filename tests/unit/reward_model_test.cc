// Tests the GP reward model (RewardModel): posterior, log marginal likelihood, incremental updates.
#include "services/reward_model/reward_model.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "services/reward_model/kernel.h"

namespace arl {
namespace {

constexpr double kTwoPi = 6.283185307179586;

Hyperparameters isotropic(double signal, double length, double noise) {
  return Hyperparameters::isotropic(signal, length, noise);
}

// k(a, b) written out from the paper's formula, with one length scale per dimension.
double seKernel(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double signal,
                const Eigen::VectorXd& lengths) {
  double r2 = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double l = lengths.size() == 1 ? lengths[0] : lengths[i];
    r2 += (a[i] - b[i]) * (a[i] - b[i]) / (l * l);
  }
  return signal * signal * std::exp(-0.5 * r2);
}

struct Dense {
  Eigen::MatrixXd k;     // K = [k(o_i, o_j)] + beta I
  Eigen::MatrixXd kinv;  // K^-1, dense inverse
};

Dense denseCovariance(const Eigen::MatrixXd& o, const Hyperparameters& h) {
  const Eigen::Index n = o.cols();
  Dense d;
  d.k.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      d.k(i, j) = seKernel(o.col(i), o.col(j), h.signal_std, h.length_scales);
    }
    d.k(i, i) += h.noise_std * h.noise_std;
  }
  d.kinv = d.k.inverse();
  return d;
}

// The three-point example: outcomes (0,0), (1,0), (0,2) rated 1, -2, 3.
struct ThreePoints {
  Eigen::MatrixXd outcomes{2, 3};
  Eigen::VectorXd ratings{3};
  Eigen::MatrixXd tests{2, 4};
  ThreePoints() {
    outcomes << 0.0, 1.0, 0.0,  //
        0.0, 0.0, 2.0;
    ratings << 1.0, -2.0, 3.0;
    // A training point, two points in between and one far away.
    tests << 1.0, 0.5, -0.3, 6.0,  //
        0.0, 0.5, 1.2, -5.0;
  }
};

void checkAgainstDense(const Hyperparameters& h, PriorMean prior) {
  const ThreePoints data;
  RewardModel model(2, h, prior);
  for (int i = 0; i < 3; ++i) model.addRating(data.outcomes.col(i), data.ratings[i]);
  ASSERT_EQ(model.size(), 3);

  const Dense d = denseCovariance(data.outcomes, h);
  const double m = prior == PriorMean::kDataMean ? data.ratings.mean() : 0.0;
  const Eigen::VectorXd centred = data.ratings.array() - m;
  const Prediction p = model.predict(data.tests);
  ASSERT_EQ(p.mean.size(), 4);
  ASSERT_EQ(p.variance.size(), 4);
  for (Eigen::Index j = 0; j < data.tests.cols(); ++j) {
    Eigen::VectorXd k(3);
    for (Eigen::Index i = 0; i < 3; ++i) {
      k[i] = seKernel(data.outcomes.col(i), data.tests.col(j), h.signal_std, h.length_scales);
    }
    // mu = m + k^T K^-1 (R - m); sigma^2 = k(o,o) - k^T K^-1 k (latent: no beta added).
    const double mu = m + k.dot(d.kinv * centred);
    const double var = h.signal_std * h.signal_std - k.dot(d.kinv * k);
    EXPECT_NEAR(p.mean[j], mu, 1e-10 * (1.0 + std::abs(mu))) << "test point " << j;
    EXPECT_NEAR(p.variance[j], var, 1e-10) << "test point " << j;
  }
  // Far from the data the posterior falls back to the prior: mean m, variance theta0^2.
  EXPECT_NEAR(p.mean[3], m, 1e-6);
  EXPECT_NEAR(p.variance[3], h.signal_std * h.signal_std, 1e-6);

  // log p(R | O) = -1/2 (R-m)^T K^-1 (R-m) - 1/2 log det K - n/2 log 2 pi.
  const double lml = -0.5 * centred.dot(d.kinv * centred) - 0.5 * std::log(d.k.determinant()) -
                     1.5 * std::log(kTwoPi);
  EXPECT_NEAR(model.logMarginalLikelihood(), lml, 1e-10 * std::abs(lml));
  EXPECT_NEAR(model.logMarginalLikelihood(h, nullptr), lml, 1e-10 * std::abs(lml));
}

TEST(RewardModelTest, PosteriorMatchesDenseFormulasIsotropic) {
  checkAgainstDense(isotropic(1.5, 0.8, 0.3), PriorMean::kZero);
}

TEST(RewardModelTest, PosteriorMatchesDenseFormulasPerDimension) {
  Hyperparameters h = isotropic(2.0, 1.0, 0.5);
  h.length_scales = Eigen::Vector2d(0.7, 1.9);
  checkAgainstDense(h, PriorMean::kZero);
}

TEST(RewardModelTest, PosteriorMatchesDenseFormulasDataMean) {
  checkAgainstDense(isotropic(1.5, 0.8, 0.3), PriorMean::kDataMean);
}

TEST(RewardModelTest, HandComputedOnePoint) {
  // One rating R = 2 at o = 0, theta0 = 1, theta1 = 1, beta = 1: K = 2, so
  // mu(o) = exp(-o^2/2) * 2 / 2 and sigma^2(o) = 1 - exp(-o^2) / 2.
  RewardModel model(1, isotropic(1.0, 1.0, 1.0));
  model.addRating(Eigen::VectorXd::Zero(1), 2.0);
  Eigen::MatrixXd o(1, 2);
  o << 0.0, 1.0;
  const Prediction p = model.predict(o);
  EXPECT_NEAR(p.mean[0], 1.0, 1e-12);
  EXPECT_NEAR(p.variance[0], 0.5, 1e-12);
  EXPECT_NEAR(p.mean[1], std::exp(-0.5), 1e-12);
  EXPECT_NEAR(p.variance[1], 1.0 - 0.5 * std::exp(-1.0), 1e-12);
  EXPECT_NEAR(p.stddev()[0], std::sqrt(0.5), 1e-12);
}

TEST(RewardModelTest, EmptyModelPredictsPrior) {
  RewardModel model(3, isotropic(4.0, 1.0, 1.0));
  const Prediction p = model.predict(Eigen::MatrixXd::Random(3, 5));
  for (Eigen::Index i = 0; i < 5; ++i) {
    EXPECT_EQ(p.mean[i], 0.0);
    EXPECT_DOUBLE_EQ(p.variance[i], 16.0);
  }
}

// No kernel entry is ever subnormal, whatever theta0 (subnormals cost ~100x in the factorisation);
// entries above DBL_MIN keep their exact value.
TEST(RewardModelTest, KernelEntriesAreNeverSubnormal) {
  for (const double theta0 : {1e-150, 1e-5, 1e-2, 1.0, 1e3}) {
    Eigen::MatrixXd d2(1, 4000);
    for (int i = 0; i < d2.cols(); ++i) d2(0, i) = 0.5 * i;
    const Eigen::MatrixXd k = squaredExponentialFromDistances(d2, theta0);
    int zeros = 0;
    for (int i = 0; i < k.cols(); ++i) {
      ASSERT_NE(std::fpclassify(k(0, i)), FP_SUBNORMAL)
          << "theta0 " << theta0 << " d2 " << d2(0, i);
      const double exact = theta0 * theta0 * std::exp(-0.5 * d2(0, i));
      if (exact >= std::numeric_limits<double>::min()) {
        EXPECT_EQ(k(0, i), exact);
      } else {
        EXPECT_EQ(k(0, i), 0.0);
        ++zeros;
      }
    }
    EXPECT_GT(zeros, 0) << "the range reached the cutoff";
  }
}

// theta with per-dimension length scales, and two sets of random 3-d outcomes (4 and 2 columns).
struct KernelScene {
  Hyperparameters h;
  Eigen::MatrixXd a, b;
  explicit KernelScene(std::uint64_t seed) : h(isotropic(1.7, 1.0, 1.0)), a(3, 4), b(3, 2) {
    h.length_scales = Eigen::Vector3d(0.5, 2.0, 1.3);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = n(rng);
    for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = n(rng);
  }
};

TEST(RewardModelTest, KernelMatchesFormula) {
  const KernelScene scene(3);
  const Hyperparameters& h = scene.h;
  const Eigen::MatrixXd &a = scene.a, &b = scene.b;
  const Eigen::MatrixXd k = squaredExponential(a, b, h);
  ASSERT_EQ(k.rows(), 4);
  ASSERT_EQ(k.cols(), 2);
  for (Eigen::Index i = 0; i < 4; ++i) {
    for (Eigen::Index j = 0; j < 2; ++j) {
      EXPECT_NEAR(k(i, j), seKernel(a.col(i), b.col(j), 1.7, h.length_scales), 1e-12);
    }
  }
}

// --- log marginal likelihood gradient ---------------------------------------------------------

RewardModel randomModel(int dim, int n, const Hyperparameters& h, PriorMean prior,
                        std::uint64_t seed, KernelKind kernel = KernelKind::kSquaredExponential) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  RewardModel model(dim, h, prior, kernel);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd o(dim);
    double sum = 0.0;  // summed by hand: GCC 12 flags a false array-bounds on o.sum()
    for (int j = 0; j < dim; ++j) {
      o[j] = 1.5 * normal(rng);
      sum += o[j];
    }
    model.addRating(o, 5.0 + 3.0 * std::sin(sum) + 0.5 * normal(rng));
  }
  return model;
}

// Log parameters in the gradient's order: [log theta0, log theta1..., log sqrt(beta)].
Eigen::VectorXd toLog(const Hyperparameters& h) {
  Eigen::VectorXd x(2 + h.length_scales.size());
  x[0] = std::log(h.signal_std);
  x.segment(1, h.length_scales.size()) = h.length_scales.array().log().matrix();
  x[x.size() - 1] = std::log(h.noise_std);
  return x;
}

Hyperparameters fromLog(const Eigen::VectorXd& x) {
  Hyperparameters h;
  h.signal_std = std::exp(x[0]);
  h.length_scales = x.segment(1, x.size() - 2).array().exp().matrix();
  h.noise_std = std::exp(x[x.size() - 1]);
  return h;
}

void checkGradient(const Hyperparameters& h, PriorMean prior,
                   KernelKind kernel = KernelKind::kSquaredExponential) {
  const RewardModel model = randomModel(3, 25, h, prior, 11, kernel);
  Eigen::VectorXd g;
  const double value = model.logMarginalLikelihood(h, &g);
  ASSERT_TRUE(std::isfinite(value));
  const Eigen::VectorXd x = toLog(h);
  ASSERT_EQ(g.size(), x.size());
  const double step = 1e-5;
  Eigen::VectorXd fd(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    Eigen::VectorXd up = x, down = x;
    up[i] += step;
    down[i] -= step;
    fd[i] = (model.logMarginalLikelihood(fromLog(up), nullptr) -
             model.logMarginalLikelihood(fromLog(down), nullptr)) /
            (2.0 * step);
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double scale = std::max({std::abs(fd[i]), std::abs(g[i]), 1e-3 * fd.norm()});
    EXPECT_LT(std::abs(g[i] - fd[i]) / scale, 1e-5)
        << "parameter " << i << ": analytic " << g[i] << ", finite difference " << fd[i];
  }
  EXPECT_LT((g - fd).norm() / fd.norm(), 1e-5);
}

TEST(RewardModelTest, LmlGradientIsotropicZeroPrior) {
  checkGradient(isotropic(2.5, 0.9, 0.7), PriorMean::kZero);
}

TEST(RewardModelTest, LmlGradientIsotropicDataMean) {
  checkGradient(isotropic(2.5, 0.9, 0.7), PriorMean::kDataMean);
}

TEST(RewardModelTest, LmlGradientPerDimensionZeroPrior) {
  Hyperparameters h = isotropic(2.5, 1.0, 0.7);
  h.length_scales = Eigen::Vector3d(0.6, 1.4, 3.0);
  checkGradient(h, PriorMean::kZero);
}

TEST(RewardModelTest, LmlGradientPerDimensionDataMean) {
  Hyperparameters h = isotropic(2.5, 1.0, 0.7);
  h.length_scales = Eigen::Vector3d(0.6, 1.4, 3.0);
  checkGradient(h, PriorMean::kDataMean);
}

// Matern 5/2's length-scale derivative is its own term (kernel.h's G): a wrong factor (say the
// squared exponential's G = k, or a missing (1 + sqrt5 r)) fails these.
TEST(RewardModelTest, LmlGradientMaternIsotropic) {
  checkGradient(isotropic(2.5, 0.9, 0.7), PriorMean::kZero, KernelKind::kMatern52);
}

TEST(RewardModelTest, LmlGradientMaternPerDimension) {
  Hyperparameters h = isotropic(2.5, 1.0, 0.7);
  h.length_scales = Eigen::Vector3d(0.6, 1.4, 3.0);
  checkGradient(h, PriorMean::kDataMean, KernelKind::kMatern52);
}

TEST(RewardModelTest, MaternMatchesFormulaAndIsLessSmooth) {
  const KernelScene scene(8);
  const Hyperparameters& h = scene.h;
  const Eigen::MatrixXd &a = scene.a, &b = scene.b;
  const Eigen::MatrixXd k = kernelMatrix(KernelKind::kMatern52, a, b, h);
  for (Eigen::Index i = 0; i < 4; ++i) {
    for (Eigen::Index j = 0; j < 2; ++j) {
      const double r = (a.col(i) - b.col(j)).cwiseQuotient(h.length_scales).norm();
      const double expected = 1.7 * 1.7 * (1.0 + std::sqrt(5.0) * r + 5.0 / 3.0 * r * r) *
                              std::exp(-std::sqrt(5.0) * r);
      EXPECT_NEAR(k(i, j), expected, 1e-12);
    }
  }
  // The same length scale: at a tenth of it, Matern 5/2 has lost more correlation than the
  // squared exponential (1 - 5 r^2 / 6 against 1 - r^2 / 2 near 0), so nearby outcomes can differ.
  const Hyperparameters one = isotropic(1.0, 1.0, 1.0);
  Eigen::MatrixXd o0 = Eigen::MatrixXd::Zero(1, 1), o1 = Eigen::MatrixXd::Constant(1, 1, 0.1);
  const double se = kernelMatrix(KernelKind::kSquaredExponential, o0, o1, one)(0, 0);
  const double m52 = kernelMatrix(KernelKind::kMatern52, o0, o1, one)(0, 0);
  EXPECT_NEAR(1.0 - se, 0.005, 1e-4);
  EXPECT_NEAR(1.0 - m52, 5.0 / 6.0 * 0.01, 2e-4);
  // A Matern model predicts through the same formulas: mu at a rated outcome near its rating.
  RewardModel model(1, isotropic(10.0, 1.0, 0.01), PriorMean::kZero, KernelKind::kMatern52);
  model.addRating(Eigen::VectorXd::Constant(1, 0.0), 7.0);
  EXPECT_NEAR(model.predict(o0).mean[0], 7.0 * 100.0 / (100.0 + 1e-4), 1e-9);
  EXPECT_NEAR(model.predict(o1).mean[0], 7.0 * 100.0 * m52 / (100.0 + 1e-4), 1e-9);
}

TEST(RewardModelTest, LmlWithOtherThetaMatchesModelBuiltWithIt) {
  // logMarginalLikelihood(theta) must not depend on the model's own theta.
  const Hyperparameters a = isotropic(1.0, 0.5, 0.2);
  const Hyperparameters b = isotropic(3.0, 2.0, 1.1);
  const RewardModel ma = randomModel(2, 12, a, PriorMean::kZero, 5);
  const RewardModel mb = randomModel(2, 12, b, PriorMean::kZero, 5);
  EXPECT_NEAR(ma.logMarginalLikelihood(b, nullptr), mb.logMarginalLikelihood(), 1e-9);
  EXPECT_NEAR(mb.logMarginalLikelihood(a, nullptr), ma.logMarginalLikelihood(), 1e-9);
}

// --- incremental updates ----------------------------------------------------------------------

void checkIncrementalEqualsBatch(const Hyperparameters& h, PriorMean prior) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = 40;
  Eigen::MatrixXd o(2, n);
  Eigen::VectorXd r(n);
  for (int i = 0; i < n; ++i) {
    o(0, i) = u(rng);
    o(1, i) = u(rng);
    r[i] = 10.0 * std::cos(o(0, i)) + o(1, i) + noise(rng);
  }
  Eigen::MatrixXd tests(2, 30);
  for (Eigen::Index i = 0; i < tests.size(); ++i) tests.data()[i] = 1.3 * u(rng);

  RewardModel incremental(2, h, prior);
  RewardModel batch(2, isotropic(7.0, 3.0, 2.0), prior);  // other theta while adding
  for (int i = 0; i < n; ++i) {
    incremental.addRating(o.col(i), r[i]);
    batch.addRating(o.col(i), r[i]);
    // Check along the way, not just at the end.
    if (i == 0 || i == 9 || i == n - 1) {
      RewardModel reference = batch;
      reference.setHyperparameters(h);
      const Prediction a = incremental.predict(tests);
      const Prediction b = reference.predict(tests);
      for (Eigen::Index j = 0; j < tests.cols(); ++j) {
        EXPECT_NEAR(a.mean[j], b.mean[j], 1e-9) << "after " << i + 1 << " ratings";
        EXPECT_NEAR(a.variance[j], b.variance[j], 1e-9) << "after " << i + 1 << " ratings";
      }
      EXPECT_NEAR(incremental.logMarginalLikelihood(), reference.logMarginalLikelihood(), 1e-9);
    }
  }
  EXPECT_EQ(incremental.size(), n);
  EXPECT_EQ(incremental.outcomes(), o);
  EXPECT_EQ(incremental.ratings(), r);
}

TEST(RewardModelTest, IncrementalAddRatingEqualsBatchZeroPrior) {
  checkIncrementalEqualsBatch(isotropic(5.0, 1.2, 0.8), PriorMean::kZero);
}

TEST(RewardModelTest, IncrementalAddRatingEqualsBatchDataMean) {
  Hyperparameters h = isotropic(5.0, 1.0, 0.8);
  h.length_scales = Eigen::Vector2d(0.9, 2.5);
  checkIncrementalEqualsBatch(h, PriorMean::kDataMean);
}

TEST(RewardModelTest, DuplicateOutcomesStayWellDefined) {
  // The same outcome rated twice (the noise keeps K positive definite): the posterior mean there
  // is the shrunk average of the two ratings, 2 theta0^2 / (2 theta0^2 + beta) * mean(R).
  RewardModel model(1, isotropic(1.0, 1.0, 0.5));
  model.addRating(Eigen::VectorXd::Constant(1, 0.3), 4.0);
  model.addRating(Eigen::VectorXd::Constant(1, 0.3), 2.0);
  const Prediction p = model.predict(Eigen::MatrixXd::Constant(1, 1, 0.3));
  EXPECT_NEAR(p.mean[0], 2.0 / 2.25 * 3.0, 1e-10);
  // sigma^2 = 1 - [1 1] K^-1 [1 1]^T with K = [[1.25 1][1 1.25]]: 1 - 2 / 2.25.
  EXPECT_NEAR(p.variance[0], 1.0 - 2.0 / 2.25, 1e-10);
}

// --- hyperparameter fit -----------------------------------------------------------------------

// The progress callback sees every evaluation, in order, and does not change the fit.
TEST(RewardModelTest, FitProgressCountsEveryEvaluationAndChangesNothing) {
  RewardModel a(1, isotropic(30.0, 3.0, 30.0));
  for (int i = 0; i < 30; ++i) {
    const double x = 0.3 * i;
    a.addRating(Eigen::VectorXd::Constant(1, x), 100.0 * std::sin(x) + (i % 3) * 5.0);
  }
  RewardModel b = a;
  std::vector<int> seen;
  const RewardModel::FitResult with =
      a.fitHyperparameters(HyperparameterBounds{}, 2, 3, HyperPrior{},
                           [&](int evaluations) { seen.push_back(evaluations); });
  const RewardModel::FitResult without = b.fitHyperparameters(HyperparameterBounds{}, 2, 3);
  ASSERT_EQ(static_cast<int>(seen.size()), with.evaluations);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], static_cast<int>(i) + 1);
  EXPECT_EQ(with.evaluations, without.evaluations);
  EXPECT_EQ(a.hyperparameters().toString(), b.hyperparameters().toString());
}

TEST(RewardModelTest, FittedNoiseMatchesKnownNoise) {
  // y = 100 sin(x) + N(0, 10^2), 200 points on [0, 10].
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::normal_distribution<double> noise(0.0, 10.0);
  RewardModel model(1, isotropic(30.0, 3.0, 30.0));
  for (int i = 0; i < 200; ++i) {
    const double x = u(rng);
    model.addRating(Eigen::VectorXd::Constant(1, x), 100.0 * std::sin(x) + noise(rng));
  }
  const double before = model.logMarginalLikelihood();
  const RewardModel::FitResult fit = model.fitHyperparameters(HyperparameterBounds{}, 3, 7);
  const Hyperparameters& h = model.hyperparameters();
  EXPECT_GT(fit.evaluations, 0);
  EXPECT_GE(fit.log_marginal_likelihood, before);
  EXPECT_NEAR(fit.log_marginal_likelihood, model.logMarginalLikelihood(), 1e-9);
  EXPECT_NEAR(h.noise_std, 10.0, 2.5) << h.toString();
  // The fitted function should also be sensible: an amplitude of the order of 100 and a length
  // scale of the order of sin's (radians), neither at a bound.
  EXPECT_GT(h.signal_std, 30.0) << h.toString();
  EXPECT_LT(h.signal_std, 1000.0) << h.toString();
  EXPECT_GT(h.length_scales[0], 0.5) << h.toString();
  EXPECT_LT(h.length_scales[0], 5.0) << h.toString();
  // At the fit, the gradient vanishes for parameters strictly inside the bounds.
  Eigen::VectorXd g;
  model.logMarginalLikelihood(h, &g);
  EXPECT_LT(g.cwiseAbs().maxCoeff(), 1e-2) << g.transpose();
}

// The fit's random restarts are drawn and can win: a sum of a fast sine and a slow trend has a
// local optimum with a long length scale (the sine as noise) and a better one with a short
// length scale (the sine as signal). L-BFGS from a long-length-scale start stays in the first.
TEST(RewardModelTest, RandomRestartsFindABetterOptimumThanTheStart) {
  auto data = [] {
    RewardModel m(1, isotropic(1.0, 30.0, 3.0));
    for (int i = 0; i < 60; ++i) {
      const double x = 0.1 * i;
      m.addRating(Eigen::VectorXd::Constant(1, x), 3.0 * std::sin(4.0 * x) + 0.5 * x);
    }
    return m;
  };
  const HyperparameterBounds bounds{1e-2, 1e2, 1e-2, 1e2, 1e-3, 1e2};
  RewardModel single = data();
  const RewardModel::FitResult one = single.fitHyperparameters(bounds, 0, 5);
  RewardModel restarted = data();
  const RewardModel::FitResult many = restarted.fitHyperparameters(bounds, 10, 5);
  EXPECT_EQ(many.restarts, 10);
  EXPECT_GT(many.evaluations, one.evaluations);
  EXPECT_GT(many.log_marginal_likelihood, one.log_marginal_likelihood + 5.0)
      << "single: " << single.hyperparameters().toString()
      << " restarted: " << restarted.hyperparameters().toString();
  EXPECT_LT(restarted.hyperparameters().length_scales[0], 1.0)
      << restarted.hyperparameters().toString();
}

// The MAP objective adds log p(theta): its gradient is checked like the likelihood's, and
// log p(theta) peaks at the medians.
TEST(RewardModelTest, HyperpriorDensityAndGradient) {
  const HyperPrior prior{true, 50.0, 0.7, 2.0, 1.1, 5.0, 0.4};
  const Hyperparameters at_median = isotropic(50.0, 2.0, 5.0);
  Eigen::VectorXd g;
  EXPECT_DOUBLE_EQ(prior.logDensity(at_median, &g), 0.0);
  EXPECT_EQ(g, Eigen::VectorXd::Zero(3));
  Hyperparameters theta;
  theta.signal_std = 80.0;
  theta.length_scales = Eigen::Vector2d(0.5, 3.0);
  theta.noise_std = 2.0;
  const double value = prior.logDensity(theta, &g);
  ASSERT_EQ(g.size(), 4);
  const double z0 = std::log(80.0 / 50.0) / 0.7, z1 = std::log(0.5 / 2.0) / 1.1,
               z2 = std::log(3.0 / 2.0) / 1.1, z3 = std::log(2.0 / 5.0) / 0.4;
  EXPECT_NEAR(value, -0.5 * (z0 * z0 + z1 * z1 + z2 * z2 + z3 * z3), 1e-12);
  // d/d(log x) by central differences in log space.
  const double h = 1e-6;
  for (int k = 0; k < 4; ++k) {
    auto shifted = [&](double d) {
      Hyperparameters t = theta;
      if (k == 0) t.signal_std *= std::exp(d);
      if (k == 1 || k == 2) t.length_scales[k - 1] *= std::exp(d);
      if (k == 3) t.noise_std *= std::exp(d);
      return prior.logDensity(t, nullptr);
    };
    EXPECT_NEAR(g[k], (shifted(h) - shifted(-h)) / (2.0 * h), 1e-6) << "parameter " << k;
  }
  HyperPrior off = prior;
  off.enabled = false;
  EXPECT_EQ(off.logDensity(theta, &g), 0.0);
  EXPECT_THROW((HyperPrior{true, -1.0, 1.0, 1.0, 1.0, 1.0, 1.0}.validate()), std::invalid_argument);
}

// A MAP fit maximises likelihood plus prior: it beats the ML fit on that objective and lands
// between the ML optimum and the prior's medians.
TEST(RewardModelTest, MapFitMaximisesLikelihoodPlusPrior) {
  auto data = [] {
    RewardModel m(1, isotropic(1.0, 1.0, 0.5));
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0.0, 0.3);
    for (int i = 0; i < 8; ++i) {
      const double x = 0.7 * i;
      m.addRating(Eigen::VectorXd::Constant(1, x), std::sin(x) + n(rng));
    }
    return m;
  };
  const HyperPrior prior{true, 1.0, 0.5, 5.0, 0.3, 0.3, 0.5};
  RewardModel ml = data();
  ml.fitHyperparameters(HyperparameterBounds{}, 3, 1);
  RewardModel map = data();
  const RewardModel::FitResult fit = map.fitHyperparameters(HyperparameterBounds{}, 3, 1, prior);
  EXPECT_NEAR(fit.log_posterior, map.logPosterior(prior), 1e-9);
  EXPECT_GE(map.logPosterior(prior), ml.logPosterior(prior) - 1e-9);
  EXPECT_GE(ml.logMarginalLikelihood(), map.logMarginalLikelihood() - 1e-9);
  // The prior wants a length scale of 5 (tight); the data a short one: MAP sits in between.
  const double l_ml = ml.hyperparameters().length_scales[0];
  const double l_map = map.hyperparameters().length_scales[0];
  EXPECT_GT(l_map, l_ml * 1.2) << "ML " << l_ml << " MAP " << l_map;
  EXPECT_LT(l_map, 5.0);
}

TEST(RewardModelTest, FitRespectsBounds) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 10.0);
  RewardModel model(1, isotropic(30.0, 1.0, 30.0));
  for (int i = 0; i < 30; ++i) {
    const double x = 0.3 * i;
    model.addRating(Eigen::VectorXd::Constant(1, x), 100.0 * std::sin(x) + noise(rng));
  }
  HyperparameterBounds b;
  b.min_noise_std = 25.0;  // above the true noise: the fit must stop at the bound
  b.max_noise_std = 40.0;
  b.min_length_scale = 0.5;
  b.max_length_scale = 2.0;
  model.fitHyperparameters(b, 2, 1);
  const Hyperparameters& h = model.hyperparameters();
  EXPECT_GE(h.noise_std, 25.0 * (1.0 - 1e-9));
  EXPECT_LE(h.noise_std, 40.0 * (1.0 + 1e-9));
  EXPECT_LT(h.noise_std, 26.0) << h.toString();
  EXPECT_GE(h.length_scales[0], 0.5 * (1.0 - 1e-9));
  EXPECT_LE(h.length_scales[0], 2.0 * (1.0 + 1e-9));
}

// --- input validation -------------------------------------------------------------------------

TEST(RewardModelTest, BadRatingsThrowAndLeaveModelUnchanged) {
  RewardModel model(2, isotropic(1.0, 1.0, 0.5));
  model.addRating(Eigen::Vector2d(0.0, 1.0), 3.0);
  model.addRating(Eigen::Vector2d(1.0, 0.0), -1.0);
  Eigen::MatrixXd tests(2, 3);
  tests << 0.1, 0.5, 2.0,  //
      0.9, 0.5, -1.0;
  const Prediction before = model.predict(tests);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  EXPECT_THROW(model.addRating(Eigen::VectorXd::Zero(3), 1.0), std::invalid_argument);
  EXPECT_EQ(model.size(), 2);
  EXPECT_THROW(model.addRating(Eigen::VectorXd::Zero(1), 1.0), std::invalid_argument);
  EXPECT_EQ(model.size(), 2);
  EXPECT_THROW(model.addRating(Eigen::Vector2d(nan, 0.0), 1.0), std::invalid_argument);
  EXPECT_EQ(model.size(), 2);
  EXPECT_THROW(model.addRating(Eigen::Vector2d(0.0, inf), 1.0), std::invalid_argument);
  EXPECT_EQ(model.size(), 2);
  EXPECT_THROW(model.addRating(Eigen::Vector2d(0.5, 0.5), nan), std::invalid_argument);
  EXPECT_EQ(model.size(), 2);
  EXPECT_THROW(model.addRating(Eigen::Vector2d(0.5, 0.5), -inf), std::invalid_argument);
  EXPECT_EQ(model.size(), 2);

  EXPECT_EQ(model.outcomes().cols(), 2);
  EXPECT_EQ(model.ratings().size(), 2);
  const Prediction after = model.predict(tests);
  EXPECT_EQ(after.mean, before.mean);
  EXPECT_EQ(after.variance, before.variance);
  // And the model still accepts a good rating.
  model.addRating(Eigen::Vector2d(0.5, 0.5), 2.0);
  EXPECT_EQ(model.size(), 3);
}

TEST(RewardModelTest, InvalidConstructionAndPredictionThrow) {
  EXPECT_THROW(RewardModel(0, isotropic(1.0, 1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(RewardModel(1, isotropic(-1.0, 1.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(RewardModel(1, isotropic(1.0, 0.0, 1.0)), std::invalid_argument);
  EXPECT_THROW(RewardModel(1, isotropic(1.0, 1.0, 0.0)), std::invalid_argument);
  Hyperparameters wrong = isotropic(1.0, 1.0, 1.0);
  wrong.length_scales = Eigen::Vector2d(1.0, 1.0);
  EXPECT_THROW(RewardModel(3, wrong), std::invalid_argument);
  RewardModel model(2, isotropic(1.0, 1.0, 1.0));
  EXPECT_THROW(model.predict(Eigen::MatrixXd::Zero(3, 1)), std::invalid_argument);
  EXPECT_THROW(model.setHyperparameters(isotropic(1.0, 1.0, -2.0)), std::invalid_argument);
  EXPECT_EQ(model.hyperparameters().noise_std, 1.0);
}

}  // namespace
}  // namespace arl

namespace arl {

// Amend / undo at the model level: replacing a rating equals having been given the new one;
// removing one equals never having had it (K refactorised without that row and column).
TEST(RewardModelTest, ReplaceAndRemoveRatingMatchAFreshModel) {
  const Hyperparameters h = Hyperparameters::isotropic(1.5, 0.8, 0.2);
  const auto o = [](double x, double y) { return Eigen::Vector2d(x, y); };
  RewardModel edited(2, h, PriorMean::kDataMean);
  edited.addRating(o(0, 0), 1.0);
  edited.addRating(o(1, 0), 2.0);
  edited.addRating(o(0, 1), 3.0);
  edited.replaceRating(1, -4.0);
  edited.removeRating(0);
  RewardModel fresh(2, h, PriorMean::kDataMean);
  fresh.addRating(o(1, 0), -4.0);
  fresh.addRating(o(0, 1), 3.0);
  ASSERT_EQ(edited.size(), 2);
  Eigen::MatrixXd at(2, 3);
  at << 0, 1, 0.5, 0, 0, 0.5;
  const Prediction a = edited.predict(at), b = fresh.predict(at);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.mean[i], b.mean[i], 1e-12) << i;
    EXPECT_NEAR(a.variance[i], b.variance[i], 1e-12) << i;
  }
  EXPECT_NEAR(edited.logMarginalLikelihood(), fresh.logMarginalLikelihood(), 1e-10);
  EXPECT_THROW(edited.replaceRating(2, 1.0), std::invalid_argument);
  EXPECT_THROW(edited.replaceRating(0, std::nan("")), std::invalid_argument);
  EXPECT_THROW(edited.removeRating(-1), std::invalid_argument);
  edited.removeRating(1);
  edited.removeRating(0);
  EXPECT_EQ(edited.size(), 0);
  EXPECT_NEAR(edited.predict(at).mean[0], 0.0, 1e-12);
}

}  // namespace arl
