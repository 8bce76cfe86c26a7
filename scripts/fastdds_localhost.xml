<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profile of the Sixton stack: talk on this host only (loopback UDP), so that no
     socket is opened on another interface. ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST alone limits
     discovery but still binds every interface. scripts/env.sh points
     FASTDDS_DEFAULT_PROFILES_FILE here unless SIXTON_NETWORK=any (leaving the host on purpose).
     - Loopback UDP only, no shared memory: measured by scripts/bench_transport.py (the figures in
       docs/results.md, "Fast DDS transport"): with shared memory a stopped or killed reader held
       a writer's publish() up for up to 2 s in 3 of 10 runs (the controller's failsafe test then
       heard nothing for 1.5 s: 2 of ~60 runs failed), with UDP in 0 of 10 (worst 13 ms); UDP
       costs about 0.2 ms of state -> command latency and 15 % of lockstep speed, and loses no
       recorded sample either. A flight stack takes the bounded hold-up. The SHM descriptor below
       stays defined (unused) for that comparison: 4 MB segment, since with the default 512 kB a
       recorder stopped for 1 s held the lockstep loop up.
     - Lost samples repaired within a 100 ms heartbeat (default 3 s): a reader that fell behind (the
       recorder, niced, on a busy machine) drops samples at the transport; with a 3 s heartbeat
       the writers of a lockstep run (about 650 samples/s, history 1000) had forgotten them before
       the repair was asked for, and a CI run lost state 213. A 10 ms heartbeat, tried first,
       made the controller's failsafe late when its simulator was stopped (SIGSTOP: a reliable
       reader that no longer acknowledges) in 1 of 3 runs of tests/test_mpc_node.py; 100 ms
       passed it. README.md, "Topics", has the whole story. -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>sixton_loopback_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>sixton_shm</transport_id>
        <type>SHM</type>
        <segment_size>4194304</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="sixton_localhost" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>sixton_loopback_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <!-- a participant announces itself every 250 ms (default 3 s): measured, a lifecycle
                 call from the orchestrator to a just-started controller waited for the next
                 announcement in most runs (3.7 s instead of 1.1 s of a lockstep run's start-up) -->
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="sixton_localhost_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="sixton_localhost_reader" is_default_profile="true">
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
