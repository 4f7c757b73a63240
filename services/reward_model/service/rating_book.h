// The reward service's book of expert ratings: which queries are open, who rated what, with
// which client and after how long. It decides the verdict on every rating that arrives (the
// first accepted rating of a query wins; a late one is told who rated it) and keeps each
// accepted rating's provenance for the record. A plain class, so that the rules are tested
// without DDS; the service only wires it to the topics.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace arl {

// A rating as it arrives from a client.
struct RatingSubmission {
  std::uint64_t query_id = 0;
  std::string expert_id;
  double rating = 0.0;
  std::string client_kind;
  double expert_seconds = 0.0;
  bool prediction_visible = false;
  bool cant_judge = false;  // the expert cannot judge this episode: no rating
};

// An accepted rating with what the record keeps about it.
struct RatingRecord {
  std::uint64_t query_id = 0;
  std::uint64_t episode_id = 0;
  double rating = 0.0;
  std::string expert_id;
  std::string client_kind;
  double expert_seconds = 0.0;
  bool prediction_visible = false;
  bool cant_judge = false;  // rating is then NaN
};

enum class RatingOutcome {
  kAccepted,
  kUnknownQuery,
  kAlreadyRated,
  kNotFinite,
  kOutOfRange,
  kNotAllowed
};

struct RatingDecision {
  RatingOutcome outcome = RatingOutcome::kUnknownQuery;
  std::string reason;    // empty when accepted; otherwise a sentence for the expert
  std::string rated_by;  // kAlreadyRated: whose rating stands
};

class RatingBook {
 public:
  // allow_cant_judge: false where every rollout needs a rating (vanilla RL).
  RatingBook(double scale_min, double scale_max, bool allow_cant_judge = true);

  // A query was published for `episode_id`: ratings of it are now accepted.
  void open(std::uint64_t query_id, std::uint64_t episode_id);
  // The verdict on one rating; an accepted one closes its query and is recorded.
  RatingDecision submit(const RatingSubmission& s);

  bool isOpen(std::uint64_t query_id) const { return open_.count(query_id) > 0; }
  // The accepted rating of a query / of an episode, if any.
  const RatingRecord* ofQuery(std::uint64_t query_id) const;
  const RatingRecord* ofEpisode(std::uint64_t episode_id) const;
  std::size_t size() const { return rated_.size(); }

 private:
  double scale_min_;
  double scale_max_;
  bool allow_cant_judge_;
  std::map<std::uint64_t, std::uint64_t> open_;  // query id -> episode id
  std::map<std::uint64_t, RatingRecord> rated_;  // by query id
  std::map<std::uint64_t, std::uint64_t> query_of_episode_;
};

}  // namespace arl
