// Tests the acquisition functions (PI, EI, GP-UCB, GP-Hedge) against their formulas.
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "services/reward_model/acquisition_function.h"
#include "services/reward_model/expected_improvement.h"
#include "services/reward_model/gp_hedge.h"
#include "services/reward_model/make_acquisition_function.h"
#include "services/reward_model/probability_of_improvement.h"
#include "services/reward_model/upper_confidence_bound.h"

namespace arl {
namespace {

// Tabulated standard normal values (Abramowitz & Stegun), not the library's implementation.
constexpr double kPhi1 = 0.8413447460685429;     // Phi(1)
constexpr double kPhiM1 = 0.15865525393145707;   // Phi(-1)
constexpr double kPhiM2 = 0.022750131948179209;  // Phi(-2)
constexpr double kPhi2 = 0.9772498680518208;     // Phi(2)
constexpr double kPdf0 = 0.3989422804014327;     // phi(0)
constexpr double kPdf1 = 0.24197072451914337;    // phi(1)
constexpr double kPdf2 = 0.05399096651318806;    // phi(2)
constexpr double kPi = 3.141592653589793;

Prediction posterior(std::vector<double> mean, std::vector<double> stddev) {
  Prediction p;
  p.mean = Eigen::Map<Eigen::VectorXd>(mean.data(), static_cast<Eigen::Index>(mean.size()));
  p.variance.resize(static_cast<Eigen::Index>(stddev.size()));
  for (std::size_t i = 0; i < stddev.size(); ++i) {
    p.variance[static_cast<Eigen::Index>(i)] = stddev[i] * stddev[i];
  }
  return p;
}

TEST(AcquisitionFunctionTest, ProbabilityOfImprovementFormula) {
  // f* = 10, xi = 0.5: gains mu - f* - xi = 0, 2, -2, 3 over sigmas 1, 2, 1, 1.5.
  const ProbabilityOfImprovement pi(0.5);
  EXPECT_EQ(pi.name(), "PI");
  const Prediction p = posterior({10.5, 12.5, 8.5, 13.5}, {1.0, 2.0, 1.0, 1.5});
  const AcquisitionContext c{10.0, 3, 2};
  const Eigen::VectorXd u = pi.utility(p, c);
  ASSERT_EQ(u.size(), 4);
  EXPECT_NEAR(u[0], 0.5, 1e-12);
  EXPECT_NEAR(u[1], kPhi1, 1e-12);
  EXPECT_NEAR(u[2], kPhiM2, 1e-12);
  EXPECT_NEAR(u[3], kPhi2, 1e-12);
}

TEST(AcquisitionFunctionTest, ProbabilityOfImprovementXiShiftsTheThreshold) {
  const Prediction p = posterior({1.0}, {1.0});
  const AcquisitionContext c{0.0, 1, 1};
  EXPECT_NEAR(ProbabilityOfImprovement(0.0).utility(p, c)[0], kPhi1, 1e-12);
  EXPECT_NEAR(ProbabilityOfImprovement(1.0).utility(p, c)[0], 0.5, 1e-12);
  EXPECT_NEAR(ProbabilityOfImprovement(2.0).utility(p, c)[0], kPhiM1, 1e-12);
}

TEST(AcquisitionFunctionTest, ProbabilityOfImprovementAtZeroSigmaIsTheLimit) {
  // As sigma -> 0, Phi(gain / sigma) -> 1 for a positive gain and 0 for a negative one.
  const ProbabilityOfImprovement pi(0.0);
  const Prediction p = posterior({5.0, -5.0}, {0.0, 0.0});
  const Eigen::VectorXd u = pi.utility(p, AcquisitionContext{0.0, 2, 1});
  EXPECT_EQ(u[0], 1.0);
  EXPECT_EQ(u[1], 0.0);
}

TEST(AcquisitionFunctionTest, ExpectedImprovementFormula) {
  // EI = g Phi(g / s) + s phi(g / s) with g = mu - f* - xi.
  const ExpectedImprovement ei(0.25);
  EXPECT_EQ(ei.name(), "EI");
  const double f = 3.0;
  // g = 0 (s = 2), g = s = 1.5, g = -2 s (s = 0.5), g = 2 s (s = 1).
  const Prediction p = posterior({3.25, 4.75, 2.25, 5.25}, {2.0, 1.5, 0.5, 1.0});
  const Eigen::VectorXd u = ei.utility(p, AcquisitionContext{f, 4, 3});
  ASSERT_EQ(u.size(), 4);
  EXPECT_NEAR(u[0], 2.0 * kPdf0, 1e-12);
  EXPECT_NEAR(u[1], 1.5 * kPhi1 + 1.5 * kPdf1, 1e-12);
  EXPECT_NEAR(u[2], -1.0 * kPhiM2 + 0.5 * kPdf2, 1e-12);
  EXPECT_NEAR(u[3], 2.0 * kPhi2 + 1.0 * kPdf2, 1e-12);
  for (Eigen::Index i = 0; i < u.size(); ++i) EXPECT_GT(u[i], 0.0);
}

TEST(AcquisitionFunctionTest, ExpectedImprovementIsZeroAtZeroSigma) {
  // The paper defines EI = 0 where sigma = 0, even for a mean far above f*.
  const ExpectedImprovement ei(0.01);
  const Prediction p = posterior({100.0, -100.0, 0.0}, {0.0, 0.0, 0.0});
  const Eigen::VectorXd u = ei.utility(p, AcquisitionContext{0.0, 3, 1});
  EXPECT_EQ(u[0], 0.0);
  EXPECT_EQ(u[1], 0.0);
  EXPECT_EQ(u[2], 0.0);
}

TEST(AcquisitionFunctionTest, UcbGammaSchedule) {
  // gamma_t = 2 log(t^(d/2+2) pi^2 / (3 delta)), t = n + 1.
  const double delta = 0.2;
  const UpperConfidenceBound ucb(1.0, delta);
  EXPECT_EQ(ucb.name(), "UCB");
  auto expected = [&](int n, int d) {
    const double t = n + 1.0;
    return 2.0 * std::log(std::pow(t, d / 2.0 + 2.0) * kPi * kPi / (3.0 * delta));
  };
  // n = 0 (t = 1): 2 log(pi^2 / (3 delta)), finite and positive.
  EXPECT_NEAR(ucb.gamma(0, 1), 2.0 * std::log(kPi * kPi / 0.6), 1e-12);
  EXPECT_TRUE(std::isfinite(ucb.gamma(0, 5)));
  EXPECT_NEAR(ucb.gamma(0, 5), ucb.gamma(0, 1), 1e-12);  // t^x = 1 for every d
  for (int n : {1, 2, 7, 50}) {
    for (int d : {1, 2, 5}) {
      EXPECT_NEAR(ucb.gamma(n, d), expected(n, d), 1e-10) << "n=" << n << " d=" << d;
    }
  }
  // Hand value: n = 3, d = 2, delta = 0.2: 2 log(4^3 pi^2 / 0.6).
  EXPECT_NEAR(ucb.gamma(3, 2), 2.0 * std::log(64.0 * kPi * kPi / 0.6), 1e-10);
}

TEST(AcquisitionFunctionTest, UcbUtilityFormula) {
  const double v = 2.0, delta = 0.1;
  const UpperConfidenceBound ucb(v, delta);
  const Prediction p = posterior({1.0, -2.0, 0.5}, {0.5, 3.0, 0.0});
  const AcquisitionContext c{123.0, 4, 3};  // the incumbent plays no part in UCB
  const double t = 5.0;
  const double gamma = 2.0 * std::log(std::pow(t, 3.5) * kPi * kPi / (3.0 * delta));
  const double kappa = std::sqrt(v * gamma);
  const Eigen::VectorXd u = ucb.utility(p, c);
  EXPECT_NEAR(u[0], 1.0 + kappa * 0.5, 1e-12);
  EXPECT_NEAR(u[1], -2.0 + kappa * 3.0, 1e-12);
  EXPECT_NEAR(u[2], 0.5, 1e-12);
  // Defined with D empty (n = 0, t = 1).
  const Eigen::VectorXd u0 = ucb.utility(p, AcquisitionContext{0.0, 0, 3});
  const double kappa0 = std::sqrt(v * 2.0 * std::log(kPi * kPi / (3.0 * delta)));
  EXPECT_NEAR(u0[1], -2.0 + kappa0 * 3.0, 1e-12);
}

TEST(AcquisitionFunctionTest, UcbRejectsBadParameters) {
  EXPECT_THROW(UpperConfidenceBound(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(UpperConfidenceBound(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(UpperConfidenceBound(1.0, 1.0), std::invalid_argument);
}

TEST(AcquisitionFunctionTest, DefaultNominationIsArgmaxAmongEligible) {
  // PI increases with mu at equal sigma: argmax is index 2, or index 1 if 2 is ineligible.
  const Prediction p = posterior({0.0, 1.0, 2.0, -1.0}, {1.0, 1.0, 1.0, 1.0});
  ProbabilityOfImprovement f(0.0);
  const AcquisitionContext c{0.0, 1, 1};
  EXPECT_EQ(f.nominate(p, c, {true, true, true, true}), 2);
  EXPECT_EQ(f.nominate(p, c, {true, true, false, true}), 1);
  EXPECT_EQ(f.nominate(p, c, {false, false, false, true}), 3);
  EXPECT_EQ(f.nominate(p, c, {false, false, false, false}), -1);
  EXPECT_THROW(f.nominate(p, c, {true, true}), std::invalid_argument);
  // Ties go to the first index.
  Eigen::VectorXd tied(3);
  tied << 1.0, 5.0, 5.0;
  EXPECT_EQ(argmaxEligible(tied, {true, true, true}), 1);
}

// --- GP-Hedge ---------------------------------------------------------------------------------

// A member whose nominee identifies it: it always nominates candidate `index_`.
class FixedNominee final : public AcquisitionFunction {
 public:
  explicit FixedNominee(Eigen::Index index) : index_(index) {}
  std::string name() const override { return "fixed" + std::to_string(index_); }
  Eigen::VectorXd utility(const Prediction& posterior, const AcquisitionContext&) const override {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(posterior.mean.size());
    u[index_] = 1.0;
    return u;
  }

 private:
  Eigen::Index index_;
};

std::unique_ptr<GpHedge> hedgeOverFixed(int members, double eta, std::uint64_t seed,
                                        HedgeUpdate update = HedgeUpdate::kAllMembers) {
  std::vector<std::unique_ptr<AcquisitionFunction>> portfolio;
  for (int j = 0; j < members; ++j) portfolio.push_back(std::make_unique<FixedNominee>(j));
  return std::make_unique<GpHedge>(std::move(portfolio), eta, seed, update);
}

Eigen::VectorXd softmax(const Eigen::VectorXd& gains, double eta) {
  Eigen::VectorXd e(gains.size());
  for (Eigen::Index i = 0; i < gains.size(); ++i) e[i] = std::exp(eta * gains[i]);
  return e / e.sum();
}

TEST(GpHedgeTest, StartsUniform) {
  auto hedge = hedgeOverFixed(4, 0.3, 1);
  EXPECT_EQ(hedge->name(), "Hedge");
  ASSERT_EQ(hedge->probabilities().size(), 4);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(hedge->probabilities()[j], 0.25, 1e-15);
  EXPECT_EQ(hedge->gains(), Eigen::VectorXd::Zero(4));
}

TEST(GpHedgeTest, SelectedMemberGainsMuAtItsNominee) {
  // The paper's wording (HedgeUpdate::kSelected): only the selected member's gain grows.
  const double eta = 0.05;
  auto hedge = hedgeOverFixed(3, eta, 42, HedgeUpdate::kSelected);
  const Prediction p = posterior({10.0, 20.0, -5.0}, {1.0, 1.0, 1.0});
  // The posterior after the nominee was rated: the gain is the mean there, not before.
  const Prediction updated = posterior({11.0, 23.0, -4.0}, {1.0, 1.0, 1.0});
  const AcquisitionContext c{0.0, 0, 1};
  const std::vector<bool> all(3, true);
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(3);
  std::vector<int> selected(3, 0);
  for (int step = 0; step < 40; ++step) {
    const Eigen::VectorXd before = hedge->probabilities();
    EXPECT_LT((before - softmax(expected, eta)).cwiseAbs().maxCoeff(), 1e-12) << "step " << step;
    const Eigen::Index nominee = hedge->nominate(p, c, all);
    const int j = hedge->lastSelected();
    ASSERT_GE(j, 0);
    ASSERT_LT(j, 3);
    ++selected[static_cast<std::size_t>(j)];
    EXPECT_EQ(nominee, j);  // member j nominates candidate j
    // A nomination alone (one that ends the query loop) credits nothing.
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(hedge->gains()[i], expected[i]) << "step " << step;
    hedge->observe(updated);
    expected[j] += updated.mean[nominee];
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(hedge->gains()[i], expected[i]) << "step " << step;
    // utility() is the utility of the member that nominated last.
    const Eigen::VectorXd u = hedge->utility(p, c);
    EXPECT_EQ(u[j], 1.0);
    EXPECT_EQ(u.sum(), 1.0);
  }
  // More than one member was selected, so the per-member bookkeeping was exercised.
  EXPECT_GE(static_cast<int>(selected[0] > 0) + (selected[1] > 0) + (selected[2] > 0), 2);
}

TEST(GpHedgeTest, AllMembersGainMuAtTheirOwnNominees) {
  // Hoffman et al. (HedgeUpdate::kAllMembers, the default): every member's gain grows by mu at
  // its own nominee, whichever member was selected; the selected member's nominee is returned.
  const double eta = 0.05;
  auto hedge = hedgeOverFixed(3, eta, 42);
  const Prediction before = posterior({1.0, 2.0, 3.0}, {1.0, 1.0, 1.0});
  const Prediction p = posterior({10.0, 20.0, -5.0}, {1.0, 1.0, 1.0});
  const AcquisitionContext c{0.0, 0, 1};
  for (int step = 1; step <= 20; ++step) {
    const Eigen::Index nominee = hedge->nominate(before, c, {true, true, true});
    EXPECT_EQ(nominee, hedge->lastSelected());
    hedge->observe(p);  // credited with the updated posterior's means
    EXPECT_DOUBLE_EQ(hedge->gains()[0], 10.0 * step);
    EXPECT_DOUBLE_EQ(hedge->gains()[1], 20.0 * step);
    EXPECT_DOUBLE_EQ(hedge->gains()[2], -5.0 * step);
    EXPECT_LT((hedge->probabilities() - softmax(hedge->gains(), eta)).cwiseAbs().maxCoeff(), 1e-12);
  }
  // After 20 steps: softmax(0.05 * (200, 400, -100)) = softmax(10, 20, -5) ~ (4.5e-5, 1, 1.4e-11).
  EXPECT_GT(hedge->probabilities()[1], 0.9999);
}

TEST(GpHedgeTest, ProbabilitiesAreSoftmaxWithoutOverflow) {
  // Gains on the +-1000 reward scale: exp(eta g) overflows unless the softmax is shifted.
  const double eta = 1.0;
  auto hedge = hedgeOverFixed(2, eta, 5);
  // Gains 6000 apart, far beyond the 709 / eta at which an unshifted (or min-shifted) exp
  // overflows.
  const Prediction p = posterior({1000.0, -1000.0}, {1.0, 1.0});
  const AcquisitionContext c{0.0, 0, 1};
  for (int i = 0; i < 3; ++i) {
    hedge->nominate(p, c, {true, true});
    hedge->observe(p);
  }
  const Eigen::VectorXd g = hedge->gains();
  ASSERT_GT(g[0] - g[1], 5000.0);
  const Eigen::VectorXd prob = hedge->probabilities();
  ASSERT_TRUE(prob.allFinite());
  EXPECT_NEAR(prob.sum(), 1.0, 1e-12);
  // Shift-invariant softmax, computed by hand from the difference of the two gains.
  const double p0 = 1.0 / (1.0 + std::exp(eta * (g[1] - g[0])));
  EXPECT_NEAR(prob[0], p0, 1e-12);
  EXPECT_NEAR(prob[1], 1.0 - p0, 1e-12);
}

TEST(GpHedgeTest, SelectionFrequenciesConvergeToEqualProbabilities) {
  // mu = 0 at every nominee keeps the gains at zero: p = (1/3, 1/3, 1/3) throughout.
  auto hedge = hedgeOverFixed(3, 0.5, 1234);
  const Prediction p = posterior({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0});
  const AcquisitionContext c{0.0, 0, 1};
  const int draws = 30000;
  std::vector<int> count(3, 0);
  for (int i = 0; i < draws; ++i)
    ++count[static_cast<std::size_t>(hedge->nominate(p, c, {true, true, true}))];
  EXPECT_EQ(hedge->gains(), Eigen::VectorXd::Zero(3));
  // Binomial std of a frequency: sqrt(p (1 - p) / N) = 0.0027; allow 5 of them.
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(count[static_cast<std::size_t>(j)] / static_cast<double>(draws), 1.0 / 3.0, 0.0136)
        << "member " << j;
  }
}

TEST(GpHedgeTest, SelectionFrequenciesFollowUnequalProbabilities) {
  // First build unequal gains, then freeze them (mu = 0 at every nominee) and sample.
  const double eta = 0.1;
  auto hedge = hedgeOverFixed(3, eta, 99);
  const AcquisitionContext c{0.0, 0, 1};
  const Prediction build = posterior({1.0, 4.0, 0.0}, {1.0, 1.0, 1.0});
  for (int i = 0; i < 10; ++i) {
    hedge->nominate(build, c, {true, true, true});
    hedge->observe(build);
  }
  const Eigen::VectorXd prob = hedge->probabilities();
  ASSERT_GT(prob.maxCoeff() - prob.minCoeff(), 0.05) << "gains too similar: " << hedge->gains();
  const Prediction frozen = posterior({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0});
  const int draws = 30000;
  std::vector<int> count(3, 0);
  for (int i = 0; i < draws; ++i) {
    ++count[static_cast<std::size_t>(hedge->nominate(frozen, c, {true, true, true}))];
  }
  EXPECT_EQ(hedge->probabilities(), prob);
  for (int j = 0; j < 3; ++j) {
    const double sd = std::sqrt(prob[j] * (1.0 - prob[j]) / draws);
    EXPECT_NEAR(count[static_cast<std::size_t>(j)] / static_cast<double>(draws), prob[j],
                5.0 * sd + 1e-9)
        << "member " << j;
  }
}

TEST(GpHedgeTest, SameSeedSameSelections) {
  auto a = hedgeOverFixed(3, 0.2, 77);
  auto b = hedgeOverFixed(3, 0.2, 77);
  auto other = hedgeOverFixed(3, 0.2, 78);
  const Prediction p = posterior({1.0, 2.0, 3.0}, {1.0, 1.0, 1.0});
  const AcquisitionContext c{0.0, 0, 1};
  int differences = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Index na = a->nominate(p, c, {true, true, true});
    EXPECT_EQ(na, b->nominate(p, c, {true, true, true}));
    differences += na != other->nominate(p, c, {true, true, true});
  }
  EXPECT_GT(differences, 0);
}

TEST(GpHedgeTest, NoEligibleNomineeLeavesGainsUnchanged) {
  auto hedge = hedgeOverFixed(2, 0.2, 3);
  // FixedNominee's default nominate() honours eligibility: nobody eligible -> -1.
  const Prediction p = posterior({5.0, 6.0}, {1.0, 1.0});
  EXPECT_EQ(hedge->nominate(p, AcquisitionContext{0.0, 0, 1}, {false, false}), -1);
  EXPECT_EQ(hedge->gains(), Eigen::VectorXd::Zero(2));
}

TEST(GpHedgeTest, RejectsBadParameters) {
  std::vector<std::unique_ptr<AcquisitionFunction>> none;
  EXPECT_THROW(GpHedge(std::move(none), 1.0, 0), std::invalid_argument);
  std::vector<std::unique_ptr<AcquisitionFunction>> one;
  one.push_back(std::make_unique<ProbabilityOfImprovement>());
  EXPECT_THROW(GpHedge(std::move(one), 0.0, 0), std::invalid_argument);
}

TEST(MakeAcquisitionFunctionTest, BuildsEachKindWithItsOptions) {
  AcquisitionFunctionOptions o;
  o.xi = 1.0;
  o.ucb_v = 2.0;
  o.ucb_delta = 0.3;
  o.hedge_eta = 0.7;
  const Prediction p = posterior({1.0}, {1.0});
  const AcquisitionContext c{0.0, 2, 1};

  o.kind = AcquisitionKind::kPI;
  auto pi = makeAcquisitionFunction(o, 1);
  EXPECT_EQ(pi->name(), "PI");
  EXPECT_NEAR(pi->utility(p, c)[0], 0.5, 1e-12);  // xi = 1 makes the gain zero

  o.kind = AcquisitionKind::kEI;
  auto ei = makeAcquisitionFunction(o, 1);
  EXPECT_EQ(ei->name(), "EI");
  EXPECT_NEAR(ei->utility(p, c)[0], kPdf0, 1e-12);

  o.kind = AcquisitionKind::kUCB;
  auto ucb = makeAcquisitionFunction(o, 1);
  EXPECT_EQ(ucb->name(), "UCB");
  const double gamma = 2.0 * std::log(std::pow(3.0, 2.5) * kPi * kPi / 0.9);
  EXPECT_NEAR(ucb->utility(p, c)[0], 1.0 + std::sqrt(2.0 * gamma), 1e-12);

  o.kind = AcquisitionKind::kHedge;
  auto hedge_base = makeAcquisitionFunction(o, 1);
  EXPECT_EQ(hedge_base->name(), "Hedge");
  auto* hedge = dynamic_cast<GpHedge*>(hedge_base.get());
  ASSERT_NE(hedge, nullptr);
  EXPECT_EQ(hedge->probabilities().size(), 3);  // {PI, EI, UCB}
  // Before any nomination, utility() is the first member's: PI.
  EXPECT_NEAR(hedge->utility(p, c)[0], 0.5, 1e-12);

  // hedge_update_all picks the gain update: every member's, or only the selected member's.
  const Prediction three = posterior({1.0, 2.0, 3.0}, {1.0, 0.5, 2.0});
  o.hedge_update_all = true;
  auto all = makeAcquisitionFunction(o, 3);
  all->nominate(three, c, {true, true, true});
  all->observe(three);
  const Eigen::VectorXd g_all = dynamic_cast<GpHedge&>(*all).gains();
  EXPECT_EQ((g_all.array() != 0.0).count(), 3) << g_all.transpose();
  o.hedge_update_all = false;
  auto selected = makeAcquisitionFunction(o, 3);
  selected->nominate(three, c, {true, true, true});
  selected->observe(three);
  const Eigen::VectorXd g_sel = dynamic_cast<GpHedge&>(*selected).gains();
  EXPECT_EQ((g_sel.array() != 0.0).count(), 1) << g_sel.transpose();

  EXPECT_EQ(toString(AcquisitionKind::kPI), "PI");
  EXPECT_EQ(toString(AcquisitionKind::kEI), "EI");
  EXPECT_EQ(toString(AcquisitionKind::kUCB), "UCB");
  EXPECT_EQ(toString(AcquisitionKind::kHedge), "Hedge");
}

}  // namespace
}  // namespace arl
