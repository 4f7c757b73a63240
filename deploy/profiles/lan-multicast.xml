<?xml version="1.0" encoding="UTF-8"?>
<!-- ARL on one LAN: Simple discovery over multicast (Fast DDS's default), UDP on the LAN interface
     only. Every host loads it with FASTRTPS_DEFAULT_PROFILES_FILE; replace 192.168.10.11 by this
     host's address on the LAN (one file per host), or use ARL_DDS_INTERFACES=<iface> instead.
     Ports (domain 0): 7400 (multicast 239.255.0.1) and 7410-7500 UDP on the LAN. docs/DEPLOY.md -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>arl_lan_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>192.168.10.11</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="arl_lan" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>arl_lan_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
