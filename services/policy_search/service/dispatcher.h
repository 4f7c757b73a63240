// Dispatch of rollouts to workers (DESIGN §2): each RolloutRequest goes to one live worker,
// least loaded first, at most `in_flight` at a time per worker. A worker that falls silent for
// longer than its lease, or that does not answer a request in time, has its outstanding
// episodes re-assigned; the first result per episode wins and later ones are dropped.
//
// Acceptance (issue 11, checks that hold with or without DDS Security): a worker id belongs to
// the DDS participant (GUID prefix) whose WorkerStatus writer announced it first, while that
// worker is alive; a WorkerStatus for the id from another participant is rejected. A
// RolloutResult is accepted only when its worker id is known, its writer belongs to that
// worker's participant, the episode was assigned to that worker, and it is the episode's first
// result. Results of simulated workers are audited: the dispatcher re-executes the episode
// locally (the policy service has the task, and a rollout is deterministic given omega and the
// seed) for each worker's first `probation` results and a random `audit_fraction` of later ones;
// a mismatch rejects the result, re-runs the episode and quarantines the worker. A worker whose
// requests keep timing out before it ever returned a result is quarantined too. Every
// rejection is counted by reason.
//
// Demonstrations (an expert asked to watch an episode again) are re-executions with the
// episode's own omega and seed, sent with RolloutRequest.demonstration = true to the worker that
// ran the episode while it is alive (on a hardware bridge: the same robot), else to any. They
// are kept apart from learning: never pending, never collected, never audited; queued behind
// learning work, and their results come back through takeDemonstrations().
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "services/common/dds/deferred_unregister.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/sender.h"
#include "services/common/dds/topics.h"
#include "services/policy_search/policy_search.h"

namespace arl {

struct DispatchOptions {
  std::chrono::milliseconds worker_lease{2500};      // silence after which a worker is lost
  std::chrono::milliseconds rollout_timeout{60000};  // a request unanswered this long is moved
  int in_flight = 2;                                 // requests queued per worker
  // A worker gets work once its own filtered request reader and result writer have matched ours
  // (a request or result written before would be lost), or, as a last resort, once it has been
  // announced this long without our seeing the matches.
  std::chrono::milliseconds join_grace{10000};
  int max_attempts = 3;  // a rollout failing this often fails the run
  // >0: a result whose outcome has another size, or a non-finite value, is bad: the episode
  // runs again, and a worker with `quarantine_after` bad results gets no more work.
  int outcome_dim = 0;
  int quarantine_after = 2;
  // Re-executes an episode here and returns its outcome (empty function: no audit). Only
  // results of WORKER_SIM workers are audited: a robot's rollout cannot be re-run in ODE.
  std::function<std::vector<double>(const Episode&)> reexecute;
  int probation = 2;              // a worker's first results, every one audited
  double audit_fraction = 0.1;    // later results audited at random (unpredictable to the worker)
  double audit_tolerance = 1e-9;  // relative, per outcome value
};

// Why results and worker announcements were rejected (ExperimentStatus.rejection_*).
namespace rejection {
inline constexpr const char* kUnknownWorker = "result_unknown_worker";  // no such worker id
// the result's writer is not in the participant that announced the worker id
inline constexpr const char* kWrongParticipant = "result_wrong_participant";
inline constexpr const char* kNotAssigned = "result_not_assigned";  // not that worker's episode
inline constexpr const char* kDuplicate = "result_duplicate";       // the episode has its result
inline constexpr const char* kBadOutcome = "result_bad_outcome";    // wrong size, non-finite
inline constexpr const char* kAuditMismatch = "result_audit_mismatch";  // re-execution disagrees
inline constexpr const char* kTimeout = "result_timeout";               // none in time
// a WorkerStatus for a worker id another live participant holds
inline constexpr const char* kWorkerIdTaken = "status_worker_id_taken";
// a WorkerStatus with an empty or oversized worker id, or an unbounded task list
inline constexpr const char* kBadAnnouncement = "status_invalid";
}  // namespace rejection

class Dispatcher {
 public:
  Dispatcher(dds::Participant& participant, std::string experiment_id, std::string task_config,
             DispatchOptions options);
  // Unregisters the requests answered since the last pump, so that the workers forget the
  // last iteration's too (waits for the workers' acknowledgements, at most 1 s each way).
  ~Dispatcher();
  Dispatcher(const Dispatcher&) = delete;
  Dispatcher& operator=(const Dispatcher&) = delete;

