// Tests REPS (dual, KL bounds, convergence), the Gaussian policy and its KL divergence.
#include "services/policy_search/reps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/policy_search/gaussian_policy.h"
#include "services/policy_search/policy_search.h"

namespace arl {
namespace {

constexpr double kLn2 = 0.6931471805599453;
constexpr double kLn3 = 1.0986122886681098;

// --- the dual ---------------------------------------------------------------------------------

TEST(RepsDualTest, HandComputedValue) {
  // R = (0, 1), no features, eta = 1, eps = 0.5: g = 0.5 + log((1 + e) / 2),
  // dg/deta = eps + log((1 + e) / 2) - (0 w0 + 1 w1) / eta with w1 = e / (1 + e).
  const Eigen::Vector2d r(0.0, 1.0);
  const RepsDual g = repsDual(1.0, Eigen::VectorXd(0), r, Eigen::MatrixXd(2, 0), 0.5);
  const double e = std::exp(1.0);
  EXPECT_NEAR(g.value, 0.5 + std::log((1.0 + e) / 2.0), 1e-12);
  EXPECT_NEAR(g.d_eta, 0.5 + std::log((1.0 + e) / 2.0) - e / (1.0 + e), 1e-12);
  EXPECT_EQ(g.d_v.size(), 0);
}

TEST(RepsDualTest, StableForLargeRewards) {
  // exp(R / eta) overflows a double for R = 1e5, eta = 1; the log-sum-exp must not.
  const Eigen::Vector3d r(1e5, 1e5 - 1.0, 1e5 - 2.0);
  const RepsDual g = repsDual(1.0, Eigen::VectorXd(0), r, Eigen::MatrixXd(3, 0), 0.1);
  ASSERT_TRUE(std::isfinite(g.value));
  const double lse = 1e5 + std::log((1.0 + std::exp(-1.0) + std::exp(-2.0)) / 3.0);
  EXPECT_NEAR(g.value, 0.1 + lse, 1e-9 * 1e5);
}

TEST(RepsDualTest, GradientMatchesFiniteDifferencesWithContext) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> n(0.0, 1.0);
  const int samples = 30, c = 3;
  Eigen::VectorXd r(samples);
  Eigen::MatrixXd features(samples, c);
  for (int i = 0; i < samples; ++i) {
    for (int j = 0; j < c; ++j) features(i, j) = n(rng) + (j == 0 ? 1.0 : 0.0);
    r[i] = 2.0 * features(i, 0) - features(i, 2) + n(rng);
  }
  const double eps = 0.7;
  for (const double eta : {0.3, 1.0, 4.0}) {
    const Eigen::Vector3d v(0.4, -0.3, 0.8);
    const RepsDual g = repsDual(eta, v, r, features, eps);
    ASSERT_EQ(g.d_v.size(), c);
    const double h = 1e-6;
    const double fd_eta = (repsDual(eta + h, v, r, features, eps).value -
                           repsDual(eta - h, v, r, features, eps).value) /
                          (2.0 * h);
    EXPECT_NEAR(g.d_eta, fd_eta, 1e-6 * std::max(1.0, std::abs(fd_eta))) << "eta " << eta;
    for (int j = 0; j < c; ++j) {
      Eigen::VectorXd up = v, down = v;
      up[j] += h;
      down[j] -= h;
      const double fd = (repsDual(eta, up, r, features, eps).value -
                         repsDual(eta, down, r, features, eps).value) /
                        (2.0 * h);
      EXPECT_NEAR(g.d_v[j], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "eta " << eta << " v" << j;
    }
    // d_v = phi_hat - sum w_i phi_i is not trivially zero here.
    EXPECT_GT(g.d_v.norm(), 1e-3);
  }
}

// --- the update -------------------------------------------------------------------------------

std::vector<Sample> sampleFrom(const GaussianPolicy& pi, int n, std::mt19937_64& rng,
                               const std::function<double(const Eigen::VectorXd&)>& reward) {
  std::vector<Sample> s;
  for (int i = 0; i < n; ++i) {
    Sample x;
    x.context = Eigen::VectorXd(0);
    x.omega = pi.sample(x.context, rng);
    x.reward = reward(x.omega);
    s.push_back(x);
  }
  return s;
}

double sampleKl(const Eigen::VectorXd& w) {
  double kl = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (w[i] > 0.0) kl += w[i] * std::log(static_cast<double>(w.size()) * w[i]);
  }
  return kl;
}

void checkKlBounds(bool bounded) {
  std::mt19937_64 rng(bounded ? 31 : 30);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int unbounded_above = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const double eps = 0.05 + 1.5 * u(rng);
    const int dim = 1 + trial % 6;
    const int samples = 5 + trial % 30;
    RepsOptions o;
    o.epsilon = eps;
    o.bounded_step = bounded;
    o.diagonal_covariance = trial % 2 == 0;
    Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(dim), Eigen::MatrixXd::Identity(dim, dim)), o);
    const double scale = std::pow(10.0, -3.0 + 6.0 * u(rng));  // rewards from 1e-3 to 1e3
    for (int update = 0; update < 3; ++update) {
      const GaussianPolicy old = reps.policy();
      std::vector<Sample> s = sampleFrom(old, samples, rng, [&](const Eigen::VectorXd& w) {
        return scale * (n(rng) - w.squaredNorm());
      });
      if (trial % 5 == 0) s[0].reward += 50.0 * scale;  // an outlier
      const UpdateReport r = reps.update(s);
      EXPECT_LE(r.sample_kl, eps * 1.05) << "trial " << trial << " update " << update;
      EXPECT_NEAR(r.sample_kl, sampleKl(reps.weights()), 1e-9);
      EXPECT_NEAR(reps.weights().sum(), 1.0, 1e-9);
      EXPECT_GT(r.eta, 0.0);
      EXPECT_GE(r.effective_samples, 1.0 - 1e-9);
      EXPECT_LE(r.effective_samples, samples + 1e-9);
      const Eigen::MatrixXd no_context(0, 1);
      EXPECT_NEAR(r.policy_kl, klDivergence(reps.policy(), old, no_context), 1e-9);
      if (r.unbounded_policy_kl > eps * 1.05) ++unbounded_above;
      if (bounded) {
        EXPECT_LE(r.policy_kl, eps * 1.05) << "trial " << trial << " update " << update;
        EXPECT_GE(r.step, 0.0);
        EXPECT_LE(r.step, 1.0);
      } else {
        EXPECT_EQ(r.policy_kl, r.unbounded_policy_kl);
        EXPECT_EQ(r.step, 1.0);
      }
    }
  }
  // The weighted-ML fit does exceed eps in some trials, so the bounded step had work to do.
  EXPECT_GT(unbounded_above, 0);
}

