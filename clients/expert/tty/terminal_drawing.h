// Compact text drawings of a query for the terminal client: the outcome vector as bars, and the
// rollout in a character grid (the five-link arm's final pose with its end-effector path, the via
// point and the goal; the via-point task's path with its via points).
#pragma once

#include <string>

#include "arl.h"

namespace arl {

std::string drawOutcome(const arl::dds::RewardQuery& q);
std::string drawRollout(const arl::dds::RewardQuery& q, int width = 60, int height = 18);

}  // namespace arl
