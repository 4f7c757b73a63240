// The DDS side of a client through which a person rates (web page, terminal): the queue of
// pending RewardQuery instances, the ratings sent and the RatingAcks that answer them. It
// never decides a rating itself; a person does, at their own pace, from another thread. One
// thread calls poll(); every other member is safe to call from any thread. A rating counts as
// delivered once acknowledged: when the reward service re-announces a query whose rating was
// not yet acknowledged (written before its reader matched), the same rating goes again.
// A client suspended (SIGSTOP, a laptop asleep) past its participant's lease has been dropped by
// the others while it kept them, and Fast DDS 2.9 does not exchange the endpoints again
// (eProsima/Fast-DDS#155): the desk then rejoins with a new participant, as the programmed expert
// does, and the re-announced pending queries bring its unacknowledged ratings again.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "services/common/backoff.h"
#include "services/common/dds/emergency_stop.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"

namespace arl {

// A query waiting for a rating, as this client knows it.
struct PendingQuery {
  arl::dds::RewardQuery query;
  std::uint64_t arrival = 0;  // order of first arrival at this client: the queue is oldest first
  std::chrono::steady_clock::time_point received;
  double published_ms = 0.0;  // the writer's source timestamp, ms since the epoch (latency figures)
};

// The answer to one of this client's ratings.
struct AckEvent {
  std::uint64_t sequence = 0;  // increases with each ack this client receives
  std::string experiment_id;
  std::uint64_t query_id = 0;
  double rating = 0.0;
  bool cant_judge = false;
  arl::dds::RatingVerdict verdict = arl::dds::RATING_ACCEPTED;
  std::string reason;
  std::string rated_by;
  std::uint32_t amends_version = 0;  // > 0: the answer to an amendment (withdraw: an undo)
  bool withdraw = false;
  std::uint32_t version = 0;  // the query's rating version the reward service now holds
};

// True for the verdicts that mean "stored": a rating, an amendment, an undo.
bool storedVerdict(arl::dds::RatingVerdict v);

// One of this expert's ratings as the desk remembers it (the page's and terminal's history,
// and what amend / undo act on): each accepted version, latest last.
struct OwnRating {
  struct Version {
    double rating = 0.0;
    bool cant_judge = false;
    bool withdrawn = false;  // undo
  };
  PendingQuery query;             // as it was shown (the viewer can show it again)
  std::vector<Version> versions;  // versions.size() is the reward service's version number
  std::uint64_t order = 0;        // when it was last changed: undo takes the latest
  bool withdrawn() const { return !versions.empty() && versions.back().withdrawn; }
};

// A query answered by some expert (this one or another), as its accepted RatingAck said.
struct Answered {
  std::string experiment_id;
  std::uint64_t query_id = 0;
  std::string expert_id;
};

// A demonstration this client asked for (idl/arl.idl: DemonstrationRequest to arl-policy, which
// has a worker re-execute the episode and answers on Demonstration).
struct DemoEvent {
  enum class State { kRequested, kQueued, kDone, kRefused, kFailed };
  std::uint64_t request_id = 0;
  std::uint64_t sequence = 0;  // increases on every change of any demonstration of this client
  std::string experiment_id;
  std::uint64_t episode_id = 0;
  std::optional<std::uint64_t> query_id;  // the query it was asked from, if any
  State state = State::kRequested;
  std::string reason;  // the policy service's words (or this client's, on a time-out)
  std::string worker_id;
  arl::dds::DisplayTrajectory trajectory;  // kDone: the fresh rollout
  std::vector<double> outcome;
  double round_trip_ms = 0.0;  // request -> the last answer
  std::chrono::steady_clock::time_point sent, last_sent;
  bool finished() const { return state != State::kRequested && state != State::kQueued; }
};
const char* demoStateName(DemoEvent::State s);

// A rating a person gave, with what the record keeps about how.
struct PersonRating {
  std::string experiment_id;
  std::uint64_t query_id = 0;
  double rating = 0.0;
  double expert_seconds = 0.0;
  bool prediction_visible = false;
  bool cant_judge = false;  // "can't judge": no rating, never asked again
};

class RatingDesk {
 public:
  using Connect = std::function<std::unique_ptr<dds::Participant>()>;
  // `connect` makes the participant, again after a suspension longer than two thirds of `lease`
  // (its lease duration). replace_after: queries are pending but no reward service has read this
  // client's ratings for this long (Fast DDS 2.9.1's start-up stall): rejoin too (0: never).
  RatingDesk(Connect connect, std::string expert_id, std::string experiment_id,
             std::string client_kind,
             std::chrono::milliseconds lease = std::chrono::milliseconds(3000),
             std::chrono::milliseconds replace_after = std::chrono::milliseconds(10000));

