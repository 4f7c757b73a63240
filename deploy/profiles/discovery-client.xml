<?xml version="1.0" encoding="UTF-8"?>
<!-- ARL across routed networks or containers: no multicast; every participant is a client of the
     Fast DDS Discovery Server (started with `fast-discovery-server -i 0 -l 10.20.0.5 -p 11811`).
     Equivalent to ROS_DISCOVERY_SERVER=10.20.0.5:11811 plus ARL_DDS_INTERFACES. Replace
     10.20.0.5 by the server's address and 10.20.1.11 by this host's (one file per host).
     Ports: 11811/udp on the server; 7410-7500/udp (domain 0 unicast) between every pair of hosts. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>arl_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>10.20.1.11</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="arl_discovery_client" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <!-- "DS" + server id 0 + "_EPROSIMA": the prefix of `fast-discovery-server -i 0` -->
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>10.20.0.5</address><port>11811</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
        <userTransports><transport_id>arl_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
