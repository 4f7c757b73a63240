#include "clients/expert/rating_desk.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "services/common/message_checks.h"

namespace arl {

namespace {
constexpr std::size_t kAcksKept = 500;
}  // namespace

RatingDesk::Link::Link(std::unique_ptr<dds::Participant> p, const std::string& experiment_id,
                       const std::string& source)
    : participant(std::move(p)),
      queries(*participant, topics::kRewardQuery, dds::TopicClass::kQuery),
      ratings(*participant, topics::kExpertRating, dds::TopicClass::kWork),
      acks(*participant, topics::kRatingAck, dds::TopicClass::kWork),
      status(*participant, topics::kExperimentStatus, dds::TopicClass::kState),
      estop(*participant, experiment_id, source),
      claims_out(*participant, topics::kQueryClaim, dds::TopicClass::kState),
      claims_in(*participant, topics::kQueryClaim, dds::TopicClass::kState),
      demo_requests(*participant, topics::kDemonstrationRequest, dds::TopicClass::kWork),
      demos_in(*participant, topics::kDemonstration, dds::TopicClass::kWork) {
  waiter.attach(claims_in.raw());
  waiter.attach(demos_in.raw());
  waiter.attach(queries.raw());
  waiter.attach(acks.raw());
  waiter.attach(status.raw());
}

RatingDesk::RatingDesk(Connect connect, std::string expert_id, std::string experiment_id,
                       std::string client_kind, std::chrono::milliseconds lease,
                       std::chrono::milliseconds replace_after)
    : expert_id_(std::move(expert_id)),
      experiment_id_(std::move(experiment_id)),
      client_kind_(std::move(client_kind)),
      connect_(std::move(connect)),
      lease_(lease),
      replace_after_(replace_after),
      link_(std::make_unique<Link>(connect_(), experiment_id_, client_kind_ + ":" + expert_id_)),
      last_poll_(std::chrono::steady_clock::now()),
      matched_at_(last_poll_),
      unmatched_limit_(replace_after),
      // Milliseconds since the epoch: new across restarts, and exact in the page's JavaScript
      // numbers (< 2^53).
      next_demo_id_(
          static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                         std::chrono::system_clock::now().time_since_epoch())
                                         .count())) {}

int RatingDesk::emergencyStop(const std::string& reason) {
  std::lock_guard<std::mutex> lock(link_mutex_);
  return link_->estop.press(reason, std::chrono::seconds(1));
}

int RatingDesk::rejoins() const {
  std::lock_guard<std::mutex> lock(link_mutex_);
  return rejoins_;
}

void RatingDesk::rejoinIfCut(std::chrono::steady_clock::time_point now,
                             std::chrono::milliseconds waited) {
  bool waiting;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting = !pending_.empty();
  }
  // Nothing pending, nobody to read ratings: no reason to read their absence as a stall.
  if (!waiting || link_->ratings.matched() > 0) {
    matched_at_ = now;
    unmatched_limit_.reset();
  }
  // poll() is called again and again: a gap of most of a lease beyond its wait since the last
  // one ended means this process was stopped, and the others may have dropped its participant
  // while it kept theirs.
  const bool suspended = now - last_poll_ > waited + lease_ * 2 / 3;
  // Queries came, so a reward service runs, but none reads this client's ratings: Fast DDS 2.9.1
  // did not complete this pair's discovery, which a new participant recovers from (Backoff).
  const bool unmatched = replace_after_.count() > 0 && now - matched_at_ > unmatched_limit_.wait();
  if (!suspended && !unmatched) return;
  if (suspended) {
    std::cerr
        << "[" << expert_id_ << "] suspended for "
        << std::chrono::duration_cast<std::chrono::milliseconds>(now - last_poll_ - waited).count()
        << " ms: rejoining with a new participant\n";
  } else {
    std::cerr << "[" << expert_id_
              << "] queries are pending but no reward service read ratings for "
              << std::chrono::duration_cast<std::chrono::seconds>(now - matched_at_).count()
              << " s: rejoining with a new participant\n";
    matched_at_ = now;
    unmatched_limit_.lengthen();
  }
  std::optional<Key> claimed;
  std::chrono::steady_clock::time_point claimed_since;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    claimed = own_claim_;
    claimed_since = own_claim_since_;
  }
  {
    std::lock_guard<std::mutex> lock(link_mutex_);
    link_.reset();  // the endpoints, then the participant
    link_ = std::make_unique<Link>(connect_(), experiment_id_, client_kind_ + ":" + expert_id_);
    ++rejoins_;
  }
  // The claim shown lives on: the new writer announces it (its client renews it as before).
  if (claimed) {
    claim(claimed->first, claimed->second);
    std::lock_guard<std::mutex> lock(mutex_);
    if (own_claim_ == claimed) own_claim_since_ = claimed_since;
  }
}

