#include "services/policy_search/service/dispatcher.h"

#include <algorithm>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "services/common/convert.h"
#include "services/common/shutdown.h"

namespace arl {

using namespace std::chrono_literals;

Dispatcher::Dispatcher(dds::Participant& participant, std::string experiment_id,
                       std::string task_config, DispatchOptions options)
    : experiment_id_(std::move(experiment_id)),
      task_config_(std::move(task_config)),
      options_(options),
      workers_in_(participant, topics::kWorkerStatus, dds::TopicClass::kWorker),
      requests_(participant, topics::kRolloutRequest, dds::TopicClass::kWork),
      results_(participant, topics::kRolloutResult, dds::TopicClass::kWork) {}

void Dispatcher::pollWorkers() {
  for (const auto& s : workers_in_.take()) {
    const std::string& id = s.data.worker_id();
    if (!s.valid()) {
      // The instance lost its writer: the worker left, or its liveliness lease ran out.
      if (s.info.instance_state != eprosima::fastdds::dds::ALIVE_INSTANCE_STATE) {
        auto it = workers_.find(id);
        if (it != workers_.end()) it->second.last_seen = Clock::time_point{};
      }
      continue;
    }
    if (!s.data.experiment_id().empty() && s.data.experiment_id() != experiment_id_) continue;
    const bool known = workers_.count(id) > 0;
    Worker& w = workers_[id];
    if (!known) w.first_seen = Clock::now();
    w.last_seen = Clock::now();
    w.experiment_id = s.data.experiment_id();
  }
}

void Dispatcher::expireWorkers(std::vector<std::uint64_t>* orphans) {
  const auto now = Clock::now();
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (now - it->second.last_seen > options_.worker_lease) {
      std::cerr << "[arl-policy] worker " << it->first << " lost; re-assigning "
                << it->second.outstanding.size() << " rollout(s)\n";
      orphans->insert(orphans->end(), it->second.outstanding.begin(), it->second.outstanding.end());
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
}

std::vector<std::string> Dispatcher::liveWorkers() const {
  std::vector<std::string> out;
  for (const auto& [id, w] : workers_) out.push_back(id);
  return out;
}

bool Dispatcher::waitForWorkers(int count, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!shutdownRequested() && Clock::now() < deadline) {
    pollWorkers();
    std::vector<std::uint64_t> none;
    expireWorkers(&none);
    if (static_cast<int>(workers_.size()) >= count) {
      // Requests written before the worker's filtered reader matches would be lost.
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      return requests_.waitForReaders(count, std::max(left, 0ms));
    }
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

bool Dispatcher::assign(const Episode& e, int attempts) {
  // Least loaded first; ties go to the name, so dispatch is reproducible given the workers.
  Worker* best = nullptr;
  std::string best_id;
  const auto now = Clock::now();
  // With as many matched request readers as known workers, every worker can already hear us.
  const bool all_matched = requests_.matched() >= static_cast<int>(workers_.size());
  for (auto& [id, w] : workers_) {
    if (static_cast<int>(w.outstanding.size()) >= options_.in_flight) continue;
    if (!all_matched && now - w.first_seen < options_.join_grace) continue;
    if (!best || w.outstanding.size() < best->outstanding.size()) {
      best = &w;
      best_id = id;
    }
  }
  if (!best) return false;
  arl::dds::RolloutRequest r;
  r.experiment_id(experiment_id_);
  r.episode_id(e.id);
  r.worker_id(best_id);
  r.task_config(task_config_);
  r.iteration(static_cast<uint32_t>(e.iteration));
  r.seed(e.seed);
  r.omega(toWire(e.omega));
  r.context_features(toWire(e.context));
  r.demonstration(false);
  if (!requests_.write(r)) return false;
  best->outstanding.insert(e.id);
  assigned_[e.id] = Assignment{best_id, Clock::now(), attempts};
  return true;
}

std::map<std::uint64_t, arl::dds::RolloutResult> Dispatcher::run(
    const std::vector<Episode>& episodes) {
  std::map<std::uint64_t, const Episode*> by_id;
  std::vector<std::uint64_t> queue;  // waiting for a worker, in the order given
  for (const Episode& e : episodes) {
    by_id[e.id] = &e;
    queue.push_back(e.id);
  }
  std::map<std::uint64_t, int> attempts;
  std::map<std::uint64_t, arl::dds::RolloutResult> done;
  dds::DataWaiter waiter;
  waiter.attach(results_.raw());
  waiter.attach(workers_in_.raw());

  auto requeue = [&](std::uint64_t id) {
    if (done.count(id) || !by_id.count(id)) return;
    auto a = assigned_.find(id);
    if (a != assigned_.end()) {
      auto w = workers_.find(a->second.worker);
      if (w != workers_.end()) w->second.outstanding.erase(id);
      assigned_.erase(a);
    }
    // Re-assigned work goes first: it is the oldest.
    if (std::find(queue.begin(), queue.end(), id) == queue.end()) queue.insert(queue.begin(), id);
    ++reassignments_;
  };

  while (done.size() < episodes.size()) {
    if (shutdownRequested()) throw std::runtime_error("shut down during dispatch");
    pollWorkers();
    std::vector<std::uint64_t> orphans;
    expireWorkers(&orphans);
    for (std::uint64_t id : orphans) {
      assigned_.erase(id);
      requeue(id);
    }
    const auto now = Clock::now();
    for (const auto& [id, a] : std::map<std::uint64_t, Assignment>(assigned_)) {
      if (by_id.count(id) && now - a.sent > options_.rollout_timeout) {
        std::cerr << "[arl-policy] episode " << id << " timed out on " << a.worker << "\n";
        requeue(id);
      }
    }
    for (auto it = queue.begin(); it != queue.end();) {
      if (assign(*by_id.at(*it), attempts[*it])) {
        it = queue.erase(it);
      } else {
        break;  // every live worker is full
      }
    }
    waiter.wait(50ms);
    for (const auto& r : results_.take()) {
      if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
      const std::uint64_t id = r.data.episode_id();
      auto sender = workers_.find(r.data.worker_id());
      if (sender != workers_.end()) sender->second.outstanding.erase(id);
      if (done.count(id) || !by_id.count(id)) continue;  // a late duplicate: first one won
      auto a = assigned_.find(id);
      if (a != assigned_.end()) {
        auto w = workers_.find(a->second.worker);
        if (w != workers_.end()) w->second.outstanding.erase(id);
        assigned_.erase(a);
      }
      if (!r.data.error().empty()) {
        if (++attempts[id] >= options_.max_attempts) {
          throw std::runtime_error("episode " + std::to_string(id) + " failed " +
                                   std::to_string(attempts[id]) + " times: " + r.data.error());
        }
        std::cerr << "[arl-policy] " << r.data.error() << "; retrying\n";
        queue.insert(queue.begin(), id);
        continue;
      }
      queue.erase(std::remove(queue.begin(), queue.end(), id), queue.end());
      done.emplace(id, r.data);
    }
  }
  return done;
}

}  // namespace arl
