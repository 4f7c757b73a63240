#include "services/reward_model/service/reward_service.h"

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "services/common/convert.h"
#include "services/common/message_checks.h"
#include "services/common/record_convert.h"
#include "services/common/shutdown.h"
#include "services/reward_model/service/rating_verdict.h"
#include "services/wiring/config.h"

namespace arl {
namespace {

using namespace std::chrono_literals;

// The DDS writer a sample came from: the sender whose cost SenderBudget bounds.
std::string senderOf(const eprosima::fastdds::dds::SampleInfo& info) {
  std::string key(16, '\0');
  for (std::size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<char>(info.publication_handle.value[static_cast<unsigned>(i)]);
  }
  return key;
}

// A fault-injection point for the crash tests: with ARL_CRASH_AFTER_RATING=N in the
// environment, the process dies (as by kill -9) right after the N-th stored rating committed and
// before its ack is sent. Counted in the store, so a restarted process passes it.
void crashPoint(std::size_t stored_ratings) {
  static const char* const at = std::getenv("ARL_CRASH_AFTER_RATING");
  if (at && std::to_string(stored_ratings) == at) {
    std::cerr << "[arl-reward] ARL_CRASH_AFTER_RATING=" << at
              << ": dying between the commit and the ack\n";
    std::_Exit(137);
  }
}

// ModelStatus.rejection_reasons: a refused rating's verdict, by name.
std::string rejectionName(arl::dds::RatingVerdict v) {
  switch (v) {
    case arl::dds::RATING_UNKNOWN_QUERY:
      return "rating_unknown_query";
    case arl::dds::RATING_ALREADY_RATED:
      return "rating_already_rated";
    case arl::dds::RATING_NOT_FINITE:
      return "rating_not_finite";
    case arl::dds::RATING_OUT_OF_RANGE:
      return "rating_out_of_range";
    case arl::dds::RATING_NOT_STORED:
      return "rating_not_stored";
    case arl::dds::RATING_INVALID:
      return "rating_invalid";
    case arl::dds::RATING_NOT_ALLOWED:
      return "rating_not_allowed";
    case arl::dds::RATING_NOT_YOURS:
      return "rating_not_yours";
    case arl::dds::RATING_STALE_VERSION:
      return "rating_stale_version";
    case arl::dds::RATING_NOTHING_TO_AMEND:
      return "rating_nothing_to_amend";
    default:
      return "rating_other";
  }
}

}  // namespace

std::string RewardService::unauthorisedSender(const dds::Received<arl::dds::ExpertRating>& r) {
  if (!rating_writers_.matched(dds::writerOf(r.info.publication_handle))) {
    ++rejections_["rating_unmatched_writer"];
    return "the rating's writer was not discovered on " + std::string(topics::kExpertRating);
  }
  const dds::ParticipantId from = dds::participantOf(r.info);
  auto [held, fresh] = expert_participant_.emplace(r.data.expert_id(), from);
  // The holder left (no writer of it matched): a restarted client may take its name again.
  if (!fresh && held->second != from && !rating_writers_.participantMatched(held->second)) {
    held->second = from;
  }
  if (held->second != from) {
    ++rejections_["rating_expert_id_taken"];
    return "expert_id '" + r.data.expert_id() + "' is held by another participant";
  }
  return "";
}

RewardService::RewardService(dds::Participant& participant, std::string experiment_id,
                             const pb::ExperimentConfig& config, const std::string& store_dir,
                             const store::StoreOptions& store_options)
    : participant_(participant),
      experiment_id_(std::move(experiment_id)),
      config_(config),
      options_(toExperimentOptions(config)),
      task_(makeTask(config.task())),
      acquisition_(makeAcquisitionAlgorithm(*task_, options_)),
      requests_(participant, topics::kRewardRequest, dds::TopicClass::kWork, &request_writers_),
      replies_(participant, topics::kRewardReply, dds::TopicClass::kWork),
      queries_(participant, topics::kRewardQuery, dds::TopicClass::kQuery),
      ratings_(participant, topics::kExpertRating, dds::TopicClass::kWork, &rating_writers_),
      acks_(participant, topics::kRatingAck, dds::TopicClass::kWork),
      status_(participant, topics::kModelStatus, dds::TopicClass::kState),
      book_(config.query().scale_min(), config.query().scale_max(), !options_.vanilla),
      journal_(store_dir, experiment_id_, config, store_options) {
  request_writers_.bind(requests_.raw());
  rating_writers_.bind(ratings_.raw());
  // The second fault-injection point: with ARL_CRASH_IN_FIT=N, the process dies (as by kill -9)
  // in the middle of the hyperparameter fit that follows the N-th stored rating, received live
  // (the fits of a replay after the restart pass it).
  if (const char* at = std::getenv("ARL_CRASH_IN_FIT")) {
    const std::string n = at;
    acquisition_.onFitProgress([this, n](int, int evaluations) {
      if (live_ratings_ > 0 && evaluations == 2 && std::to_string(journal_.ratings()) == n) {
        std::cerr << "[arl-reward] ARL_CRASH_IN_FIT=" << n
                  << ": dying inside the hyperparameter fit\n";
        std::_Exit(137);
      }
    });
  }
}

bool RewardService::run(std::chrono::milliseconds replace_after) {
  dds::DataWaiter waiter;
  waiter.attach(requests_.raw());
  waiter.attach(ratings_.raw());
  publishModelStatus(0);
  replay();
  const auto started = std::chrono::steady_clock::now();
  bool met_policy = false;
  while (!shutdownRequested()) {
    waiter.wait(dds::kIdleWait);
    if (!met_policy && replace_after.count() > 0) {
      met_policy = requests_.matched() > 0;
      if (!met_policy && std::chrono::steady_clock::now() - started > replace_after) return false;
    }
    std::vector<dds::Received<arl::dds::RewardRequest>> incoming = std::move(early_requests_);
    early_requests_.clear();
    for (auto& r : requests_.take()) incoming.push_back(std::move(r));
    for (const auto& r : incoming) {
      if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
      if (!requester_.admits(dds::participantOf(r.info))) {
        // Another participant than the policy service holding this experiment: not answered
        // now. Kept: a policy service restarted before its dead predecessor's lease ran out
        // is answered as soon as it does, not after its next re-send.
        deferred_request_ = std::make_pair(dds::participantOf(r.info), r.data);
        if (++rejections_["request_other_participant"] <= 5) {
          std::cerr << "[arl-reward] a RewardRequest for iteration " << r.data.iteration()
                    << " from another participant than the policy service of experiment '"
                    << experiment_id_ << "' refused\n";
        }
        continue;
      }
      handleRequest(r.data);
    }
    if (deferred_request_ && requester_.holds(deferred_request_->first)) {
      const arl::dds::RewardRequest request = std::move(deferred_request_->second);
      deferred_request_.reset();
      handleRequest(request);
    }
    drainRatings(std::nullopt);  // ratings with nothing pending are acknowledged as rejected
  }
  // The last acks: delivered, then unregistered, so that no expert's reader keeps them.
  acks_.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  sent_acks_.release(acks_, /*force=*/true);
  return true;
}

void RewardService::handleRequest(const arl::dds::RewardRequest& request, bool replaying) {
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
    checkRewardRequest(request, task_->outcomeDim());
    // Stored before the episodes are used: a restart replays exactly what was received.
    if (!replaying) journal_.recordRequest(request);
    current_iteration_ = request.iteration();
    applyAmendments(request.iteration());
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
  } catch (const store::StoreError&) {
    throw;  // the service stops; restarted, it replays the store to where it was
  } catch (const std::exception& e) {
    if (shutdownRequested()) return;  // interrupted while waiting for the expert
    reply.error(e.what());
    std::cerr << "[arl-reward] " << e.what() << "\n";
  }
  answered_[request.iteration()] = Answered{request.episode_ids(), reply};
  if (replaying) {
    if (const auto stored = journal_.storedReply(request.iteration())) {
      checkReplay(*stored, reply);
      // Answered before the restart: a repeated request gets the reply first sent, with who
      // rated each query (the replay does not rebuild the provenance).
      arl::dds::RewardReply first = fromRecord(*stored, experiment_id_);
      first.request_id(reply.request_id());
      answered_[request.iteration()].reply = std::move(first);
      return;
    }
  }
  journal_.recordReply(reply);
  // After a restart the requester's reply reader may not have matched yet: a reply written
  // before would be lost (the requester re-sends on the match, answered from answered_).
  replies_.waitForReaders(1, 2s);
  // The status first: the requester, once it has the reply, reads the loop's outcome with it
  // (ModelStatus.asking, relayed to the experts' pages).
  publishModelStatus(0);
  replies_.write(reply);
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
  const LoopReport& loop = acquisition_.lastLoop();
  reply.loop_asked(static_cast<uint32_t>(loop.asked));
  reply.loop_stop(toKey(loop.stop));
  reply.loop_utility(loop.utility);
  reply.loop_sigma_ratio(loop.sigma_ratio);
  reply.outcome_scale(acquisition_.outcomeScale());
  return reply;
}

