// Ratings as JSON lines: the exchange format between experiments (reward transfer, Fig. 11).
// One JSON object per line, at least {"outcome": [numbers], "rating": number}; the keys
// episode_id, query_id, expert_id, iteration, unix_time_ns are kept by writers and ignored here.
#pragma once

#include <string>
#include <vector>

#include "services/experiment/experiment.h"

namespace arl {

// Reads every rating of `path`; throws ConfigError naming the file and line of the first bad
// one (not JSON, no outcome or rating, a non-finite value, an outcome not of outcome_dim).
std::vector<PriorRating> readPriorRatings(const std::string& path, int outcome_dim);
// Writes the queries of a run in the same format; expert_id names who answered each, from
// `provenance` (parallel to `queries`), or kProgrammedExpertId where it names nobody (an
// in-process run's expert).
void writeRatingsJsonl(const std::string& path, const std::vector<Query>& queries,
                       const std::vector<RatingProvenance>& provenance = {});

}  // namespace arl
