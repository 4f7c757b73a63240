// What the expert-client tests play as the reward service (expert_client_test, rating_desk_test):
// a query as arl-reward announces it, and the ratings that reach its reader.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "services/common/dds/participant.h"

namespace arl::test {

// A query as the reward service sends it (clients refuse an empty scale).
inline arl::dds::RewardQuery pendingQuery(const std::string& experiment, std::uint64_t query_id) {
  arl::dds::RewardQuery q;
  q.experiment_id(experiment);
  q.query_id(query_id);
  q.episode_id(query_id + 100);
  q.scale_min(0.0);
  q.scale_max(1000.0);
  q.outcome({0.5});
  return q;
}

// The ratings that arrive within `within` (returns at the first batch).
inline std::vector<arl::dds::ExpertRating> ratingsWithin(
    dds::Reader<arl::dds::ExpertRating>& reader, std::chrono::milliseconds within) {
  std::vector<arl::dds::ExpertRating> out;
  const auto deadline = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < deadline && out.empty()) {
    reader.wait(std::chrono::milliseconds(20));
    for (const auto& r : reader.take()) {
      if (r.valid()) out.push_back(r.data);
    }
  }
  return out;
}

}  // namespace arl::test
