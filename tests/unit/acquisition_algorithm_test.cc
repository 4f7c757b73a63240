// Tests the acquisition algorithm (Table I's query loop): stopping rules, lambda, budgets, experts.
#include "services/reward_model/acquisition_algorithm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "services/reward_model/gp_hedge.h"
#include "services/reward_model/make_acquisition_function.h"
#include "services/reward_model/probability_of_improvement.h"

namespace arl {
namespace {

Hyperparameters theta(double signal, double length, double noise) {
  return Hyperparameters::isotropic(signal, length, noise);
}

AcquisitionOptions fixedHyperparameters() {
  AcquisitionOptions o;
  o.fit_hyperparameters = false;
  return o;
}

AcquisitionAlgorithm make(AcquisitionKind kind, const AcquisitionOptions& options,
                          const Hyperparameters& h, int dim = 1, std::uint64_t seed = 1) {
  AcquisitionFunctionOptions f;
  f.kind = kind;
  return AcquisitionAlgorithm(RewardModel(dim, h), makeAcquisitionFunction(f, seed), options, seed);
}

Outcome scalar(double x) { return Eigen::VectorXd::Constant(1, x); }

// The two-candidate scene: o = 0 is rated 10 by the expert, o = 5 rated 0; theta = (1, 1, 0.1).
// With D empty both have mu = 0, sigma = 1, so PI nominates the first (o = 0). After that rating
// mu(0) = 10 / 1.01 = 9.90 and sigma(0) = 0.0995, so PI(0) = Phi(-1.1) = 0.14, while at o = 5
// mu = 0, sigma = 1 and PI(5) = Phi(-10) ~ 0: the argmax is the rated outcome.
double twoCandidateExpert(std::uint64_t, const Outcome& o) { return o[0] == 0.0 ? 10.0 : 0.0; }

TEST(AcquisitionAlgorithmTest, SparseSamplingStopsWhenArgmaxIsRated) {
  AcquisitionOptions o = fixedHyperparameters();
  o.lambda = 1.0;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  const std::vector<Query> asked =
      algo.update(0, {100, 101}, {scalar(0.0), scalar(5.0)}, twoCandidateExpert);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].episode_id, 100u);
  EXPECT_EQ(asked[0].iteration, 0);
  EXPECT_EQ(asked[0].rating, 10.0);
  EXPECT_NEAR(asked[0].sigma_ratio, 10.0, 1e-12);  // sigma = theta0 = 1 over sqrt(beta) = 0.1
  EXPECT_EQ(algo.queries(), 1);
  EXPECT_EQ(algo.model().size(), 1);
  EXPECT_EQ(algo.candidates(), 2);
  EXPECT_EQ(algo.stops().rated_argmax, 1);
  EXPECT_EQ(algo.stops().threshold + algo.stops().budget + algo.stops().exhausted, 0);
  // The loop's report: one question, ended by the rated argmax o = 0, whose sigma ratio is
  // 0.0995 / 0.1 and whose PI is Phi((9.90 - 10 - 0.01) / 0.0995) = Phi(-1.1).
  const LoopReport& loop = algo.lastLoop();
  EXPECT_EQ(loop.iteration, 0);
  EXPECT_EQ(loop.asked, 1);
  EXPECT_EQ(loop.stop, StopReason::kRatedArgmax);
  EXPECT_NEAR(loop.sigma_ratio, std::sqrt(1.0 - 1.0 / 1.01) / 0.1, 1e-9);
  EXPECT_NEAR(
      loop.utility,
      0.5 * std::erfc((10.0 - 10.0 / 1.01 + 0.01) / std::sqrt(1.0 - 1.0 / 1.01) / std::sqrt(2.0)),
      1e-9);
  EXPECT_EQ(toString(loop.stop), "the best outcome is already rated");

  // Confirm the reason for stopping independently: PI's argmax over all candidates is o = 0.
  Eigen::MatrixXd c(1, 2);
  c << 0.0, 5.0;
  const Prediction p = algo.predict(c);
  const Eigen::VectorXd u =
      ProbabilityOfImprovement(0.01).utility(p, AcquisitionContext{10.0, 1, 1});
  EXPECT_GT(u[0], u[1]);
  // ...while the unrated o = 5 would still pass the lambda test.
  EXPECT_GT(std::sqrt(p.variance[1]) / 0.1, o.lambda);
}

TEST(AcquisitionAlgorithmTest, NonSparseQueriesUnratedWhenArgmaxIsRated) {
  AcquisitionOptions o = fixedHyperparameters();
  o.sparse = false;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  const std::vector<Query> asked =
      algo.update(0, {100, 101}, {scalar(0.0), scalar(5.0)}, twoCandidateExpert);
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0].episode_id, 100u);
  EXPECT_EQ(asked[1].episode_id, 101u);
  EXPECT_EQ(asked[1].outcome, scalar(5.0));
  EXPECT_EQ(algo.model().size(), 2);
  EXPECT_EQ(algo.stops().exhausted, 1);
  EXPECT_EQ(algo.stops().rated_argmax, 0);
  // Everything is rated now: nothing left to ask, even with new calls.
  EXPECT_TRUE(algo.update(1, {}, {}, twoCandidateExpert).empty());
}

