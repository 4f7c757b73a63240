// arl-expert: an expert client. It reads the pending RewardQuery instances of one experiment (or
// all), rates each once, and reads the RatingAck that says whether the rating was kept. A rating
// counts as delivered only once acknowledged: a rating written before the reward service's
// reader has matched is lost, and the service's re-announcement of the still pending query
// brings the same rating again (the service keeps only the first). The
// programmed mode is the paper's noisy expert: it re-executes the queried episode (omega and
// seed travel with the query) to get the true reward and adds N(0, sigma^2) seeded by episode.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "sim/task.h"

namespace arl {

// Returns the rating for a query, or nothing to leave it for another expert.
using RatingPolicy = std::function<std::optional<double>(const arl::dds::RewardQuery&)>;

class ExpertClient {
 public:
  ExpertClient(dds::Participant& participant, std::string expert_id, std::string experiment_id);
  void run(const RatingPolicy& rate);  // until shutdownRequested()
  int rated() const { return static_cast<int>(answers_.size()); }
  int acknowledged() const { return accepted_; }  // ACCEPTED acks received
  void reportAcknowledged() const;                // one line on stderr

 private:
  std::string expert_id_;
  std::string experiment_id_;
  dds::Reader<arl::dds::RewardQuery> queries_;
  dds::Writer<arl::dds::ExpertRating> ratings_;
  dds::Reader<arl::dds::RatingAck> acks_;
  struct Answer {
    arl::dds::ExpertRating rating;
    bool acknowledged = false;
  };
  // Send `a` unless acknowledged; a rating is never asked for twice.
  void send(Answer& a);
  std::map<std::pair<std::string, std::uint64_t>, Answer> answers_;  // by (experiment, query)
  std::set<std::pair<std::string, std::uint64_t>> unusable_;  // malformed queries, reported once
  int accepted_ = 0;
};

// The programmed expert's rating policy: re-execute, take the ground truth, add noise.
RatingPolicy programmedRatings(double noise_std, std::uint64_t experiment_seed);

}  // namespace arl