  // Reads what arrived on DDS (waits up to `timeout` for something). Call from one thread.
  void poll(std::chrono::milliseconds timeout);

  // The pending queries, oldest first (the experiment filter applied).
  std::vector<PendingQuery> pending() const;
  std::optional<PendingQuery> find(const std::string& experiment_id, std::uint64_t query_id) const;
  // Sends a rating. Returns an error sentence, or nothing once it is written.
  std::optional<std::string> submit(const PersonRating& r);
  // Amend / undo one of this expert's accepted ratings (the latest version the reward service
  // acknowledged is the one named). Returns an error sentence, or nothing once it is written.
  std::optional<std::string> amend(const std::string& experiment_id, std::uint64_t query_id,
                                   double rating, bool cant_judge, bool withdraw = false);
  // Undoes this expert's latest rating that still stands; returns its key, or an error.
  std::pair<std::optional<std::pair<std::string, std::uint64_t>>, std::string> undoLast();
  // This expert's ratings, latest change first.
  std::vector<OwnRating> history() const;
  std::optional<OwnRating> own(const std::string& experiment_id, std::uint64_t query_id) const;
  // The latest queries answered by anyone (oldest first): lets a page say who rated the query
  // it was showing.
  std::vector<Answered> answered() const;
  // The latest ExperimentStatus of each experiment shown (the page's progress panel).
  std::vector<arl::dds::ExperimentStatus> experiments() const;
  // Acks received after `after` (a sequence number), oldest first.
  std::vector<AckEvent> acksAfter(std::uint64_t after) const;

  // Asks the policy service of `experiment_id` to re-execute `episode_id` for this expert to
  // watch. Returns the request id, or an error sentence (one demonstration at a time).
  std::pair<std::optional<std::uint64_t>, std::string> requestDemonstration(
      const std::string& experiment_id, std::uint64_t episode_id,
      std::optional<std::uint64_t> query_id = std::nullopt);
  // This client's latest demonstrations, oldest first.
  std::vector<DemoEvent> demonstrations() const;
  // No answer from a policy service in this long: the request is given up (none is running).
  static constexpr std::chrono::seconds kDemoAnswerTimeout{10};
  // A queued demonstration unanswered this long is given up (the policy service's own time-out
  // answers first).
  static constexpr std::chrono::seconds kDemoRunTimeout{180};

  // Increases on every change of the queue or the acks; waitForChange blocks until it passes
  // `seen` (or the timeout). Lets the page's event stream sleep between changes.
  std::uint64_t version() const;
  std::uint64_t waitForChange(std::uint64_t seen, std::chrono::milliseconds timeout) const;
  // Wakes every waiter (shutdown).
  void wakeAll();

  const std::string& expertId() const { return expert_id_; }
  const std::string& experimentFilter() const { return experiment_id_; }

  // Claims (idl/arl.idl QueryClaim): this client shows `query_id` of `experiment_id` to its
  // expert now, for `lease` unless claimed again; release() when rated, skipped or put away.
  // A client claims one query at a time: a new claim releases the previous one.
  void claim(const std::string& experiment_id, std::uint64_t query_id,
             std::chrono::milliseconds lease = kClaimLease);
  // `flush`: waits (at most that long) until the readers have the release, for a client about
  // to exit (its claim would otherwise hold the query for the rest of its lease).
  void release(std::chrono::milliseconds flush = std::chrono::milliseconds(0));
  // The other expert whose live claim on the query comes first (claimed before this client's
  // own claim on it, or while this client has none), if any.
  std::optional<std::string> claimedByOther(const std::string& experiment_id,
                                            std::uint64_t query_id) const;
  static constexpr std::chrono::milliseconds kClaimLease{30000};
  static constexpr std::size_t kMaxClaimedQueries = 1024;  // claims kept of queries not pending