TEST(AcquisitionAlgorithmTest, LambdaThresholdIsStrict) {
  // D empty: sigma = theta0 = 1, sqrt(beta) = 0.5, so the ratio is exactly 2.
  const Hyperparameters h = theta(1.0, 1.0, 0.5);
  int calls = 0;
  const Expert expert = [&](std::uint64_t, const Outcome&) {
    ++calls;
    return 1.0;
  };
  AcquisitionOptions at = fixedHyperparameters();
  at.lambda = 2.0;
  AcquisitionAlgorithm no = make(AcquisitionKind::kPI, at, h);
  EXPECT_TRUE(no.update(0, {1, 2, 3}, {scalar(0.0), scalar(4.0), scalar(8.0)}, expert).empty());
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(no.stops().threshold, 1);
  EXPECT_EQ(no.lastLoop().stop, StopReason::kThreshold);
  EXPECT_EQ(no.lastLoop().asked, 0);
  EXPECT_NEAR(no.lastLoop().sigma_ratio, 2.0, 1e-12);

  AcquisitionOptions below = fixedHyperparameters();
  below.lambda = 1.99;
  AcquisitionAlgorithm yes = make(AcquisitionKind::kPI, below, h);
  const std::vector<Query> asked =
      yes.update(0, {1, 2, 3}, {scalar(0.0), scalar(4.0), scalar(8.0)}, expert);
  ASSERT_FALSE(asked.empty());
  EXPECT_NEAR(asked[0].sigma_ratio, 2.0, 1e-12);
  for (const Query& q : asked) EXPECT_GT(q.sigma_ratio, 1.99);
  EXPECT_EQ(calls, static_cast<int>(asked.size()));
}

TEST(AcquisitionAlgorithmTest, HugeLambdaMeansNoQueries) {
  AcquisitionOptions o;  // hyperparameter fitting on: still nothing may be asked
  o.lambda = 1e9;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(100.0, 1.0, 20.0));
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 3.0);
  int calls = 0;
  const Expert expert = [&](std::uint64_t, const Outcome&) { return static_cast<double>(++calls); };
  std::uint64_t id = 0;
  for (int it = 0; it < 5; ++it) {
    std::vector<std::uint64_t> ids;
    std::vector<Outcome> outcomes;
    for (int i = 0; i < 8; ++i) {
      ids.push_back(id++);
      outcomes.push_back(scalar(n(rng)));
    }
    EXPECT_TRUE(algo.update(it, ids, outcomes, expert).empty());
  }
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(algo.queries(), 0);
  EXPECT_EQ(algo.model().size(), 0);
  EXPECT_EQ(algo.candidates(), 40);
}

// Outcomes ten length scales apart and an expert that rates 0: UCB always prefers an unrated
// candidate (mu = 0, sigma = 1) over a rated one (mu ~ 0, sigma ~ 0.1), so only limits stop it.
struct SpreadScene {
  std::uint64_t next_id = 0;
  double next_x = 0.0;
  void iteration(int count, std::vector<std::uint64_t>* ids, std::vector<Outcome>* outcomes) {
    ids->clear();
    outcomes->clear();
    for (int i = 0; i < count; ++i) {
      ids->push_back(next_id++);
      outcomes->push_back(scalar(next_x));
      next_x += 10.0;
    }
  }
};

TEST(AcquisitionAlgorithmTest, BudgetIsNeverExceededAcrossUpdates) {
  AcquisitionOptions o = fixedHyperparameters();
  o.budget = 5;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(1.0, 1.0, 0.1));
  SpreadScene scene;
  int calls = 0;
  const Expert expert = [&](std::uint64_t, const Outcome&) {
    ++calls;
    return 0.0;
  };
  int total = 0;
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  for (int it = 0; it < 10; ++it) {
    scene.iteration(3, &ids, &outcomes);
    total += static_cast<int>(algo.update(it, ids, outcomes, expert).size());
    EXPECT_LE(total, 5) << "after iteration " << it;
    EXPECT_EQ(algo.queries(), total);
  }
  // The scene wants a query per candidate (30), so the budget is what stopped it.
  EXPECT_EQ(total, 5);
  EXPECT_EQ(calls, 5);
  // Iteration 0 rates its 3 candidates and stops on the rated argmax; iteration 1 asks 2 and
  // ends on the budget, as does every later one.
  EXPECT_EQ(algo.stops().rated_argmax, 1);
  EXPECT_EQ(algo.stops().budget, 9);
  EXPECT_EQ(algo.model().size(), 5);
}

TEST(AcquisitionAlgorithmTest, UnlimitedBudgetQueriesEveryCandidateInTheSpreadScene) {
  // The control for the budget tests: without limits the scene asks about everything.
  AcquisitionAlgorithm algo =
      make(AcquisitionKind::kUCB, fixedHyperparameters(), theta(1.0, 1.0, 0.1));
  SpreadScene scene;
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  scene.iteration(6, &ids, &outcomes);
  EXPECT_EQ(algo.update(0, ids, outcomes, [](std::uint64_t, const Outcome&) { return 0.0; }).size(),
            6u);
}

