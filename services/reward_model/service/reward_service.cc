#include "services/reward_model/service/reward_service.h"

#include <cmath>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "services/common/config.h"
#include "services/common/convert.h"
#include "services/common/shutdown.h"

namespace arl {
namespace {

using namespace std::chrono_literals;

}  // namespace

RewardService::RewardService(dds::Participant& participant, std::string experiment_id,
                             const pb::ExperimentConfig& config)
    : participant_(participant),
      experiment_id_(std::move(experiment_id)),
      config_(config),
      options_(toExperimentOptions(config)),
      task_(makeTask(config.task())),
      acquisition_(makeAcquisitionAlgorithm(*task_, options_)),
      requests_(participant, topics::kRewardRequest, dds::TopicClass::kWork),
      replies_(participant, topics::kRewardReply, dds::TopicClass::kWork),
      queries_(participant, topics::kRewardQuery, dds::TopicClass::kQuery),
      ratings_(participant, topics::kExpertRating, dds::TopicClass::kWork),
      acks_(participant, topics::kRatingAck, dds::TopicClass::kWork),
      status_(participant, topics::kModelStatus, dds::TopicClass::kState),
      book_(config.query().scale_min(), config.query().scale_max(), !options_.vanilla) {}

void RewardService::run() {
  dds::DataWaiter waiter;
  waiter.attach(requests_.raw());
  waiter.attach(ratings_.raw());
  publishModelStatus(0);
  while (!shutdownRequested()) {
    waiter.wait(20ms);
    for (const auto& r : requests_.take()) {
      if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
      handleRequest(r.data);
    }
    drainRatings(std::nullopt);  // ratings with nothing pending are acknowledged as rejected
  }
}

void RewardService::handleRequest(const arl::dds::RewardRequest& request) {
  const auto done = answered_.find(request.iteration());
  if (done != answered_.end()) {
    arl::dds::RewardReply reply = done->second.reply;
    reply.request_id(request.request_id());
    if (done->second.episode_ids != request.episode_ids()) {
      // Not a retry: another run on this experiment id (a restarted or second arl-policy).
      // Answering it from the store would hand it another run's rewards.
      reply.mean({});
      reply.stddev({});
      reply.error("iteration " + std::to_string(request.iteration()) + " of experiment '" +
                  experiment_id_ +
                  "' was already answered for other episodes: is a second arl-policy running "
                  "on this experiment id, or was it restarted? Use a new --experiment id.");
    }
    // A retry (or a duplicate delivery): the same reply, and no second round of queries.
    replies_.write(reply);
    return;
  }
  const std::size_t n = request.episode_ids().size();
  const std::size_t d = request.outcome_dim();
  const std::size_t w = request.omega_dim();
  arl::dds::RewardReply reply;
  reply.experiment_id(experiment_id_);
  reply.iteration(request.iteration());
  reply.request_id(request.request_id());
  try {
    if (static_cast<int>(d) != task_->outcomeDim() || request.outcomes().size() != n * d ||
        request.seeds().size() != n || request.omegas().size() != n * w ||
        request.trajectories().size() != n) {
      throw std::invalid_argument("RewardRequest for iteration " +
                                  std::to_string(request.iteration()) +
                                  ": sizes of outcomes, seeds, omegas and trajectories disagree");
    }
    std::vector<std::uint64_t> new_ids;
    std::vector<Outcome> new_outcomes;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t id = request.episode_ids()[i];
      if (episodes_.count(id)) continue;
      Episode e{slice(request.outcomes(), i, d), slice(request.omegas(), i, w), request.seeds()[i],
                request.trajectories()[i]};
      new_ids.push_back(id);
      new_outcomes.push_back(e.outcome);
      episodes_.emplace(id, std::move(e));
    }
    const int iteration = static_cast<int>(request.iteration());
    std::vector<Query> asked;
    if (options_.vanilla) {
      for (std::size_t i = 0; i < new_ids.size(); ++i) {
        const double r = ask(new_ids[i], iteration, request.task_config());
        vanilla_ratings_[new_ids[i]] = r;
        asked.push_back(Query{new_ids[i], iteration, new_outcomes[i], r, 0.0});
      }
    } else {
      const Expert expert = [&](std::uint64_t episode_id, const Outcome&) {
        return ask(episode_id, iteration, request.task_config());
      };
      asked = acquisition_.update(iteration, new_ids, new_outcomes, expert);
    }
    reply = answer(request, asked);
  } catch (const std::exception& e) {
    if (shutdownRequested()) return;  // interrupted while waiting for the expert
    reply.error(e.what());
    std::cerr << "[arl-reward] " << e.what() << "\n";
  }
  answered_[request.iteration()] = Answered{request.episode_ids(), reply};
  replies_.write(reply);
  publishModelStatus(0);
}

