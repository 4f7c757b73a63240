// Tests the rules on the policy update (issue 17): REPS's sample weights, the GP's joint
// posterior they read, WeightUncertainty, ExpectedPolicyDivergence, and the query loop with a
// rule. The central terms are checked against independent computations: the weight error with
// draws of its own, EPD against the GP with the hypothetical rating actually added.
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "services/reward_model/acquisition_algorithm.h"
#include "services/reward_model/expected_policy_divergence.h"
#include "services/reward_model/make_acquisition_function.h"
#include "services/reward_model/sample_weights.h"
#include "services/reward_model/weight_uncertainty.h"

namespace arl {
namespace {

double klToUniform(const Eigen::VectorXd& w) {
  return klDivergence(w, Eigen::VectorXd::Constant(w.size(), 1.0 / static_cast<double>(w.size())));
}

Eigen::MatrixXd row(std::initializer_list<double> xs) {
  Eigen::MatrixXd m(1, static_cast<Eigen::Index>(xs.size()));
  Eigen::Index i = 0;
  for (double x : xs) m(0, i++) = x;
  return m;
}

TEST(SampleWeightsTest, TheBoundIsMetAndTheWeightsFollowTheRewards) {
  const Eigen::VectorXd r = (Eigen::VectorXd(6) << 3.0, -1.0, 7.5, 2.0, 7.0, 0.0).finished();
  for (const double eps : {0.1, 0.5, 1.0}) {
    const SampleWeights w = repsSampleWeights(r, eps);
    EXPECT_NEAR(w.weights.sum(), 1.0, 1e-12);
    EXPECT_NEAR(klToUniform(w.weights), eps, 1e-9) << "eps " << eps;
    EXPECT_GT(w.weights[2], w.weights[4]);
    EXPECT_GT(w.weights[4], w.weights[0]);
    EXPECT_GT(w.weights[0], w.weights[3]);
    EXPECT_GT(w.weights[5], w.weights[1]);
  }
}

TEST(SampleWeightsTest, InvariantToAnAffineChangeOfTheRewards) {
  const Eigen::VectorXd r = (Eigen::VectorXd(4) << 0.3, 0.1, 0.35, 0.2).finished();
  const SampleWeights a = repsSampleWeights(r, 1.0);
  const SampleWeights b = repsSampleWeights(1000.0 * r.array() + 500.0, 1.0);
  EXPECT_LT((a.weights - b.weights).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(b.eta / a.eta, 1000.0, 1e-6 * 1000.0);
}

TEST(SampleWeightsTest, EqualRewardsAndALooseBound) {
  const SampleWeights flat = repsSampleWeights(Eigen::VectorXd::Constant(4, 2.0), 1.0);
  EXPECT_LT((flat.weights.array() - 0.25).abs().maxCoeff(), 1e-15);
  // log(3 / 1) < 2: every weight may sit on the best sample.
  const SampleWeights loose =
      repsSampleWeights((Eigen::VectorXd(3) << 1.0, 5.0, 2.0).finished(), 2.0);
  EXPECT_EQ(loose.weights, (Eigen::VectorXd(3) << 0.0, 1.0, 0.0).finished());
  EXPECT_THROW(repsSampleWeights(Eigen::VectorXd(0), 1.0), std::invalid_argument);
  EXPECT_THROW(repsSampleWeights(Eigen::VectorXd::Ones(2), 0.0), std::invalid_argument);
}

// A 1-D model rated at a few points and a batch of five samples around them.
struct Scene {
  RewardModel model{1, Hyperparameters::isotropic(10.0, 1.0, 1.0)};
  Eigen::MatrixXd batch = row({-0.4, 0.1, 0.5, 0.9, 2.5});
  Scene() {
    model.addRating(row({0.0}).col(0), 5.0);
    model.addRating(row({1.0}).col(0), 8.0);
  }
};

// A batch whose order a model has pinned down with thirteen precise ratings along it, and a
// model that has seen nothing near it.
struct OrderScene {
  Eigen::MatrixXd batch = row({0.0, 0.3, 0.6, 0.9, 1.2});
  RewardModel known{1, Hyperparameters::isotropic(10.0, 1.0, 0.1)};
  RewardModel unknown{1, Hyperparameters::isotropic(10.0, 1.0, 0.1)};
  OrderScene() {
    for (int k = 0; k <= 12; ++k) known.addRating(row({0.1 * k}).col(0), 10.0 * 0.1 * k);
    unknown.addRating(row({3.0}).col(0), 1.0);
  }
};

// Under the known order no sample is worth the rule's threshold; under the unknown one some is.
void expectOnlyTheUnknownOrderAsks(const UpdateRule& rule) {
  const OrderScene scene;
  const Eigen::VectorXd known = rule.value(scene.known, scene.batch);
  const Eigen::VectorXd unknown = rule.value(scene.unknown, scene.batch);
  EXPECT_LT(known.maxCoeff(), rule.threshold()) << rule.name() << ": " << known.transpose();
  EXPECT_GT(unknown.maxCoeff(), rule.threshold()) << rule.name() << ": " << unknown.transpose();
}

TEST(RewardModelJointTest, MatchesTheMarginalsAndIsSymmetric) {
  const Scene s;
  const Prediction m = s.model.predict(s.batch);
  const JointPrediction j = s.model.predictJoint(s.batch);
  EXPECT_LT((j.mean - m.mean).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((j.covariance.diagonal() - m.variance).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((j.covariance - j.covariance.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(s.model.predictJoint(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
}

// E on small cases: the right order, the reverse, ties, and the weight each pair carries.
TEST(WeightUncertaintyTest, OrderErrorWeighsPairsByTheirContrast) {
  const Eigen::VectorXd f = (Eigen::VectorXd(3) << 0.0, 1.0, 3.0).finished();
  const Eigen::VectorXd w = (Eigen::VectorXd(3) << 0.1, 0.3, 0.6).finished();
  EXPECT_EQ(WeightUncertainty::orderError(f, f, w), 0.0);
  EXPECT_EQ(WeightUncertainty::orderError(-f, f, w), 1.0);
  EXPECT_EQ(WeightUncertainty::orderError(Eigen::VectorXd::Zero(3), f, w), 0.5);
  // Only the pair (1, 2), contrast 0.3 of 0.2 + 0.5 + 0.3, is reversed.
  const Eigen::VectorXd g = (Eigen::VectorXd(3) << 0.0, 3.0, 1.0).finished();
  EXPECT_NEAR(WeightUncertainty::orderError(g, f, w), 0.3 / 1.0, 1e-15);
}

// u against its definition, with draws made here and the rating actually added to a copy of
// the GP (not the rule's rank-1 update): the two Monte Carlo estimates of U - U_i agree within
// their sampling error.
TEST(WeightUncertaintyTest, IsTheOrderErrorARatingRemoves) {
  const Scene s;
  const WeightUncertainty rule(1.0, 0.05);
  const Eigen::VectorXd u = rule.value(s.model, s.batch);
  const JointPrediction p = s.model.predictJoint(s.batch);
  const Eigen::LLT<Eigen::MatrixXd> llt(p.covariance + 1e-12 * Eigen::MatrixXd::Identity(5, 5));
  const double noise = s.model.hyperparameters().noise_std;
  std::mt19937_64 rng(99);
  std::normal_distribution<double> normal;
  const int draws = 4000;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(5);
  for (int m = 0; m < draws; ++m) {
    Eigen::VectorXd z(5);
    for (Eigen::Index i = 0; i < 5; ++i) z[i] = normal(rng);
    const Eigen::VectorXd f = p.mean + llt.matrixL() * z;
    const Eigen::VectorXd truth = repsSampleWeights(f, 1.0).weights;
    const double e = normal(rng);
    for (Eigen::Index i = 0; i < 5; ++i) {
      RewardModel rated = s.model;
      rated.addRating(s.batch.col(i), f[i] + noise * e);
      expected[i] += WeightUncertainty::orderError(p.mean, f, truth) -
                     WeightUncertainty::orderError(rated.predict(s.batch).mean, f, truth);
    }
  }
  expected /= draws;
  for (Eigen::Index i = 0; i < 5; ++i) {
    EXPECT_NEAR(u[i], expected[i], 0.03 + 0.2 * std::abs(expected[i])) << "sample " << i;
  }
  EXPECT_GT(u.maxCoeff(), 0.05) << u.transpose();
  EXPECT_EQ(u, rule.value(s.model, s.batch));  // deterministic: the same bits again
}

// A rating whose noise drowns what it could say is not worth asking for, however uncertain
// the weights: the same batch and model with a 100 times noisier expert.
TEST(WeightUncertaintyTest, ANoisyRatingIsWorthLess) {
  RewardModel precise(1, Hyperparameters::isotropic(10.0, 1.0, 0.1));
  RewardModel noisy(1, Hyperparameters::isotropic(10.0, 1.0, 100.0));
  const Eigen::MatrixXd batch = row({0.0, 0.5, 1.0, 1.5});
  const WeightUncertainty rule(1.0, 0.05);
  const Eigen::VectorXd a = rule.value(precise, batch), b = rule.value(noisy, batch);
  EXPECT_GT(a.maxCoeff(), 4.0 * b.maxCoeff()) << a.transpose() << " / " << b.transpose();
}

// Where many precise ratings pin the order down, the weights are settled; the same batch under
// a model that has seen nothing near it is worth asking about.
TEST(WeightUncertaintyTest, KnownOrderIsNotWorthAskingUnknownOrderIs) {
  expectOnlyTheUnknownOrderAsks(WeightUncertainty(1.0, 0.05));
}

// A flat posterior mean over samples of unknown order leaves the weights uncertain: the rule
// asks where improvement-based acquisition, with nothing better than the incumbent, would not.
TEST(WeightUncertaintyTest, AFlatMeanOfUnknownOrderIsWorthAsking) {
  const RewardModel empty(1, Hyperparameters::isotropic(10.0, 1.0, 0.5));
  const Eigen::VectorXd u = WeightUncertainty(1.0, 0.05).value(empty, row({0.0, 0.5, 1.0, 1.5}));
  EXPECT_GT(u.maxCoeff(), 0.05) << u.transpose();
}

// REPS does not see the rewards' units, and neither does the rule: the same scene in units a
// thousand times smaller (ratings, signal and noise alike) values every sample the same.
TEST(WeightUncertaintyTest, InvariantToTheRewardsUnits) {
  RewardModel a(1, Hyperparameters::isotropic(10.0, 1.0, 1.0));
  RewardModel b(1, Hyperparameters::isotropic(0.01, 1.0, 0.001));
  for (const double x : {0.0, 1.0, 1.7}) {
    a.addRating(row({x}).col(0), 5.0 + 3.0 * x);
    b.addRating(row({x}).col(0), 0.001 * (5.0 + 3.0 * x));
  }
  const Eigen::MatrixXd batch = row({-0.4, 0.1, 0.5, 0.9, 2.5});
  const WeightUncertainty rule(1.0, 0.05);
  const Eigen::VectorXd ua = rule.value(a, batch), ub = rule.value(b, batch);
  EXPECT_LT((ua - ub).cwiseAbs().maxCoeff(), 1e-6) << ua.transpose() << " / " << ub.transpose();
  EXPECT_GT(ua.maxCoeff(), 0.01);
}

// EPD's hypothetical ratings, against the GP with the rating actually added (fixed theta).
TEST(ExpectedPolicyDivergenceTest, IsTheMeanKlAfterTheTwoHypotheticalRatings) {
  const Scene s;
  const ExpectedPolicyDivergence rule(1.0, 0.1);
  const Eigen::VectorXd epd = rule.value(s.model, s.batch);
  const JointPrediction p = s.model.predictJoint(s.batch);
  const Eigen::VectorXd current = repsSampleWeights(p.mean, 1.0).weights;
  const double beta = s.model.hyperparameters().noiseVariance();
  for (Eigen::Index i = 0; i < s.batch.cols(); ++i) {
    const double spread = std::sqrt(p.covariance(i, i) + beta);
    double expected = 0.0;
    for (const double r : {p.mean[i] + spread, p.mean[i] - spread}) {
      RewardModel rated = s.model;
      rated.addRating(s.batch.col(i), r);
      const Eigen::VectorXd moved = repsSampleWeights(rated.predict(s.batch).mean, 1.0).weights;
      expected += 0.5 * klDivergence(moved, current);
    }
    EXPECT_NEAR(epd[i], expected, 1e-6 * (1.0 + expected)) << "sample " << i;
    EXPECT_GT(epd[i], 0.0);
  }
}

// A rating where the model already knows the order moves the update little; where it knows
// nothing, much.
TEST(ExpectedPolicyDivergenceTest, KnownOrderIsWorthLittle) {
  expectOnlyTheUnknownOrderAsks(ExpectedPolicyDivergence(1.0, 0.1));
}

TEST(UpdateRuleTest, BadParametersAreRefused) {
  EXPECT_THROW(WeightUncertainty(0.0, 0.05), std::invalid_argument);
  EXPECT_THROW(WeightUncertainty(1.0, -1.0), std::invalid_argument);
  EXPECT_THROW(ExpectedPolicyDivergence(-1.0, 0.1), std::invalid_argument);
  AcquisitionFunctionOptions f;
  f.kind = AcquisitionKind::kWeightUncertainty;
  EXPECT_THROW(makeAcquisitionFunction(f, 1), std::invalid_argument);
  f.kind = AcquisitionKind::kPI;
  EXPECT_THROW(makeUpdateRule(f), std::invalid_argument);
}

// The loop with a rule: it asks about this iteration's samples only, until no rating is worth
// the threshold, and says so.
TEST(UpdateRuleLoopTest, AsksAboutThisIterationUntilSettled) {
  AcquisitionOptions o;
  o.fit_hyperparameters = false;
  o.initial_ratings = 0;
  AcquisitionFunctionOptions f;
  f.kind = AcquisitionKind::kWeightUncertainty;
  AcquisitionAlgorithm algo(RewardModel(1, Hyperparameters::isotropic(10.0, 1.0, 0.5)),
                            makeUpdateRule(f), o, 1);
  const auto truth = [](std::uint64_t, const Outcome& x) { return 10.0 * x[0]; };
  std::vector<Outcome> first, second;
  std::vector<std::uint64_t> ids1, ids2;
  for (int k = 0; k < 12; ++k) {
    first.push_back(row({0.2 * k}).col(0));
    ids1.push_back(static_cast<std::uint64_t>(k));
    second.push_back(row({0.5 + 0.1 * k}).col(0));
    ids2.push_back(static_cast<std::uint64_t>(100 + k));
  }
  const std::vector<Query> q1 = algo.update(0, ids1, first, truth);
  ASSERT_FALSE(q1.empty());
  EXPECT_LT(q1.size(), first.size());
  EXPECT_EQ(algo.lastLoop().stop, StopReason::kSettled);
  EXPECT_LE(algo.lastLoop().utility, 0.05);
  EXPECT_EQ(algo.stops().threshold, 1);
  const std::vector<Query> q2 = algo.update(1, ids2, second, truth);
  for (const Query& q : q2) EXPECT_GE(q.episode_id, 100u) << "asked about an earlier iteration";
  EXPECT_EQ(algo.lastLoop().stop, StopReason::kSettled);
  EXPECT_EQ(algo.criterionName(), "WEIGHT_UNCERTAINTY");
  EXPECT_EQ(toString(StopReason::kSettled),
            "no rating would change the policy update enough (below the rule's threshold)");
}

}  // namespace
}  // namespace arl