double RewardService::ask(std::uint64_t episode_id, int iteration, const std::string& task_config) {
  const Episode& e = episodes_.at(episode_id);
  arl::dds::RewardQuery q;
  q.experiment_id(experiment_id_);
  const RewardJournal::Slot slot =
      journal_.openQuery(static_cast<std::uint32_t>(iteration), episode_id);
  query_of_episode_[episode_id] = slot.query_id;
  if (slot.rating) {  // replaying: asked and rated before the restart
    rated_queries_.insert(slot.query_id);
    // Who rated it, for the iteration's reply (the queries CSV) and for the verdict on a late
    // rating of it. The client's own time and what it showed are not in the store: 0 and false.
    if (!book_.ofQuery(slot.query_id)) {
      book_.open(slot.query_id, episode_id);
      book_.submit(RatingSubmission{slot.query_id, slot.expert_id, *slot.rating, slot.client_kind,
                                    0.0, false, std::isnan(*slot.rating)});
    }
    return *slot.rating;
  }
  pending_slot_ = slot;
  q.query_id(slot.query_id);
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
  pending_ = q;
  book_.open(q.query_id(), episode_id);
  publishModelStatus(1);
  queries_.write(q);
  auto announced = std::chrono::steady_clock::now();
  dds::DataWaiter waiter;
  waiter.attach(ratings_.raw());
  while (!shutdownRequested()) {
    if (const std::optional<double> r = drainRatings(q.query_id())) {
      // Both: the closing sample for every DDS implementation, the dispose for Fast DDS's
      // TRANSIENT_LOCAL history (a late joiner must not be shown an answered query).
      q.closed(true);
      queries_.write(q);
      queries_.dispose(q);
      queries_.unregister(q);
      pending_.reset();
      return *r;
    }
    takeRequestsWhileAsking();
    // TRANSIENT_LOCAL alone can miss a late joiner: re-announce the pending query now and then.
    if (std::chrono::steady_clock::now() - announced > 2s) {
      queries_.write(q);
      publishModelStatus(1);  // the experts connected, for `arl status`
      announced = std::chrono::steady_clock::now();
    }
    waiter.wait(dds::kIdleWait);
  }
  throw std::runtime_error("shut down while waiting for a rating");
}