TEST(RepsTest, SampleKlIsBoundedByEpsilon) { checkKlBounds(false); }

TEST(RepsTest, BoundedStepKeepsPolicyKlWithinEpsilon) { checkKlBounds(true); }

TEST(RepsTest, SampleKlWithContextIsBoundedAndWeightsMatchTheDual) {
  // Contextual REPS: features phi(s) = (s), policy N(a + A s, Sigma), reward depends on s.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const double eps = 0.5;
  RepsOptions o;
  o.epsilon = eps;
  Reps reps(GaussianPolicy(Eigen::Vector2d::Zero(), Eigen::MatrixXd::Zero(2, 1),
                           Eigen::Matrix2d::Identity()),
            o);
  ASSERT_EQ(reps.policy().contextDim(), 1);
  std::vector<Sample> s;
  for (int i = 0; i < 40; ++i) {
    Sample x;
    x.context = Eigen::VectorXd::Constant(1, 2.0 * n(rng));
    x.omega = reps.policy().sample(x.context, rng);
    // The best omega depends on the context: omega* = (s, -s).
    x.reward = -(x.omega - Eigen::Vector2d(x.context[0], -x.context[0])).squaredNorm() +
               5.0 * x.context[0];
    s.push_back(x);
  }
  const UpdateReport r = reps.update(s);
  EXPECT_LE(r.sample_kl, eps * 1.05);
  EXPECT_NEAR(r.sample_kl, sampleKl(reps.weights()), 1e-9);
  // The value function absorbs the context's own reward (5 s), so the gain should point toward
  // omega* = (s, -s): A ~ (+, -).
  EXPECT_GT(reps.policy().gain()(0, 0), 0.0);
  EXPECT_LT(reps.policy().gain()(1, 0), 0.0);
}

