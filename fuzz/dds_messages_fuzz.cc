// libFuzzer target: every DDS message type a service receives (RewardRequest, ExpertRating,
// RolloutResult, WorkerStatus, RewardReply, RewardQuery, DemonstrationRequest, RatingAck), fed
// through the same
// deserialisation as on the wire (the generated PubSubType from a serialized payload with its
// CDR encapsulation), then through the very checks the services run before using a sample
// (services/common/message_checks.h, and arl-reward's verdict on a rating,
// services/reward_model/service/rating_verdict.h), and into the store records they are kept as.
// Beyond crashes and sanitizer reports, the target aborts when a check lets through what the
// service would then misuse: a stored rating that is not pending, not finite or off the scale;
// a request or reply accepted with sequences that disagree; a rating or a demonstration request
// accepted whose answer cannot reach the expert id it names (an id with a NUL character: found
// by this target), or a well-formed one refused. The first byte picks the type.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "arlPubSubTypes.h"
#include "services/common/message_checks.h"
#include "services/common/record_convert.h"
#include "services/reward_model/service/rating_verdict.h"

namespace {

template <typename PubSub, typename T>
bool deserialize(const std::uint8_t* data, std::size_t size, T* out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);  // an empty payload has no buffer
  payload.length = static_cast<std::uint32_t>(size);
  // fastddsgen's deserialize() lets every fastcdr exception but NotEnoughMemory escape (a bad
  // encapsulation header: BadParamException); dds::Reader::take() drops such samples.
  try {
    return type.deserialize(&payload, out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

// Aborts (a libFuzzer finding) when `ok` is false.
void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "invariant violated: %s\n", what);
    std::abort();
  }
}