TEST(AcquisitionAlgorithmTest, MaxPerIterationIsRespected) {
  AcquisitionOptions o = fixedHyperparameters();
  o.max_per_iteration = 2;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(1.0, 1.0, 0.1));
  SpreadScene scene;
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  for (int it = 0; it < 6; ++it) {
    scene.iteration(5, &ids, &outcomes);
    const auto asked =
        algo.update(it, ids, outcomes, [](std::uint64_t, const Outcome&) { return 0.0; });
    EXPECT_EQ(asked.size(), 2u) << "iteration " << it;
    for (const Query& q : asked) EXPECT_EQ(q.iteration, it);
    // Ended by the cap before a third nomination: no utility or ratio to report.
    EXPECT_EQ(algo.lastLoop().stop, StopReason::kBudget);
    EXPECT_EQ(algo.lastLoop().iteration, it);
    EXPECT_EQ(algo.lastLoop().asked, 2);
    EXPECT_TRUE(std::isnan(algo.lastLoop().utility));
  }
  EXPECT_EQ(algo.queries(), 12);
}

TEST(AcquisitionAlgorithmTest, BudgetSpreadOverIterations) {
  // budget 6 over 3 iterations: cumulative shares ceil(6 k / 3) = 2, 4, 6.
  AcquisitionOptions o = fixedHyperparameters();
  o.budget = 6;
  o.budget_iterations = 3;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(1.0, 1.0, 0.1));
  SpreadScene scene;
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  const int expected_total[] = {2, 4, 6, 6, 6};
  for (int it = 0; it < 5; ++it) {
    scene.iteration(4, &ids, &outcomes);
    algo.update(it, ids, outcomes, [](std::uint64_t, const Outcome&) { return 0.0; });
    EXPECT_EQ(algo.queries(), expected_total[it]) << "iteration " << it;
  }
}

TEST(AcquisitionAlgorithmTest, InitialRatingsAreForcedInTheFirstIteration) {
  AcquisitionOptions o = fixedHyperparameters();
  o.lambda = 1e9;  // would forbid every query
  o.initial_ratings = 3;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  SpreadScene scene;
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  scene.iteration(5, &ids, &outcomes);
  const Expert zero = [](std::uint64_t, const Outcome&) { return 0.0; };
  EXPECT_EQ(algo.update(0, ids, outcomes, zero).size(), 3u);
  scene.iteration(5, &ids, &outcomes);
  EXPECT_TRUE(algo.update(1, ids, outcomes, zero).empty());
  EXPECT_EQ(algo.queries(), 3);
}

// Many iterations of a learning-like scene: outcomes concentrate (and repeat exactly) over time.
void checkNeverAsksTwice(AcquisitionKind kind, bool sparse) {
  AcquisitionOptions o;
  o.sparse = sparse;
  o.lambda = 0.5;
  o.restarts = 1;
  // Avoid the degenerate fit with one or two ratings (DESIGN §4, "known traps").
  o.fit_after_ratings = 6;
  o.initial_ratings = 4;
  o.bounds.min_signal_std = 1.0;
  o.bounds.min_noise_std = 1.0;
  AcquisitionAlgorithm algo = make(kind, o, theta(20.0, 1.0, 5.0), 2, 17);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  std::map<std::uint64_t, int> calls;
  std::map<std::uint64_t, Outcome> shown;
  const Expert expert = [&](std::uint64_t id, const Outcome& outcome) {
    ++calls[id];
    EXPECT_TRUE(shown.count(id)) << "unknown episode " << id;
    if (shown.count(id)) {
      EXPECT_EQ(outcome, shown[id]) << "episode " << id;
    }
    // Ratings around zero, with several bumps, so that every function keeps finding
    // improvements (PI with ratings far above the prior mean would stop after one).
    return 20.0 * std::sin(3.0 * outcome[0]) + 20.0 * std::cos(2.0 * outcome[1]) + 5.0 * n(rng);
  };
  std::uint64_t id = 1000;
  Outcome previous = Eigen::Vector2d(0.3, -0.2);
  int total = 0;
  for (int it = 0; it < 25; ++it) {
    const double spread = 2.0 / (1.0 + it);
    std::vector<std::uint64_t> ids;
    std::vector<Outcome> outcomes;
    for (int i = 0; i < 8; ++i) {
      // Every fourth episode repeats the previous outcome exactly (a converged policy).
      const Outcome out =
          i % 4 == 3 ? previous : Outcome(Eigen::Vector2d(spread * n(rng), spread * n(rng)));
      ids.push_back(id);
      outcomes.push_back(out);
      shown[id] = out;
      previous = out;
      ++id;
    }
    total += static_cast<int>(algo.update(it, ids, outcomes, expert).size());
  }
  EXPECT_GT(total, 3) << "the scene should make several queries";
  EXPECT_EQ(algo.queries(), total);
  EXPECT_EQ(static_cast<int>(calls.size()), total);
  for (const auto& [episode, count] : calls) EXPECT_EQ(count, 1) << "episode " << episode;
}

