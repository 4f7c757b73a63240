// QoS by topic class (DESIGN §2), set explicitly on both ends because a default Fast DDS 2.9
// DataReader is BEST_EFFORT and VOLATILE. Each preset is also a named XML profile
// (deploy/fastdds-profiles.xml): when FASTRTPS_DEFAULT_PROFILES_FILE loads a profile of that name,
// it replaces the compiled-in preset, so a deployment tunes QoS without recompiling.
#pragma once

#include <string>

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace arl::dds {

enum class TopicClass {
  kWork,    // requests, results, ratings: RELIABLE, KEEP_ALL, nothing may be dropped
  kQuery,   // RewardQuery: RELIABLE, TRANSIENT_LOCAL, one instance per query
  kState,   // statuses: RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
  kWorker,  // WorkerStatus: as kState, with an AUTOMATIC liveliness lease
};

// The XML profile name of a topic class ("arl_work", "arl_query", "arl_state", "arl_worker").
std::string profileName(TopicClass c);

eprosima::fastdds::dds::DataWriterQos writerQos(TopicClass c);
eprosima::fastdds::dds::DataReaderQos readerQos(TopicClass c);

// The transports a participant uses, named as Fast DDS >= 2.12's FASTDDS_BUILTIN_TRANSPORTS
// (which 2.9 itself ignores, so ARL reads it): "UDPv4" (also when unset), "DEFAULT" (UDPv4 and
// shared memory) or "SHM". Throws std::invalid_argument naming the accepted values.
enum class Transport { kUdp, kUdpAndShm, kShm };
Transport transportFromName(const std::string& name);

// Participant QoS: the factory default (an XML default profile applies), a short lease so a
// killed process is noticed within seconds, not 20 s, and the transports above unless the XML
// profile chose its own. Their UDP binds to loopback only unless ARL_DDS_INTERFACES names other
// interfaces (interfaces.h); throws std::invalid_argument for an unknown interface.
eprosima::fastdds::dds::DomainParticipantQos participantQos(const std::string& name,
                                                            double lease_seconds);

}  // namespace arl::dds
