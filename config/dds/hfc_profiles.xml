<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 profiles of hfc, selected by name.  Every participant profile here is loopback-only:
  builtin transports are off, shared memory opens no sockets, and UDP is whitelisted to 127.0.0.1 with
  no multicast locator.  hfc refuses at start-up any participant profile that enables the builtin
  transports or a UDP transport without an interface whitelist (common/dds/participant_factory.cpp).

  Participant profiles  hfc_shm (default), hfc_udp
  Endpoint profiles     hfc_lockstep   state, commands: the per-step critical path.  BEST_EFFORT: the protocol
                                       repairs a lost sample itself (a receiver with nothing new for a few round
                                       trips re-publishes what the other side needs; duplicates change nothing),
                                       in milliseconds, where RELIABLE waits for a heartbeat (docs/protocol.md)
                        hfc_error      virtual errors: as lockstep.  No liveliness lease and no deadline: either
                                       restarts a timer on every sample written and received (Fast DDS 2.9.1's
                                       LivelinessManager and deadline timers), and waking the timer thread
                                       twice per sample cost a third of the swarm's speed (docs/benchmarks.md).
                                       Edge health is the agent's own (AgentLockstep: no sample for
                                       dds.edge_stale_after is STALE, for dds.edge_lost_after LOST), and a dead
                                       neighbour is one whose writer is unmatched (its participant's lease)
                        hfc_record     diagnostics, telemetry: RELIABLE, KEEP_ALL, several steps per sample, so the
                                       monitor sees every step; off the critical path
                        hfc_status     agent/plant status: last value per instance, TRANSIENT_LOCAL; AUTOMATIC
                                       liveliness, for the WLP traffic that keeps every participant's lease fresh
                        hfc_lockstep_batch  dds.batched_lockstep's state and command batches: as lockstep
                        hfc_lockstep_reliable, hfc_error_reliable: the RELIABLE variants, for bench/ only
                        hfc_observe_record  hfc_topic's BEST_EFFORT reader of the record topics (reader only)
  maxInitialPeersRange is raised in code to 2N + 8 for a swarm of N UAVs.

  Measured on Fast DDS 2.9.1 (docs/dds.md): disablePositiveAcks is not used (a VOLATILE writer with a finite
  keep duration crashed, and samples were lost).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>hfc_shm_transport</transport_id>
        <type>SHM</type>
        <segment_size>16777216</segment_size>
        <port_queue_capacity>8192</port_queue_capacity>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>hfc_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- RTPS messages of at most 1400 bytes: a larger sample (a record batch, about 16 kB) is split into
             DATA_FRAGs that fit one Ethernet frame each, and a lost one is repaired alone.  Without this a
             16 kB sample left as one UDP datagram of 12 IP fragments; across a lossy link (namespaces,
             containers) one lost fragment lost it all, and 10 % loss lost 72 % of the batches.  On one
             host's loopback (dds.address 127.x) hfc raises it to 65000 bytes, one datagram per batch: nothing
             is lost on the wire there, and the fragments cost 11 % of the steps/s (common/dds/participant.hpp). -->
        <maxMessageSize>1400</maxMessageSize>
        <!-- 2 MiB socket buffers (the kernel's default is 208 kB; net.core.rmem_max caps what is granted).
             The record stream arrives in bursts of DATA_FRAGs; across a bridge the monitor's container dropped
             204 datagrams (RcvbufErrors) in a 20 s compose flight behind the default buffer, each one a repair,
             and 0 behind 2 MiB (tests/integration/docker_engine_test.py, docs/docker.md). -->
        <sendBufferSize>2097152</sendBufferSize>
        <receiveBufferSize>2097152</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>16</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="hfc_shm">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hfc_shm_transport</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="hfc_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>hfc_udp_loopback</transport_id>
        </userTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>4</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <data_writer profile_name="hfc_lockstep">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples><max_instances>64</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="hfc_lockstep">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples><max_instances>64</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- dds.batched_lockstep: the state and command batches.  As hfc_lockstep, one instance; a batch's size
         grows with the swarm (about 110 bytes per UAV), so samples are reallocated as needed. -->
    <data_writer profile_name="hfc_lockstep_batch">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="hfc_lockstep_batch">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="hfc_lockstep_reliable">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples><max_instances>64</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="hfc_lockstep_reliable">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384</max_samples><max_instances>64</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="hfc_error">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="hfc_error">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="hfc_error_reliable">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod></times>
    </data_writer>
    <data_reader profile_name="hfc_error_reliable">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>256</max_samples><max_instances>1</max_instances><max_samples_per_instance>256</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <data_writer profile_name="hfc_record">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>8192</max_samples>
          <max_instances>1</max_instances>
          <max_samples_per_instance>8192</max_samples_per_instance>
          <!-- Preallocated at creation, each of the type's maximum size (a diagnostics batch is about 47 kB);
               more are allocated as needed, up to max_samples. -->
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="hfc_record">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>524288</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>8192</max_samples_per_instance>
          <!-- Preallocated at creation, each of the type's maximum size: at 1024 a record reader took 47 MB and
               64 ms to create, so the monitor of 100 UAVs (101 of them) took 4.8 GB and 13 s before it read
               anything.  More are allocated as needed, up to max_samples. -->
          <allocated_samples>32</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- hfc_topic's reader of the record topics (docs/tools.md): BEST_EFFORT, so that an observer never holds
         samples in the RELIABLE KEEP_ALL writers' histories (a paused `hfc_topic echo hfc/diagnostics` would
         otherwise keep every batch it has not acknowledged, and the plant would wait for its acknowledgement
         at the end).  A BEST_EFFORT reader matches a RELIABLE writer.  Not used by the swarm itself. -->
    <data_reader profile_name="hfc_observe_record">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4096</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>64</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <data_writer profile_name="hfc_status">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples><max_instances>64</max_instances><max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <!-- A finite AUTOMATIC lease makes each participant's WLP assert its liveliness every 0.5 s to every
             matched participant, the discovery server included.  Without one (the virtual errors had it until
             2026-12-21), a client's lease at the server lapsed under 10 % loss, the server forgot its endpoints
             ("has no associated participant"), and the plant never matched that agent again (dds_netns_netloss
             failed 2 of 2).  Here it costs nothing: status samples come twice a second. -->
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>2</sec></lease_duration><announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="hfc_status">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples><max_instances>64</max_instances><max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>1</sec></max_blocking_time></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness><kind>AUTOMATIC</kind><lease_duration><sec>2</sec></lease_duration><announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period></liveliness>
      </qos>
    </data_reader>
  </profiles>
</dds>