TEST(AcquisitionAlgorithmTest, NeverQueriesAnEpisodeTwicePI) {
  checkNeverAsksTwice(AcquisitionKind::kPI, true);
}
TEST(AcquisitionAlgorithmTest, NeverQueriesAnEpisodeTwiceEI) {
  checkNeverAsksTwice(AcquisitionKind::kEI, true);
}
TEST(AcquisitionAlgorithmTest, NeverQueriesAnEpisodeTwiceUCB) {
  checkNeverAsksTwice(AcquisitionKind::kUCB, true);
}
TEST(AcquisitionAlgorithmTest, NeverQueriesAnEpisodeTwiceHedge) {
  checkNeverAsksTwice(AcquisitionKind::kHedge, true);
}
// GP-Hedge in the loop is credited with the posterior that includes the rating just made (Hoffman
// et al., Algorithm 2), not the one it nominated from. Two-candidate scene, budget 1: with D empty
// every member nominates o = 0 (mu = 0, sigma = 1 everywhere), whose rating 10 makes mu(0) =
// 10 / 1.01; before the rating mu(0) was 0, so crediting the old posterior leaves every gain at 0.
TEST(AcquisitionAlgorithmTest, HedgeGainsComeFromThePosteriorAfterTheRating) {
  AcquisitionOptions o = fixedHyperparameters();
  o.initial_ratings = 0;
  o.budget = 1;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kHedge, o, theta(1.0, 1.0, 0.1));
  const std::vector<Query> asked =
      algo.update(0, {100, 101}, {scalar(0.0), scalar(5.0)}, twoCandidateExpert);
  ASSERT_EQ(asked.size(), 1u);
  ASSERT_EQ(asked[0].episode_id, 100u);
  const auto* hedge = dynamic_cast<const GpHedge*>(algo.function());
  ASSERT_NE(hedge, nullptr);
  ASSERT_EQ(hedge->gains().size(), 3);
  const double updated = algo.predict(Eigen::MatrixXd::Zero(1, 1)).mean[0];
  EXPECT_NEAR(updated, 10.0 / 1.01, 1e-9);
  for (Eigen::Index j = 0; j < hedge->gains().size(); ++j) {
    EXPECT_NEAR(hedge->gains()[j], updated, 1e-9) << "member " << j;
  }
}

TEST(AcquisitionAlgorithmTest, NeverQueriesAnEpisodeTwiceNonSparse) {
  checkNeverAsksTwice(AcquisitionKind::kPI, false);
}

TEST(AcquisitionAlgorithmTest, InfiniteExpertRatingThrows) {
  // (NaN is kCantJudge, below.)
  for (const double bad :
       {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    AcquisitionAlgorithm algo =
        make(AcquisitionKind::kPI, fixedHyperparameters(), theta(1.0, 1.0, 0.1));
    EXPECT_THROW(algo.update(0, {1, 2}, {scalar(0.0), scalar(3.0)},
                             [&](std::uint64_t, const Outcome&) { return bad; }),
                 std::invalid_argument);
    EXPECT_EQ(algo.model().size(), 0);  // the bad rating was not added
  }
}

TEST(AcquisitionAlgorithmTest, CantJudgeIsRatedButUninformative) {
  // The standard algorithm with lambda = 0 asks about every unrated candidate until none is left.
  AcquisitionOptions o = fixedHyperparameters();
  o.sparse = false;
  o.lambda = 0.0;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  std::map<std::uint64_t, int> asked;
  const Expert expert = [&](std::uint64_t id, const Outcome&) {
    // (A second question about episode 2 gets a rating, so that a broken algorithm ends.)
    return ++asked[id] == 1 && id == 2 ? kCantJudge : 1.0;
  };
  const std::vector<Query> q =
      algo.update(0, {1, 2, 3}, {scalar(0.0), scalar(5.0), scalar(10.0)}, expert);
  EXPECT_EQ(asked[2], 1);  // never asked again
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(algo.model().size(), 2);  // no observation from the episode that was not judged
  EXPECT_EQ(algo.queries(), 3);       // but it was asked: it counts against the budget
  EXPECT_EQ(algo.stops().exhausted, 1);
  algo.update(1, {4}, {scalar(2.5)}, expert);
  EXPECT_EQ(asked[2], 1);
  for (const Query& x : q) EXPECT_EQ(std::isnan(x.rating), x.episode_id == 2);
}

TEST(AcquisitionAlgorithmTest, RejectsMalformedInput) {
  AcquisitionAlgorithm algo =
      make(AcquisitionKind::kPI, fixedHyperparameters(), theta(1.0, 1.0, 0.1), 2);
  const Expert zero = [](std::uint64_t, const Outcome&) { return 0.0; };
  EXPECT_THROW(algo.update(0, {1, 2}, {Eigen::Vector2d(0, 0)}, zero), std::invalid_argument);
  EXPECT_THROW(algo.update(0, {1}, {scalar(0.0)}, zero), std::invalid_argument);
  EXPECT_THROW(algo.update(0, {1}, {Eigen::Vector2d(0, std::nan(""))}, zero),
               std::invalid_argument);
  EXPECT_EQ(algo.candidates(), 0);

  AcquisitionFunctionOptions f;
  AcquisitionOptions negative;
  negative.lambda = -1.0;
  EXPECT_THROW(AcquisitionAlgorithm(RewardModel(1, theta(1, 1, 1)), makeAcquisitionFunction(f, 0),
                                    negative, 0),
               std::invalid_argument);
  AcquisitionOptions budget;
  budget.budget = -3;
  EXPECT_THROW(AcquisitionAlgorithm(RewardModel(1, theta(1, 1, 1)), makeAcquisitionFunction(f, 0),
                                    budget, 0),
               std::invalid_argument);
  EXPECT_THROW(
      AcquisitionAlgorithm(RewardModel(1, theta(1, 1, 1)), std::unique_ptr<AcquisitionFunction>(),
                           AcquisitionOptions{}, 0),
      std::invalid_argument);
  EXPECT_THROW(AcquisitionAlgorithm(RewardModel(1, theta(1, 1, 1)), std::unique_ptr<UpdateRule>(),
                                    AcquisitionOptions{}, 0),
               std::invalid_argument);
}

// Iteration 0 on twelve outcomes 0, 0.5, ..., 5.5 (episodes 0..11).
void updateOnGrid(AcquisitionAlgorithm* algo, const Expert& expert) {
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  for (int i = 0; i < 12; ++i) {
    ids.push_back(static_cast<std::uint64_t>(i));
    outcomes.push_back(scalar(0.5 * i));
  }
  algo->update(0, ids, outcomes, expert);
}

TEST(AcquisitionAlgorithmTest, FitsHyperparametersAfterQueries) {
  // With fitting on, the model's theta moves away from a poor start once there are ratings.
  AcquisitionOptions o;
  o.lambda = 0.1;
  o.sparse = false;
  o.max_per_iteration = 12;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(1.0, 1.0, 1.0));
  updateOnGrid(&algo, [](std::uint64_t, const Outcome& x) { return 200.0 * std::sin(x[0]); });
  EXPECT_EQ(algo.model().size(), 12);
  EXPECT_GT(algo.model().hyperparameters().signal_std, 10.0)
      << algo.model().hyperparameters().toString();
}

