// libFuzzer target: every DDS message type a service receives (RewardRequest, ExpertRating,
// RolloutResult, WorkerStatus, RewardReply, RewardQuery, RatingAck), fed through the same
// deserialisation as on the wire (the generated PubSubType from a serialized payload with its
// CDR encapsulation), then through the checks the services apply before using a sample, and
// into the store records they are kept as. The first byte picks the type.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "arlPubSubTypes.h"
#include "services/common/record_convert.h"

namespace {

template <typename PubSub, typename T>
bool deserialize(const std::uint8_t* data, std::size_t size, T* out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  // fastddsgen's deserialize() lets every fastcdr exception but NotEnoughMemory escape (a bad
  // encapsulation header: BadParamException); dds::Reader::take() drops such samples.
  try {
    return type.deserialize(&payload, out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

// The size checks arl-reward applies to a RewardRequest before it slices it.
bool consistent(const arl::dds::RewardRequest& r) {
  const std::size_t n = r.episode_ids().size(), d = r.outcome_dim(), w = r.omega_dim();
  if (d == 0 || d > 1000 || w > 100000) return false;
  if (r.outcomes().size() != n * d || r.seeds().size() != n || r.omegas().size() != n * w ||
      r.trajectories().size() != n) {
    return false;
  }
  for (double v : r.outcomes()) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 7;
  ++data;
  --size;
  using namespace arl::dds;
  switch (kind) {
    case 0: {
      RewardRequest r;
      if (deserialize<RewardRequestPubSubType>(data, size, &r) && consistent(r)) {
        for (const auto& t : r.trajectories()) (void)arl::toRecord(t);
      }
      break;
    }
    case 1: {
      ExpertRating r;
      if (deserialize<ExpertRatingPubSubType>(data, size, &r)) {
        (void)(r.expert_id().size() > 256 || !std::isfinite(r.rating()));
      }
      break;
    }
    case 2: {
      RolloutResult r;
      if (deserialize<RolloutResultPubSubType>(data, size, &r)) {
        const auto record = arl::toRecord(r);
        (void)arl::fromRecord(record, r.experiment_id());
      }
      break;
    }
    case 3: {
      WorkerStatus r;
      (void)deserialize<WorkerStatusPubSubType>(data, size, &r);
      break;
    }
    case 4: {
      RewardReply r;
      if (deserialize<RewardReplyPubSubType>(data, size, &r)) {
        (void)arl::fromRecord(arl::toRecord(r), r.experiment_id());
      }
      break;
    }
    case 5: {
      RewardQuery r;
      (void)deserialize<RewardQueryPubSubType>(data, size, &r);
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