void RewardService::takeRequestsWhileAsking() {
  for (auto& r : requests_.take()) {
    // The policy's re-send of the iteration being asked about is answered when the loop ends.
    if (r.valid() && r.data.experiment_id() == experiment_id_ &&
        r.data.iteration() == current_iteration_ && requester_.holds(dds::participantOf(r.info))) {
      continue;
    }
    if (early_requests_.size() < 100) early_requests_.push_back(std::move(r));  // run() sees them
  }
}

std::optional<double> RewardService::drainRatings(std::optional<std::uint64_t> waiting_for) {
  std::optional<double> accepted;
  sent_acks_.release(acks_);
  for (const auto& r : ratings_.take()) {
    if (!r.valid() || r.data.experiment_id() != experiment_id_) continue;
    const arl::dds::ExpertRating& rating = r.data;
    arl::dds::RatingAck ack;
    ack.experiment_id(experiment_id_);
    ack.query_id(rating.query_id());
    const std::string form = ratingFormProblem(rating);
    ack.expert_id(form.empty() ? rating.expert_id() : std::string());  // never echo a huge id
    std::ostringstream why;
    const store::StoredRating* kept = journal_.ratingOf(rating.query_id());
    bool stored_now = false;
    std::string refused;  // the sender may not rate as it claims (counted by unauthorisedSender)
    if (!form.empty()) {
      ack.verdict(arl::dds::RATING_INVALID);
      why << form;
    } else if (refused = unauthorisedSender(r); !refused.empty()) {
      // Not acknowledged: the sender learns nothing, and a real client whose rating this was
      // (a match not yet seen) sends it again on the query's next announcement.
      std::uint64_t n = 0;
      for (const auto& [reason, count] : rejections_) n += count;
      if (n <= 5 || n % 1000 == 0) {  // a flood must not flood the log
        std::cerr << "[arl-reward] rating of query " << rating.query_id() << " as '"
                  << rating.expert_id() << "' refused (" << n << " refused so far): " << refused
                  << "\n";
      }
      continue;
    } else if (rating.amends_version() > 0) {
      stored_now = handleAmendment(rating, ack, why);
    } else {
      RatingContext context;
      context.scale_min = config_.query().scale_min();
      context.scale_max = config_.query().scale_max();
      context.vanilla = options_.vanilla;
      if (waiting_for && !accepted) context.pending = *waiting_for;
      if (kept) context.kept = RatingContext::Kept{kept->expert_id, kept->rating};
      context.already_rated = rated_queries_.count(rating.query_id()) > 0;
      const RatingRecord* first = book_.ofQuery(rating.query_id());
      context.rated_by = first ? first->expert_id : (kept ? kept->expert_id : "");
      const RatingJudgement judgement = judgeRating(rating, context);
      ack.verdict(judgement.verdict);
      why << judgement.reason;
      if (judgement.action == RatingAction::kStore) {
        arl::dds::ExpertRating stored = rating;
        if (rating.cant_judge()) stored.rating(kCantJudge);
        try {
          journal_.recordRating(pending_slot_, stored);  // committed before the ack is sent
          crashPoint(journal_.ratings());
          ++live_ratings_;
          rated_queries_.insert(rating.query_id());
          accepted = stored.rating();
          stored_now = true;
          // The provenance of the record (client, the expert's time, what was visible).
          book_.submit(RatingSubmission{rating.query_id(), rating.expert_id(), rating.rating(),
                                        rating.client_kind(), rating.expert_seconds(),
                                        rating.prediction_visible(), rating.cant_judge()});
        } catch (const store::StoreError& e) {
          ack.verdict(arl::dds::RATING_NOT_STORED);
          why << "the rating could not be stored, send it again later: " << e.what();
          std::cerr << "[arl-reward] rating of query " << rating.query_id()
                    << " refused, not stored: " << e.what() << "\n";
        }
      }
    }
    ack.reason(why.str());
    ack.amends_version(rating.amends_version());
    ack.version(journal_.versionOf(rating.query_id()));
    if (ack.verdict() != arl::dds::RATING_ACCEPTED && ack.verdict() != arl::dds::RATING_AMENDED &&
        ack.verdict() != arl::dds::RATING_WITHDRAWN) {
      ++rejections_[rejectionName(ack.verdict())];
    }
    if (!stored_now && !budget_.allow(senderOf(r.info), std::chrono::steady_clock::now())) {
      ++rejections_["rating_dropped_flood"];
      continue;  // a flood from one sender: dropped unacknowledged, counted below
    }
    acks_.write(ack);
    sent_acks_.add(ack);
  }
  if (const std::uint64_t dropped = budget_.takeDropped()) {
    dropped_ratings_ += dropped;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flood_report_ > 5s) {
      std::cerr << "[arl-reward] " << dropped_ratings_
                << " rejected rating(s) dropped unacknowledged: a sender exceeded "
                << kRejectedPerSecond << " rejected ratings per second\n";
      dropped_ratings_ = 0;
      last_flood_report_ = now;
    }
  }
  return accepted;
}

