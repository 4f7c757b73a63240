// Which network interfaces a participant's UDP transport may use. Local stays local: unless told
// otherwise, a participant binds to loopback only, so `arl run` and every test can neither
// discover nor be discovered by an experiment elsewhere on the lab's network. A deployment over
// several hosts names its interfaces in ARL_DDS_INTERFACES (or picks transports in an XML
// profile, which wins over this).
#pragma once

#include <string>
#include <vector>

namespace arl::dds {

// The environment variable read by participantQos().
inline constexpr const char* kInterfacesVariable = "ARL_DDS_INTERFACES";

// The IPv4 addresses for Fast DDS's interface whitelist, from a spec:
//   ""  or "lo" or "loopback"  -> {"127.0.0.1"}
//   "all"                      -> {} (no whitelist: every interface, Fast DDS's own default)
//   "eth0,10.77.0.2"           -> the IPv4 addresses of each named interface, and each address
// Throws std::invalid_argument naming the entry that is neither an IPv4 address nor an interface
// with an IPv4 address on this host.
std::vector<std::string> interfaceWhitelist(const std::string& spec);

// Discovery by unicast to fixed addresses (Fast DDS's initial peers), for networks that carry no
// multicast where a Discovery Server cannot be used: DDS Security needs Fast DDS 2.10 for that,
// so the secure compose variant lists its services' addresses here.
inline constexpr const char* kPeersVariable = "ARL_DDS_PEERS";

// The IPv4 addresses of a comma-separated ARL_DDS_PEERS spec ("" -> none). Throws
// std::invalid_argument naming an entry that is not an IPv4 address.
std::vector<std::string> initialPeers(const std::string& spec);

}  // namespace arl::dds
