#include "services/reward_model/make_acquisition_function.h"

#include <stdexcept>
#include <vector>

#include "services/reward_model/expected_improvement.h"
#include "services/reward_model/expected_policy_divergence.h"
#include "services/reward_model/gp_hedge.h"
#include "services/reward_model/probability_of_improvement.h"
#include "services/reward_model/upper_confidence_bound.h"
#include "services/reward_model/weight_uncertainty.h"

namespace arl {

bool isUpdateRule(AcquisitionKind kind) {
  return kind == AcquisitionKind::kWeightUncertainty || kind == AcquisitionKind::kEpd;
}

std::unique_ptr<UpdateRule> makeUpdateRule(const AcquisitionFunctionOptions& options) {
  switch (options.kind) {
    case AcquisitionKind::kWeightUncertainty:
      return std::make_unique<WeightUncertainty>(options.reps_epsilon, options.weight_threshold);
    case AcquisitionKind::kEpd:
      return std::make_unique<ExpectedPolicyDivergence>(options.reps_epsilon,
                                                        options.epd_threshold);
    default:
      throw std::invalid_argument("makeUpdateRule: " + toString(options.kind) +
                                  " is an acquisition function, not a rule on the policy update");
  }
}

std::unique_ptr<AcquisitionFunction> makeAcquisitionFunction(
    const AcquisitionFunctionOptions& options, std::uint64_t seed) {
  switch (options.kind) {
    case AcquisitionKind::kPI:
      return std::make_unique<ProbabilityOfImprovement>(options.xi);
    case AcquisitionKind::kEI:
      return std::make_unique<ExpectedImprovement>(options.xi);
    case AcquisitionKind::kUCB:
      return std::make_unique<UpperConfidenceBound>(options.ucb_v, options.ucb_delta);
    case AcquisitionKind::kHedge: {
      std::vector<std::unique_ptr<AcquisitionFunction>> portfolio;
      portfolio.push_back(std::make_unique<ProbabilityOfImprovement>(options.xi));
      portfolio.push_back(std::make_unique<ExpectedImprovement>(options.xi));
      portfolio.push_back(std::make_unique<UpperConfidenceBound>(options.ucb_v, options.ucb_delta));
      return std::make_unique<GpHedge>(
          std::move(portfolio), options.hedge_eta, seed,
          options.hedge_update_all ? HedgeUpdate::kAllMembers : HedgeUpdate::kSelected);
    }
    case AcquisitionKind::kWeightUncertainty:
    case AcquisitionKind::kEpd:
      break;
  }
  throw std::invalid_argument("makeAcquisitionFunction: " + toString(options.kind) +
                              " is a rule on the policy update (makeUpdateRule)");
}

std::string toString(AcquisitionKind kind) {
  switch (kind) {
    case AcquisitionKind::kPI:
      return "PI";
    case AcquisitionKind::kEI:
      return "EI";
    case AcquisitionKind::kUCB:
      return "UCB";
    case AcquisitionKind::kHedge:
      return "Hedge";
    case AcquisitionKind::kWeightUncertainty:
      return "WEIGHT_UNCERTAINTY";
    case AcquisitionKind::kEpd:
      return "EPD";
  }
  return "?";
}

}  // namespace arl
