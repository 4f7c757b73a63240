#include "services/common/dds/qos.h"

namespace arl::dds {
namespace fd = eprosima::fastdds::dds;
namespace {

// Keyed topics hold one instance per episode or query: the default limit of 10 instances
// would stall the eleventh. These bounds are generous for an experiment of 10^5 episodes.
constexpr int32_t kMaxInstances = 100000;
constexpr int32_t kMaxSamples = 400000;

template <class Qos>
void workQos(Qos& q) {
  q.reliability().kind = fd::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fd::VOLATILE_DURABILITY_QOS;
  q.history().kind = fd::KEEP_ALL_HISTORY_QOS;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples = kMaxSamples;
  q.resource_limits().max_samples_per_instance = 4;
}

template <class Qos>
void stateQos(Qos& q, int32_t depth) {
  q.reliability().kind = fd::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fd::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples = kMaxSamples;
  q.resource_limits().max_samples_per_instance = depth;
}

}  // namespace

std::string profileName(TopicClass c) {
  switch (c) {
    case TopicClass::kWork:
      return "arl_work";
    case TopicClass::kQuery:
      return "arl_query";
    case TopicClass::kState:
      return "arl_state";
    case TopicClass::kWorker:
      return "arl_worker";
  }
  return "arl_work";
}

namespace {

// What writers and readers of a class share: they must agree for the endpoints to match.
template <class Qos>
void classQos(Qos& q, TopicClass c) {
  if (c == TopicClass::kWork) {
    workQos(q);
    return;
  }
  stateQos(q, 1);
  if (c == TopicClass::kWorker) {
    q.liveliness().kind = fd::AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = {2, 0};
  }
}

}  // namespace

fd::DataWriterQos writerQos(TopicClass c) {
  fd::DataWriterQos q;
  classQos(q, c);
  if (c == TopicClass::kWorker) q.liveliness().announcement_period = {0, 500000000};
  // Loss recovery is paced by the heartbeat: 3 s by default, far too slow for a rollout.
  q.reliable_writer_qos().times.heartbeatPeriod = {0, 100000000};
  q.reliability().max_blocking_time = {5, 0};
  return q;
}

fd::DataReaderQos readerQos(TopicClass c) {
  fd::DataReaderQos q;
  classQos(q, c);
  return q;
}

fd::DomainParticipantQos participantQos(const std::string& name, double lease_seconds) {
  fd::DomainParticipantQos q;
  q.name(name);
  const auto whole = static_cast<int32_t>(lease_seconds);
  const auto nanos = static_cast<uint32_t>((lease_seconds - whole) * 1e9);
  q.wire_protocol().builtin.discovery_config.leaseDuration = {whole, nanos};
  const double announce = lease_seconds / 3.0;
  const auto aw = static_cast<int32_t>(announce);
  q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {
      aw, static_cast<uint32_t>((announce - aw) * 1e9)};
  return q;
}

}  // namespace arl::dds