bool finite(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

// A RatingContext drawn from the rating itself (so that the fuzzer can reach every branch):
// the low bits of the query id choose what the service knows.
arl::RatingContext contextFor(const arl::dds::ExpertRating& r) {
  const std::uint64_t q = r.query_id();
  arl::RatingContext c;
  c.scale_min = 0.0;
  c.scale_max = (q & 1) ? 1000.0 : 1.0;
  c.vanilla = (q & 2) != 0;
  if (q & 4) c.pending = (q & 8) ? q : q + 1;
  if (q & 16) c.kept = arl::RatingContext::Kept{(q & 32) ? r.expert_id() : "someone", r.rating()};
  c.already_rated = (q & 64) != 0;
  c.rated_by = c.already_rated ? "someone" : "";
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 8;
  ++data;
  --size;
  using namespace arl::dds;
  switch (kind) {
    case 0: {
      RewardRequest r;
      if (!deserialize<RewardRequestPubSubType>(data, size, &r)) break;
      bool accepted = true;
      try {
        arl::checkRewardRequest(r, static_cast<int>(r.outcome_dim() % 4));
      } catch (const std::invalid_argument&) {
        accepted = false;
      }
      if (accepted) {
        const std::size_t n = r.episode_ids().size();
        require(r.outcomes().size() == n * r.outcome_dim() && r.seeds().size() == n &&
                    r.omegas().size() == n * r.omega_dim() && r.trajectories().size() == n,
                "a RewardRequest accepted with sequences that disagree");
        require(finite(r.outcomes()), "a RewardRequest accepted with a non-finite outcome");
        for (const auto& t : r.trajectories()) (void)arl::toRecord(t);
      }
      break;
    }
    case 1: {
      ExpertRating r;
      if (!deserialize<ExpertRatingPubSubType>(data, size, &r)) break;
      if (!arl::ratingFormProblem(r).empty()) {
        require(r.expert_id().size() > arl::kMaxIdLength ||
                    r.expert_id().find('\0') != std::string::npos,
                "a well-formed rating refused");
        break;
      }
      {
        // arl-reward acknowledges it to the expert id it names: the ack must carry that id.
        RatingAck ack;
        ack.experiment_id(r.experiment_id());
        ack.query_id(r.query_id());
        ack.expert_id(r.expert_id());
        RatingAckPubSubType type;
        eprosima::fastrtps::rtps::SerializedPayload_t payload(
            type.getSerializedSizeProvider(&ack)());
        RatingAck back;
        require(type.serialize(&ack, &payload) && type.deserialize(&payload, &back) &&
                    back.expert_id() == r.expert_id(),
                "the ack of a well-formed rating does not reach its expert");
      }
      const arl::RatingContext c = contextFor(r);
      const arl::RatingJudgement j = arl::judgeRating(r, c);
      if (j.action == arl::RatingAction::kStore) {
        require(j.verdict == RATING_ACCEPTED, "stored without RATING_ACCEPTED");
        require(c.pending && *c.pending == r.query_id(), "stored a rating of a query not pending");
        require(!c.already_rated, "stored a second rating of a rated query");
        require(r.cant_judge() ? !c.vanilla
                               : std::isfinite(r.rating()) && r.rating() >= c.scale_min &&
                                     r.rating() <= c.scale_max,
                "stored a rating that is not finite, off the scale, or a vanilla can't-judge");
      } else if (j.action == arl::RatingAction::kAlreadyStored) {
        require(c.kept && c.kept->expert_id == r.expert_id(),
                "acknowledged as stored a rating that is not the expert's own");
      } else {
        require(j.verdict != RATING_ACCEPTED && !j.reason.empty(), "a refusal without a reason");
      }
      break;
    }
    case 2: {
      RolloutResult r;
      if (!deserialize<RolloutResultPubSubType>(data, size, &r)) break;
      const int dim = 1 + static_cast<int>(r.episode_id() % 3);
      if (arl::rolloutResultProblem(r, dim).empty() && r.error().empty()) {
        require(static_cast<int>(r.outcome().size()) == dim && finite(r.outcome()),
                "a RolloutResult accepted with a wrong or non-finite outcome");
      }
      const auto record = arl::toRecord(r);
      (void)arl::fromRecord(record, r.experiment_id());
      break;
    }
    case 3: {
      WorkerStatus r;
      if (deserialize<WorkerStatusPubSubType>(data, size, &r) &&
          arl::workerStatusProblem(r).empty()) {
        require(!r.worker_id().empty() && r.worker_id().size() <= arl::kMaxIdLength,
                "a WorkerStatus accepted with an unusable worker id");
      }
      break;
    }
    case 4: {
      RewardReply r;
      if (!deserialize<RewardReplyPubSubType>(data, size, &r)) break;
      const std::size_t episodes = r.iteration() % 8;
      if (arl::rewardReplyProblem(r, episodes).empty()) {
        require(r.error().empty() && r.mean().size() == episodes && finite(r.mean()) &&
                    (r.stddev().empty() || r.stddev().size() == episodes),
                "a RewardReply accepted that REPS cannot use");
      }
      (void)arl::fromRecord(arl::toRecord(r), r.experiment_id());
      break;
    }
    case 5: {
      RewardQuery r;
      if (deserialize<RewardQueryPubSubType>(data, size, &r) &&
          arl::rewardQueryProblem(r).empty()) {
        require(r.scale_min() < r.scale_max() && std::isfinite(r.scale_max() - r.scale_min()) &&
                    !r.outcome().empty() && finite(r.outcome()),
                "a RewardQuery shown that the rating bar or the viewer cannot use");
      }
      break;
    }
    case 6: {
      DemonstrationRequest r;
      if (!deserialize<DemonstrationRequestPubSubType>(data, size, &r)) break;
      const std::string problem = arl::demonstrationRequestProblem(r);
      const bool usable_id = !r.expert_id().empty() && r.expert_id().size() <= arl::kMaxIdLength &&
                             r.expert_id().find('\0') == std::string::npos;
      require(problem.empty() == usable_id,
              problem.empty() ? "a DemonstrationRequest accepted with an unusable expert id"
                              : "a well-formed DemonstrationRequest refused");
      if (problem.empty()) {
        // arl-policy answers it on Demonstration, addressed to the expert id: it must go out.
        Demonstration d;
        d.experiment_id(r.experiment_id());
        d.expert_id(r.expert_id());
        d.request_id(r.request_id());
        d.episode_id(r.episode_id());
        d.verdict(DEMONSTRATION_UNKNOWN);
        d.reason("episode " + std::to_string(r.episode_id()) + " is not a finished episode");
        DemonstrationPubSubType type;
        eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&d)());
        require(type.serialize(&d, &payload),
                "the answer to an accepted request does not serialize");
        Demonstration back;
        require(type.deserialize(&payload, &back) && back.expert_id() == r.expert_id() &&
                    back.request_id() == r.request_id(),
                "the answer to an accepted request does not reach its expert");
      }
      break;
    }
    default: {
      RatingAck r;
      (void)deserialize<RatingAckPubSubType>(data, size, &r);
      break;
    }
  }
  return 0;
}