void RatingDesk::poll(std::chrono::milliseconds timeout) {
  link_->waiter.wait(timeout);
  // After the wait: a process stopped is most likely stopped inside it.
  rejoinIfCut(std::chrono::steady_clock::now(), timeout);
  const auto queries = link_->queries.take();
  const auto acks = link_->acks.take();
  const auto statuses = link_->status.take();
  const auto claims = link_->claims_in.take();
  const auto demos = link_->demos_in.take();
  std::vector<arl::dds::ExpertRating> resend;
  std::vector<arl::dds::DemonstrationRequest> resend_demos;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    bool any = false;
    const auto now = std::chrono::steady_clock::now();
    for (const auto& d : demos) {
      if (!d.valid() || d.data.expert_id() != expert_id_) continue;
      for (DemoEvent& e : demos_) {
        // A late answer to a request this client gave up on is still news: it shows.
        if (e.request_id != d.data.request_id() || e.experiment_id != d.data.experiment_id() ||
            (e.finished() && e.state != DemoEvent::State::kFailed)) {
          continue;
        }
        using V = arl::dds::DemonstrationVerdict;
        switch (d.data.verdict()) {
          case V::DEMONSTRATION_QUEUED:
            e.state = DemoEvent::State::kQueued;
            break;
          case V::DEMONSTRATION_DONE:
            e.state = DemoEvent::State::kDone;
            break;
          case V::DEMONSTRATION_REFUSED:
          case V::DEMONSTRATION_UNKNOWN:
            e.state = DemoEvent::State::kRefused;
            break;
          default:
            e.state = DemoEvent::State::kFailed;
            break;
        }
        e.reason = d.data.reason();
        e.worker_id = d.data.worker_id();
        e.trajectory = d.data.trajectory();
        e.outcome.assign(d.data.outcome().begin(), d.data.outcome().end());
        e.round_trip_ms = std::chrono::duration<double, std::milli>(now - e.sent).count();
        e.sequence = next_demo_seq_++;
        any = true;
      }
    }
    for (DemoEvent& e : demos_) {
      const auto waited = now - e.sent;
      // Unanswered for a second: the request may have gone out before the policy service's
      // reader matched (VOLATILE: lost). The same request again; the service answers one copy.
      if (e.state == DemoEvent::State::kRequested && waited < kDemoAnswerTimeout &&
          now - e.last_sent > std::chrono::seconds(1)) {
        arl::dds::DemonstrationRequest r;
        r.experiment_id(e.experiment_id);
        r.expert_id(expert_id_);
        r.request_id(e.request_id);
        r.episode_id(e.episode_id);
        resend_demos.push_back(r);
        e.last_sent = now;
      }
      if ((e.state == DemoEvent::State::kRequested && waited > kDemoAnswerTimeout) ||
          (e.state == DemoEvent::State::kQueued && waited > kDemoRunTimeout)) {
        e.state = DemoEvent::State::kFailed;
        e.reason = e.worker_id.empty()
                       ? "no answer from arl-policy of experiment '" + e.experiment_id +
                             "' (it is not running, or has finished)"
                       : "no demonstration from " + e.worker_id + " in time";
        e.sequence = next_demo_seq_++;
        any = true;
      }
    }
    for (const auto& c : claims) {
      if (!c.valid() || c.data.expert_id() == expert_id_) continue;
      const Key key{c.data.experiment_id(), c.data.query_id()};
      auto& of_query = claims_[key];
      if (c.data.released() || !(c.data.lease_seconds() > 0.0)) {
        if (of_query.erase(c.data.expert_id())) any = true;
        if (of_query.empty()) claims_.erase(key);
        continue;
      }
      // A lease is at most a minute, whatever a client says: a crashed page frees its query.
      const auto lease = std::chrono::milliseconds(
          static_cast<long>(1000.0 * std::min(c.data.lease_seconds(), 60.0)));
      // Since when: the claim's age by its writer's clock (never negative, at most a lease), so
      // that a claim made before this client's own but delivered later (from the history of a
      // client that started first) still counts as first.
      const auto age = std::chrono::nanoseconds(std::clamp<long long>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(
              std::chrono::system_clock::now().time_since_epoch())
                  .count() -
              static_cast<long long>(c.info.source_timestamp.to_ns()),
          0LL, std::chrono::duration_cast<std::chrono::nanoseconds>(lease).count()));
      auto [it, fresh] = of_query.try_emplace(c.data.expert_id(), Claim{now - age, now + lease});
      if (!fresh) it->second.until = now + lease;
      if (fresh) any = true;
    }
    for (const auto& q : queries) {
      if (!q.valid() || q.data.closed()) {
        // Closed, disposed or unregistered: answered, or its reward service is gone.
        const auto k = keys_.find(q.info.instance_handle);
        if (k != keys_.end() && pending_.erase(k->second)) any = true;
        if (q.valid()) {
          const Key key{q.data.experiment_id(), q.data.query_id()};
          if (pending_.erase(key)) any = true;
        }
        continue;
      }
      const arl::dds::RewardQuery& query = q.data;
      if (!experiment_id_.empty() && query.experiment_id() != experiment_id_) continue;
      const Key key{query.experiment_id(), query.query_id()};
      if (const std::string bad = rewardQueryProblem(query); !bad.empty()) {
        // Not shown: a scale the bar cannot span, or an outcome that cannot be drawn.
        if (unusable_.insert(key).second) std::cerr << "[" << expert_id_ << "] " << bad << "\n";
        continue;
      }
      keys_[q.info.instance_handle] = key;
      if (closed_.count(key)) continue;
      const auto s = sent_.find(key);
      if (s != sent_.end() && !s->second.acknowledged) resend.push_back(s->second.rating);
      if (!pending_.count(key)) {
        const auto& ts = q.info.source_timestamp;
        pending_[key] = PendingQuery{query, next_arrival_++, std::chrono::steady_clock::now(),
                                     1e-6 * static_cast<double>(ts.to_ns())};
        any = true;
      }
    }
    // Claims whose lease ran out are forgotten (an expired lease is news: the page may now show
    // that query). A claim on a query not pending here is kept while its lease runs: a client
    // starting up may learn of the claim before the query itself; past a bound (a flood),
    // claims of queries not pending go.
    const bool crowded = claims_.size() > kMaxClaimedQueries;
    for (auto c = claims_.begin(); c != claims_.end();) {
      for (auto e = c->second.begin(); e != c->second.end();) {
        if (e->second.until < now) {
          e = c->second.erase(e);
          any = true;
        } else {
          ++e;
        }
      }
      c = (c->second.empty() || (crowded && !pending_.count(c->first))) ? claims_.erase(c)
                                                                        : std::next(c);
    }
    for (const auto& a : acks) {
      if (!a.valid()) continue;
      if (a.data.verdict() == arl::dds::RATING_ACCEPTED &&
          (experiment_id_.empty() || a.data.experiment_id() == experiment_id_)) {
        answered_.push_back(
            Answered{a.data.experiment_id(), a.data.query_id(), a.data.expert_id()});
        if (answered_.size() > kAcksKept) answered_.pop_front();
        any = true;
      }
      if (a.data.expert_id() != expert_id_) continue;
      const Key key{a.data.experiment_id(), a.data.query_id()};
      const auto s = sent_.find(key);
      if (s == sent_.end() || s->second.acknowledged) continue;  // not ours, or a re-sent copy
      // The ack of an earlier rating of this query (a late copy) is not this one's.
      if (a.data.amends_version() != s->second.rating.amends_version()) continue;
      s->second.acknowledged = true;  // any verdict is final for that rating
      AckEvent e;
      e.sequence = next_ack_++;
      e.experiment_id = key.first;
      e.query_id = key.second;
      e.rating = s->second.rating.rating();
      e.cant_judge = s->second.rating.cant_judge();
      e.verdict = a.data.verdict();
      e.reason = a.data.reason();
      e.rated_by = a.data.rated_by();
      e.amends_version = a.data.amends_version();
      e.withdraw = s->second.rating.withdraw();
      e.version = a.data.version();
      if (storedVerdict(e.verdict)) {
        OwnRating& own = own_[key];
        if (own.versions.empty()) own.query = s->second.query;
        // An "already stored" answer to a re-sent copy adds no version.
        const std::size_t version =
            std::max<std::size_t>(e.version, own.versions.empty() ? 1 : own.versions.size());
        if (own.versions.size() < version) {
          own.versions.resize(version);
          own.versions.back() = OwnRating::Version{e.rating, e.cant_judge, e.withdraw};
        }
        own.order = next_order_++;
      }
      if (e.verdict == arl::dds::RATING_ACCEPTED || e.verdict == arl::dds::RATING_ALREADY_RATED ||
          e.verdict == arl::dds::RATING_UNKNOWN_QUERY ||
          e.verdict == arl::dds::RATING_NOT_ALLOWED) {
        pending_.erase(key);  // nothing left to rate
        closed_[key] = true;
      }
      acks_seen_.push_back(std::move(e));
      if (acks_seen_.size() > kAcksKept) acks_seen_.pop_front();
      any = true;
    }
    for (const auto& s : statuses) {
      if (!s.valid() || (!experiment_id_.empty() && s.data.experiment_id() != experiment_id_)) {
        continue;
      }
      experiments_[s.data.experiment_id()] = s.data;
      any = true;
    }
    if (any) changed();
  }
  std::lock_guard<std::mutex> lock(link_mutex_);
  for (const auto& r : resend) link_->ratings.write(r);
  for (const auto& r : resend_demos) link_->demo_requests.write(r);
  last_poll_ = std::chrono::steady_clock::now();
}