// local_length_scale: a length scale fitted on a wide first iteration of a smooth (linear)
// reward is long; once an iteration contracts to a spread of 0.1, the fit's bound is 2 x 0.1 and
// the model's length scale is at most that, while the same run without the option keeps the
// long one. A wide iteration afterwards gives the options' bound back.
TEST(AcquisitionAlgorithmTest, LocalLengthScaleFollowsTheIterationsSpread) {
  auto run = [](double local) {
    AcquisitionOptions o;
    o.lambda = 0.0;
    o.sparse = false;
    o.budget = 12;
    o.local_length_scale = local;
    AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(1.0, 1.0, 1.0));
    const Expert linear = [](std::uint64_t, const Outcome& x) { return 10.0 * x[0]; };
    updateOnGrid(&algo, linear);
    const double wide = algo.model().hyperparameters().length_scales[0];
    algo.update(1, {20, 21, 22}, {scalar(2.0), scalar(2.05), scalar(2.1)}, linear);
    const double contracted = algo.model().hyperparameters().length_scales[0];
    const double bound = algo.maxLengthScale();
    algo.update(2, {30, 31}, {scalar(0.0), scalar(5.0)}, linear);
    return std::make_tuple(wide, contracted, bound, algo.maxLengthScale());
  };
  const auto [wide, contracted, bound, widened] = run(2.0);
  EXPECT_GT(wide, 1.0);  // the first iteration's spread is 5.5: a bound of 11
  EXPECT_NEAR(bound, 0.2, 1e-12);
  EXPECT_LE(contracted, 0.2 + 1e-12);
  EXPECT_NEAR(widened, 10.0, 1e-12);  // 2 x 5
  const auto [plain_wide, plain_contracted, plain_bound, plain_widened] = run(0.0);
  EXPECT_GT(plain_wide, 1.0);
  EXPECT_EQ(plain_contracted, plain_wide);  // no rating, no fit: nothing changed it
  EXPECT_EQ(plain_bound, AcquisitionOptions{}.bounds.max_length_scale);
  (void)plain_widened;
  AcquisitionOptions bad;
  bad.local_length_scale = -1.0;
  EXPECT_THROW(make(AcquisitionKind::kUCB, bad, theta(1.0, 1.0, 1.0)), std::invalid_argument);
}

// Records the context it is asked in and nominates a fixed candidate (or the last, if fewer).
class SpyFunction final : public AcquisitionFunction {
 public:
  explicit SpyFunction(Eigen::Index pick, std::vector<double>* incumbents)
      : pick_(pick), incumbents_(incumbents) {}
  std::string name() const override { return "spy"; }
  Eigen::VectorXd utility(const Prediction& posterior, const AcquisitionContext&) const override {
    return Eigen::VectorXd::Zero(posterior.mean.size());
  }
  Eigen::Index nominate(const Prediction& posterior, const AcquisitionContext& context,
                        const std::vector<bool>&) override {
    incumbents_->push_back(context.incumbent);
    return std::min<Eigen::Index>(pick_, posterior.mean.size() - 1);
  }

 private:
  Eigen::Index pick_;
  std::vector<double>* incumbents_;
};

