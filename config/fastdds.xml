<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS transports of every process scripts/iauv starts (FASTRTPS_DEFAULT_PROFILES_FILE, unless the
  user sets it). Shared memory with 16 MiB segments, so that a camera image (0.9 MB) travels in one piece
  through the same FIFO as the small messages of its tick, instead of fragmented best-effort UDP; and UDP
  on the loopback interface only, so that DDS never leaves this machine whatever the discovery settings.
  The shared-memory health check gives a reader process 10 s (Fast DDS's default: 1 s) to service its port
  before the port is taken for dead and regenerated, which drops everything queued in it: a stack stopped
  for 1.5 s on a loaded machine lost a lockstep tick that way, and nothing answered it. A stalled reader
  keeps what was sent to it for longer than the stack's command writers stay alive by liveliness
  (iauv_common.ros.qos.COMMAND_LIVELINESS_LEASE, 2 s); a crashed one is found at once by its lock files
  (tests/workspace/test_fastdds_profile.py).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>iauv_shared_memory</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
      <maxMessageSize>4194304</maxMessageSize>
      <healthy_check_timeout_ms>10000</healthy_check_timeout_ms>
    </transport_descriptor>
    <transport_descriptor>
      <transport_id>iauv_udp_loopback</transport_id>
      <type>UDPv4</type>
      <interfaceWhiteList>
        <address>127.0.0.1</address>
      </interfaceWhiteList>
    </transport_descriptor>
  </transport_descriptors>
  <participant profile_name="iauv_participant" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>iauv_shared_memory</transport_id>
        <transport_id>iauv_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
