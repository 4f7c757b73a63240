// Builds the acquisition algorithm's criterion by name: an acquisition function (PI, EI, GP-UCB
// or GP-Hedge over the three) or a rule on the policy update (WEIGHT_UNCERTAINTY, EPD:
// update_rule.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "services/reward_model/acquisition_function.h"
#include "services/reward_model/update_rule.h"

namespace arl {

enum class AcquisitionKind { kPI, kEI, kUCB, kHedge, kWeightUncertainty, kEpd };

struct AcquisitionFunctionOptions {
  AcquisitionKind kind = AcquisitionKind::kPI;
  double xi = 0.01;
  double ucb_v = 1.0;
  double ucb_delta = 0.1;
  double hedge_eta = 0.01;
  bool hedge_update_all = true;    // see GpHedge
  double reps_epsilon = 1.0;       // the policy search's KL bound, which the update rules mirror
  double weight_threshold = 0.05;  // expected error of a REPS weight (WeightUncertainty)
  double epd_threshold = 0.1;      // nats (ExpectedPolicyDivergence)
};

// True for the rules on the policy update (makeUpdateRule), false for acquisition functions.
bool isUpdateRule(AcquisitionKind kind);

// Throws std::invalid_argument for an update rule's kind (and makeUpdateRule for the others).
std::unique_ptr<AcquisitionFunction> makeAcquisitionFunction(
    const AcquisitionFunctionOptions& options, std::uint64_t seed);
std::unique_ptr<UpdateRule> makeUpdateRule(const AcquisitionFunctionOptions& options);

std::string toString(AcquisitionKind kind);

}  // namespace arl
