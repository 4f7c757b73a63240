// A rating as an expert client sends it, for the unit tests of the checks on ratings
// (message_checks_test, rating_verdict_test).
#pragma once

#include <cstdint>
#include <string>

#include "arl.h"

namespace arl::test {

inline arl::dds::ExpertRating rating(std::uint64_t query, double value,
                                     const std::string& who = "anna") {
  arl::dds::ExpertRating r;
  r.query_id(query);
  r.rating(value);
  r.expert_id(who);
  return r;
}

}  // namespace arl::test