bool RewardService::handleAmendment(const arl::dds::ExpertRating& rating, arl::dds::RatingAck& ack,
                                    std::ostringstream& why) {
  const std::uint64_t q = rating.query_id();
  const std::vector<store::StoredRating>& versions = journal_.versionsOf(q);
  const std::uint32_t current = static_cast<std::uint32_t>(versions.size());
  const std::uint32_t named = rating.amends_version();
  const bool cant_judge = rating.cant_judge() && !rating.withdraw();
  const auto same = [&](const store::StoredRating& r) {  // the same correction again?
    return r.expert_id == rating.expert_id() &&
           (rating.withdraw()
                ? r.kind == store::kUndoKind
                : r.kind != store::kUndoKind &&
                      (cant_judge ? std::isnan(r.rating) : r.rating == rating.rating()));
  };
  const double lo = config_.query().scale_min(), hi = config_.query().scale_max();
  if (versions.empty()) {
    ack.verdict(arl::dds::RATING_NOTHING_TO_AMEND);
    why << "query " << q << " has no stored rating to amend (unknown, or not rated yet)";
  } else if (versions.front().expert_id != rating.expert_id()) {
    ack.verdict(arl::dds::RATING_NOT_YOURS);
    ack.rated_by(versions.front().expert_id);
    why << "query " << q << " was rated by '" << versions.front().expert_id
        << "': only that expert may amend it";
  } else if (named < current && same(versions[named])) {
    // The expert's own correction again (its ack was lost, or it re-sent): kept once.
    ack.verdict(rating.withdraw() ? arl::dds::RATING_WITHDRAWN : arl::dds::RATING_AMENDED);
    why << "query " << q << ": this correction is already stored as version " << named + 1;
  } else if (named != current) {
    ack.verdict(arl::dds::RATING_STALE_VERSION);
    why << "query " << q << " has rating version " << current << ", not " << named
        << (named < current ? " (that version was already amended)" : "")
        << ": amend the current version";
  } else if (versions.back().kind == store::kUndoKind) {
    ack.verdict(arl::dds::RATING_STALE_VERSION);
    why << "the rating of query " << q
        << " was taken back (undo); rate the episode again when it is asked";
  } else if (options_.vanilla && (rating.withdraw() || cant_judge)) {
    ack.verdict(arl::dds::RATING_NOT_ALLOWED);
    why << "vanilla RL needs a rating of every rollout: it cannot be "
        << (rating.withdraw() ? "taken back" : "changed to \"can't judge\"");
  } else if (!rating.withdraw() && !cant_judge && !std::isfinite(rating.rating())) {
    ack.verdict(arl::dds::RATING_NOT_FINITE);
    why << "the amended rating is not a finite number";
  } else if (!rating.withdraw() && !cant_judge && (rating.rating() < lo || rating.rating() > hi)) {
    ack.verdict(arl::dds::RATING_OUT_OF_RANGE);
    why << "rating " << rating.rating() << " outside [" << lo << ", " << hi << "]";
  } else {
    const std::uint32_t from = current_iteration_ + 1;
    arl::dds::ExpertRating corrected = rating;
    if (cant_judge) corrected.rating(kCantJudge);
    try {
      const store::StoredRating& r = journal_.recordAmendment(
          corrected, rating.withdraw() ? store::kUndoKind : store::kAmendmentKind, from);
      amendments_[from].push_back(Amendment{r.episode_id, r.rating, rating.withdraw()});
    } catch (const store::StoreError& e) {
      ack.verdict(arl::dds::RATING_NOT_STORED);
      why << "the correction could not be stored, send it again later: " << e.what();
      return false;
    }
    ack.verdict(rating.withdraw() ? arl::dds::RATING_WITHDRAWN : arl::dds::RATING_AMENDED);
    why << "query " << q << ": version " << current << " replaced by version " << current + 1;
    if (rating.withdraw()) {
      why << " (undo: withdrawn)";
    } else if (cant_judge) {
      why << " (can't judge)";
    } else {
      why << " (rating " << rating.rating() << ")";
    }
    why << "; the model uses it from iteration " << from;
    return true;
  }
  return false;
}

