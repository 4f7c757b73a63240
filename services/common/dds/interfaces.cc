#include "services/common/dds/interfaces.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace arl::dds {

namespace {

bool isIpv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

// The IPv4 addresses of interface `name` (empty if there is none, or no such interface).
std::vector<std::string> addressesOf(const std::string& name) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  const std::unique_ptr<ifaddrs, decltype(&freeifaddrs)> owner(list, &freeifaddrs);
  std::vector<std::string> out;
  for (const ifaddrs* i = list; i; i = i->ifa_next) {
    if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET || name != i->ifa_name) continue;
    char text[INET_ADDRSTRLEN] = {0};
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if (inet_ntop(AF_INET, &sin->sin_addr, text, sizeof(text))) out.emplace_back(text);
  }
  return out;
}

}  // namespace

std::vector<std::string> interfaceWhitelist(const std::string& spec) {
  if (spec.empty() || spec == "lo" || spec == "loopback") return {"127.0.0.1"};
  if (spec == "all") return {};
  std::vector<std::string> out;
  std::stringstream in(spec);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    if (entry.empty()) continue;
    std::vector<std::string> add;
    if (isIpv4(entry)) {
      add = {entry};
    } else {
      add = addressesOf(entry);
      if (add.empty()) {
        throw std::invalid_argument(
            std::string(kInterfacesVariable) + "='" + spec + "': '" + entry +
            "' is neither an IPv4 address nor an interface with an IPv4 address on this host "
            "(use interface names, addresses, 'lo' or 'all')");
      }
    }
    for (const std::string& a : add) {
      if (std::find(out.begin(), out.end(), a) == out.end()) out.push_back(a);
    }
  }
  if (out.empty()) {
    throw std::invalid_argument(std::string(kInterfacesVariable) + "='" + spec +
                                "' names no interface");
  }
  return out;
}

std::vector<std::string> initialPeers(const std::string& spec) {
  std::vector<std::string> out;
  std::stringstream in(spec);
  std::string entry;
  while (std::getline(in, entry, ',')) {
    if (entry.empty()) continue;
    if (!isIpv4(entry)) {
      throw std::invalid_argument(std::string(kPeersVariable) + "='" + spec + "': '" + entry +
                                  "' is not an IPv4 address (host names are not resolved: a "
                                  "container not started yet has none)");
    }
    if (std::find(out.begin(), out.end(), entry) == out.end()) out.push_back(entry);
  }
  return out;
}

}  // namespace arl::dds
