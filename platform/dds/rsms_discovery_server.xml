<?xml version="1.0" encoding="UTF-8" ?>
<!-- The Fast DDS discovery server of a flight-test network without multicast (platform/docs/README.md, "Across
     hosts"). Run it on one computer of the network, usually the estimation computer:
         fastdds discovery -x platform/dds/rsms_discovery_server.xml
     and give every rsms process RSMS_DDS_PROFILE=deployment, RSMS_DDS_INTERFACES=<its address> and
     RSMS_DDS_DISCOVERY_SERVER=10.61.0.1:11811.
     The server, like every rsms participant, must whitelist the flight-test interface: Fast DDS 2.9 sends to a
     participant on its own host through 127.0.0.1, where a whitelisted participant does not listen (Fast DDS
     issue 3285), so a server without a whitelist never reaches the rsms processes on its own computer.
     The address is the reference installation's (the estimation computer, 10.61.0.1, port 11811); an
     installation edits the two addresses below. Server id 0: the GUID prefix is Fast DDS's for id 0, which is
     what a client expects for the first server of RSMS_DDS_DISCOVERY_SERVER. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>rsms.udp.discovery</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.61.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="rsms.discovery.server" is_default_profile="true">
      <rtps>
        <name>rsms-discovery-server</name>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>rsms.udp.discovery</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>SERVER</discoveryProtocol>
            <!-- As the rsms participants: a dead client is dropped after 3 s. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>10.61.0.1</address>
                <port>11811</port>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