void RatingDesk::writeClaimRelease(const Key& key) {
  arl::dds::QueryClaim r;
  r.experiment_id(key.first);
  r.query_id(key.second);
  r.expert_id(expert_id_);
  r.released(true);
  std::lock_guard<std::mutex> link(link_mutex_);
  link_->claims_out.write(r);
}

void RatingDesk::claim(const std::string& experiment_id, std::uint64_t query_id,
                       std::chrono::milliseconds lease) {
  const Key key{experiment_id, query_id};
  std::lock_guard<std::mutex> lock(mutex_);
  if (own_claim_ && *own_claim_ != key) writeClaimRelease(*own_claim_);
  if (!own_claim_ || *own_claim_ != key) own_claim_since_ = std::chrono::steady_clock::now();
  own_claim_ = key;
  arl::dds::QueryClaim c;
  c.experiment_id(experiment_id);
  c.query_id(query_id);
  c.expert_id(expert_id_);
  c.lease_seconds(1e-3 * static_cast<double>(lease.count()));
  std::lock_guard<std::mutex> link(link_mutex_);
  link_->claims_out.write(c);
}

void RatingDesk::release(std::chrono::milliseconds flush) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!own_claim_) return;
    writeClaimRelease(*own_claim_);
    own_claim_.reset();
  }
  if (flush.count() > 0) {
    std::lock_guard<std::mutex> link(link_mutex_);
    link_->claims_out.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
        static_cast<std::int32_t>(flush.count() / 1000),
        static_cast<std::uint32_t>((flush.count() % 1000) * 1000000)));
  }
}

