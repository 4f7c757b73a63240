#include "services/policy_search/service/dispatcher.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <thread>

#include "services/common/convert.h"
#include "services/common/message_checks.h"
#include "services/common/shutdown.h"

namespace arl {

using namespace std::chrono_literals;

namespace {

// 64-bit mix (splitmix64's finaliser): which results are audited, from the episode id and salt.
std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

Dispatcher::Dispatcher(dds::Participant& participant, std::string experiment_id,
                       std::string task_config, DispatchOptions options)
    : experiment_id_(std::move(experiment_id)),
      task_config_(std::move(task_config)),
      options_(options),
      workers_in_(participant, topics::kWorkerStatus, dds::TopicClass::kWorker),
      requests_(participant, topics::kRolloutRequest, dds::TopicClass::kWork, &request_readers_),
      results_(participant, topics::kRolloutResult, dds::TopicClass::kWork, &result_writers_),
      audit_salt_((std::uint64_t{std::random_device{}()} << 32) ^ std::random_device{}()) {
  result_writers_.bind(results_.raw());
}

void Dispatcher::reject(const std::string& reason, const std::string& what) {
  ++rejections_[reason];
  // A flood must not flood the log: the first few of each reason, then every thousandth.
  const int n = ++logged_[reason];
  if (n <= 5 || n % 1000 == 0) {
    std::cerr << "[arl-policy] rejected (" << reason << ", " << rejections_[reason]
              << " so far): " << what << "\n";
  }
}

void Dispatcher::blame(const std::string& worker, bool at_once) {
  const int n = ++bad_results_[worker];
  if ((at_once || n >= options_.quarantine_after) && quarantined_.insert(worker).second) {
    std::cerr << "[arl-policy] worker " << worker << " quarantined after " << n
              << " bad results: it gets no more work\n";
  }
}

void Dispatcher::pollWorkers() {
  for (const auto& s : workers_in_.take()) {
    const std::string& id = s.data.worker_id();
    const dds::ParticipantId from = dds::participantOf(s.info);
    if (!s.valid()) {
      // The instance lost its writer: the worker left, or its liveliness lease ran out. Only
      // the worker's own participant can say so (another's dispose is no news of it).
      if (s.info.instance_state != eprosima::fastdds::dds::ALIVE_INSTANCE_STATE) {
        auto it = workers_.find(id);
        if (it != workers_.end() &&
            (it->second.participant == from ||
             s.info.publication_handle == eprosima::fastrtps::rtps::c_InstanceHandle_Unknown)) {
          it->second.last_seen = Clock::time_point{};
        }
      }
      continue;
    }
    if (!s.data.experiment_id().empty() && s.data.experiment_id() != experiment_id_) continue;
    if (const std::string bad = workerStatusProblem(s.data); !bad.empty()) {
      reject(rejection::kBadAnnouncement, "a WorkerStatus refused: " + bad);
      continue;
    }
    auto known = workers_.find(id);
    if (known != workers_.end() && known->second.participant != from) {
      // The id is held by a live worker of another participant: an impostor, or a second
      // worker started with the same --worker-id. The first keeps it until it is lost.
      reject(rejection::kWorkerIdTaken, "a WorkerStatus for worker " + id +
                                            " from another participant than the one holding it");
      continue;
    }
    Worker& w = workers_[id];
    if (known == workers_.end()) {
      w.first_seen = Clock::now();
      w.participant = from;
    }
    w.last_seen = Clock::now();
    w.experiment_id = s.data.experiment_id();
    w.kind = s.data.kind();
  }
}

void Dispatcher::expireWorkers(std::vector<std::uint64_t>* orphans) {
  const auto now = Clock::now();
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (now - it->second.last_seen > options_.worker_lease) {
      std::cerr << "[arl-policy] worker " << it->first << " lost; re-assigning "
                << it->second.outstanding.size() << " rollout(s)\n";
      orphans->insert(orphans->end(), it->second.outstanding.begin(), it->second.outstanding.end());
      // A lost worker forfeits its episodes: when it is back (a partition healed), its late
      // results for them are refused as not assigned. (A worker only slow keeps its claim: its
      // timed-out episode goes to another as well, and the first correct result is kept.)
      for (std::uint64_t id : it->second.outstanding) {
        if (auto a = assignees_.find(id); a != assignees_.end()) a->second.erase(it->first);
      }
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
    // Requests written before a worker's filtered reader matches would be lost; a worker of
    // another experiment matching our writer is no sign that ours has.
    const auto ready = std::count_if(workers_.begin(), workers_.end(),
                                     [&](auto& kv) { return connected(kv.second); });
    if (ready >= count) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

bool Dispatcher::connected(const Worker& w) {
  return request_readers_.participantMatched(w.participant) &&
         result_writers_.participantMatched(w.participant);
}

bool Dispatcher::eligible(const std::string& id, const Worker& w, Clock::time_point now) {
  if (quarantined_.count(id)) return false;
  if (w.load() >= options_.in_flight) return false;
  // join_grace is the last resort for a worker whose endpoints we never see matched (none known).
  return connected(w) || now - w.first_seen >= options_.join_grace;
}

bool Dispatcher::assign(const Episode& e, int attempts) {
  // Least loaded first; ties go to the name, so dispatch is reproducible given the workers.
  Worker* best = nullptr;
  std::string best_id;
  const auto now = Clock::now();
  for (auto& [id, w] : workers_) {
    if (!eligible(id, w, now)) continue;
    if (!best || w.load() < best->load()) {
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
  assignees_[e.id].insert(best_id);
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

std::string Dispatcher::unauthorised(const dds::Received<arl::dds::RolloutResult>& r) {
  const std::string& worker = r.data.worker_id();
  const std::uint64_t id = r.data.episode_id();
  const std::string what = "a result for episode " + std::to_string(id) + " as worker " + worker;
  auto w = workers_.find(worker);
  if (w == workers_.end()) {
    reject(rejection::kUnknownWorker, what + ", which is not a live worker");
    return rejection::kUnknownWorker;
  }
  if (w->second.participant != dds::participantOf(r.info)) {
    reject(rejection::kWrongParticipant,
           what + " from another participant than the one that announced the worker");
    return rejection::kWrongParticipant;
  }
  if (!pending_.count(id)) {
    // Usually a slow worker answering after its episode was moved and answered elsewhere.
    reject(rejection::kDuplicate, what + ": the episode has its result");
    return rejection::kDuplicate;
  }
  const auto a = assignees_.find(id);
  if (a == assignees_.end() || !a->second.count(worker)) {
    reject(rejection::kNotAssigned, what + ", which was not sent the episode");
    return rejection::kNotAssigned;
  }
  return "";
}

bool Dispatcher::failsAudit(const arl::dds::RolloutResult& r) {
  if (!options_.reexecute || !r.error().empty()) return false;
  const Worker& w = workers_.at(r.worker_id());
  if (w.kind != arl::dds::WORKER_SIM) return false;
  const bool probation = w.results < options_.probation;
  const double draw = static_cast<double>(mix(r.episode_id() ^ audit_salt_) >> 11) * 0x1.0p-53;
  if (!probation && draw >= options_.audit_fraction) return false;
  ++audits_;
  const std::vector<double> truth = options_.reexecute(pending_.at(r.episode_id()));
  bool same = truth.size() == r.outcome().size();
  for (std::size_t i = 0; same && i < truth.size(); ++i) {
    const double tol = options_.audit_tolerance * std::max(1.0, std::abs(truth[i]));
    same = std::abs(truth[i] - r.outcome()[i]) <= tol;
  }
  return !same;
}

void Dispatcher::takeResults() {
  for (auto& r : results_.take()) {
    if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
    if (r.data.demonstration()) {  // never a learning sample, whatever it says
      takeDemonstration(r);
      continue;
    }
    const std::uint64_t id = r.data.episode_id();
    if (!unauthorised(r).empty()) continue;  // counted; the episode waits for its worker
    workers_.at(r.data.worker_id()).outstanding.erase(id);
    auto a = assigned_.find(id);
    if (a != assigned_.end()) {
      auto w = workers_.find(a->second.worker);
      if (w != workers_.end()) w->second.outstanding.erase(id);
      assigned_.erase(a);
    }
    if (const std::string bad = rolloutResultProblem(r.data, options_.outcome_dim); !bad.empty()) {
      // The worker's fault, not the episode's: it runs again, and the worker may be quarantined.
      reject(rejection::kBadOutcome, bad + "; episode " + std::to_string(id) + " runs again");
      blame(r.data.worker_id());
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
    // Well-formed and not an error: the audit may re-execute it.
    if (failsAudit(r.data)) {
      const std::string& worker = r.data.worker_id();
      reject(rejection::kAuditMismatch, "worker " + worker + "'s outcome of episode " +
                                            std::to_string(id) +
                                            " differs from its re-execution here");
      blame(worker, true);
      if (std::find(queue_.begin(), queue_.end(), id) == queue_.end()) {
        queue_.insert(queue_.begin(), id);
      }
      continue;
    }
    queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
    pending_.erase(id);
    attempts_.erase(id);
    assignees_.erase(id);
    ++workers_.at(r.data.worker_id()).results;
    done_.emplace(id, std::move(r.data));
    if (!demos_.count(id)) release(id);
  }
}

Dispatcher::~Dispatcher() {
  if (!answered_.empty()) {
    const eprosima::fastrtps::Duration_t second(1, 0);
    requests_.raw()->wait_for_acknowledgments(second);
    answered_.release(requests_, true);
    requests_.raw()->wait_for_acknowledgments(second);  // the unregistrations reach the workers
  }
  // The endpoints live on with the participant: they must not call this object's listeners.
  requests_.raw()->set_listener(nullptr);
  results_.raw()->set_listener(nullptr);
}

void Dispatcher::release(std::uint64_t id) {
  arl::dds::RolloutRequest key;
  key.experiment_id(experiment_id_);
  key.episode_id(id);
  answered_.add(std::move(key));
}

void Dispatcher::sendQueued() {
  for (auto it = queue_.begin(); it != queue_.end();) {
    if (!assign(pending_.at(*it), attempts_[*it])) break;  // every live worker is full
    it = queue_.erase(it);
  }
  // Learning first: a demonstration takes a slot only once the learning work has one.
  sendDemonstrations();
}

std::string Dispatcher::demonstrate(const Episode& episode, const std::string& preferred) {
  const auto it = demos_.find(episode.id);
  if (it != demos_.end()) return it->second.worker;  // one re-execution answers both
  Demo& d = demos_[episode.id];
  d.episode = episode;
  d.preferred = preferred;
  d.queued = Clock::now();
  demo_queue_.push_back(episode.id);
  sendDemonstrations();
  return d.worker;
}

void Dispatcher::sendDemonstrations() {
  const auto now = Clock::now();
  for (auto it = demo_queue_.begin(); it != demo_queue_.end();) {
    Demo& d = demos_.at(*it);
    // The worker that ran the episode, while it is alive and not quarantined (on a robot bridge:
    // the same robot repeats the motion); if it is busy, the demonstration waits for it.
    std::string chosen;
    const auto p = workers_.find(d.preferred);
    if (p != workers_.end() && !quarantined_.count(d.preferred)) {
      if (eligible(p->first, p->second, now)) chosen = p->first;
    } else {
      const Worker* best = nullptr;
      for (const auto& [id, w] : workers_) {
        if (!eligible(id, w, now)) continue;
        if (!best || w.load() < best->load()) {
          best = &w;
          chosen = id;
        }
      }
    }
    if (chosen.empty()) {
      ++it;
      continue;
    }
    arl::dds::RolloutRequest r;
    r.experiment_id(experiment_id_);
    r.episode_id(d.episode.id);
    r.worker_id(chosen);
    r.task_config(task_config_);
    r.iteration(static_cast<uint32_t>(d.episode.iteration));
    r.seed(d.episode.seed);
    r.omega(toWire(d.episode.omega));
    r.context_features(toWire(d.episode.context));
    r.demonstration(true);
    if (!requests_.write(r)) {
      ++it;
      continue;
    }
    ++workers_.at(chosen).demonstrations;
    d.worker = chosen;
    d.sent = now;
    it = demo_queue_.erase(it);
  }
}

void Dispatcher::finishDemonstration(std::uint64_t id, arl::dds::RolloutResult result,
                                     std::string error) {
  const auto it = demos_.find(id);
  if (it == demos_.end()) return;
  if (!it->second.worker.empty()) {
    const auto w = workers_.find(it->second.worker);
    if (w != workers_.end() && w->second.demonstrations > 0) --w->second.demonstrations;
  }
  DemonstrationResult done;
  done.episode_id = id;
  done.worker_id = it->second.worker;
  done.result = std::move(result);
  done.error = std::move(error);
  demos_done_.push_back(std::move(done));
  demo_queue_.erase(std::remove(demo_queue_.begin(), demo_queue_.end(), id), demo_queue_.end());
  demos_.erase(it);
  if (!pending_.count(id)) release(id);
}

void Dispatcher::takeDemonstration(const dds::Received<arl::dds::RolloutResult>& r) {
  const std::string& worker = r.data.worker_id();
  const std::uint64_t id = r.data.episode_id();
  const std::string what =
      "a demonstration of episode " + std::to_string(id) + " as worker " + worker;
  const auto w = workers_.find(worker);
  if (w == workers_.end()) {
    return reject(rejection::kUnknownWorker, what + ", which is not a live worker");
  }
  if (w->second.participant != dds::participantOf(r.info)) {
    return reject(rejection::kWrongParticipant,
                  what + " from another participant than the one that announced the worker");
  }
  const auto d = demos_.find(id);
  if (d == demos_.end() || d->second.worker != worker) {
    return reject(rejection::kNotAssigned, what + ", which was not asked for it");
  }
  std::string error = r.data.error();
  if (error.empty()) error = rolloutResultProblem(r.data, options_.outcome_dim);
  finishDemonstration(id, r.data, error);
}

void Dispatcher::expireDemonstrations() {
  const auto now = Clock::now();
  std::vector<std::pair<std::uint64_t, std::string>> failed;
  for (auto& [id, d] : demos_) {
    if (!d.worker.empty() && !workers_.count(d.worker)) {
      // Its worker is lost: queued again, for any worker (the one that ran it is gone too, or
      // was not the one asked).
      d.worker.clear();
      d.preferred.clear();
      d.queued = now;
      demo_queue_.push_back(id);
    } else if (!d.worker.empty() && now - d.sent > options_.rollout_timeout) {
      failed.emplace_back(id, "worker " + d.worker + " did not return the demonstration within " +
                                  std::to_string(options_.rollout_timeout.count() / 1000) + " s");
    } else if (d.worker.empty() && now - d.queued > options_.rollout_timeout) {
      failed.emplace_back(id, "no worker was free for the demonstration within " +
                                  std::to_string(options_.rollout_timeout.count() / 1000) + " s");
    }
  }
  for (auto& [id, why] : failed) finishDemonstration(id, {}, why);
}

std::vector<Dispatcher::DemonstrationResult> Dispatcher::takeDemonstrations() {
  std::vector<DemonstrationResult> out;
  out.swap(demos_done_);
  return out;
}

void Dispatcher::pump() {
  if (shutdownRequested()) throw std::runtime_error("shut down during dispatch");
  pollWorkers();
  // Results first: a result that arrived during a long wait elsewhere (a human rating) is not
  // a time-out.
  takeResults();
  answered_.release(requests_);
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
    const std::string worker = assigned_.at(id).worker;
    reject(rejection::kTimeout, "episode " + std::to_string(id) + " timed out on " + worker);
    // A worker that takes work and has never answered (a phantom) must not keep getting it; a
    // worker that has delivered is only slow, and keeps its place.
    auto w = workers_.find(worker);
    if (w != workers_.end() && w->second.results == 0 &&
        ++w->second.timeouts >= options_.quarantine_after && quarantined_.insert(worker).second) {
      std::cerr << "[arl-policy] worker " << worker << " quarantined: " << w->second.timeouts
                << " requests timed out and it never returned a result\n";
    }
    requeue(id);
  }
  expireDemonstrations();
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
    if (idle_) idle_();
    waiter.wait(dds::kIdleWait);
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
