<?xml version="1.0" encoding="UTF-8"?>
<!-- RSMS Fast DDS 2.9 profiles, loaded explicitly at start (platform/dds/participant.cpp).
     Participant profiles choose the network; topic profiles (one writer and one reader profile per topic) fix
     the QoS every process agrees on. The per-topic table with the reasons is in platform/docs/README.md. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- The embedded default runs on one machine: UDP on loopback only, nothing leaves the host. -->
      <transport_descriptor>
        <transport_id>rsms.udp.loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <!-- A deployment: UDP on the flight-test network interfaces only (never every interface of the host).
           The addresses below are the reference installation's (the RSMS host on the flight-test LAN); an
           installation edits them, or names its own at run time (RSMS_DDS_INTERFACES, built in code: Fast DDS
           2.9 XML takes no environment variables). -->
      <transport_descriptor>
        <transport_id>rsms.udp.deployment</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>10.61.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Default: loopback, UDP only. UDP rather than shared memory: no /dev/shm files are left behind by a
         killed process, and DDS-NOTES saw a shared-memory reader stall for good under load; it costs ~3 us. -->
    <participant profile_name="rsms.participant.loopback" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>rsms.udp.loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- A dead participant is dropped after 3 s instead of the default 20 s. -->
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Deployment: across hosts on the flight-test network, UDP only (shared memory is same-host only).
         Selected without recompiling: RSMS_DDS_PROFILE=deployment (RSMS_DDS_INTERFACES=addr[,addr] replaces the
         whitelist; RSMS_DDS_PEERS=addr[,addr] adds unicast discovery peers where multicast does not pass; a
         discovery server: RSMS_DDS_DISCOVERY_SERVER=ip:port, see platform/docs/README.md "Across hosts"). SPDP multicast
         (239.255.0.1) stays on for networks that carry it. -->
    <participant profile_name="rsms.participant.deployment">
      <rtps>
        <userTransports>
          <transport_id>rsms.udp.deployment</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- BladeState: 35 samples/s per blade. Deadline 2 trigger periods (57 ms at 7/rev, 293 rpm); liveliness
         MANUAL_BY_TOPIC (every write asserts it; DDS-NOTES: safer per-writer signal in 2.9); exclusive ownership
         so a hot backup estimation process can take over; the primary writes with a higher strength. -->
    <data_writer profile_name="rsms.BladeState.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>57000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="rsms.BladeState.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>57000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>150000000</nanosec></lease_duration>
        </liveliness>
        <ownership><kind>EXCLUSIVE</kind></ownership>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_reader>

    <!-- StereoCentroids: acquisition -> estimation, one per trigger, every one counts. Deadline 100 ms: a
         record of a lost frame closes only at the assembler timeout (60 ms after its trigger), so the gap
         between two records reaches 67 ms when a camera stalls; 100 ms is a stream that stopped (health). -->
    <data_writer profile_name="rsms.StereoCentroids.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="rsms.StereoCentroids.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
    </data_reader>

    <!-- RotorHarmonics: one per blade per revolution (5 Hz); a late joiner (the PAI) gets the last one at once. -->
    <data_writer profile_name="rsms.RotorHarmonics.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="rsms.RotorHarmonics.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_reader>

    <!-- RotorState: one per trigger instant for the whole rotor (35/s at 7/rev, up to 263/s), read by RSF control
         computers at their loop rate. RELIABLE and VOLATILE as BladeState: a late joiner wants the next state, not
         an old one; deadline 57 ms (2 trigger periods at 7/rev, 293 rpm: a stream that stopped); liveliness
         MANUAL_BY_TOPIC (every write asserts it) so a control computer sees a dead writer within 150 ms. -->
    <data_writer profile_name="rsms.RotorState.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>57000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>100000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="rsms.RotorState.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>0</sec><nanosec>57000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>0</sec><nanosec>150000000</nanosec></lease_duration>
        </liveliness>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos></topic>
    </data_reader>

    <!-- HealthStatus: on change and periodically, per component and unit; the current state for late joiners. -->
    <data_writer profile_name="rsms.HealthStatus.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <!-- one instance per component and unit: more than the default limit of 10 -->
        <resourceLimitsQos>
          <max_samples>256</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_writer>
    <data_reader profile_name="rsms.HealthStatus.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <!-- one instance per component and unit: more than the default limit of 10 -->
        <resourceLimitsQos>
          <max_samples>1024</max_samples>
          <max_instances>256</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
    </data_reader>
    <!-- SessionConfiguration: once at start; kept for late joiners (the recorder stores it with the data). -->
    <data_writer profile_name="rsms.SessionConfiguration.writer">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_writer>
    <data_reader profile_name="rsms.SessionConfiguration.reader">
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
    </data_reader>
  </profiles>
</dds>
