#include "services/reward_model/service/rating_verdict.h"

#include <cmath>
#include <sstream>

#include "services/common/message_checks.h"

namespace arl {

std::string ratingFormProblem(const arl::dds::ExpertRating& rating) {
  // The ack names the expert id (an empty one is allowed): the ack of "alice\0x" would reach
  // "alice", and the record would hold an id that prints as hers.
  return idFormProblem("expert_id", rating.expert_id());
}

RatingJudgement judgeRating(const arl::dds::ExpertRating& rating, const RatingContext& c) {
  RatingJudgement j;
  std::ostringstream why;
  const std::uint64_t q = rating.query_id();
  if (c.kept && c.kept->expert_id == rating.expert_id() &&
      (c.kept->rating == rating.rating() || (rating.cant_judge() && std::isnan(c.kept->rating)))) {
    // The expert's own rating again (its ack was lost, or it re-sent): it is kept, once.
    j.verdict = arl::dds::RATING_ACCEPTED;
    j.action = RatingAction::kAlreadyStored;
    why << "query " << q << ": this rating is already stored";
  } else if (c.already_rated) {
    j.verdict = arl::dds::RATING_ALREADY_RATED;
    why << "query " << q << " was already rated" << (c.rated_by.empty() ? "" : " by " + c.rated_by);
  } else if (!c.pending || *c.pending != q) {
    j.verdict = arl::dds::RATING_UNKNOWN_QUERY;
    why << "query " << q << " is not pending";
  } else if (rating.cant_judge() && c.vanilla) {
    j.verdict = arl::dds::RATING_NOT_ALLOWED;
    why << "vanilla RL needs a rating of every rollout: \"can't judge\" is not allowed";
  } else if (!rating.cant_judge() && !std::isfinite(rating.rating())) {
    j.verdict = arl::dds::RATING_NOT_FINITE;
    why << "the rating is not a finite number";
  } else if (!rating.cant_judge() &&
             (rating.rating() < c.scale_min || rating.rating() > c.scale_max)) {
    j.verdict = arl::dds::RATING_OUT_OF_RANGE;
    why << "rating " << rating.rating() << " outside [" << c.scale_min << ", " << c.scale_max
        << "]";
  } else {
    j.verdict = arl::dds::RATING_ACCEPTED;
    j.action = RatingAction::kStore;
  }
  j.reason = why.str();
  return j;
}

}  // namespace arl
