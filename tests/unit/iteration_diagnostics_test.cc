// Tests the per-iteration diagnostics (issue 17): Spearman's rho, the outcome spread in the
// model's units, and diagnose() over a real acquisition algorithm.
#include "services/experiment/iteration_diagnostics.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "services/reward_model/make_acquisition_function.h"

namespace arl {
namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(IterationDiagnosticsTest, SpearmanOfMonotoneAndReversedOrders) {
  const Eigen::VectorXd a = vec({1, 2, 3, 4, 5});
  EXPECT_NEAR(spearman(a, vec({10, 20, 25, 100, 1000})), 1.0, 1e-12);  // any increasing map
  EXPECT_NEAR(spearman(a, vec({5, 4, 3, 2, 1})), -1.0, 1e-12);
  // One swap of neighbours among five: rho = 1 - 6 * 2 / (5 * 24) = 0.9.
  EXPECT_NEAR(spearman(a, vec({1, 2, 4, 3, 5})), 0.9, 1e-12);
}

TEST(IterationDiagnosticsTest, SpearmanGivesTiesTheirMeanRank) {
  // Ranks of {1, 2, 2, 3} are {1, 2.5, 2.5, 4}; against {1, 2, 3, 4}: Pearson of the ranks.
  const double rho = spearman(vec({1, 2, 2, 3}), vec({1, 2, 3, 4}));
  const Eigen::VectorXd r = vec({1, 2.5, 2.5, 4}), s = vec({1, 2, 3, 4});
  const Eigen::VectorXd cr = r.array() - r.mean(), cs = s.array() - s.mean();
  EXPECT_NEAR(rho, cr.dot(cs) / (cr.norm() * cs.norm()), 1e-12);
  EXPECT_LT(rho, 1.0);
}

TEST(IterationDiagnosticsTest, SpearmanIsUndefinedForAConstant) {
  // A flat mu cannot rank anything: the diagnostic says so rather than report 0.
  EXPECT_TRUE(std::isnan(spearman(vec({3, 3, 3}), vec({1, 2, 3}))));
  EXPECT_TRUE(std::isnan(spearman(vec({1}), vec({1}))));
  EXPECT_THROW(spearman(vec({1, 2}), vec({1, 2, 3})), std::invalid_argument);
}

TEST(IterationDiagnosticsTest, OutcomeSpreadIsTheRmsDistanceFromTheCentroid) {
  Eigen::MatrixXd o(2, 4);
  o << 1, -1, 0, 0,  //
      0, 0, 2, -2;
  // Distances from the centroid (0, 0): 1, 1, 2, 2; RMS = sqrt((1 + 1 + 4 + 4) / 4).
  EXPECT_NEAR(outcomeSpread(o), std::sqrt(10.0 / 4.0), 1e-12);
  EXPECT_EQ(outcomeSpread(o.leftCols(1)), 0.0);
}

TEST(IterationDiagnosticsTest, DiagnoseReadsTheLoopTheModelAndTheRanking) {
  AcquisitionOptions options;
  options.fit_hyperparameters = false;
  options.outcome_scaling = OutcomeScaling::kSpread;
  AcquisitionFunctionOptions f;
  AcquisitionAlgorithm algo(RewardModel(1, Hyperparameters::isotropic(1.0, 1.0, 0.1)),
                            makeAcquisitionFunction(f, 1), options, 1);
  std::vector<Outcome> outcomes;
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 4; ++i) {
    outcomes.push_back(Eigen::VectorXd::Constant(1, 2.0 * i));
    ids.push_back(static_cast<std::uint64_t>(i));
  }
  algo.update(0, ids, outcomes, [](std::uint64_t, const Outcome& o) { return -o[0]; });
  Eigen::MatrixXd m(1, 4);
  m << 0, 2, 4, 6;
  const Prediction p = algo.predict(m);
  const IterationDiagnostics d = diagnose(algo, m, p.mean, vec({0, -2, -4, -6}));
  EXPECT_EQ(d.loop.iteration, 0);
  EXPECT_EQ(d.loop.asked, algo.lastLoop().asked);
  EXPECT_EQ(d.hyperparameters.signal_std, 1.0);
  // The spread scale is this iteration's own spread: in model units the spread is 1.
  EXPECT_NEAR(d.outcome_spread, 1.0, 1e-12);
  EXPECT_NEAR(d.mu_range, p.mean.maxCoeff() - p.mean.minCoeff(), 1e-12);
  EXPECT_NEAR(d.rank_correlation, spearman(p.mean, vec({0, -2, -4, -6})), 1e-12);
  // No ground truth: no rank correlation.
  EXPECT_TRUE(std::isnan(diagnose(algo, m, p.mean, Eigen::VectorXd()).rank_correlation));
}

}  // namespace
}  // namespace arl