std::optional<std::string> RatingDesk::claimedByOther(const std::string& experiment_id,
                                                      std::uint64_t query_id) const {
  const Key key{experiment_id, query_id};
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = claims_.find(key);
  if (it == claims_.end()) return std::nullopt;
  const auto now = std::chrono::steady_clock::now();
  const bool mine = own_claim_ && *own_claim_ == key;
  std::optional<std::string> first;
  std::chrono::steady_clock::time_point first_since;
  for (const auto& [expert, c] : it->second) {
    if (c.until < now || (mine && c.since >= own_claim_since_)) continue;
    if (!first || c.since < first_since) {
      first = expert;
      first_since = c.since;
    }
  }
  return first;
}

const char* demoStateName(DemoEvent::State s) {
  switch (s) {
    case DemoEvent::State::kRequested:
      return "requested";
    case DemoEvent::State::kQueued:
      return "queued";
    case DemoEvent::State::kDone:
      return "done";
    case DemoEvent::State::kRefused:
      return "refused";
    case DemoEvent::State::kFailed:
      return "failed";
  }
  return "?";
}

std::pair<std::optional<std::uint64_t>, std::string> RatingDesk::requestDemonstration(
    const std::string& experiment_id, std::uint64_t episode_id,
    std::optional<std::uint64_t> query_id) {
  arl::dds::DemonstrationRequest r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const DemoEvent& e : demos_) {
      if (!e.finished()) {
        return {std::nullopt, "your demonstration of episode " + std::to_string(e.episode_id) +
                                  " is still on its way; wait for it"};
      }
    }
    if (std::lock_guard<std::mutex> link(link_mutex_); link_->demo_requests.matched() == 0) {
      return {std::nullopt,
              "no arl-policy is listening on this domain (not started, or its experiment ended)"};
    }
    DemoEvent e;
    e.request_id = next_demo_id_++;
    e.sequence = next_demo_seq_++;
    e.experiment_id = experiment_id;
    e.episode_id = episode_id;
    e.query_id = query_id;
    e.sent = e.last_sent = std::chrono::steady_clock::now();
    demos_.push_back(e);
    if (demos_.size() > 20) demos_.pop_front();
    r.experiment_id(experiment_id);
    r.expert_id(expert_id_);
    r.request_id(e.request_id);
    r.episode_id(episode_id);
    changed();
  }
  if (std::unique_lock<std::mutex> link(link_mutex_); !link_->demo_requests.write(r)) {
    link.unlock();
    std::lock_guard<std::mutex> lock(mutex_);
    for (DemoEvent& e : demos_) {
      if (e.request_id == r.request_id()) e.state = DemoEvent::State::kFailed;
    }
    return {std::nullopt, "the request could not be sent now"};
  }
  return {r.request_id(), ""};
}

