// ARL_DDS_INTERFACES parsing: loopback by default, names and addresses resolved, errors named.
#include "services/common/dds/interfaces.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace arl::dds {
namespace {

using Strings = std::vector<std::string>;

TEST(InterfaceWhitelist, UnsetMeansLoopbackOnly) {
  EXPECT_EQ(interfaceWhitelist(""), Strings{"127.0.0.1"});
  EXPECT_EQ(interfaceWhitelist("loopback"), Strings{"127.0.0.1"});
}

TEST(InterfaceWhitelist, AllMeansNoWhitelist) { EXPECT_TRUE(interfaceWhitelist("all").empty()); }

TEST(InterfaceWhitelist, NamesAndAddressesResolveWithoutDuplicates) {
  // "lo" as a list entry is resolved like any interface name (127.0.0.1 on every Linux host).
  EXPECT_EQ(interfaceWhitelist("lo,127.0.0.1,10.77.0.2"), (Strings{"127.0.0.1", "10.77.0.2"}));
}

TEST(InterfaceWhitelist, UnknownInterfaceIsNamedInTheError) {
  try {
    interfaceWhitelist("127.0.0.1,nosuch0");
    FAIL() << "accepted an unknown interface";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'nosuch0'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ARL_DDS_INTERFACES"), std::string::npos) << e.what();
  }
  EXPECT_THROW(interfaceWhitelist(","), std::invalid_argument);
}

TEST(InitialPeers, AddressesInOrderWithoutDuplicates) {
  EXPECT_TRUE(initialPeers("").empty());
  EXPECT_EQ(initialPeers("10.79.0.10,10.79.0.11,,10.79.0.10"),
            (Strings{"10.79.0.10", "10.79.0.11"}));
}

TEST(InitialPeers, AHostNameIsNamedInTheError) {
  try {
    initialPeers("10.79.0.10,reward");
    FAIL() << "accepted a host name";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'reward' is not an IPv4 address"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("ARL_DDS_PEERS"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace arl::dds
