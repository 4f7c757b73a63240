<?xml version="1.0" encoding="UTF-8"?>
<!-- The reward service's host when the expert rates from across the internet: a TCPv4 listener on
     port 7450 announced with the public address (wan_addr, NAT forwarded to this host), next to UDP
     for the lab's LAN. Replace 203.0.113.10 (public) and 192.168.10.11 (LAN). Open 7450/tcp inbound
     only. Plain TCP is not encrypted: tunnel it (WireGuard, SSH) or use DDS Security. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>arl_wan_tcp</transport_id>
        <type>TCPv4</type>
        <listening_ports><port>7450</port></listening_ports>
        <wan_addr>203.0.113.10</wan_addr>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>arl_lan_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>192.168.10.11</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="arl_tcp_server" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>arl_wan_tcp</transport_id>
          <transport_id>arl_lan_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
