#include "sim/worker/rollout_worker.h"

#include <chrono>
#include <iostream>

#include "services/common/convert.h"
#include "services/common/dds/worker_filter.h"
#include "services/common/shutdown.h"
#include "services/wiring/config.h"

namespace arl {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

RolloutWorker::RolloutWorker(dds::Participant& participant, std::string worker_id,
                             std::string experiment_id)
    : worker_id_(std::move(worker_id)),
      experiment_id_(std::move(experiment_id)),
      status_(participant, topics::kWorkerStatus, dds::TopicClass::kWorker),
      requests_(participant, topics::kRolloutRequest, dds::TopicClass::kWork,
                "arl/rollout_request/" + worker_id_, dds::kWorkerFilterExpression,
                {"'" + worker_id_ + "'"}, dds::kWorkerFilterClass),
      results_(participant, topics::kRolloutResult, dds::TopicClass::kWork) {}

RolloutWorker::RolloutWorker(dds::Participant& participant, std::string worker_id,
                             std::string experiment_id, arl::dds::WorkerKind kind,
                             std::vector<std::string> tasks, Executor executor)
    : RolloutWorker(participant, std::move(worker_id), std::move(experiment_id)) {
  kind_ = kind;
  task_names_ = std::move(tasks);
  executor_ = std::move(executor);
}

void RolloutWorker::announce() {
  arl::dds::WorkerStatus s;
  s.worker_id(worker_id_);
  s.experiment_id(experiment_id_);
  s.kind(kind_);
  s.tasks(task_names_);
  s.capacity(1);
  s.outstanding(static_cast<uint32_t>(outstanding_));
  status_.write(s);
}

const Task& RolloutWorker::task(const std::string& task_config) {
  auto it = tasks_.find(task_config);
  if (it == tasks_.end()) {
    it = tasks_.emplace(task_config, makeTask(parseTaskConfig(task_config))).first;
  }
  return *it->second;
}

arl::dds::RolloutResult RolloutWorker::execute(const arl::dds::RolloutRequest& request) {
  arl::dds::RolloutResult result;
  result.experiment_id(request.experiment_id());
  result.episode_id(request.episode_id());
  result.worker_id(worker_id_);
  result.iteration(request.iteration());
  result.demonstration(request.demonstration());  // the policy service keeps it out of learning
  try {
    const Task& t = task(request.task_config());
    const auto t0 = Clock::now();
    const Rollout r = executor_ ? executor_(t, request)
                                : t.execute(fromWire(request.omega()),
                                            fromWire(request.context_features()), request.seed());
    result.simulation_seconds(std::chrono::duration<double>(Clock::now() - t0).count());
    result.outcome(toWire(r.outcome));
    result.trajectory(toWire(r.trajectory));
    result.ground_truth(r.ground_truth);
  } catch (const std::exception& e) {
    result.error(std::string("worker ") + worker_id_ + ": " + e.what());
  }
  return result;
}

// Every result is an instance of its own (experiment, episode), unregistered once every reader
// has acknowledged everything sent (dds::DeferredUnregister says why not at once).
void RolloutWorker::releaseAcknowledged() { sent_.release(results_); }

std::size_t RolloutWorker::clearHeldResults() {
  std::size_t changes = 0;
  results_.raw()->clear_history(&changes);
  return changes;
}

void RolloutWorker::run() {
  dds::DataWaiter waiter;
  waiter.attach(requests_.raw());
  auto last_announce = Clock::now() - 1h;
  while (!shutdownRequested()) {
    if (Clock::now() - last_announce > 500ms) {
      announce();  // a heartbeat: the policy service re-assigns the work of a silent worker
      last_announce = Clock::now();
    }
    waiter.wait(dds::kIdleWait);
    releaseAcknowledged();
    for (const auto& r : requests_.take()) {
      if (!r.valid() || r.data.worker_id() != worker_id_) continue;
      if (!experiment_id_.empty() && r.data.experiment_id() != experiment_id_) continue;
      ++outstanding_;
      const auto t0 = Clock::now();
      const arl::dds::RolloutResult result = execute(r.data);
      --outstanding_;
      releaseAcknowledged();
      ++executed_;
      if (!results_.write(result)) {
        std::cerr << "[" << worker_id_ << "] could not send the result of episode "
                  << result.episode_id() << "\n";
      }
      arl::dds::RolloutResult key;
      key.experiment_id(result.experiment_id());
      key.episode_id(result.episode_id());
      sent_.add(std::move(key));
      busy_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
      if (Clock::now() - last_announce > 500ms) {
        announce();
        last_announce = Clock::now();
      }
    }
  }
}

}  // namespace arl
