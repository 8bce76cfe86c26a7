<?xml version="1.0" encoding="UTF-8" ?>
<!-- Fast DDS profile of the Sixton stack when it leaves the host on purpose (SIXTON_NETWORK=any:
     simulator and flight computer apart). scripts/env.sh points FASTDDS_DEFAULT_PROFILES_FILE here.
     - UDPv4 only: shared memory would bypass the network between two namespaces of one host.
     - Fast repair of lost samples: the streams are reliable (lockstep and the recorder need every
       sample) and reliable delivery is in order, so one lost packet holds back every later state
       until it is re-sent. Fast DDS asks for repairs on the writer's heartbeat, 3 s by default:
       measured across a veth link with 5 % loss, that kept the controller in its stale-state
       failsafe for almost the whole flight. A 5 ms heartbeat bounds the hold to about a period. -->
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>sixton_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="sixton_network" is_default_profile="true">
      <rtps>
        <userTransports>
          <transport_id>sixton_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
    <data_writer profile_name="sixton_network_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="sixton_network_reader" is_default_profile="true">
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