  // Queues episodes; they are sent in the order given, after anything queued before.
  void submit(const std::vector<Episode>& episodes);
  // Blocks until every episode in `ids` (all submitted) has a result and returns those results,
  // while dispatching everything queued. Results of other episodes are kept for a later call,
  // so work the caller need not wait for (an evaluation rollout) runs on a free worker
  // meanwhile. Throws on shutdown or a rollout that keeps failing.
  std::map<std::uint64_t, arl::dds::RolloutResult> collect(const std::vector<std::uint64_t>& ids);
  // Whether a submitted episode has its result (collect returns it at once), after one
  // round of dispatch without waiting.
  bool finished(std::uint64_t id);
  // submit, then collect them all.
  std::map<std::uint64_t, arl::dds::RolloutResult> run(const std::vector<Episode>& episodes);
  // Waits until at least `count` workers are alive.
  bool waitForWorkers(int count, std::chrono::milliseconds timeout);
  std::vector<std::string> liveWorkers() const;
  std::vector<std::string> quarantinedWorkers() const {
    return std::vector<std::string>(quarantined_.begin(), quarantined_.end());
  }
  int reassignments() const { return reassignments_; }
  // Rejected results and announcements so far, by reason (the rejection:: names).
  const std::map<std::string, std::uint64_t>& rejections() const { return rejections_; }
  int audits() const { return audits_; }

  // One round of dispatch without waiting (results in, lost work moved, queued work sent): lets
  // the caller keep workers and demonstrations going while it waits for something else.
  void poll() { pump(); }
  // Wakes `waiter` on what poll() reads (results, worker announcements), so that a caller that
  // waits for something else still serves them at once rather than on its next time-out.
  void attachTo(dds::DataWaiter& waiter) {
    waiter.attach(results_.raw());
    waiter.attach(workers_in_.raw());
  }
  // Called on every round of collect()'s wait (the policy service answers demonstration
  // requests there); it must not call collect().
  void setIdle(std::function<void()> idle) { idle_ = std::move(idle); }

  // A finished demonstration: the worker's result (its error set if it failed), or why none came.
  struct DemonstrationResult {
    std::uint64_t episode_id = 0;
    std::string worker_id;
    arl::dds::RolloutResult result;
    std::string error;  // non-empty: no usable result
  };
  // Queues a re-execution of `episode` for display, preferably on `preferred` (the worker that
  // ran it). A demonstration of an episode already queued or running is not queued twice: its
  // one result answers both. Returns the worker it runs on, or "" while queued.
  std::string demonstrate(const Episode& episode, const std::string& preferred);
  // Demonstrations finished since the last call.
  std::vector<DemonstrationResult> takeDemonstrations();
  // Demonstrations queued or running.
  int demonstrationsInFlight() const { return static_cast<int>(demos_.size()); }

 private:
  using Clock = std::chrono::steady_clock;
  struct Worker {
    Clock::time_point first_seen;
    Clock::time_point last_seen;
    std::string experiment_id;
    std::set<std::uint64_t> outstanding;
    dds::ParticipantId participant{};  // whose WorkerStatus writer announced it
    arl::dds::WorkerKind kind = arl::dds::WORKER_SIM;
    int results = 0;         // accepted so far (the first `probation` are all audited)
    int timeouts = 0;        // requests it let time out
    int demonstrations = 0;  // demonstration requests it is running
    int load() const { return static_cast<int>(outstanding.size()) + demonstrations; }
  };
  struct Demo {
    Episode episode;
    std::string preferred;
    std::string worker;  // empty: queued
    Clock::time_point queued, sent;
  };
  struct Assignment {
    std::string worker;
    Clock::time_point sent;
    int attempts = 0;
  };

