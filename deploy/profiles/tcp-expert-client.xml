<?xml version="1.0" encoding="UTF-8"?>
<!-- The remote expert (arl-expert) across the internet: TCPv4 only, connecting out to the reward
     service's host at 203.0.113.10:7450 (tcp-expert-server.xml). Needs no inbound port: the
     expert's firewall or NAT only has to allow the outgoing connection. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>arl_wan_tcp</transport_id>
        <type>TCPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="arl_tcp_client" is_default_profile="true">
      <rtps>
        <builtin>
          <initialPeersList>
            <locator>
              <tcpv4>
                <address>203.0.113.10</address>
                <!-- no logical <port>: the server sets no unicast locators of its own -->
                <physical_port>7450</physical_port>
              </tcpv4>
            </locator>
          </initialPeersList>
        </builtin>
        <userTransports><transport_id>arl_wan_tcp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
