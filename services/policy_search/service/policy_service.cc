#include "services/policy_search/service/policy_service.h"

#include <unistd.h>

#include <cstdio>
#include <deque>
#include <iostream>
#include <stdexcept>

#include "services/common/convert.h"
#include "services/common/dds/topics.h"
#include "services/common/message_checks.h"
#include "services/common/repeated_line.h"
#include "services/common/shutdown.h"
#include "services/experiment/iteration_diagnostics.h"
#include "services/wiring/config.h"
#include "sim/task_registry.h"

namespace arl {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// The in-process runner's diagnostics of an iteration, from what the reward service reported:
// the iteration's own samples are the window's last, as there.
IterationDiagnostics diagnoseReply(const Task& task, const std::vector<Episode>& episodes,
                                   const std::map<std::uint64_t, arl::dds::RolloutResult>& results,
                                   const arl::dds::RewardReply& reply) {
  const Eigen::Index n = static_cast<Eigen::Index>(episodes.size());
  Eigen::MatrixXd own(task.outcomeDim(), n);
  Eigen::VectorXd truth(task.hasGroundTruth() ? n : 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const arl::dds::RolloutResult& r = results.at(episodes[static_cast<std::size_t>(i)].id);
    own.col(i) = fromWire(r.outcome());
    if (truth.size() > 0) truth[i] = r.ground_truth();
  }
  LoopReport loop;
  loop.iteration = static_cast<int>(reply.iteration());
  loop.asked = static_cast<int>(reply.loop_asked());
  loop.stop = StopReason::kNone;
  if (!reply.loop_stop().empty()) {
    try {
      loop.stop = stopReasonFromKey(reply.loop_stop());
    } catch (const std::invalid_argument&) {
      // A reward service of another version: a diagnostics column is no reason to stop a run.
      loop.stop = StopReason::kUnknown;
    }
  }
  loop.utility = reply.loop_utility();
  loop.sigma_ratio = reply.loop_sigma_ratio();
  Hyperparameters h;
  h.signal_std = reply.signal_std();
  h.length_scales = fromWire(reply.length_scales());
  h.noise_std = reply.noise_std();
  const Eigen::VectorXd mu = fromWire(reply.mean()).tail(n);
  return diagnose(loop, h, reply.outcome_scale() > 0.0 ? reply.outcome_scale() : 1.0, own, mu,
                  truth);
}

// The dispatcher checks every result's outcome against the task's dimension, and audits
// results by re-executing them here (on a task of its own: the dispatcher's calls never
// overlap the run loop's use of its task, but they need not share one).
DispatchOptions checkedOutcomes(DispatchOptions options, const pb::ExperimentConfig& config) {
  std::shared_ptr<const Task> task = makeTask(config.task());
  options.outcome_dim = task->outcomeDim();
  if (!options.reexecute) {
    options.reexecute = [task](const Episode& e) {
      return toWire(task->execute(e.omega, e.context, e.seed).outcome);
    };
  }
  return options;
}

void setRejections(arl::dds::ExperimentStatus& s, const Dispatcher& d,
                   std::uint64_t foreign_replies) {
  s.rejection_reasons().clear();
  s.rejection_counts().clear();
  for (const auto& [reason, n] : d.rejections()) {
    s.rejection_reasons().push_back(reason);
    s.rejection_counts().push_back(n);
  }
  if (foreign_replies > 0) {
    s.rejection_reasons().push_back("reply_other_participant");
    s.rejection_counts().push_back(foreign_replies);
  }
  s.audited_results(static_cast<uint32_t>(d.audits()));
}

}  // namespace