// f(o*) as the loop hands it to the acquisition function: the best rating in D (the paper), or
// the best posterior mean at a rated outcome. Three warm-start ratings {4, 9, 1} at o = 0, 0.5
// and 3; the posterior mean at o = 0.5 is pulled below 9 by its neighbour rated 4.
void checkIncumbent(IncumbentRule rule) {
  AcquisitionOptions o = fixedHyperparameters();
  o.initial_ratings = 3;
  o.lambda = 0.0;
  o.incumbent = rule;
  std::vector<double> incumbents;
  AcquisitionAlgorithm algo(RewardModel(1, theta(5.0, 1.0, 1.0)),
                            std::make_unique<SpyFunction>(0, &incumbents), o, 1);
  const std::map<double, double> rating = {{0.0, 4.0}, {0.5, 9.0}, {3.0, 1.0}};
  const Expert expert = [&](std::uint64_t, const Outcome& x) { return rating.at(x[0]); };
  // The warm start (largest variance first) rates all three; then the spy nominates o = 0,
  // which is rated: the loop stops after one call to the spy.
  algo.update(0, {1, 2, 3}, {scalar(0.0), scalar(0.5), scalar(3.0)}, expert);
  ASSERT_EQ(algo.queries(), 3);
  ASSERT_EQ(incumbents.size(), 1u);
  const Prediction at_rated = algo.model().predict(algo.model().outcomes());
  const double expected = rule == IncumbentRule::kBestRating ? 9.0 : at_rated.mean.maxCoeff();
  EXPECT_DOUBLE_EQ(incumbents[0], expected);
  if (rule == IncumbentRule::kBestMean) {
    EXPECT_LT(incumbents[0], 8.9);  // not the best rating
  }
}

TEST(AcquisitionAlgorithmTest, IncumbentIsTheBestRating) {
  checkIncumbent(IncumbentRule::kBestRating);
}
TEST(AcquisitionAlgorithmTest, IncumbentIsTheBestMeanAtARatedOutcome) {
  checkIncumbent(IncumbentRule::kBestMean);
}

// The warm start asks where the model knows least (largest variance), not where it expects most.
TEST(AcquisitionAlgorithmTest, WarmStartAsksWhereTheVarianceIsLargest) {
  AcquisitionOptions o = fixedHyperparameters();
  o.initial_ratings = 2;
  o.lambda = 1e9;  // no query beyond the warm start
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  // o = 0 is rated 10 first (all variances equal: the first index); then o = 0.2 has a large
  // mean (near the rating) and a small variance, o = 4 a zero mean and the prior variance.
  const Expert expert = [](std::uint64_t, const Outcome& x) { return x[0] == 0.0 ? 10.0 : 1.0; };
  const std::vector<Query> asked =
      algo.update(0, {10, 11, 12}, {scalar(0.0), scalar(0.2), scalar(4.0)}, expert);
  ASSERT_EQ(asked.size(), 2u);
  EXPECT_EQ(asked[0].episode_id, 10u);
  EXPECT_EQ(asked[1].episode_id, 12u);
}

// predictive_threshold: the test is sqrt(sigma^2 + beta) / sqrt(beta) > lambda. With D empty,
// sigma = theta0 = 0.1 = sqrt(beta): the latent ratio is 1, the predictive one sqrt(2).
TEST(AcquisitionAlgorithmTest, PredictiveThresholdAddsTheNoiseToSigma) {
  for (const bool predictive : {false, true}) {
    AcquisitionOptions o = fixedHyperparameters();
    o.lambda = 1.2;
    o.predictive_threshold = predictive;
    AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(0.1, 1.0, 0.1));
    const std::vector<Query> asked =
        algo.update(0, {1}, {scalar(0.0)}, [](std::uint64_t, const Outcome&) { return 1.0; });
    if (predictive) {
      ASSERT_EQ(asked.size(), 1u);
      EXPECT_NEAR(asked[0].sigma_ratio, std::sqrt(2.0), 1e-12);
    } else {
      EXPECT_TRUE(asked.empty());
      EXPECT_EQ(algo.stops().threshold, 1);
    }
  }
}

// Outcomes are divided by one scale from the first iteration: the RMS of the per-dimension
// ranges (kRange) or the RMS deviation (kSpread). The expert and the records see the task's units.
TEST(AcquisitionAlgorithmTest, OutcomeScalingUsesTheFirstIteration) {
  const std::vector<Outcome> first = {Eigen::Vector2d(0.0, 10.0), Eigen::Vector2d(4.0, 16.0),
                                      Eigen::Vector2d(2.0, 13.0)};
  // Ranges 4 and 6: sqrt((16 + 36) / 2). Deviations from (2, 13): sqrt((4+4+0 + 9+9+0) / 6).
  const double range = std::sqrt(26.0);
  const double spread = std::sqrt(26.0 / 6.0);
  for (const auto& [scaling, expected] :
       {std::pair{OutcomeScaling::kNone, 1.0}, std::pair{OutcomeScaling::kRange, range},
        std::pair{OutcomeScaling::kSpread, spread}}) {
    AcquisitionOptions o = fixedHyperparameters();
    o.outcome_scaling = scaling;
    o.initial_ratings = 1;
    AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1), 2);
    std::vector<Outcome> shown;
    const Expert expert = [&](std::uint64_t, const Outcome& x) {
      shown.push_back(x);
      return 1.0;
    };
    const std::vector<Query> asked = algo.update(0, {1, 2, 3}, first, expert);
    EXPECT_DOUBLE_EQ(algo.outcomeScale(), expected);
    ASSERT_FALSE(asked.empty());
    // The expert saw, and the record keeps, the outcome as the task reported it.
    EXPECT_EQ(shown[0], first[static_cast<std::size_t>(asked[0].episode_id - 1)]);
    EXPECT_EQ(asked[0].outcome, shown[0]);
    // The model holds it divided by the scale; predictions take the task's units.
    EXPECT_TRUE(algo.model().outcomes().col(0).isApprox(shown[0] / expected));
    Eigen::MatrixXd probe(2, 1);
    probe.col(0) = shown[0];
    EXPECT_DOUBLE_EQ(algo.predict(probe).mean[0], algo.model().predict(probe / expected).mean[0]);
    // A later iteration does not move the scale.
    algo.update(1, {4}, {Eigen::Vector2d(100.0, -50.0)}, expert);
    EXPECT_DOUBLE_EQ(algo.outcomeScale(), expected);
  }
}