void RewardService::applyAmendments(std::uint32_t iteration) {
  while (!amendments_.empty() && amendments_.begin()->first <= iteration) {
    for (const Amendment& a : amendments_.begin()->second) {
      try {
        if (!options_.vanilla) {
          acquisition_.amend(a);
        } else if (vanilla_ratings_.count(a.episode_id) && !a.withdraw) {
          vanilla_ratings_[a.episode_id] = a.rating;
        }
      } catch (const std::invalid_argument& e) {
        std::cerr << "[arl-reward] amendment of episode " << a.episode_id
                  << " not applied: " << e.what() << "\n";
      }
    }
    amendments_.erase(amendments_.begin());
  }
}

void RewardService::replay() {
  const std::vector<arl::dds::RewardRequest> stored = journal_.storedRequests();
  for (const store::StoredRating& r : journal_.storedAmendments()) {
    amendments_[r.applies_from_iteration].push_back(
        Amendment{r.episode_id, r.rating, r.kind == store::kUndoKind});
  }
  if (journal_.durable()) {
    std::cerr << "[arl-reward] store " << journal_.file() << ": " << stored.size()
              << " stored iteration(s) to replay\n";
  } else {
    std::cerr << "[arl-reward] no --store: ratings are kept in memory only\n";
  }
  for (const arl::dds::RewardRequest& r : stored) {
    if (shutdownRequested()) return;
    handleRequest(r, true);
  }
}

