// Compact text drawings of a query for the terminal client: the outcome vector as bars, and the
// rollout's scene (sim/scene.h, from the task config through the registry) in a character grid
// as it ends: chains as lines, tracks with their trails, objects as outlines, markers as symbols.
#pragma once

#include <string>

#include "arl.h"

namespace arl {

std::string drawOutcome(const arl::dds::RewardQuery& q);
std::string drawRollout(const arl::dds::RewardQuery& q, int width = 60, int height = 18);

}  // namespace arl