PolicyService::PolicyService(dds::Participant& participant, std::string experiment_id,
                             const pb::ExperimentConfig& config, PolicyServiceOptions options)
    : participant_(participant),
      experiment_id_(std::move(experiment_id)),
      config_(config),
      options_(std::move(options)),
      dispatcher_(participant, experiment_id_, taskConfigText(config.task()),
                  checkedOutcomes(options_.dispatch, config)),
      reward_requests_(participant, topics::kRewardRequest, dds::TopicClass::kWork),
      reward_replies_(participant, topics::kRewardReply, dds::TopicClass::kWork),
      models_(participant, topics::kModelStatus, dds::TopicClass::kState, &model_writers_),
      status_(participant, topics::kExperimentStatus, dds::TopicClass::kState),
      journal_(options_.store, experiment_id_, config),
      demo_requests_(participant, topics::kDemonstrationRequest, dds::TopicClass::kWork),
      demos_out_(participant, topics::kDemonstration, dds::TopicClass::kWork),
      demo_gate_(options_.demonstrations) {
  taskKind(config_.task()).checkOverDds(config_.task());
  model_writers_.bind(models_.raw());
  dispatcher_.setIdle([this] { serveDemonstrations(); });
}

void PolicyService::answerDemonstration(const std::string& expert, std::uint64_t request_id,
                                        std::uint64_t episode,
                                        arl::dds::DemonstrationVerdict verdict,
                                        const std::string& reason, const std::string& worker,
                                        const arl::dds::RolloutResult* result) {
  arl::dds::Demonstration d;
  d.experiment_id(experiment_id_);
  d.expert_id(expert);
  d.request_id(request_id);
  d.episode_id(episode);
  d.verdict(verdict);
  d.reason(reason);
  d.worker_id(worker);
  if (result) {
    d.outcome(result->outcome());
    d.trajectory(result->trajectory());
    d.simulation_seconds(result->simulation_seconds());
  }
  demos_out_.write(d);
}

void PolicyService::serveDemonstrations() {
  for (const auto& r : demo_requests_.take()) {
    if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;  // another's
    const std::string& expert = r.data.expert_id();
    const std::uint64_t request = r.data.request_id();
    const std::uint64_t id = r.data.episode_id();
    if (!demonstrationRequestProblem(r.data).empty()) continue;  // cannot be answered to anyone
    if (!demo_seen_.insert({expert, request}).second) continue;  // a copy: answered already
    demo_seen_order_.emplace_back(expert, request);
    if (demo_seen_order_.size() > 4096) {
      demo_seen_.erase(demo_seen_order_.front());
      demo_seen_order_.pop_front();
    }
    const auto e = episodes_.find(id);
    const auto by = ran_by_.find(id);
    if (e == episodes_.end() || by == ran_by_.end()) {
      answerDemonstration(expert, request, id, arl::dds::DEMONSTRATION_UNKNOWN,
                          "episode " + std::to_string(id) + " is not a finished episode of " +
                              "experiment '" + experiment_id_ + "' (" +
                              std::to_string(ran_by_.size()) + " episodes so far)");
      continue;
    }
    if (const std::string why = demo_gate_.admit(expert, Clock::now()); !why.empty()) {
      answerDemonstration(expert, request, id, arl::dds::DEMONSTRATION_REFUSED, why);
      continue;
    }
    const std::string worker = dispatcher_.demonstrate(e->second, by->second);
    demo_waiting_[id].push_back(DemoWaiter{expert, request});
    answerDemonstration(expert, request, id, arl::dds::DEMONSTRATION_QUEUED,
                        worker.empty()
                            ? "queued: waiting for a free worker (" + by->second + " ran it)"
                            : "re-executing on " + worker,
                        worker);
  }
  for (const Dispatcher::DemonstrationResult& d : dispatcher_.takeDemonstrations()) {
    const auto w = demo_waiting_.find(d.episode_id);
    if (w == demo_waiting_.end()) continue;
    for (const DemoWaiter& who : w->second) {
      demo_gate_.finished(who.expert);
      if (d.error.empty()) {
        answerDemonstration(who.expert, who.request_id, d.episode_id, arl::dds::DEMONSTRATION_DONE,
                            "re-executed on " + d.worker_id + " with the episode's omega and seed",
                            d.worker_id, &d.result);
      } else {
        answerDemonstration(who.expert, who.request_id, d.episode_id,
                            arl::dds::DEMONSTRATION_FAILED, d.error, d.worker_id);
      }
    }
    demo_waiting_.erase(w);
  }
}