void RewardService::checkReplay(const pb::RewardReplyRecord& stored,
                                const arl::dds::RewardReply& replayed) {
  // What the learner uses; who rated each query is not part of the replay.
  pb::RewardReplyRecord now = toRecord(replayed), then = stored;
  for (pb::RewardReplyRecord* r : {&now, &then}) {
    r->clear_query_expert_ids();
    r->clear_query_client_kinds();
    r->clear_query_expert_seconds();
    r->clear_query_prediction_visible();
  }
  if (now.SerializeAsString() != then.SerializeAsString()) {
    std::cerr << "[arl-reward] warning: the replay of iteration " << stored.iteration()
              << " gives another reply than the one stored: the result may differ from an "
                 "uninterrupted run\n";
  }
}

void RewardService::publishModelStatus(int pending) {
  arl::dds::ModelStatus s;
  s.experiment_id(experiment_id_);
  const RewardModel& m = acquisition_.model();
  s.ratings(static_cast<uint32_t>(options_.vanilla ? vanilla_ratings_.size() : m.size()));
  s.candidates(static_cast<uint32_t>(acquisition_.candidates()));
  s.pending_queries(static_cast<uint32_t>(pending));
  // Asked so far: those answered (can't judge and undone included) and the one pending.
  const std::size_t answered =
      options_.vanilla ? vanilla_ratings_.size() : static_cast<std::size_t>(acquisition_.queries());
  s.queries(static_cast<uint32_t>(answered + static_cast<std::size_t>(pending)));
  s.signal_std(m.hyperparameters().signal_std);
  s.length_scales(toWire(m.hyperparameters().length_scales));
  s.noise_std(m.hyperparameters().noise_std);
  s.log_marginal_likelihood(m.logMarginalLikelihood());
  s.pending_since_unix_ns(pending ? pending_slot_.asked_unix_ns : 0);
  s.experts(static_cast<uint32_t>(ratings_.matched()));
  if (!options_.vanilla) s.asking(acquisition_.askingStatus());
  for (const auto& [reason, n] : rejections_) {
    s.rejection_reasons().push_back(reason);
    s.rejection_counts().push_back(n);
  }
  status_.write(s);
}

}  // namespace arl
