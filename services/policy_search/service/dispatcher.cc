#include "services/policy_search/service/dispatcher.h"

#include <algorithm>
#include <cmath>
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
  // With as many matched request readers and result writers as known workers, every worker
  // can already hear us and be heard (a result written before its writer matches is lost).
  const int known = static_cast<int>(workers_.size());
  const bool all_matched = requests_.matched() >= known && results_.matched() >= known;
  for (auto& [id, w] : workers_) {
    if (quarantined_.count(id)) continue;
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

void Dispatcher::submit(const std::vector<Episode>& episodes) {
  for (const Episode& e : episodes) {
    if (pending_.count(e.id) || done_.count(e.id)) {
      throw std::logic_error("episode " + std::to_string(e.id) + " submitted twice");
    }
    pending_.emplace(e.id, e);
    queue_.push_back(e.id);
  }
}

void Dispatcher::requeue(std::uint64_t id) {
  if (!pending_.count(id)) return;
  auto a = assigned_.find(id);
  if (a != assigned_.end()) {
    auto w = workers_.find(a->second.worker);
    if (w != workers_.end()) w->second.outstanding.erase(id);
    assigned_.erase(a);
  }
  // Re-assigned work goes first: it is the oldest.
  if (std::find(queue_.begin(), queue_.end(), id) == queue_.end()) {
    queue_.insert(queue_.begin(), id);
  }
  ++reassignments_;
}

std::string Dispatcher::badOutcome(const arl::dds::RolloutResult& r) const {
  if (options_.outcome_dim <= 0 || !r.error().empty()) return "";
  const std::string who =
      "worker " + r.worker_id() + " returned for episode " + std::to_string(r.episode_id()) + " ";
  if (static_cast<int>(r.outcome().size()) != options_.outcome_dim) {
    return who + std::to_string(r.outcome().size()) + " outcome values (the task has " +
           std::to_string(options_.outcome_dim) + ")";
  }
  for (const double v : r.outcome()) {
    if (!std::isfinite(v)) return who + "a non-finite outcome";
  }
  return "";
}

void Dispatcher::takeResults() {
  for (auto& r : results_.take()) {
    if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
    const std::uint64_t id = r.data.episode_id();
    auto sender = workers_.find(r.data.worker_id());
    if (sender != workers_.end()) sender->second.outstanding.erase(id);
    if (!pending_.count(id)) continue;  // a late duplicate: the first result won
    auto a = assigned_.find(id);
    if (a != assigned_.end()) {
      auto w = workers_.find(a->second.worker);
      if (w != workers_.end()) w->second.outstanding.erase(id);
      assigned_.erase(a);
    }
    if (const std::string bad = badOutcome(r.data); !bad.empty()) {
      // The worker's fault, not the episode's: it runs again, and the worker may be quarantined.
      const std::string& worker = r.data.worker_id();
      const int n = ++bad_results_[worker];
      std::cerr << "[arl-policy] " << bad << "; episode " << id << " runs again\n";
      if (n >= options_.quarantine_after && quarantined_.insert(worker).second) {
        std::cerr << "[arl-policy] worker " << worker << " quarantined after " << n
                  << " bad results: it gets no more work\n";
      }
      if (std::find(queue_.begin(), queue_.end(), id) == queue_.end()) {
        queue_.insert(queue_.begin(), id);
      }
      continue;
    }
    if (!r.data.error().empty()) {
      if (++attempts_[id] >= options_.max_attempts) {
        throw std::runtime_error("episode " + std::to_string(id) + " failed " +
                                 std::to_string(attempts_[id]) + " times: " + r.data.error());
      }
      std::cerr << "[arl-policy] " << r.data.error() << "; retrying\n";
      if (std::find(queue_.begin(), queue_.end(), id) == queue_.end()) {
        queue_.insert(queue_.begin(), id);
      }
      continue;
    }
    queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
    pending_.erase(id);
    attempts_.erase(id);
    done_.emplace(id, std::move(r.data));
  }
}

void Dispatcher::sendQueued() {
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (!assign(pending_.at(*it), attempts_[*it])) break;  // every live worker is full
    it = queue_.erase(it);
  }
}

void Dispatcher::pump() {
  if (shutdownRequested()) throw std::runtime_error("shut down during dispatch");
  pollWorkers();
  // Results first: a result that arrived during a long wait elsewhere (a human rating) is not
  // a time-out.
  takeResults();
  std::vector<std::uint64_t> orphans;
  expireWorkers(&orphans);
  for (std::uint64_t id : orphans) {
    assigned_.erase(id);
    requeue(id);
  }
  const auto now = Clock::now();
  std::vector<std::uint64_t> late;
  for (const auto& [id, a] : assigned_) {
    if (pending_.count(id) && now - a.sent > options_.rollout_timeout) late.push_back(id);
  }
  for (std::uint64_t id : late) {
    std::cerr << "[arl-policy] episode " << id << " timed out on " << assigned_.at(id).worker
              << "\n";
    requeue(id);
  }
  sendQueued();
}

std::map<std::uint64_t, arl::dds::RolloutResult> Dispatcher::collect(
    const std::vector<std::uint64_t>& ids) {
  for (std::uint64_t id : ids) {
    if (!pending_.count(id) && !done_.count(id)) {
      throw std::logic_error("episode " + std::to_string(id) + " was never submitted");
    }
  }
  auto all_done = [&] {
    return std::all_of(ids.begin(), ids.end(), [&](std::uint64_t id) { return done_.count(id); });
  };
  dds::DataWaiter waiter;
  waiter.attach(results_.raw());
  waiter.attach(workers_in_.raw());
  pump();
  while (!all_done()) {
    waiter.wait(20ms);
    pump();
  }
  std::map<std::uint64_t, arl::dds::RolloutResult> out;
  for (std::uint64_t id : ids) {
    auto it = done_.find(id);
    out.emplace(id, std::move(it->second));
    done_.erase(it);
  }
  return out;
}

bool Dispatcher::finished(std::uint64_t id) {
  pump();
  return done_.count(id) > 0;
}

std::map<std::uint64_t, arl::dds::RolloutResult> Dispatcher::run(
    const std::vector<Episode>& episodes) {
  submit(episodes);
  std::vector<std::uint64_t> ids;
  for (const Episode& e : episodes) ids.push_back(e.id);
  return collect(ids);
}

}  // namespace arl
