<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS transports of every process scripts/iauv starts (FASTRTPS_DEFAULT_PROFILES_FILE, unless the
  user sets it). Shared memory with 16 MiB segments, so that a camera image (0.9 MB) travels in one piece
  through the same FIFO as the small messages of its tick, instead of fragmented best-effort UDP; and UDP
  on the loopback interface only, so that DDS never leaves this machine whatever the discovery settings.
  The shared-memory health check keeps Fast DDS's default (1 s): a reader process stopped longer than that
  has its port taken for dead and what was queued in it dropped (tests/e2e/test_reproducibility.py), but
  10 s made a fresh-clone test suite lose messages and hang readers where processes are killed.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>iauv_shared_memory</transport_id>
      <type>SHM</type>
      <segment_size>16777216</segment_size>
      <maxMessageSize>4194304</maxMessageSize>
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
