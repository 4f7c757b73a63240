// arl-expert: an expert client. It reads the pending RewardQuery instances of one experiment (or
// all), rates each once, and reads the RatingAck that says whether the rating was kept. A rating
// counts as delivered only once acknowledged: a rating written before the reward service's
// reader has matched is lost, and the service's re-announcement of the still pending query
// brings the same rating again (the service keeps only the first). The
// programmed mode is the paper's noisy expert: it re-executes the queried episode (omega and
// seed travel with the query) to get the true reward and adds N(0, sigma^2) seeded by episode.
// A client that was suspended (SIGSTOP, a laptop asleep) for longer than its participant's lease
// has been dropped by the others while it may still believe in them; Fast DDS 2.9 then does not
// exchange the endpoints again (the one-sided lease expiry of eProsima/Fast-DDS#155), so the
// client rejoins with a new participant, and the re-announced pending query brings its
// unacknowledged rating again. It rejoins likewise when no reward service has read its ratings
// for a while: a pair whose discovery Fast DDS 2.9.1 never completed is found again.
// An expert that rates experiment after experiment (--any-experiment) keeps nothing of a query
// once it is both acknowledged and closed: the answer is dropped and the rating's DDS instance
// unregistered (the soak saw it grow 8.6 MB an hour, and at 100 000 ratings the writer would
// have refused new instances). Not before both: until closed, the query may be announced again,
// and the kept answer is what stops it being rated twice.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "services/common/dds/deferred_unregister.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "sim/task.h"

namespace arl {

// Returns the rating for a query, or nothing to leave it for another expert.
using RatingPolicy = std::function<std::optional<double>(const arl::dds::RewardQuery&)>;

class ExpertClient {
 public:
  using Connect = std::function<std::unique_ptr<dds::Participant>()>;
  // `connect` makes the participant, again after a suspension; `lease` is its lease duration.
  // replace_after: no reward service matched for this long, the client rejoins too (0: never).
  ExpertClient(Connect connect, std::string expert_id, std::string experiment_id,
               std::chrono::milliseconds lease = std::chrono::milliseconds(3000),
               std::chrono::milliseconds replace_after = std::chrono::milliseconds(10000));
  void run(const RatingPolicy& rate);       // until shutdownRequested()
  int rejoins() const { return rejoins_; }  // new participants (a suspension, no reward service)
  int rated() const { return rated_; }
  // Answers still kept: queries not yet both acknowledged and closed (tests; a bounded number).
  std::size_t held() const { return answers_.size(); }
  // How many ratings and unregistrations the rating writer still holds in its history, which it
  // then clears: for tests, once the client has stopped.
  std::size_t clearHeldRatings();
  int acknowledged() const { return accepted_; }  // ACCEPTED acks received
  void reportAcknowledged() const;                // one line on stderr

 private:
  struct Link {
    explicit Link(std::unique_ptr<dds::Participant> p);
    std::unique_ptr<dds::Participant> participant;
    dds::Reader<arl::dds::RewardQuery> queries;
    dds::Writer<arl::dds::ExpertRating> ratings;
    dds::Reader<arl::dds::RatingAck> acks;
  };
  Connect connect_;
  std::string expert_id_;
  std::string experiment_id_;
  std::chrono::milliseconds lease_;
  std::chrono::milliseconds replace_after_;
  std::unique_ptr<Link> link_;
  int rejoins_ = 0;
  struct Answer {
    arl::dds::ExpertRating rating;
    bool acknowledged = false;
    bool closed = false;  // the reward service announced the query answered (or disposed it)
    dds::fd::InstanceHandle_t query;  // the query's instance here: a disposal names only that
  };
  // Send `a` unless acknowledged; a rating is never asked for twice.
  void send(Answer& a);
  using Key = std::pair<std::string, std::uint64_t>;  // (experiment, query)
  // Drops the answer of `it` once it is acknowledged and closed, and unregisters its rating.
  void forgetIfDone(std::map<Key, Answer>::iterator it);
  std::map<Key, Answer> answers_;
  std::set<Key> unusable_;                                    // malformed queries, reported once
  dds::DeferredUnregister<arl::dds::ExpertRating> finished_;  // ratings no longer needed
  int rated_ = 0;
  int accepted_ = 0;
};

// The programmed expert's rating policy: re-execute, take the ground truth, add noise.
RatingPolicy programmedRatings(double noise_std, std::uint64_t experiment_seed);

}  // namespace arl
