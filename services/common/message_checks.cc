#include "services/common/message_checks.h"

#include <cmath>
#include <stdexcept>

namespace arl {

namespace {

bool allFinite(const std::vector<double>& v) {
  for (const double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

std::string idProblem(const char* what, const std::string& id) {
  if (id.empty()) return std::string(what) + " is empty";
  return idFormProblem(what, id);
}

}  // namespace

std::string idFormProblem(const char* what, const std::string& id) {
  if (id.size() > kMaxIdLength) {
    return std::string(what) + " has " + std::to_string(id.size()) + " characters (at most " +
           std::to_string(kMaxIdLength) + ")";
  }
  // DDS strings cross the wire as C strings: the answer to "alice\0x" would go to "alice".
  if (id.find('\0') != std::string::npos) return std::string(what) + " contains a NUL character";
  return "";
}

void checkRewardRequest(const arl::dds::RewardRequest& request, int outcome_dim) {
  const std::size_t n = request.episode_ids().size();
  const std::size_t d = request.outcome_dim();
  const std::size_t w = request.omega_dim();
  const std::string it = "RewardRequest for iteration " + std::to_string(request.iteration());
  if (static_cast<int>(d) != outcome_dim) {
    throw std::invalid_argument(it + ": sizes disagree: outcome_dim is " + std::to_string(d) +
                                ", the task's " + std::to_string(outcome_dim));
  }
  if (n > kMaxEpisodesPerRequest) {
    throw std::invalid_argument(it + " carries " + std::to_string(n) + " episodes (at most " +
                                std::to_string(kMaxEpisodesPerRequest) + ")");
  }
  // Products in 64 bits cannot overflow here: n <= 1e5 and d, w < 2^32.
  if (request.outcomes().size() != n * d || request.seeds().size() != n ||
      request.omegas().size() != n * w || request.trajectories().size() != n) {
    throw std::invalid_argument(it +
                                ": sizes of outcomes, seeds, omegas and trajectories disagree");
  }
  for (std::size_t i = 0; i < n * d; ++i) {
    if (!std::isfinite(request.outcomes()[i])) {
      throw std::invalid_argument(it + ": episode " + std::to_string(request.episode_ids()[i / d]) +
                                  " has a non-finite outcome");
    }
  }
}

std::string rolloutResultProblem(const arl::dds::RolloutResult& r, int outcome_dim) {
  if (outcome_dim <= 0 || !r.error().empty()) return "";
  const std::string who =
      "worker " + r.worker_id() + " returned for episode " + std::to_string(r.episode_id()) + " ";
  if (static_cast<int>(r.outcome().size()) != outcome_dim) {
    return who + std::to_string(r.outcome().size()) + " outcome values (the task has " +
           std::to_string(outcome_dim) + ")";
  }
  if (!allFinite(r.outcome())) return who + "a non-finite outcome";
  return "";
}

std::string workerStatusProblem(const arl::dds::WorkerStatus& s) {
  if (std::string p = idProblem("worker_id", s.worker_id()); !p.empty()) return p;
  if (s.experiment_id().size() > kMaxIdLength) {
    return "experiment_id of worker " + s.worker_id() + " has " +
           std::to_string(s.experiment_id().size()) + " characters";
  }
  if (s.tasks().size() > 1000) {
    return "worker " + s.worker_id() + " lists " + std::to_string(s.tasks().size()) +
           " tasks (at most 1000)";
  }
  return "";
}

std::string demonstrationRequestProblem(const arl::dds::DemonstrationRequest& r) {
  return idProblem("expert_id", r.expert_id());
}

std::string rewardReplyProblem(const arl::dds::RewardReply& r, std::size_t episodes) {
  if (!r.error().empty()) return "reward model: " + r.error();
  if (r.mean().size() != episodes) {
    return "reward model replied with " + std::to_string(r.mean().size()) + " rewards for " +
           std::to_string(episodes) + " episodes";
  }
  if (!r.stddev().empty() && r.stddev().size() != episodes) {
    return "reward model replied with " + std::to_string(r.stddev().size()) +
           " standard deviations for " + std::to_string(episodes) + " episodes";
  }
  if (!allFinite(r.mean())) return "reward model replied with a non-finite reward";
  for (const double s : r.stddev()) {
    if (!(s >= 0.0) || !std::isfinite(s)) {
      return "reward model replied with a standard deviation that is negative or not finite";
    }
  }
  return "";
}

std::string rewardQueryProblem(const arl::dds::RewardQuery& q) {
  const std::string which = "query " + std::to_string(q.query_id());
  if (q.experiment_id().size() > kMaxIdLength) return which + ": experiment_id too long";
  // The width must be finite too: the rating bar divides by it.
  if (!std::isfinite(q.scale_max() - q.scale_min()) || !(q.scale_min() < q.scale_max())) {
    return which + ": the rating scale [" + std::to_string(q.scale_min()) + ", " +
           std::to_string(q.scale_max()) + "] is empty or not finite";
  }
  if (q.outcome().empty() || !allFinite(q.outcome())) {
    return which + ": the outcome is empty or not finite";
  }
  return "";
}

}  // namespace arl