arl::dds::RewardReply PolicyService::requestRewards(const arl::dds::RewardRequest& request) {
  // The replier answers only after its query loop; a human may take long, so a time-out
  // re-sends the same request (the service replies to a repeat from its store).
  dds::DataWaiter waiter;
  waiter.attach(reward_replies_.raw());
  waiter.attach(demo_requests_.raw());
  dispatcher_.attachTo(waiter);
  // Replies not yet taken: from before any ModelStatus of the experiment (a starting reward
  // service writes both; the status may arrive second), or from another participant than the
  // reward service holding the experiment: refused (counted once), but kept while the iteration
  // lasts, since a restarted reward service answers before its dead predecessor's lease ends.
  struct Held {
    dds::Received<arl::dds::RewardReply> reply;
    bool counted = false;
  };
  std::deque<Held> unverified;
  RepeatedLine not_queued;  // a wait of hours must not write a line per time-out
  for (;;) {
    if (shutdownRequested()) throw std::runtime_error("shut down while waiting for rewards");
    // A re-send that cannot be queued within max_blocking_time (the copies sent before are
    // still unacknowledged: seen once in CI while the expert was cut off) is not fatal: those
    // copies carry the same request, and the wait below goes on.
    if (!reward_requests_.write(request)) {
      if (const auto repeats = not_queued.occur(Clock::now())) {
        std::cerr << "[arl-policy] the reward request of iteration " << request.iteration()
                  << " could not be queued again (earlier copies not yet acknowledged); waiting"
                  << *repeats << "\n";
      }
    }
    const auto deadline = Clock::now() + options_.reward_timeout;
    const int matches = rewardReaderMatches();
    while (Clock::now() < deadline && !shutdownRequested()) {
      // What this loop serves wakes it; the time-out only paces the checks below (a waiting
      // experiment may wait for hours: at 20 ms it cost 4 % of a core, docs/RESULTS.md).
      waiter.wait(dds::kIdleWait);
      // The expert may be looking at a query now, and ask to see its episode again: the
      // workers (and demonstrations) keep going while the rewards are awaited.
      dispatcher_.poll();
      serveDemonstrations();
      // A reward service (re)started since the request went out missed it: send it again now
      // rather than after the time-out.
      if (rewardReaderMatches() != matches) break;
      if (const auto m = takeModelStatus()) relayModel(m->queries(), m->asking());
      for (auto& r : reward_replies_.take()) {
        if (!r.valid() || r.data.experiment_id() != experiment_id_ ||
            r.data.iteration() != request.iteration()) {
          continue;
        }
        unverified.push_back(Held{std::move(r), false});
        if (unverified.size() > 1000) unverified.pop_front();  // a flood costs bounded memory
      }
      if (!rewarder_.known()) continue;
      for (Held& h : unverified) {
        const dds::Received<arl::dds::RewardReply>& r = h.reply;
        if (!rewarder_.holds(dds::participantOf(r.info))) {
          if (!h.counted && ++foreign_replies_ <= 5) {
            std::cerr << "[arl-policy] a RewardReply for iteration " << r.data.iteration()
                      << " from another participant than the reward service refused\n";
          }
          h.counted = true;
          continue;
        }
        if (const std::string bad = rewardReplyProblem(r.data, request.episode_ids().size());
            !bad.empty()) {
          throw std::runtime_error(bad);
        }
        return r.data;
      }
    }
  }
}

int PolicyService::rewardReaderMatches() const {
  eprosima::fastdds::dds::PublicationMatchedStatus s;
  reward_requests_.raw()->get_publication_matched_status(s);
  return s.total_count;
}