// A MAP fit: with two ratings the likelihood alone runs the length scale or the noise to a
// bound; the hyperprior keeps theta within a few prior standard deviations of its medians.
TEST(AcquisitionAlgorithmTest, HyperpriorKeepsAnEarlyFitAwayFromTheBounds) {
  AcquisitionOptions o;
  o.initial_ratings = 2;
  o.lambda = 1e9;
  o.restarts = 3;
  o.bounds = HyperparameterBounds{1e-3, 1e4, 1e-3, 1e3, 1e-3, 1e4};
  // Two equal ratings: the likelihood grows without bound as the length scale does.
  const Expert expert = [](std::uint64_t, const Outcome&) { return 800.0; };
  const std::vector<Outcome> outcomes = {scalar(0.0), scalar(1.0)};
  auto fitted = [&](bool prior) {
    AcquisitionOptions p = o;
    p.prior = HyperPrior{prior, 500.0, 1.0, 1.0, 1.0, 20.0, 0.5};
    AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, p, theta(500.0, 1.0, 20.0));
    algo.update(0, {1, 2}, outcomes, expert);
    return algo.model().hyperparameters();
  };
  const Hyperparameters ml = fitted(false);
  const Hyperparameters map = fitted(true);
  // Maximum likelihood: the length scale runs to its bound (the trap of DESIGN §4).
  EXPECT_GT(ml.length_scales[0], 100.0) << ml.toString();
  EXPECT_GT(map.noise_std, 20.0 * std::exp(-3.0 * 0.5)) << map.toString();
  EXPECT_LT(map.noise_std, 20.0 * std::exp(3.0 * 0.5)) << map.toString();
  EXPECT_GT(map.length_scales[0], std::exp(-3.0)) << map.toString();
  EXPECT_LT(map.length_scales[0], std::exp(3.0)) << map.toString();
}

// ---------- amend / undo (an expert's correction of an answer already given) ----------

// An amendment replaces the observation: the model afterwards is the model that had been given
// the corrected rating in the first place (same K, same alpha), and the query count is unchanged.
TEST(AcquisitionAlgorithmTest, AmendmentReplacesTheObservation) {
  const AcquisitionOptions o = fixedHyperparameters();
  AcquisitionAlgorithm amended = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  amended.update(0, {100, 101}, {scalar(0.0), scalar(5.0)}, twoCandidateExpert);
  ASSERT_EQ(amended.model().size(), 1);
  const double before = amended.predict(scalar(0.0)).mean[0];
  EXPECT_NEAR(before, 10.0 / 1.01, 1e-9);
  amended.amend(Amendment{100, 4.0, false});
  EXPECT_EQ(amended.model().size(), 1);
  EXPECT_EQ(amended.model().ratings()[0], 4.0);
  EXPECT_EQ(amended.queries(), 1);
  // The same as a model that was told 4 from the start.
  AcquisitionAlgorithm direct = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  direct.update(0, {100, 101}, {scalar(0.0), scalar(5.0)},
                [](std::uint64_t, const Outcome& x) { return x[0] == 0.0 ? 4.0 : 0.0; });
  for (const double x : {0.0, 0.5, 2.0, 5.0}) {
    EXPECT_NEAR(amended.predict(scalar(x)).mean[0], direct.predict(scalar(x)).mean[0], 1e-12) << x;
    EXPECT_NEAR(amended.predict(scalar(x)).variance[0], direct.predict(scalar(x)).variance[0],
                1e-12);
  }
  EXPECT_NEAR(amended.predict(scalar(0.0)).mean[0], 4.0 / 1.01, 1e-9);
}

// Undo withdraws the observation and the answer: the candidate is unrated again (the next loop
// may ask about it; it does here, since it is the argmax), and the query no longer spends the
// budget.
TEST(AcquisitionAlgorithmTest, UndoWithdrawsTheObservationAndTheQueryMayBeAskedAgain) {
  AcquisitionOptions o = fixedHyperparameters();
  o.budget = 1;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  algo.update(0, {100, 101}, {scalar(0.0), scalar(5.0)}, twoCandidateExpert);
  ASSERT_EQ(algo.queries(), 1);
  algo.amend(Amendment{100, 0.0, true});
  EXPECT_EQ(algo.model().size(), 0);
  EXPECT_EQ(algo.queries(), 1);  // it was asked: the count of questions stays
  EXPECT_NEAR(algo.predict(scalar(0.0)).mean[0], 0.0, 1e-12);
  // The budget of 1 was refunded: the episode is asked about again, and answered 7 this time.
  std::vector<std::uint64_t> seen;
  const std::vector<Query> asked = algo.update(1, {}, {}, [&](std::uint64_t id, const Outcome&) {
    seen.push_back(id);
    return 7.0;
  });
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].episode_id, 100u);
  EXPECT_EQ(algo.model().size(), 1);
  EXPECT_EQ(algo.queries(), 2);
  EXPECT_NEAR(algo.predict(scalar(0.0)).mean[0], 7.0 / 1.01, 1e-9);
  // Taking back a rating that is not there is refused.
  EXPECT_THROW(algo.amend(Amendment{101, 1.0, false}), std::invalid_argument);
  EXPECT_THROW(algo.amend(Amendment{999, 1.0, false}), std::invalid_argument);
}

