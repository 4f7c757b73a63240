<?xml version="1.0" encoding="UTF-8"?>
<!-- ARL across routed networks without a Discovery Server: Simple discovery by unicast to a fixed
     list of peers, multicast off. List every ARL host (this one included does no harm); replace
     the addresses, and 10.20.1.11 by this host's. A host not listed is found only if it lists
     one that is. Ports: 7410-7500/udp (domain 0) between every pair of hosts. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>arl_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>10.20.1.11</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="arl_initial_peers" is_default_profile="true">
      <rtps>
        <builtin>
          <!-- an empty unicast locator list replaces the multicast metatraffic (no multicast) -->
          <metatrafficUnicastLocatorList><locator/></metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>10.20.1.11</address></udpv4></locator>
            <locator><udpv4><address>10.20.1.12</address></udpv4></locator>
            <locator><udpv4><address>10.20.2.21</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports><transport_id>arl_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
