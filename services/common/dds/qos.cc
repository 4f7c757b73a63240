#include "services/common/dds/qos.h"

#include <cstdlib>
#include <memory>
#include <stdexcept>

#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include "services/common/dds/interfaces.h"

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
  // A newly matched reader gets the history (a worker's announcement, a pending query) after
  // the first heartbeat / acknack exchange: 12 ms and 70 ms by default, 2 ms here.
  q.reliable_writer_qos().times.initialHeartbeatDelay = {0, 2000000};
  q.reliability().max_blocking_time = {5, 0};
  return q;
}

fd::DataReaderQos readerQos(TopicClass c) {
  fd::DataReaderQos q;
  classQos(q, c);
  q.reliable_reader_qos().times.initialAcknackDelay = {0, 2000000};
  return q;
}

Transport transportFromName(const std::string& name) {
  if (name.empty() || name == "UDPv4") return Transport::kUdp;
  if (name == "DEFAULT") return Transport::kUdpAndShm;
  if (name == "SHM") return Transport::kShm;
  throw std::invalid_argument("FASTDDS_BUILTIN_TRANSPORTS='" + name +
                              "': ARL understands UDPv4 (its default), DEFAULT (UDPv4 + shared "
                              "memory) and SHM");
}

fd::DomainParticipantQos participantQos(const std::string& name, double lease_seconds) {
  // The factory's default carries the XML default participant profile, if one was loaded. Fast
  // DDS 2.9 loads FASTRTPS_DEFAULT_PROFILES_FILE lazily, in the first create_participant: load it
  // now, or the default read here is the built-in one and a profile's transports are ignored.
  auto* factory = fd::DomainParticipantFactory::get_instance();
  factory->load_profiles();
  fd::DomainParticipantQos q = factory->get_default_participant_qos();
  q.name(name);
  // A profile that chose its own transports wins; otherwise the environment decides. UDP is the
  // default because a process killed while it held a Fast DDS 2.9 shared-memory port can stall
  // the discovery of participants started after it (eProsima/Fast-DDS#1144, #2003).
  if (q.transport().use_builtin_transports && q.transport().user_transports.empty()) {
    const char* env = std::getenv("FASTDDS_BUILTIN_TRANSPORTS");
    const Transport t = transportFromName(env ? env : "");
    // Loopback only unless ARL_DDS_INTERFACES names others (interfaces.h): local stays local.
    const char* ifaces = std::getenv(kInterfacesVariable);
    const std::vector<std::string> whitelist = interfaceWhitelist(ifaces ? ifaces : "");
    if (t != Transport::kUdpAndShm || !whitelist.empty()) {
      q.transport().use_builtin_transports = false;
      if (t != Transport::kShm) {
        const char* drop = std::getenv("ARL_TEST_DROP_PERCENT");
        if (drop && *drop) {
          // Fault injection for tests: Fast DDS's test UDP transport drops this percentage of
          // every kind of RTPS message (data, heartbeats, acknacks, discovery) it sends.
          auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
          const int percent = std::stoi(drop);
          if (percent < 0 || percent > 100) {
            throw std::invalid_argument("ARL_TEST_DROP_PERCENT='" + std::string(drop) +
                                        "': a percentage, 0 to 100");
          }
          lossy->percentageOfMessagesToDrop = static_cast<uint8_t>(percent);
          lossy->interfaceWhiteList = whitelist;
          q.transport().user_transports.push_back(lossy);
        } else {
          auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
          udp->interfaceWhiteList = whitelist;
          q.transport().user_transports.push_back(udp);
        }
      }
      if (t != Transport::kUdp) {
        q.transport().user_transports.push_back(
            std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
      }
    }
  }
  // Initial peers (ARL_DDS_PEERS): announcements go by unicast to each address, on the
  // well-known ports of its first participants (port 0: Fast DDS fills them in), and multicast
  // is off: one unicast metatraffic locator (any address of the allowed interfaces, the
  // well-known port) replaces Fast DDS's default multicast and unicast ones, as in
  // deploy/profiles/initial-peers.xml. Discovery then rests on the list alone.
  if (const char* peers = std::getenv(kPeersVariable)) {
    const std::vector<std::string> addresses = initialPeers(peers);
    for (const std::string& address : addresses) {
      eprosima::fastrtps::rtps::Locator_t peer;
      peer.kind = LOCATOR_KIND_UDPv4;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, address);
      q.wire_protocol().builtin.initialPeersList.push_back(peer);
    }
    if (!addresses.empty()) {
      eprosima::fastrtps::rtps::Locator_t any;
      any.kind = LOCATOR_KIND_UDPv4;
      q.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(any);
    }
  }
  const auto whole = static_cast<int32_t>(lease_seconds);
  const auto nanos = static_cast<uint32_t>((lease_seconds - whole) * 1e9);
  q.wire_protocol().builtin.discovery_config.leaseDuration = {whole, nanos};
  const double announce = lease_seconds / 3.0;
  const auto aw = static_cast<int32_t>(announce);
  q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {
      aw, static_cast<uint32_t>((announce - aw) * 1e9)};
  // Processes of one experiment start within milliseconds of each other: announce every 20 ms
  // at first (Fast DDS: 5 x 100 ms), so that they find each other in tens of milliseconds.
  q.wire_protocol().builtin.discovery_config.initial_announcements.count = 10;
  q.wire_protocol().builtin.discovery_config.initial_announcements.period = {0, 20000000};
  return q;
}

}  // namespace arl::dds