TEST(RepsTest, WeightsAreExponentialInReward) {
  // Without features, w_i ∝ exp(R_i / eta): log-weight differences are reward differences / eta.
  std::mt19937_64 rng(2);
  Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Identity(3, 3)),
            RepsOptions{});
  const std::vector<Sample> s = sampleFrom(
      reps.policy(), 20, rng, [](const Eigen::VectorXd& w) { return 10.0 - w.squaredNorm(); });
  const UpdateReport r = reps.update(s);
  const Eigen::VectorXd& w = reps.weights();
  for (int i = 1; i < 20; ++i) {
    EXPECT_NEAR(std::log(w[i] / w[0]), (s[i].reward - s[0].reward) / r.eta, 1e-6);
  }
  // And the new mean is the weighted mean of the samples.
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(3);
  for (int i = 0; i < 20; ++i) mean += w[i] * s[static_cast<std::size_t>(i)].omega;
  EXPECT_LT((reps.policy().mean() - mean).norm(), 1e-9);
}

TEST(RepsTest, EqualRewardsLeaveTheSamplesUniform) {
  std::mt19937_64 rng(3);
  Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2)),
            RepsOptions{});
  const std::vector<Sample> s =
      sampleFrom(reps.policy(), 10, rng, [](const Eigen::VectorXd&) { return 3.0; });
  const UpdateReport r = reps.update(s);
  EXPECT_NEAR(r.sample_kl, 0.0, 1e-12);
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(reps.weights()[i], 0.1, 1e-12);
}

// The weighted maximum-likelihood covariance with the unbiased normaliser of weighted samples:
// Sigma = sum_i w_i (omega_i - mu)(omega_i - mu)^T / (1 - sum_i w_i^2), checked against the
// update's own weights (diagonal and full covariance).
TEST(RepsTest, WeightedCovarianceUsesTheUnbiasedNormaliser) {
  for (const bool diagonal : {true, false}) {
    std::mt19937_64 rng(21);
    RepsOptions o;
    o.diagonal_covariance = diagonal;
    o.min_std = 1e-9;
    Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Identity(3, 3)), o);
    const std::vector<Sample> s = sampleFrom(reps.policy(), 12, rng, [](const Eigen::VectorXd& w) {
      return -(w - Eigen::Vector3d(1.0, -0.5, 0.2)).squaredNorm();
    });
    ASSERT_TRUE(reps.update(s).failure.empty());
    const Eigen::VectorXd w = reps.weights();
    Eigen::VectorXd mu = Eigen::VectorXd::Zero(3);
    for (int i = 0; i < 12; ++i) mu += w[i] * s[static_cast<std::size_t>(i)].omega;
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(3, 3);
    for (int i = 0; i < 12; ++i) {
      const Eigen::VectorXd d = s[static_cast<std::size_t>(i)].omega - mu;
      cov += w[i] * d * d.transpose();
    }
    cov /= 1.0 - w.squaredNorm();
    if (diagonal) cov = Eigen::MatrixXd(cov.diagonal().asDiagonal());
    EXPECT_LT((reps.policy().mean() - mu).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((reps.policy().covariance() - cov).cwiseAbs().maxCoeff(), 1e-10)
        << "diagonal " << diagonal << "\n"
        << reps.policy().covariance() << "\nvs\n"
        << cov;
    // The normaliser matters here: the weights are far from uniform.
    EXPECT_GT(w.squaredNorm(), 1.5 / 12.0);
  }
}