void PolicyService::publishStatus(int iteration, int rollouts, int queries, double predicted,
                                  bool finished) {
  // The model's last word on asking, published before its reply (reward_service.cc).
  if (const auto m = takeModelStatus()) last_status_.asking(m->asking());
  arl::dds::ExperimentStatus s;
  s.experiment_id(experiment_id_);
  s.task(taskName(config_));
  s.iteration(static_cast<uint32_t>(iteration));
  s.rollouts(static_cast<uint32_t>(rollouts));
  s.total_rollouts(config_.total_rollouts());
  s.queries(static_cast<uint32_t>(queries));
  // What the expert's page shows as "left in the budget" (vanilla RL rates every rollout).
  s.query_budget(config_.acquisition() == pb::VANILLA
                     ? config_.total_rollouts()
                     : static_cast<uint32_t>(config_.query().budget()));
  s.mean_predicted_reward(predicted);
  s.workers(dispatcher_.liveWorkers());
  s.finished(finished);
  s.quarantined_workers(dispatcher_.quarantinedWorkers());
  setRejections(s, dispatcher_, foreign_replies_);
  s.asking(last_status_.asking());
  last_status_ = s;
  status_.write(s);
}

std::optional<arl::dds::ModelStatus> PolicyService::takeModelStatus() {
  std::optional<arl::dds::ModelStatus> latest;
  for (const auto& m : models_.take()) {
    if (m.valid() && m.data.experiment_id() == experiment_id_ &&
        rewarder_.admits(dds::participantOf(m.info))) {
      latest = m.data;
    }
  }
  return latest;
}

void PolicyService::relayModel(std::uint32_t queries, const std::string& asking) {
  if (queries == last_status_.queries() && asking == last_status_.asking()) return;
  last_status_.queries(queries);
  last_status_.asking(asking);
  status_.write(last_status_);
}

void PolicyService::publishWaiting(const std::string& waiting_for) {
  last_status_.waiting_for(waiting_for);
  last_status_.workers(dispatcher_.liveWorkers());
  last_status_.quarantined_workers(dispatcher_.quarantinedWorkers());
  setRejections(last_status_, dispatcher_, foreign_replies_);
  status_.write(last_status_);
}

std::string PolicyService::awaitPeers(std::chrono::milliseconds timeout) {
  const auto t0 = Clock::now();
  publishStatus(0, 0, 0, 0.0, false);
  publishWaiting("workers");
  if (journal_.durable() && journal_.storedIterations() > 0 && !resume_said_) {
    std::cerr << "[arl-policy] store " << journal_.file() << ": resuming after "
              << journal_.storedIterations() << " stored iteration(s)\n";
  }
  resume_said_ = true;
  std::string missing;
  if (!dispatcher_.waitForWorkers(options_.min_workers, timeout)) {
    missing = "no rollout worker appeared";
  } else {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::max(Clock::duration::zero(), timeout - (Clock::now() - t0)));
    if (!reward_requests_.waitForReaders(1, left) || !reward_replies_.waitForWriters(1, left)) {
      missing = "no reward-model service answered";
    }
  }
  time_.startup += std::chrono::duration<double>(Clock::now() - t0).count();
  missing_peers_ = missing;
  return missing;
}