arl::dds::RewardReply RewardService::answer(const arl::dds::RewardRequest& request,
                                            const std::vector<Query>& asked) {
  const std::size_t n = request.episode_ids().size();
  const std::size_t d = request.outcome_dim();
  arl::dds::RewardReply reply;
  reply.experiment_id(experiment_id_);
  reply.iteration(request.iteration());
  reply.request_id(request.request_id());
  std::vector<double> mean(n), stddev(n, 0.0);
  if (options_.vanilla) {
    for (std::size_t i = 0; i < n; ++i) mean[i] = vanilla_ratings_.at(request.episode_ids()[i]);
  } else {
    Eigen::MatrixXd o(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) {
      o.col(static_cast<Eigen::Index>(i)) = slice(request.outcomes(), i, d);
    }
    const Prediction p = acquisition_.predict(o);
    const Eigen::VectorXd s = p.stddev();
    mean = toWire(p.mean);
    stddev = toWire(s);
  }
  reply.mean(std::move(mean));
  reply.stddev(std::move(stddev));
  reply.queries(static_cast<uint32_t>(asked.size()));
  reply.ratings(options_.vanilla ? static_cast<uint32_t>(vanilla_ratings_.size())
                                 : static_cast<uint32_t>(acquisition_.queries()));
  for (const Query& q : asked) {
    reply.query_episode_ids().push_back(q.episode_id);
    reply.query_ratings().push_back(q.rating);
    reply.query_sigma_ratios().push_back(q.sigma_ratio);
    const RatingRecord* r = book_.ofEpisode(q.episode_id);
    reply.query_expert_ids().push_back(r ? r->expert_id : "");
    reply.query_client_kinds().push_back(r ? r->client_kind : "");
    reply.query_expert_seconds().push_back(r ? r->expert_seconds : 0.0);
    reply.query_prediction_visible().push_back(r ? r->prediction_visible : false);
  }
  const Hyperparameters& h = acquisition_.model().hyperparameters();
  reply.signal_std(h.signal_std);
  reply.length_scales(toWire(h.length_scales));
  reply.noise_std(h.noise_std);
  const StopCounts& stops = acquisition_.stops();
  reply.stops_rated_argmax(static_cast<uint32_t>(stops.rated_argmax));
  reply.stops_threshold(static_cast<uint32_t>(stops.threshold));
  reply.stops_budget(static_cast<uint32_t>(stops.budget));
  reply.stops_exhausted(static_cast<uint32_t>(stops.exhausted));
  return reply;
}

double RewardService::ask(std::uint64_t episode_id, int iteration, const std::string& task_config) {
  const Episode& e = episodes_.at(episode_id);
  arl::dds::RewardQuery q;
  q.experiment_id(experiment_id_);
  q.query_id(next_query_id_++);
  q.episode_id(episode_id);
  q.iteration(static_cast<uint32_t>(iteration));
  q.task_config(task_config);
  q.outcome(toWire(e.outcome));
  q.trajectory(e.trajectory);
  q.omega(toWire(e.omega));
  q.seed(e.seed);
  q.scale_min(config_.query().scale_min());
  q.scale_max(config_.query().scale_max());
  q.prediction_std(-1.0);
  if (!options_.vanilla) {
    const Prediction p = acquisition_.predict(e.outcome);
    q.prediction_mean(p.mean[0]);
    q.prediction_std(p.stddev()[0]);
  }
  query_of_episode_[episode_id] = q.query_id();
  pending_ = q;
  book_.open(q.query_id(), episode_id);
  publishModelStatus(1);
  queries_.write(q);
  auto announced = std::chrono::steady_clock::now();
  dds::DataWaiter waiter;
  waiter.attach(ratings_.raw());
  while (!shutdownRequested()) {
    if (const std::optional<double> r = drainRatings(q.query_id())) {
      queries_.dispose(q);
      queries_.unregister(q);
      pending_.reset();
      return *r;
    }
    // TRANSIENT_LOCAL alone can miss a late joiner: re-announce the pending query now and then.
    if (std::chrono::steady_clock::now() - announced > 2s) {
      queries_.write(q);
      announced = std::chrono::steady_clock::now();
    }
    waiter.wait(20ms);
  }
  throw std::runtime_error("shut down while waiting for a rating");
}

std::optional<double> RewardService::drainRatings(std::optional<std::uint64_t> waiting_for) {
  std::optional<double> accepted;
  for (const auto& r : ratings_.take()) {
    if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
    const arl::dds::ExpertRating& rating = r.data;
    arl::dds::RatingAck ack;
    ack.experiment_id(experiment_id_);
    ack.query_id(rating.query_id());
    ack.expert_id(rating.expert_id());
    const RatingDecision d = book_.submit(RatingSubmission{
        rating.query_id(), rating.expert_id(), rating.rating(), rating.client_kind(),
        rating.expert_seconds(), rating.prediction_visible(), rating.cant_judge()});
    switch (d.outcome) {
      case RatingOutcome::kAccepted:
        ack.verdict(arl::dds::RATING_ACCEPTED);
        if (waiting_for && *waiting_for == rating.query_id()) {
          accepted = rating.cant_judge() ? kCantJudge : rating.rating();
        }
        break;
      case RatingOutcome::kUnknownQuery:
        ack.verdict(arl::dds::RATING_UNKNOWN_QUERY);
        break;
      case RatingOutcome::kAlreadyRated:
        ack.verdict(arl::dds::RATING_ALREADY_RATED);
        break;
      case RatingOutcome::kNotFinite:
        ack.verdict(arl::dds::RATING_NOT_FINITE);
        break;
      case RatingOutcome::kOutOfRange:
        ack.verdict(arl::dds::RATING_OUT_OF_RANGE);
        break;
      case RatingOutcome::kNotAllowed:
        ack.verdict(arl::dds::RATING_NOT_ALLOWED);
        break;
    }
    ack.rated_by(d.rated_by);
    ack.reason(d.reason);
    acks_.write(ack);
  }
  return accepted;
}

void RewardService::publishModelStatus(int pending) {
  arl::dds::ModelStatus s;
  s.experiment_id(experiment_id_);
  const RewardModel& m = acquisition_.model();
  s.ratings(static_cast<uint32_t>(options_.vanilla ? vanilla_ratings_.size() : m.size()));
  s.candidates(static_cast<uint32_t>(acquisition_.candidates()));
  s.pending_queries(static_cast<uint32_t>(pending));
  s.signal_std(m.hyperparameters().signal_std);
  s.length_scales(toWire(m.hyperparameters().length_scales));
  s.noise_std(m.hyperparameters().noise_std);
  s.log_marginal_likelihood(m.logMarginalLikelihood());
  status_.write(s);
}

}  // namespace arl
