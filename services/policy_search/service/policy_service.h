// arl-policy: the policy-search service shell (DESIGN §2). It owns one experiment: the policy,
// the iteration loop of Table I and the dispatch of rollouts. Results are consumed in
// episode-id order and rewards come from the reward-model service (request/reply correlated by
// iteration and request id, with a time-out and retries), so a run gives the same numbers as
// the in-process runner. It writes the same experiment directory as `arl experiment`.
#pragma once

#include <chrono>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "arl.pb.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/sender.h"
#include "services/policy_search/service/demonstration_gate.h"
#include "services/policy_search/service/dispatcher.h"
#include "services/policy_search/service/policy_journal.h"
#include "services/wiring/report.h"

namespace arl {

struct PolicyServiceOptions {
  std::string out;                                  // experiment directory; empty: none
  std::chrono::milliseconds reward_timeout{10000};  // before a RewardRequest is re-sent
  std::chrono::milliseconds startup_timeout{60000};
  int min_workers = 1;
  bool progress = true;
  DispatchOptions dispatch;
  // Experiment store directory (policy_journal.h); empty: nothing durable.
  std::string store;
  DemonstrationLimits demonstrations;
};

// Where an experiment's wall time went, as the policy service saw it.
struct PolicyServiceTime {
  double startup = 0.0;   // waiting for workers and the reward model
  double rollouts = 0.0;  // from dispatching an iteration to its last result
  double rewards = 0.0;   // from the reward request to its reply (queries to the expert included)
};

class PolicyService {
 public:
  PolicyService(dds::Participant& participant, std::string experiment_id,
                const pb::ExperimentConfig& config, PolicyServiceOptions options);
  // Waits at most `timeout` for the peers a run needs (options' min_workers workers, the reward
  // service). Returns "" when they are all matched, else what is missing, in words; run() then
  // waits no more (and fails if something was missing). A caller may instead give up on this
  // participant and start again with a new one.
  std::string awaitPeers(std::chrono::milliseconds timeout);
  // Runs the experiment to the end (awaiting the peers first unless awaitPeers() found them);
  // returns the run (what summary.json is made of).
  SeedRun run();
  const PolicyServiceTime& time() const { return time_; }

 private:
  arl::dds::RewardReply requestRewards(const arl::dds::RewardRequest& request);
  int rewardReaderMatches() const;  // reward-request readers matched so far, ever
  void publishStatus(int iteration, int rollouts, int queries, double predicted, bool finished);
  // The reward service's count of queries asked (ModelStatus.queries, the pending one
  // included) in the status, written again when it changed: the experts' pages show it while
  // they rate, not after the iteration. With it, whether the learner still asks (in words).
  void relayModel(std::uint32_t queries, const std::string& asking);
  // The latest ModelStatus from this experiment's reward service since the last call, if any.
  std::optional<arl::dds::ModelStatus> takeModelStatus();
  // The last status again, saying what the service now waits for.
  void publishWaiting(const std::string& waiting_for);
  // Demonstration on request: takes the experts' DemonstrationRequests, hands admitted ones to
  // the dispatcher and answers finished ones. Called wherever the service waits (for rollouts,
  // for rewards, i.e. while an expert has a query pending). Reads only the episodes sampled so
  // far; it never touches the policy search, its RNG or the store.
  void serveDemonstrations();
  void answerDemonstration(const std::string& expert, std::uint64_t request_id,
                           std::uint64_t episode, arl::dds::DemonstrationVerdict verdict,
                           const std::string& reason, const std::string& worker = "",
                           const arl::dds::RolloutResult* result = nullptr);

  dds::Participant& participant_;
  std::string experiment_id_;
  pb::ExperimentConfig config_;
  PolicyServiceOptions options_;
  Dispatcher dispatcher_;
  dds::Writer<arl::dds::RewardRequest> reward_requests_;
  dds::Reader<arl::dds::RewardReply> reward_replies_;
  // The reward service of this experiment is the participant publishing its ModelStatus (the
  // first, while it lives): its replies are taken, anyone else's refused. A reply races the
  // real one, so "the first replier" would be whoever is fastest; the ModelStatus is published
  // when the service starts, before any request.
  dds::MatchedWriters model_writers_;  // recorded from the creation of models_ (before it)
  dds::Reader<arl::dds::ModelStatus> models_;
  dds::SenderPin rewarder_{model_writers_};
  std::uint64_t foreign_replies_ = 0;  // replies refused: from another participant
  dds::Writer<arl::dds::ExperimentStatus> status_;
  std::uint64_t next_request_id_ = 1;
  PolicyServiceTime time_;
  std::optional<std::string> missing_peers_;  // set by awaitPeers(): "" when all were there
  bool resume_said_ = false;
  PolicyJournal journal_;
  arl::dds::ExperimentStatus last_status_;
  dds::Reader<arl::dds::DemonstrationRequest> demo_requests_;
  dds::Writer<arl::dds::Demonstration> demos_out_;
  DemonstrationGate demo_gate_;
  std::map<std::uint64_t, Episode> episodes_;    // every episode sampled, as sampled
  std::map<std::uint64_t, std::string> ran_by_;  // the worker whose result was used
  struct DemoWaiter {
    std::string expert;
    std::uint64_t request_id = 0;
  };
  std::map<std::uint64_t, std::vector<DemoWaiter>> demo_waiting_;  // by episode
  // Requests answered (expert, request id), the latest few thousand: a client re-sends an
  // unanswered request (it may have been lost before our reader matched), and a copy that
  // arrives after all is answered once.
  std::set<std::pair<std::string, std::uint64_t>> demo_seen_;
  std::deque<std::pair<std::string, std::uint64_t>> demo_seen_order_;
};

}  // namespace arl