SeedRun PolicyService::run() {
  const auto t0 = Clock::now();
  const std::unique_ptr<Task> task = makeTask(config_.task());
  const ExperimentOptions options = toExperimentOptions(config_);
  PolicySearch search = makePolicySearch(*task, options);
  const int per_iteration = options.policy_search.rollouts_per_iteration;
  const int iterations = options.total_rollouts / per_iteration;
  const std::string task_config = taskConfigText(config_.task());

  if (!missing_peers_) awaitPeers(options_.startup_timeout);
  if (!missing_peers_->empty()) {
    throw std::runtime_error(*missing_peers_ + " within " +
                             std::to_string(options_.startup_timeout.count() / 1000) + " s");
  }
  SeedRun run;
  run.seed = config_.seed();
  ExperimentResult& result = run.result;
  result.initial_true_reward = evaluatePolicyMean(*task, search.learner().policy());
  std::map<std::uint64_t, arl::dds::RolloutResult> window_results;
  const bool tty = options_.progress && isatty(fileno(stderr));

  // The policy after iteration k is scored by a rollout of its mean run here, not by a worker
  // (issue 11): the true reward is the experiment's result, and a worker's answer could be
  // fabricated; recomputing it from a returned outcome would trust the outcome. One rollout
  // per iteration (a few ms for the planar tasks) on this service.
  for (int it = 0; it < iterations; ++it) {
    const std::vector<Episode> episodes = search.sampleIteration();
    for (const Episode& e : episodes) episodes_.emplace(e.id, e);  // a copy, for demonstrations
    // Episodes with a stored result (a restart) are not run again; the others are dispatched
    // with their ids, hence their original seeds.
    std::vector<Episode> to_run;
    for (const Episode& e : episodes) {
      if (!journal_.result(e.id)) to_run.push_back(e);
    }
    dispatcher_.submit(to_run);
    std::vector<std::uint64_t> ids;
    for (const Episode& e : to_run) ids.push_back(e.id);
    const auto dispatched = Clock::now();
    if (!ids.empty()) publishWaiting("rollouts");
    std::map<std::uint64_t, arl::dds::RolloutResult> results = dispatcher_.collect(ids);
    journal_.recordResults(results);  // stored before they are used
    for (const Episode& e : episodes) {
      if (!results.count(e.id)) results.emplace(e.id, *journal_.result(e.id));
    }
    for (const auto& [id, r] : results) ran_by_[id] = r.worker_id();
    time_.rollouts += std::chrono::duration<double>(Clock::now() - dispatched).count();
    for (const Episode& e : episodes) {  // consumed in episode-id order
      const arl::dds::RolloutResult& r = results.at(e.id);
      if (static_cast<int>(r.outcome().size()) != task->outcomeDim()) {
        throw std::runtime_error("episode " + std::to_string(e.id) + " returned " +
                                 std::to_string(r.outcome().size()) + " outcome values");
      }
      search.setOutcome(e.id, fromWire(r.outcome()));
    }
    for (const auto& [id, r] : results) run.simulation_seconds += r.simulation_seconds();
    // A task's own report (grasp labels) may grade every rollout; a worker does not report a
    // grade (its answer could be fabricated, as for the true reward above), so each episode is
    // run again here, on the same task, with its omega and seed: the in-process runner's grades.
    if (taskKind(config_.task()).gradesEveryRollout()) {
      for (const Episode& e : episodes) {
        run.rollout_ground_truth.push_back(task->execute(e.omega, e.context, e.seed).ground_truth);
      }
    }
    for (auto& [id, r] : results) window_results.emplace(id, std::move(r));
    const std::vector<Episode> window = search.window();
    for (auto i = window_results.begin(); i != window_results.end();) {
      i = i->first < window.front().id ? window_results.erase(i) : std::next(i);
    }

    arl::dds::RewardRequest request;
    request.experiment_id(experiment_id_);
    request.iteration(static_cast<uint32_t>(it));
    request.request_id(next_request_id_++);
    request.outcome_dim(static_cast<uint32_t>(task->outcomeDim()));
    request.omega_dim(static_cast<uint32_t>(task->parameterDim()));
    request.task_config(task_config);
    for (const Episode& e : window) {
      const arl::dds::RolloutResult& r = window_results.at(e.id);
      request.episode_ids().push_back(e.id);
      request.outcomes().insert(request.outcomes().end(), r.outcome().begin(), r.outcome().end());
      request.seeds().push_back(e.seed);
      request.omegas().insert(request.omegas().end(), e.omega.data(),
                              e.omega.data() + e.omega.size());
      request.trajectories().push_back(r.trajectory());
    }
    const auto requested = Clock::now();
    const std::optional<arl::dds::RewardReply> stored_reply = journal_.reply(it);
    // The experts see the rollouts they are asked about as done, not one iteration late.
    last_status_.rollouts(static_cast<uint32_t>((it + 1) * per_iteration));
    if (!stored_reply) publishWaiting("rewards");
    const arl::dds::RewardReply reply = stored_reply ? *stored_reply : requestRewards(request);
    time_.rewards += std::chrono::duration<double>(Clock::now() - requested).count();

    IterationRecord record;
    record.iteration = it;
    const std::vector<double> rewards(reply.mean().begin(), reply.mean().end());
    record.predicted_reward = iterationMean(rewards, episodes.size());
    if (config_.acquisition() != pb::VANILLA)
      record.diagnostics = diagnoseReply(*task, episodes, window_results, reply);
    for (std::size_t q = 0; q < reply.query_episode_ids().size(); ++q) {
      const std::uint64_t id = reply.query_episode_ids()[q];
      const auto r = window_results.find(id);
      result.queries.push_back(
          Query{id, it, r != window_results.end() ? fromWire(r->second.outcome()) : Outcome(),
                reply.query_ratings()[q], reply.query_sigma_ratios()[q]});
      if (q < reply.query_expert_ids().size() && q < reply.query_client_kinds().size() &&
          q < reply.query_expert_seconds().size() && q < reply.query_prediction_visible().size()) {
        result.provenance.push_back(
            RatingProvenance{reply.query_expert_ids()[q], reply.query_client_kinds()[q],
                             reply.query_expert_seconds()[q], reply.query_prediction_visible()[q]});
      } else {
        result.provenance.emplace_back();  // a reward service that does not say
      }
    }
    record.update = search.update(rewards);
    journal_.checkpoint(it, search, reply);
    record.rollouts = (it + 1) * per_iteration;
    record.queries = static_cast<int>(reply.ratings());
    record.true_reward = evaluatePolicyMean(*task, search.learner().policy());
    result.iterations.push_back(record);
    result.final_hyperparameters.signal_std = reply.signal_std();
    result.final_hyperparameters.length_scales = fromWire(reply.length_scales());
    result.final_hyperparameters.noise_std = reply.noise_std();
    result.stops = StopCounts{
        static_cast<int>(reply.stops_rated_argmax()), static_cast<int>(reply.stops_threshold()),
        static_cast<int>(reply.stops_budget()), static_cast<int>(reply.stops_exhausted())};
    publishStatus(it + 1, record.rollouts, record.queries, record.predicted_reward, false);
    if (tty) {
      std::fprintf(stderr,
                   "\r[arl] iteration %d/%d  rollouts %d  queries %d  predicted reward %.1f   ",
                   it + 1, iterations, record.rollouts, record.queries, record.predicted_reward);
      std::fflush(stderr);
    }
  }
  if (tty) std::fprintf(stderr, "\n");
  for (const auto& [id, waiting] : demo_waiting_) {
    for (const DemoWaiter& who : waiting) {
      answerDemonstration(who.expert, who.request_id, id, arl::dds::DEMONSTRATION_FAILED,
                          "the experiment finished before the demonstration came back");
    }
  }
  result.final_true_reward =
      result.iterations.empty() ? result.initial_true_reward : result.iterations.back().true_reward;
  run.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  const IterationRecord* last = result.iterations.empty() ? nullptr : &result.iterations.back();
  publishStatus(iterations, last ? last->rollouts : 0, last ? last->queries : 0,
                last ? last->predicted_reward : 0.0, true);
  status_.raw()->wait_for_acknowledgments({2, 0});
  const nlohmann::json summary =
      options_.out.empty()
          ? summarize(taskName(config_), acquisitionName(config_), {run}, run.wall_seconds)
          : writeExperimentOutputs(options_.out, config_, {run}, run.wall_seconds, 1);
  journal_.finished(summary.dump(2));
  return run;
}

}  // namespace arl
