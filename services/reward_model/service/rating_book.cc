#include "services/reward_model/service/rating_book.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace arl {

RatingBook::RatingBook(double scale_min, double scale_max, bool allow_cant_judge)
    : scale_min_(scale_min), scale_max_(scale_max), allow_cant_judge_(allow_cant_judge) {
  if (!(scale_min < scale_max)) {
    throw std::invalid_argument("rating scale: scale_min must be below scale_max");
  }
}

void RatingBook::open(std::uint64_t query_id, std::uint64_t episode_id) {
  open_[query_id] = episode_id;
}

RatingDecision RatingBook::submit(const RatingSubmission& s) {
  RatingDecision d;
  std::ostringstream why;
  if (const RatingRecord* r = ofQuery(s.query_id)) {
    d.outcome = RatingOutcome::kAlreadyRated;
    d.rated_by = r->expert_id;
    why << "query " << s.query_id << " was already rated " << r->rating << " by "
        << (r->expert_id.empty() ? std::string("an unnamed expert") : "'" + r->expert_id + "'");
  } else if (!isOpen(s.query_id)) {
    d.outcome = RatingOutcome::kUnknownQuery;
    why << "query " << s.query_id << " is not pending";
  } else if (s.cant_judge && !allow_cant_judge_) {
    d.outcome = RatingOutcome::kNotAllowed;
    why << "this experiment needs a rating of every rollout: \"can't judge\" is not possible";
  } else if (s.cant_judge) {
    d.outcome = RatingOutcome::kAccepted;
    why << "can't judge: episode " << open_.at(s.query_id) << " will not be asked again";
  } else if (!std::isfinite(s.rating)) {
    d.outcome = RatingOutcome::kNotFinite;
    why << "the rating is not a finite number";
  } else if (s.rating < scale_min_ || s.rating > scale_max_) {
    d.outcome = RatingOutcome::kOutOfRange;
    why << "rating " << s.rating << " outside [" << scale_min_ << ", " << scale_max_ << "]";
  } else {
    d.outcome = RatingOutcome::kAccepted;
  }
  if (d.outcome == RatingOutcome::kAccepted) {
    const std::uint64_t episode = open_.at(s.query_id);
    open_.erase(s.query_id);
    // A client's time is only kept if it is one (a clock gone wrong must not poison the record).
    const double t =
        std::isfinite(s.expert_seconds) && s.expert_seconds >= 0.0 ? s.expert_seconds : 0.0;
    rated_[s.query_id] =
        RatingRecord{s.query_id,           episode,       s.cant_judge ? std::nan("") : s.rating,
                     s.expert_id,          s.client_kind, t,
                     s.prediction_visible, s.cant_judge};
    query_of_episode_[episode] = s.query_id;
  }
  d.reason = why.str();
  return d;
}

const RatingRecord* RatingBook::ofQuery(std::uint64_t query_id) const {
  const auto it = rated_.find(query_id);
  return it == rated_.end() ? nullptr : &it->second;
}

const RatingRecord* RatingBook::ofEpisode(std::uint64_t episode_id) const {
  const auto it = query_of_episode_.find(episode_id);
  return it == query_of_episode_.end() ? nullptr : ofQuery(it->second);
}

}  // namespace arl