std::vector<DemoEvent> RatingDesk::demonstrations() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::vector<DemoEvent>(demos_.begin(), demos_.end());
}

std::vector<PendingQuery> RatingDesk::pending() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<PendingQuery> out;
  for (const auto& [k, p] : pending_) out.push_back(p);
  std::sort(out.begin(), out.end(),
            [](const PendingQuery& a, const PendingQuery& b) { return a.arrival < b.arrival; });
  return out;
}

std::optional<PendingQuery> RatingDesk::find(const std::string& experiment_id,
                                             std::uint64_t query_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = pending_.find(Key{experiment_id, query_id});
  if (it == pending_.end()) return std::nullopt;
  return it->second;
}

bool storedVerdict(arl::dds::RatingVerdict v) {
  return v == arl::dds::RATING_ACCEPTED || v == arl::dds::RATING_AMENDED ||
         v == arl::dds::RATING_WITHDRAWN;
}

std::optional<std::string> RatingDesk::amend(const std::string& experiment_id,
                                             std::uint64_t query_id, double rating, bool cant_judge,
                                             bool withdraw) {
  arl::dds::ExpertRating r;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Key key{experiment_id, query_id};
    const auto own = own_.find(key);
    if (own == own_.end()) {
      return "query " + std::to_string(query_id) + " of experiment '" + experiment_id +
             "' has no accepted rating of yours to amend";
    }
    if (own->second.withdrawn()) {
      return "your rating of query " + std::to_string(query_id) + " was already taken back";
    }
    const auto s = sent_.find(key);
    if (s != sent_.end() && !s->second.acknowledged &&
        std::chrono::steady_clock::now() - s->second.at < kCorrectionRetry) {
      return "a rating of query " + std::to_string(query_id) +
             " is on its way; wait for its acknowledgement";
    }
    if (!withdraw && !cant_judge && !std::isfinite(rating)) return "the rating is not a number";
    r.experiment_id(experiment_id);
    r.query_id(query_id);
    r.expert_id(expert_id_);
    r.rating(withdraw || cant_judge ? 0.0 : rating);
    r.client_kind(client_kind_);
    r.cant_judge(cant_judge && !withdraw);
    r.amends_version(static_cast<std::uint32_t>(own->second.versions.size()));
    r.withdraw(withdraw);
    sent_[key] = Sent{r, false, own->second.query, std::chrono::steady_clock::now()};
  }
  if (std::lock_guard<std::mutex> link(link_mutex_); !link_->ratings.write(r)) {
    return "the amendment of query " + std::to_string(query_id) + " could not be sent now";
  }
  return std::nullopt;
}

