// arl-reward: the reward-model service shell (DESIGN §2). It owns the acquisition algorithm of
// one experiment; a RewardRequest (the outcomes of one iteration) is answered only after the
// query loop for that iteration is over, as Table I orders it. Queries go out as one
// RewardQuery instance each (TRANSIENT_LOCAL, re-announced while pending, disposed when
// answered); every ExpertRating gets a RatingAck. A repeated request returns the stored reply and
// never queries again.
// Issue 11 (checks without DDS Security): a rating is accepted only from a writer this service
// discovered (matched) on ExpertRating, and an expert_id belongs to the participant that first
// rated with it while that participant's rating writer stays matched: another participant
// claiming it is refused, unacknowledged. Every refused rating is counted by reason in
// ModelStatus. On an open domain any participant can still rate under a name of its own: that
// is what DDS Security's authentication and permissions close (docs/RELIABILITY.md, "Checks without
// security").
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "arl.pb.h"
#include "services/common/dds/deferred_unregister.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/sender.h"
#include "services/common/dds/topics.h"
#include "services/experiment/experiment.h"
#include "services/reward_model/service/rating_book.h"
#include "services/reward_model/service/reward_journal.h"
#include "services/reward_model/service/sender_budget.h"

namespace arl {

class RewardService {
 public:
  // `store_dir` empty: nothing is durable. Otherwise the service continues the experiment the
  // store holds (reward_journal.h) and acknowledges a rating only once it is committed there.
  RewardService(dds::Participant& participant, std::string experiment_id,
                const pb::ExperimentConfig& config, const std::string& store_dir = "",
                const store::StoreOptions& store_options = {});
  // Serves until shutdownRequested() (returns true). With `replace_after` > 0, returns false
  // instead when no policy service has matched its request reader by then: a pair whose
  // discovery Fast DDS 2.9.1 never completed (DEPLOY "DDS Security"), which the caller recovers
  // from with a new participant and a new service on the same store.
  bool run(std::chrono::milliseconds replace_after = std::chrono::milliseconds(0));

 private:
  struct Episode {
    Outcome outcome;
    Eigen::VectorXd omega;
    std::uint64_t seed = 0;
    arl::dds::DisplayTrajectory trajectory;
  };

  void handleRequest(const arl::dds::RewardRequest& request, bool replaying = false);
  // Handles the stored requests again, answering the expert's part from the store.
  void replay();
  void checkReplay(const pb::RewardReplyRecord& stored, const arl::dds::RewardReply& replayed);
  arl::dds::RewardReply answer(const arl::dds::RewardRequest& request,
                               const std::vector<Query>& asked);
  // Publishes the query and blocks until an accepted rating arrives (or shutdown).
  double ask(std::uint64_t episode_id, int iteration, const std::string& task_config);
  // Acknowledges every rating in the reader; returns the accepted rating of `waiting_for`.
  std::optional<double> drainRatings(std::optional<std::uint64_t> waiting_for);
  // Takes the RewardRequests that arrive during a query loop: a reader that is not read fills
  // (KEEP_ALL, 4 samples per instance), and the policy's re-sends then block it for seconds and
  // keep its writer heart-beating every 100 ms (4 % of a core while an expert takes his time).
  // A re-send of the iteration being asked about is dropped; any other request is kept for run().
  void takeRequestsWhileAsking();
  void publishModelStatus(int pending);
  // Amend / undo: the verdict on a correction (ExpertRating.amends_version > 0), stored and
  // scheduled for the next iteration when accepted (returns true then).
  bool handleAmendment(const arl::dds::ExpertRating& rating, arl::dds::RatingAck& ack,
                       std::ostringstream& why);
  // Applies the corrections scheduled up to `iteration`, before its query loop (and so at the
  // same point when a restart replays the store).
  void applyAmendments(std::uint32_t iteration);
  // Why this rating's sender may not rate as it claims (empty: it may); binds a new expert_id
  // to the sender's participant.
  std::string unauthorisedSender(const dds::Received<arl::dds::ExpertRating>& r);

  dds::Participant& participant_;
  std::string experiment_id_;
  pb::ExperimentConfig config_;
  ExperimentOptions options_;
  std::unique_ptr<Task> task_;
  AcquisitionAlgorithm acquisition_;

  // Who wrote on requests_ and ratings_, recorded from the readers' creation (before them).
  dds::MatchedWriters request_writers_, rating_writers_;
  dds::Reader<arl::dds::RewardRequest> requests_;
  dds::Writer<arl::dds::RewardReply> replies_;
  dds::Writer<arl::dds::RewardQuery> queries_;
  dds::Reader<arl::dds::ExpertRating> ratings_;
  dds::SenderPin requester_{request_writers_};  // the policy service holding the experiment
  // The last request refused while another requester held the pin, and who sent it.
  std::optional<std::pair<dds::ParticipantId, arl::dds::RewardRequest>> deferred_request_;
  std::vector<dds::Received<arl::dds::RewardRequest>> early_requests_;  // taken while asking
  dds::Writer<arl::dds::RatingAck> acks_;
  // Each ack is an instance in every expert's reader; a long-lived expert (the programmed one
  // serving many experiments) would keep one per rating for ever, after this service is gone.
  dds::DeferredUnregister<arl::dds::RatingAck> sent_acks_;
  dds::Writer<arl::dds::ModelStatus> status_;

  std::map<std::uint64_t, Episode> episodes_;        // every episode seen, by id
  std::map<std::uint64_t, double> vanilla_ratings_;  // VANILLA: the rating of each episode
  struct Answered {
    std::vector<std::uint64_t> episode_ids;  // what was asked, to tell a retry from a clash
    arl::dds::RewardReply reply;
  };
  std::map<std::uint32_t, Answered> answered_;  // by iteration
  std::map<std::uint64_t, std::uint64_t> query_of_episode_;
  std::set<std::uint64_t> rated_queries_;
  RatingBook book_;  // the provenance of every accepted rating, and who rated a query
  std::optional<arl::dds::RewardQuery> pending_;
  std::uint32_t current_iteration_ = 0;  // the latest iteration whose query loop began
  std::map<std::uint32_t, std::vector<Amendment>> amendments_;  // not applied yet, by iteration
  RewardJournal journal_;
  RewardJournal::Slot pending_slot_;
  static constexpr double kRejectedPerSecond = 50.0;
  SenderBudget budget_{kRejectedPerSecond, 2 * kRejectedPerSecond};
  std::uint64_t dropped_ratings_ = 0;
  std::uint64_t live_ratings_ = 0;  // ratings stored by this process (not replayed)
  std::chrono::steady_clock::time_point last_flood_report_;
  std::map<std::string, dds::ParticipantId> expert_participant_;  // expert_id -> who holds it
  std::map<std::string, std::uint64_t> rejections_;               // refused ratings by reason
};

}  // namespace arl