// Finite rewards near +-DBL_MAX: the range must not overflow (it would make the weights NaN).
TEST(RepsTest, HugeFiniteRewardsStillUpdate) {
  Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1)),
            RepsOptions{});
  const double big = std::numeric_limits<double>::max();
  const std::vector<Sample> s = {
      Sample{Eigen::VectorXd(0), Eigen::VectorXd::Constant(1, 1.0), big},
      Sample{Eigen::VectorXd(0), Eigen::VectorXd::Constant(1, -1.0), -big},
      Sample{Eigen::VectorXd(0), Eigen::VectorXd::Constant(1, 0.5), 0.0}};
  const UpdateReport r = reps.update(s);
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_TRUE(reps.weights().allFinite());
  EXPECT_GT(reps.policy().mean()[0], 0.0);  // toward the best sample
}

// Any failure of the dual's optimiser (here NLopt's generic failure on an absurd bound) leaves the
// policy exactly as it was and says why; it is not thrown into the iteration loop.
TEST(RepsTest, AFailedDualLeavesThePolicyUnchangedAndSaysWhy) {
  RepsOptions o;
  o.epsilon = 1e300;
  Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Identity(1, 1)), o);
  const GaussianPolicy before = reps.policy();
  std::vector<Sample> s;
  for (int i = 0; i < 5; ++i) {
    s.push_back(
        Sample{Eigen::VectorXd(0), Eigen::VectorXd::Constant(1, i), static_cast<double>(i)});
  }
  UpdateReport r;
  ASSERT_NO_THROW(r = reps.update(s));
  EXPECT_NE(r.failure.find("dual optimisation failed"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("policy is unchanged"), std::string::npos) << r.failure;
  EXPECT_EQ(reps.policy().mean(), before.mean());
  EXPECT_EQ(reps.policy().covariance(), before.covariance());
  EXPECT_EQ(r.step, 0.0);
}

// reuse_iterations = 2: each update sees the last two iterations' samples, oldest first, and the
// window slides (the third iteration's window holds iterations 1 and 2).
TEST(PolicySearchTest, ReuseIterationsWindowHoldsTheLastIterations) {
  PolicySearchOptions ps;
  ps.rollouts_per_iteration = 3;
  ps.reuse_iterations = 2;
  PolicySearch search(
      std::make_unique<Reps>(
          GaussianPolicy(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2)), RepsOptions{}),
      ps, 11);
  std::vector<std::vector<std::uint64_t>> ids;
  for (int it = 0; it < 3; ++it) {
    const std::vector<Episode> episodes = search.sampleIteration();
    ASSERT_EQ(episodes.size(), 3u);
    ids.emplace_back();
    for (const Episode& e : episodes) {
      ids.back().push_back(e.id);
      search.setOutcome(e.id, Eigen::VectorXd::Constant(1, e.omega[0]));
    }
    const std::vector<Episode> window = search.window();
    std::vector<std::uint64_t> expected;
    for (int k = std::max(0, it - 1); k <= it; ++k) {
      expected.insert(expected.end(), ids[static_cast<std::size_t>(k)].begin(),
                      ids[static_cast<std::size_t>(k)].end());
    }
    std::vector<std::uint64_t> got;
    for (const Episode& e : window) got.push_back(e.id);
    EXPECT_EQ(got, expected) << "iteration " << it;
    ASSERT_EQ(search.windowOutcomes().size(), window.size());
    std::vector<double> rewards;
    for (const Episode& e : window) rewards.push_back(-e.omega.squaredNorm());
    EXPECT_THROW(search.update(std::vector<double>(window.size() + 1, 0.0)), std::invalid_argument);
    EXPECT_TRUE(search.update(rewards).failure.empty());
  }
}

TEST(RepsTest, RejectsBadInput) {
  EXPECT_THROW(Reps(GaussianPolicy(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2)),
                    RepsOptions{0.0}),
               std::invalid_argument);
  Reps reps(GaussianPolicy(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Identity(2, 2)),
            RepsOptions{});
  const GaussianPolicy before = reps.policy();
  std::vector<Sample> one{Sample{Eigen::VectorXd(0), Eigen::Vector2d(1, 1), 1.0}};
  EXPECT_THROW(reps.update(one), std::invalid_argument);
  std::vector<Sample> wrong{Sample{Eigen::VectorXd(0), Eigen::Vector2d(1, 1), 1.0},
                            Sample{Eigen::VectorXd(0), Eigen::Vector3d(1, 1, 1), 2.0}};
  EXPECT_THROW(reps.update(wrong), std::invalid_argument);
  std::vector<Sample> nan{Sample{Eigen::VectorXd(0), Eigen::Vector2d(1, 1), 1.0},
                          Sample{Eigen::VectorXd(0), Eigen::Vector2d(0, 1), std::nan("")}};
  EXPECT_THROW(reps.update(nan), std::invalid_argument);
  EXPECT_EQ(reps.policy().mean(), before.mean());
}