std::pair<std::optional<std::pair<std::string, std::uint64_t>>, std::string>
RatingDesk::undoLast() {
  std::optional<Key> last;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::uint64_t latest = 0;
    for (const auto& [k, own] : own_) {
      if (!own.withdrawn() && own.order > latest) {
        latest = own.order;
        last = k;
      }
    }
  }
  if (!last) return {std::nullopt, "nothing to undo: no rating of yours stands"};
  if (auto error = amend(last->first, last->second, 0.0, false, true)) {
    return {std::nullopt, *error};
  }
  return {last, ""};
}

std::vector<OwnRating> RatingDesk::history() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<OwnRating> out;
  for (const auto& [k, own] : own_) out.push_back(own);
  std::sort(out.begin(), out.end(),
            [](const OwnRating& a, const OwnRating& b) { return a.order > b.order; });
  return out;
}

std::optional<OwnRating> RatingDesk::own(const std::string& experiment_id,
                                         std::uint64_t query_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = own_.find(Key{experiment_id, query_id});
  if (it == own_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> RatingDesk::submit(const PersonRating& r) {
  arl::dds::ExpertRating rating;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const Key key{r.experiment_id, r.query_id};
    if (!pending_.count(key)) {
      return "query " + std::to_string(r.query_id) + " of experiment '" + r.experiment_id +
             "' is not pending (already answered, or never asked)";
    }
    const auto s = sent_.find(key);
    if (s != sent_.end() && !s->second.acknowledged) {
      return "a rating of query " + std::to_string(r.query_id) +
             " is on its way; wait for its acknowledgement";
    }
    rating.experiment_id(r.experiment_id);
    rating.query_id(r.query_id);
    rating.expert_id(expert_id_);
    rating.rating(r.rating);
    rating.client_kind(client_kind_);
    rating.expert_seconds(r.expert_seconds);
    rating.prediction_visible(r.prediction_visible);
    rating.cant_judge(r.cant_judge);
    sent_[key] = Sent{rating, false, pending_.at(key), std::chrono::steady_clock::now()};
  }
  if (std::unique_lock<std::mutex> link(link_mutex_); !link_->ratings.write(rating)) {
    link.unlock();
    // Still recorded as sent: the query's next announcement brings it again.
    std::cerr << "[" << expert_id_ << "] could not send the rating of query " << r.query_id
              << " now; it goes again on the query's next announcement\n";
  }
  return std::nullopt;
}

std::vector<AckEvent> RatingDesk::acksAfter(std::uint64_t after) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<AckEvent> out;
  for (const AckEvent& e : acks_seen_) {
    if (e.sequence > after) out.push_back(e);
  }
  return out;
}

std::vector<Answered> RatingDesk::answered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return std::vector<Answered>(answered_.begin(), answered_.end());
}

std::vector<arl::dds::ExperimentStatus> RatingDesk::experiments() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<arl::dds::ExperimentStatus> out;
  for (const auto& [id, s] : experiments_) out.push_back(s);
  return out;
}

std::uint64_t RatingDesk::version() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return version_;
}

std::uint64_t RatingDesk::waitForChange(std::uint64_t seen,
                                        std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return version_ != seen; });
  return version_;
}

void RatingDesk::wakeAll() {
  std::lock_guard<std::mutex> lock(mutex_);
  changed();
}

void RatingDesk::changed() {
  ++version_;
  cv_.notify_all();
}

}  // namespace arl
