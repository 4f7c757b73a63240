// arl-sim-worker: a rollout worker (DESIGN §2). It announces itself on WorkerStatus (a short
// liveliness lease plus a heartbeat the policy service watches), reads only the RolloutRequests
// addressed to it (a content filter on worker_id), executes them in ODE and returns the outcome
// and a display trajectory. Tasks come with each request, so one worker serves any experiment.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "services/common/dds/deferred_unregister.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "sim/task.h"

namespace arl {

class RolloutWorker {
 public:
  // How a request is executed: in ODE (the default: the task itself) or elsewhere, e.g. on a
  // robot behind arl-hw-bridge. Throws to report an error in the result.
  using Executor =
      std::function<Rollout(const Task& task, const arl::dds::RolloutRequest& request)>;

  RolloutWorker(dds::Participant& participant, std::string worker_id, std::string experiment_id);
  // A worker of another kind (WORKER_HARDWARE) with its own executor and task names.
  RolloutWorker(dds::Participant& participant, std::string worker_id, std::string experiment_id,
                arl::dds::WorkerKind kind, std::vector<std::string> tasks, Executor executor);
  void run();  // until shutdownRequested()
  int executed() const { return executed_; }
  // How many results and unregistrations the result writer still holds in its history, which
  // it then clears: for tests, once the work is done (a worker that outlives experiments must
  // hold nothing of the finished ones).
  std::size_t clearHeldResults();
  double busySeconds() const { return busy_seconds_; }

 private:
  void announce();
  arl::dds::RolloutResult execute(const arl::dds::RolloutRequest& request);
  const Task& task(const std::string& task_config);
  // Unregisters the results sent so far once every reader has acknowledged them (see run()).
  void releaseAcknowledged();

  std::string worker_id_;
  std::string experiment_id_;
  dds::Writer<arl::dds::WorkerStatus> status_;
  dds::Reader<arl::dds::RolloutRequest> requests_;
  dds::Writer<arl::dds::RolloutResult> results_;
  dds::DeferredUnregister<arl::dds::RolloutResult> sent_;  // results not unregistered yet
  std::map<std::string, std::unique_ptr<Task>> tasks_;     // by task_config text
  arl::dds::WorkerKind kind_ = arl::dds::WORKER_SIM;
  std::vector<std::string> task_names_{"five_link", "via_point", "grasp"};
  Executor executor_;
  int outstanding_ = 0;
  int executed_ = 0;
  double busy_seconds_ = 0.0;  // executing requests, conversions and replies included
};

}  // namespace arl
