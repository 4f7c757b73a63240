// arl-reward's verdict on an incoming ExpertRating (not an amendment), as a pure function of the
// rating and what the service knows of its query, so that the service and the libFuzzer target
// (fuzz/dds_messages_fuzz.cc) run the same rules: a rating is stored only for the query that is
// pending, once, finite and within the scale (or "can't judge"); the same expert's identical
// rating again is acknowledged as stored without storing it twice; anything else is refused with
// a reason the expert's client shows.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "arl.h"

namespace arl {

// What the service knows of the rating's query when the rating arrives.
struct RatingContext {
  double scale_min = 0.0, scale_max = 0.0;
  bool vanilla = false;  // vanilla RL: every rollout needs a rating, "can't judge" is refused
  // The query the service is waiting on now (none: nothing pending, or it was just answered).
  std::optional<std::uint64_t> pending;
  // The rating already stored for this query, if any (expert and value; NaN: "can't judge").
  struct Kept {
    std::string expert_id;
    double rating = 0.0;
  };
  std::optional<Kept> kept;
  bool already_rated = false;  // the query has an accepted rating
  std::string rated_by;        // who gave it, if known
};

enum class RatingAction {
  kRefuse,         // acknowledge with the verdict; nothing stored
  kAlreadyStored,  // RATING_ACCEPTED: this very rating is stored (its ack was lost)
  kStore,          // RATING_ACCEPTED once committed; the caller stores it, then acks
};

struct RatingJudgement {
  arl::dds::RatingVerdict verdict = arl::dds::RATING_INVALID;
  RatingAction action = RatingAction::kRefuse;
  std::string reason;  // empty for kStore
};

// A problem with the rating's form alone (an oversized expert_id, or one with a NUL character),
// before anything else is looked at; empty if none.
std::string ratingFormProblem(const arl::dds::ExpertRating& rating);

// The verdict on a well-formed rating that is not an amendment (amends_version == 0).
RatingJudgement judgeRating(const arl::dds::ExpertRating& rating, const RatingContext& context);

}  // namespace arl