// --- convergence on a 100-dimensional quadratic bandit -----------------------------------------

TEST(RepsTest, ConvergesOnHundredDimensionalQuadratic) {
  // R(w) = 100 - |w - w*|^2 with w* = 1: R(0) = 0 at the start, R(w*) = 100. N = 30 samples per
  // update, eps = 1, diagonal covariance, the bounded step on (without it the weighted-ML fit
  // moves the Gaussian by a KL of 10-15 per update and the variance collapses far from w*).
  const int dim = 100;
  const Eigen::VectorXd target = Eigen::VectorXd::Ones(dim);
  auto reward = [&](const Eigen::VectorXd& w) { return 100.0 - (w - target).squaredNorm(); };
  RepsOptions o;
  o.epsilon = 1.0;
  o.diagonal_covariance = true;
  o.bounded_step = true;
  PolicySearchOptions ps;
  ps.rollouts_per_iteration = 30;
  ps.reuse_iterations = 1;
  PolicySearch search(
      std::make_unique<Reps>(
          GaussianPolicy(Eigen::VectorXd::Zero(dim), Eigen::MatrixXd::Identity(dim, dim)), o),
      ps, 2024);
  const auto t0 = std::chrono::steady_clock::now();
  double previous = reward(search.learner().policy().mean());
  EXPECT_NEAR(previous, 0.0, 1e-12);
  int improvements = 0;
  for (int it = 0; it < 200; ++it) {
    const std::vector<Episode> episodes = search.sampleIteration();
    std::vector<double> rewards;
    for (const Episode& e : episodes) {
      search.setOutcome(e.id, Eigen::VectorXd::Zero(1));
      rewards.push_back(reward(e.omega));
    }
    const UpdateReport r = search.update(rewards);
    EXPECT_LE(r.sample_kl, o.epsilon * 1.05);
    EXPECT_LE(r.policy_kl, o.epsilon * 1.05);
    const double now = reward(search.learner().policy().mean());
    improvements += now > previous;
    previous = now;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const GaussianPolicy& pi = search.learner().policy();
  EXPECT_GE(reward(pi.mean()), 99.0);
  EXPECT_GT(improvements, 100);  // mostly monotone progress, not one lucky jump
  // Diagonal covariance stays diagonal.
  EXPECT_EQ((pi.covariance() - Eigen::MatrixXd(pi.covariance().diagonal().asDiagonal())).norm(),
            0.0);
  EXPECT_LT(seconds, 10.0);
}

// --- the Gaussian policy ----------------------------------------------------------------------

TEST(GaussianPolicyTest, KlDivergenceDiagonalByHand) {
  // p = N((1, 2), diag(2, 1)), q = N(0, diag(1, 4)):
  // KL = 1/2 [tr(Sq^-1 Sp) + dm^T Sq^-1 dm - d + ln(det Sq / det Sp)]
  //    = 1/2 [(2 + 1/4) + (1 + 4/4) - 2 + ln(4 / 2)] = 1/2 (2.25 + ln 2).
  const GaussianPolicy p(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(2.0, 1.0).asDiagonal());
  const GaussianPolicy q(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 4.0).asDiagonal());
  const Eigen::MatrixXd none(0, 1);
  EXPECT_NEAR(klDivergence(p, q, none), 0.5 * (2.25 + kLn2), 1e-12);
  // Reverse direction: 1/2 [(1/2 + 4) + (1/2 + 4) - 2 + ln(2 / 4)] = 1/2 (7 - ln 2).
  EXPECT_NEAR(klDivergence(q, p, none), 0.5 * (7.0 - kLn2), 1e-12);
  EXPECT_NEAR(klDivergence(p, p, none), 0.0, 1e-12);
}