  void pollWorkers();
  void expireWorkers(std::vector<std::uint64_t>* orphans);
  bool assign(const Episode& episode, int attempts);
  // One round of dispatch: results in, lost or late work re-queued, queued work sent.
  void pump();
  void takeResults();
  // Why a result's sender may not answer for the episode (empty: it may); counts the reason.
  std::string unauthorised(const dds::Received<arl::dds::RolloutResult>& r);
  // Whether the audit re-executed the episode and found another outcome.
  bool failsAudit(const arl::dds::RolloutResult& r);
  void reject(const std::string& reason, const std::string& what);
  // A bad result or a time-out against `worker`; quarantines it after quarantine_after.
  void blame(const std::string& worker, bool at_once = false);
  void requeue(std::uint64_t id);
  // The episode's request is answered (its result, and any demonstration of it): unregistered,
  // so that the workers, which outlive experiments, forget its instance, once every worker has
  // acknowledged every request (dds::DeferredUnregister).
  void release(std::uint64_t id);
  void sendQueued();
  // A worker that may take a request now (free slot, and it can hear us and be heard).
  bool eligible(const std::string& id, const Worker& w, Clock::time_point now);
  // Whether worker `w`'s own request reader has matched our request writer and its result
  // writer our result reader. Counting matches is not enough: the request topic is shared by
  // every experiment on the domain, so another experiment's worker matching first would pass
  // for this one (integration.web_claims lost both its first requests that way).
  bool connected(const Worker& w);
  void sendDemonstrations();
  void expireDemonstrations();
  void takeDemonstration(const dds::Received<arl::dds::RolloutResult>& r);
  void finishDemonstration(std::uint64_t id, arl::dds::RolloutResult result, std::string error);

  std::string experiment_id_;
  std::string task_config_;
  DispatchOptions options_;
  dds::Reader<arl::dds::WorkerStatus> workers_in_;
  // Before requests_ and results_: each endpoint reports its matches to them from birth.
  dds::MatchedReaders request_readers_;
  dds::MatchedWriters result_writers_;
  dds::Writer<arl::dds::RolloutRequest> requests_;
  dds::DeferredUnregister<arl::dds::RolloutRequest> answered_;  // requests to unregister
  dds::Reader<arl::dds::RolloutResult> results_;
  std::map<std::string, Worker> workers_;
  std::map<std::uint64_t, Assignment> assigned_;
  std::map<std::uint64_t, Episode> pending_;  // submitted, without a result yet
  std::vector<std::uint64_t> queue_;          // pending and waiting for a worker, in order
  std::map<std::uint64_t, int> attempts_;     // failed executions per pending episode
  std::map<std::uint64_t, arl::dds::RolloutResult> done_;  // results not yet collected
  int reassignments_ = 0;
  std::map<std::string, int> bad_results_;  // by worker
  std::set<std::string> quarantined_;
  std::map<std::uint64_t, std::set<std::string>> assignees_;  // pending episode: sent to whom
  std::map<std::string, std::uint64_t> rejections_;
  std::map<std::string, int> logged_;  // rejections logged per reason (the log is bounded)
  int audits_ = 0;
  std::uint64_t audit_salt_;  // random per process: a worker cannot tell which results are audited
  std::function<void()> idle_;
  std::map<std::uint64_t, Demo> demos_;    // by episode id
  std::vector<std::uint64_t> demo_queue_;  // not yet sent, in order of request
  std::vector<DemonstrationResult> demos_done_;
};

}  // namespace arl
