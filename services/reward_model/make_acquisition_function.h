// Builds an acquisition function by name: PI, EI, GP-UCB or GP-Hedge over the three.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "services/reward_model/acquisition_function.h"

namespace arl {

enum class AcquisitionKind { kPI, kEI, kUCB, kHedge };

struct AcquisitionFunctionOptions {
  AcquisitionKind kind = AcquisitionKind::kPI;
  double xi = 0.01;
  double ucb_v = 1.0;
  double ucb_delta = 0.1;
  double hedge_eta = 0.01;
  bool hedge_update_all = true;  // see GpHedge
};

std::unique_ptr<AcquisitionFunction> makeAcquisitionFunction(
    const AcquisitionFunctionOptions& options, std::uint64_t seed);

std::string toString(AcquisitionKind kind);

}  // namespace arl