  // The expert's emergency stop: every robot bridge of the desk's experiment (of the whole
  // domain when the desk shows every experiment) stops at once. Returns the bridges on the domain
  // that heard it (each one stops if it serves that experiment).
  int emergencyStop(const std::string& reason);
  // New participants since the start (a suspension, a reward service that never read ratings).
  int rejoins() const;

 private:
  using Key = std::pair<std::string, std::uint64_t>;  // (experiment, query)
  struct Sent {
    arl::dds::ExpertRating rating;
    bool acknowledged = false;
    PendingQuery query;  // as shown, for the history
    std::chrono::steady_clock::time_point at = std::chrono::steady_clock::now();
  };
  // A correction unanswered for this long may be sent again (no re-announcement brings it back:
  // the query is not pending; a copy that arrives after all is stored once).
  static constexpr std::chrono::seconds kCorrectionRetry{5};
  void changed();                          // with mutex_ held
  void writeClaimRelease(const Key& key);  // with mutex_ held
  // Replaces the participant and every endpoint when this client was suspended or is unmatched.
  void rejoinIfCut(std::chrono::steady_clock::time_point now, std::chrono::milliseconds waited);

  // The participant and its endpoints: replaced as a whole on a rejoin.
  struct Link {
    Link(std::unique_ptr<dds::Participant> p, const std::string& experiment_id,
         const std::string& source);
    std::unique_ptr<dds::Participant> participant;
    dds::Reader<arl::dds::RewardQuery> queries;
    dds::Writer<arl::dds::ExpertRating> ratings;
    dds::Reader<arl::dds::RatingAck> acks;
    dds::Reader<arl::dds::ExperimentStatus> status;
    dds::EmergencyStopButton estop;
    dds::Writer<arl::dds::QueryClaim> claims_out;
    dds::Reader<arl::dds::QueryClaim> claims_in;
    dds::Writer<arl::dds::DemonstrationRequest> demo_requests;
    dds::Reader<arl::dds::Demonstration> demos_in;
    dds::DataWaiter waiter;
  };

  std::string expert_id_;
  std::string experiment_id_;
  std::string client_kind_;
  Connect connect_;
  std::chrono::milliseconds lease_;
  std::chrono::milliseconds replace_after_;
  // The poll thread reads link_ freely (only it replaces it); every other thread, and the
  // replacement, hold link_mutex_. Lock order: mutex_, then link_mutex_.
  mutable std::mutex link_mutex_;
  std::unique_ptr<Link> link_;
  int rejoins_ = 0;
  std::chrono::steady_clock::time_point last_poll_, matched_at_;
  Backoff unmatched_limit_;

  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::uint64_t version_ = 1;
  std::uint64_t next_arrival_ = 1;
  std::uint64_t next_ack_ = 1;
  std::map<Key, PendingQuery> pending_;
  std::map<Key, bool> closed_;  // answered (by anyone): a late re-announcement is not news
  std::set<Key> unusable_;      // malformed queries (rewardQueryProblem), reported once
  std::map<dds::fd::InstanceHandle_t, Key> keys_;  // a dispose carries only the instance
  std::map<Key, Sent> sent_;
  std::deque<AckEvent> acks_seen_;  // the latest few hundred
  std::deque<Answered> answered_;   // the latest few hundred
  std::map<std::string, arl::dds::ExperimentStatus> experiments_;
  std::map<Key, OwnRating> own_;
  std::uint64_t next_order_ = 1;
  struct Claim {
    std::chrono::steady_clock::time_point since, until;  // first seen, lease end
  };
  std::map<Key, std::map<std::string, Claim>> claims_;  // live claims of other experts
  std::optional<Key> own_claim_;
  std::deque<DemoEvent> demos_;  // the latest few
  std::uint64_t next_demo_id_;   // from the clock: a restarted client does not reuse ids
  std::uint64_t next_demo_seq_ = 1;
  std::chrono::steady_clock::time_point own_claim_since_;
};

}  // namespace arl
