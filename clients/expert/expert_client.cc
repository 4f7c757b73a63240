#include "clients/expert/expert_client.h"

#include <chrono>
#include <iostream>

#include "clients/expert/programmed_expert.h"
#include "services/common/config.h"
#include "services/common/convert.h"
#include "services/common/message_checks.h"
#include "services/common/shutdown.h"
#include "services/experiment/experiment.h"

namespace arl {

using namespace std::chrono_literals;

ExpertClient::ExpertClient(dds::Participant& participant, std::string expert_id,
                           std::string experiment_id)
    : expert_id_(std::move(expert_id)),
      experiment_id_(std::move(experiment_id)),
      queries_(participant, topics::kRewardQuery, dds::TopicClass::kQuery),
      ratings_(participant, topics::kExpertRating, dds::TopicClass::kWork),
      acks_(participant, topics::kRatingAck, dds::TopicClass::kWork) {}

void ExpertClient::run(const RatingPolicy& rate) {
  dds::DataWaiter waiter;
  waiter.attach(queries_.raw());
  waiter.attach(acks_.raw());
  while (!shutdownRequested()) {
    waiter.wait(20ms);
    for (const auto& q : queries_.take()) {
      if (!q.valid() || q.data.closed()) continue;  // answered already
      const arl::dds::RewardQuery& query = q.data;
      if (!experiment_id_.empty() && query.experiment_id() != experiment_id_) continue;
      const auto key = std::make_pair(query.experiment_id(), query.query_id());
      if (const std::string bad = rewardQueryProblem(query); !bad.empty()) {
        if (unusable_.insert(key).second) std::cerr << "[" << expert_id_ << "] " << bad << "\n";
        continue;
      }
      auto it = answers_.find(key);
      if (it == answers_.end()) {
        const std::optional<double> r = rate(query);
        if (!r) continue;
        Answer a;
        a.rating.experiment_id(query.experiment_id());
        a.rating.query_id(query.query_id());
        a.rating.expert_id(expert_id_);
        a.rating.rating(*r);
        a.rating.client_kind(kProgrammedExpertId);  // a machine: no expert's time to measure
        it = answers_.emplace(key, std::move(a)).first;
      }
      // A first announcement, or a re-announcement of a query whose rating was not yet
      // acknowledged (lost before the reader matched): send it (again).
      send(it->second);
    }
    for (const auto& a : acks_.take()) {
      if (!a.valid() || a.data.expert_id() != expert_id_) continue;
      auto it = answers_.find(std::make_pair(a.data.experiment_id(), a.data.query_id()));
      if (it != answers_.end()) {
        if (it->second.acknowledged) continue;  // the answer to a re-sent copy
        // Any verdict is final but "not stored": that rating goes again on the next announcement.
        it->second.acknowledged = a.data.verdict() != arl::dds::RATING_NOT_STORED;
        if (a.data.verdict() == arl::dds::RATING_ACCEPTED) ++accepted_;
      }
      if (a.data.verdict() != arl::dds::RATING_ACCEPTED) {
        std::cerr << "[" << expert_id_ << "] rating of query " << a.data.query_id()
                  << " not kept: " << a.data.reason() << "\n";
      }
    }
  }
}

void ExpertClient::reportAcknowledged() const {
  std::cerr << "[" << expert_id_ << "] " << answers_.size() << " queries rated, " << accepted_
            << " ratings acknowledged as stored\n";
}

void ExpertClient::send(Answer& a) {
  if (a.acknowledged) return;
  if (!ratings_.write(a.rating)) {
    std::cerr << "[" << expert_id_ << "] could not send the rating of query " << a.rating.query_id()
              << "; it goes again on the query's next announcement\n";
  }
}

RatingPolicy programmedRatings(double noise_std, std::uint64_t experiment_seed) {
  auto tasks = std::make_shared<std::map<std::string, std::unique_ptr<Task>>>();
  const ProgrammedExpert expert(noise_std, experiment_seed);
  return [tasks, expert](const arl::dds::RewardQuery& q) -> std::optional<double> {
    auto it = tasks->find(q.task_config());
    if (it == tasks->end()) {
      it = tasks->emplace(q.task_config(), makeTask(parseTaskConfig(q.task_config()))).first;
    }
    // The truth follows from the outcome where the task allows; otherwise "demonstrate the
    // corresponding trajectory": the same omega and seed give the same rollout.
    const Task& task = *it->second;
    const std::optional<double> truth = task.groundTruth(fromWire(q.outcome()));
    if (truth) return expert.rateOnScale(q.episode_id(), *truth, q.scale_min(), q.scale_max());
    const Rollout r = task.execute(fromWire(q.omega()), Eigen::VectorXd(0), q.seed());
    return expert.rateOnScale(q.episode_id(), r.ground_truth, q.scale_min(), q.scale_max());
  };
}

}  // namespace arl
