#include "services/reward_model/make_acquisition_function.h"

#include <vector>

#include "services/reward_model/expected_improvement.h"
#include "services/reward_model/gp_hedge.h"
#include "services/reward_model/probability_of_improvement.h"
#include "services/reward_model/upper_confidence_bound.h"

namespace arl {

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
  }
  return nullptr;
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
  }
  return "?";
}

}  // namespace arl