// "Can't judge" <-> a rating: the observation appears or leaves, the candidate stays answered.
TEST(AcquisitionAlgorithmTest, AmendmentToAndFromCantJudge) {
  const AcquisitionOptions o = fixedHyperparameters();
  AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
  algo.update(0, {100, 101}, {scalar(0.0), scalar(5.0)}, twoCandidateExpert);
  algo.amend(Amendment{100, kCantJudge, false});
  EXPECT_EQ(algo.model().size(), 0);
  EXPECT_EQ(algo.queries(), 1);
  algo.amend(Amendment{100, 3.0, false});
  ASSERT_EQ(algo.model().size(), 1);
  EXPECT_EQ(algo.model().ratings()[0], 3.0);
  EXPECT_THROW(algo.amend(Amendment{100, std::numeric_limits<double>::infinity(), false}),
               std::invalid_argument);
}

// With hyperparameter fitting on, an amendment is followed by a fit, as a new rating is; the
// same amendments at the same point give the same bits (a replay is exact).
TEST(AcquisitionAlgorithmTest, AmendmentsAreDeterministic) {
  AcquisitionOptions o;
  o.initial_ratings = 3;
  auto run = [&](bool amend) {
    AcquisitionAlgorithm algo = make(AcquisitionKind::kPI, o, theta(1.0, 1.0, 0.1));
    const auto expert = [](std::uint64_t, const Outcome& x) { return std::sin(x[0]) * 5; };
    const std::vector<Query> asked =
        algo.update(0, {1, 2, 3, 4}, {scalar(0.0), scalar(1.0), scalar(2.5), scalar(4.0)}, expert);
    EXPECT_EQ(asked.size(), 3u);
    const Outcome at = asked[0].outcome;
    if (amend) algo.amend(Amendment{asked[0].episode_id, asked[0].rating - 3.0, false});
    algo.update(1, {5, 6}, {scalar(0.5), scalar(3.0)}, expert);
    return std::make_pair(algo.predict(at).mean[0], algo.model().hyperparameters());
  };
  const auto a = run(true), b = run(true), plain = run(false);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second.length_scales[0], b.second.length_scales[0]);
  EXPECT_EQ(a.second.signal_std, b.second.signal_std);
  EXPECT_LT(a.first, plain.first);  // the observation there moved down by 3
}

// The words and keys follow StopReason's order (a table in acquisition_algorithm.cc).
TEST(AcquisitionAlgorithmTest, StopReasonsHaveTheirOwnWordsAndKeys) {
  EXPECT_EQ(toKey(StopReason::kNone), "none");
  EXPECT_EQ(toKey(StopReason::kRatedArgmax), "rated_argmax");
  EXPECT_EQ(toKey(StopReason::kThreshold), "threshold");
  EXPECT_EQ(toKey(StopReason::kBudget), "budget");
  EXPECT_EQ(toKey(StopReason::kExhausted), "exhausted");
  EXPECT_EQ(toKey(StopReason::kSettled), "settled");
  EXPECT_EQ(toKey(StopReason::kUnknown), "unknown");
  for (const StopReason r :
       {StopReason::kNone, StopReason::kRatedArgmax, StopReason::kThreshold, StopReason::kBudget,
        StopReason::kExhausted, StopReason::kSettled, StopReason::kUnknown}) {
    EXPECT_EQ(stopReasonFromKey(toKey(r)), r);
  }
  EXPECT_THROW(stopReasonFromKey("bored"), std::invalid_argument);
  EXPECT_EQ(toString(StopReason::kBudget), "the query budget is spent");
  EXPECT_EQ(toString(StopReason::kExhausted), "every outcome is rated");
}

// Quiet since the first loop without a question, and said so until a loop asks again.
TEST(AcquisitionAlgorithmTest, AskingStatusNamesTheFirstQuietIteration) {
  AcquisitionOptions o = fixedHyperparameters();
  o.budget = 2;
  AcquisitionAlgorithm algo = make(AcquisitionKind::kUCB, o, theta(1.0, 1.0, 0.1));
  SpreadScene scene;
  std::vector<std::uint64_t> ids;
  std::vector<Outcome> outcomes;
  const Expert zero = [](std::uint64_t, const Outcome&) { return 0.0; };
  scene.iteration(5, &ids, &outcomes);
  ASSERT_EQ(algo.update(0, ids, outcomes, zero).size(), 2u);
  EXPECT_EQ(algo.askingStatus(), "");
  for (int it = 1; it < 4; ++it) {
    scene.iteration(5, &ids, &outcomes);
    EXPECT_TRUE(algo.update(it, ids, outcomes, zero).empty());
    EXPECT_EQ(algo.askingStatus(), "stopped asking since iteration 1: the query budget is spent");
  }
}

}  // namespace
}  // namespace arl
