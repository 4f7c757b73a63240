#include "clients/expert/expert_client.h"

#include <chrono>
#include <iostream>

#include "clients/expert/programmed_expert.h"
#include "services/common/backoff.h"
#include "services/common/convert.h"
#include "services/common/message_checks.h"
#include "services/common/shutdown.h"
#include "services/experiment/experiment.h"
#include "services/wiring/config.h"

namespace arl {

using namespace std::chrono_literals;

ExpertClient::Link::Link(std::unique_ptr<dds::Participant> p)
    : participant(std::move(p)),
      queries(*participant, topics::kRewardQuery, dds::TopicClass::kQuery),
      ratings(*participant, topics::kExpertRating, dds::TopicClass::kWork),
      acks(*participant, topics::kRatingAck, dds::TopicClass::kWork) {}

ExpertClient::ExpertClient(Connect connect, std::string expert_id, std::string experiment_id,
                           std::chrono::milliseconds lease, std::chrono::milliseconds replace_after)
    : connect_(std::move(connect)),
      expert_id_(std::move(expert_id)),
      experiment_id_(std::move(experiment_id)),
      lease_(lease),
      replace_after_(replace_after),
      link_(std::make_unique<Link>(connect_())) {}

void ExpertClient::run(const RatingPolicy& rate) {
  auto waiter = std::make_unique<dds::DataWaiter>();
  waiter->attach(link_->queries.raw());
  waiter->attach(link_->acks.raw());
  auto last = std::chrono::steady_clock::now();
  auto matched_at = last;  // when a reward service last read this client's ratings
  Backoff unmatched_limit(replace_after_);
  while (!shutdownRequested()) {
    waiter->wait(20ms);
    const auto now = std::chrono::steady_clock::now();
    if (link_->ratings.matched() > 0) {
      matched_at = now;
      unmatched_limit.reset();
    }
    // The loop turns every 20 ms: a gap of most of a lease means this process was stopped, and
    // the others may have dropped its participant while it kept theirs.
    const bool suspended = now - last > lease_ * 2 / 3;
    // No reward service for a while: none may be running, or Fast DDS 2.9.1 never completed
    // this pair's discovery (the start-up stall, DEPLOY "DDS Security"), which a new
    // participant recovers from (Backoff).
    const bool unmatched = replace_after_.count() > 0 && now - matched_at > unmatched_limit.wait();
    if (suspended || unmatched) {
      if (suspended) {
        std::cerr << "[" << expert_id_ << "] suspended for "
                  << std::chrono::duration_cast<std::chrono::milliseconds>(now - last).count()
                  << " ms: rejoining with a new participant\n";
      } else {
        std::cerr << "[" << expert_id_ << "] no reward service read ratings for "
                  << std::chrono::duration_cast<std::chrono::seconds>(now - matched_at).count()
                  << " s: rejoining with a new participant\n";
        matched_at = now;
        unmatched_limit.lengthen();
      }
      waiter.reset();
      link_.reset();       // the endpoints, then the participant
      finished_.forget();  // its instances went with the old writer
      link_ = std::make_unique<Link>(connect_());
      waiter = std::make_unique<dds::DataWaiter>();
      waiter->attach(link_->queries.raw());
      waiter->attach(link_->acks.raw());
      ++rejoins_;
    }
    last = std::chrono::steady_clock::now();
    finished_.release(link_->ratings);
    for (const auto& q : link_->queries.take()) {
      if (!q.valid()) {
        // arl-reward disposes a query right after its closing sample, which a reader keeping
        // one sample an instance may then never show: the disposal closes it too.
        if (q.info.instance_state == dds::fd::NOT_ALIVE_DISPOSED_INSTANCE_STATE) {
          for (auto it = answers_.begin(); it != answers_.end(); ++it) {
            if (it->second.query != q.info.instance_handle) continue;
            it->second.closed = true;
            forgetIfDone(it);
            break;
          }
        }
        continue;
      }
      const arl::dds::RewardQuery& query = q.data;
      if (!experiment_id_.empty() && query.experiment_id() != experiment_id_) continue;
      const Key key(query.experiment_id(), query.query_id());
      if (query.closed()) {  // answered (by this expert or another): never announced again
        if (auto it = answers_.find(key); it != answers_.end()) {
          it->second.closed = true;
          forgetIfDone(it);
        }
        continue;
      }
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
        a.query = q.info.instance_handle;
        it = answers_.emplace(key, std::move(a)).first;
        ++rated_;
      }
      // A first announcement, or a re-announcement of a query whose rating was not yet
      // acknowledged (lost before the reader matched): send it (again).
      send(it->second);
    }
    for (const auto& a : link_->acks.take()) {
      if (!a.valid() || a.data.expert_id() != expert_id_) continue;
      auto it = answers_.find(Key(a.data.experiment_id(), a.data.query_id()));
      if (it != answers_.end()) {
        if (it->second.acknowledged) continue;  // the answer to a re-sent copy
        // Any verdict is final but "not stored": that rating goes again on the next announcement.
        it->second.acknowledged = a.data.verdict() != arl::dds::RATING_NOT_STORED;
        if (a.data.verdict() == arl::dds::RATING_ACCEPTED) ++accepted_;
        forgetIfDone(it);
      }
      if (a.data.verdict() != arl::dds::RATING_ACCEPTED) {
        std::cerr << "[" << expert_id_ << "] rating of query " << a.data.query_id()
                  << " not kept: " << a.data.reason() << "\n";
      }
    }
  }
}

void ExpertClient::reportAcknowledged() const {
  std::cerr << "[" << expert_id_ << "] " << rated_ << " queries rated, " << accepted_
            << " ratings acknowledged as stored\n";
}

void ExpertClient::forgetIfDone(std::map<Key, Answer>::iterator it) {
  if (!it->second.acknowledged || !it->second.closed) return;
  arl::dds::ExpertRating key;
  key.experiment_id(it->second.rating.experiment_id());
  key.query_id(it->second.rating.query_id());
  finished_.add(std::move(key));
  answers_.erase(it);
}

std::size_t ExpertClient::clearHeldRatings() {
  std::size_t changes = 0;
  link_->ratings.raw()->clear_history(&changes);
  return changes;
}

void ExpertClient::send(Answer& a) {
  if (a.acknowledged) return;
  if (!link_->ratings.write(a.rating)) {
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
