// arl-reward: the reward-model service shell (DESIGN §2). It owns the acquisition algorithm of
// one experiment; a RewardRequest (the outcomes of one iteration) is answered only after the
// query loop for that iteration is over, as Table I orders it. Queries go out as one
// RewardQuery instance each (TRANSIENT_LOCAL, re-announced while pending, disposed when
// answered); every ExpertRating gets a RatingAck. A repeated request returns the stored reply and
// never queries again.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

#include "arl.pb.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/experiment/experiment.h"
#include "services/reward_model/service/rating_book.h"

namespace arl {

class RewardService {
 public:
  RewardService(dds::Participant& participant, std::string experiment_id,
                const pb::ExperimentConfig& config);
  // Serves until shutdownRequested().
  void run();

 private:
  struct Episode {
    Outcome outcome;
    Eigen::VectorXd omega;
    std::uint64_t seed = 0;
    arl::dds::DisplayTrajectory trajectory;
  };

  void handleRequest(const arl::dds::RewardRequest& request);
  arl::dds::RewardReply answer(const arl::dds::RewardRequest& request,
                               const std::vector<Query>& asked);
  // Publishes the query and blocks until an accepted rating arrives (or shutdown).
  double ask(std::uint64_t episode_id, int iteration, const std::string& task_config);
  // Acknowledges every rating in the reader; returns the accepted rating of `waiting_for`.
  std::optional<double> drainRatings(std::optional<std::uint64_t> waiting_for);
  void publishModelStatus(int pending);

  dds::Participant& participant_;
  std::string experiment_id_;
  pb::ExperimentConfig config_;
  ExperimentOptions options_;
  std::unique_ptr<Task> task_;
  AcquisitionAlgorithm acquisition_;

  dds::Reader<arl::dds::RewardRequest> requests_;
  dds::Writer<arl::dds::RewardReply> replies_;
  dds::Writer<arl::dds::RewardQuery> queries_;
  dds::Reader<arl::dds::ExpertRating> ratings_;
  dds::Writer<arl::dds::RatingAck> acks_;
  dds::Writer<arl::dds::ModelStatus> status_;

  std::map<std::uint64_t, Episode> episodes_;        // every episode seen, by id
  std::map<std::uint64_t, double> vanilla_ratings_;  // VANILLA: the rating of each episode
  struct Answered {
    std::vector<std::uint64_t> episode_ids;  // what was asked, to tell a retry from a clash
    arl::dds::RewardReply reply;
  };
  std::map<std::uint32_t, Answered> answered_;  // by iteration
  std::map<std::uint64_t, std::uint64_t> query_of_episode_;
  RatingBook book_;  // verdicts and the provenance of every accepted rating
  std::uint64_t next_query_id_ = 1;
  std::optional<arl::dds::RewardQuery> pending_;
};

}  // namespace arl