TEST(GaussianPolicyTest, KlDivergenceFullCovarianceByHand) {
  // p = N((1, 0), I), q = N(0, [[2, 1], [1, 2]]): Sq^-1 = 1/3 [[2, -1], [-1, 2]], det Sq = 3,
  // tr(Sq^-1) = 4/3, dm^T Sq^-1 dm = 2/3, so KL = 1/2 (4/3 + 2/3 - 2 + ln 3) = ln(3) / 2.
  Eigen::Matrix2d sq;
  sq << 2.0, 1.0, 1.0, 2.0;
  const GaussianPolicy p(Eigen::Vector2d(1.0, 0.0), Eigen::Matrix2d::Identity());
  const GaussianPolicy q(Eigen::Vector2d::Zero(), sq);
  EXPECT_NEAR(klDivergence(p, q, Eigen::MatrixXd(0, 1)), 0.5 * kLn3, 1e-12);
}

TEST(GaussianPolicyTest, KlDivergenceAveragesOverContexts) {
  // Same covariance I; means differ by A s with A = (1, 0)^T: Mahalanobis s^2, KL = s^2 / 2.
  // Over contexts s = 1 and s = 3 the average is (1 + 9) / 2 / 2 = 2.5.
  const GaussianPolicy p(Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.0),
                         Eigen::Matrix2d::Identity());
  const GaussianPolicy q(Eigen::Vector2d::Zero(), Eigen::MatrixXd::Zero(2, 1),
                         Eigen::Matrix2d::Identity());
  Eigen::MatrixXd contexts(1, 2);
  contexts << 1.0, 3.0;
  EXPECT_NEAR(klDivergence(p, q, contexts), 2.5, 1e-12);
}

TEST(GaussianPolicyTest, SamplesHaveTheRequestedMoments) {
  Eigen::Matrix2d cov;
  cov << 1.0, 0.6, 0.6, 2.0;
  const GaussianPolicy pi(Eigen::Vector2d(3.0, -1.0), cov);
  std::mt19937_64 rng(10);
  const int n = 40000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d x = pi.sample(Eigen::VectorXd(0), rng);
    sum += x;
    outer += x * x.transpose();
  }
  const Eigen::Vector2d mean = sum / n;
  const Eigen::Matrix2d c = outer / n - mean * mean.transpose();
  EXPECT_NEAR(mean[0], 3.0, 0.03);
  EXPECT_NEAR(mean[1], -1.0, 0.03);
  EXPECT_NEAR(c(0, 0), 1.0, 0.05);
  EXPECT_NEAR(c(0, 1), 0.6, 0.05);
  EXPECT_NEAR(c(1, 1), 2.0, 0.08);
  // Same seed, same sample.
  std::mt19937_64 a(5), b(5);
  EXPECT_EQ(pi.sample(Eigen::VectorXd(0), a), pi.sample(Eigen::VectorXd(0), b));
}

TEST(GaussianPolicyTest, RejectsInvalidParameters) {
  Eigen::Matrix2d indefinite;
  indefinite << 1.0, 2.0, 2.0, 1.0;
  EXPECT_THROW(GaussianPolicy(Eigen::Vector2d::Zero(), indefinite), std::invalid_argument);
  EXPECT_THROW(GaussianPolicy(Eigen::Vector2d::Zero(), Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  EXPECT_THROW(GaussianPolicy(Eigen::VectorXd(0), Eigen::MatrixXd(0, 0)), std::invalid_argument);
  const GaussianPolicy pi(Eigen::Vector2d::Zero(), Eigen::MatrixXd::Zero(2, 1),
                          Eigen::Matrix2d::Identity());
  EXPECT_THROW(pi.meanFor(Eigen::Vector2d(1.0, 2.0)), std::invalid_argument);
  EXPECT_EQ(pi.meanFor(Eigen::VectorXd::Constant(1, 4.0)), Eigen::Vector2d::Zero());
}

}  // namespace
}  // namespace arl
