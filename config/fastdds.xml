<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS transports of every process scripts/iauv starts (FASTRTPS_DEFAULT_PROFILES_FILE, unless the
  user sets it). Shared memory with 16 MiB segments, so that a camera image (0.9 MB) travels in one piece
  through the same FIFO as the small messages of its tick, instead of fragmented best-effort UDP; and UDP
  on the loopback interface only, so that DDS never leaves this machine whatever the discovery settings.
  The shared-memory health check keeps Fast DDS's default (1 s): a reader process stopped longer than that
  has its port taken for dead and what was queued in it dropped (tests/e2e/test_reproducibility.py), but
  10 s made a fresh-clone test suite lose messages and hang readers where processes are killed.
  Discovery: a participant that learns of a newer one from the newer one's announcements does not answer
  it; the newer one learns of it (and can match its endpoints) only at its next announcement. Fast DDS
  announces 5 times 100 ms apart at creation, then every 3 s, so processes started more than half a
  second apart (a mission's are, by the seconds their imports take) waited up to 3 s for each other:
  a mission's first tick came 4.3-4.9 s after its start, 1.6 s with 5 s of initial announcements
  (docs/architecture.md, "Start-up"). The announcement every second after that bounds the wait of a
  process that joins later (a live view, a test's probe) to a second.
  Writers: a reliable writer learns that its readers have a sample only from the acknowledgement they
  send in answer to its heartbeat, and Fast DDS's writers send one every 3 s once no sample is waiting
  to go (a heartbeat rides on a sample only when the history is full). So a process's flush at
  shutdown (iauv_common.ros.spinning.flush_publishers) waited for the next heartbeat, up to its 2 s
  FLUSH_TIMEOUT: the stop of the simulator and the stack took 1.20-1.52 s, 0.43-0.53 s with a
  heartbeat every 100 ms (docs/architecture.md, "The end of a run"). The same period bounds how long
  a reliable reader that missed a sample waits for it to be sent again.
  Every sample a reliable writer sends to a reader in another process starts that reader's NACK
  suppression timer, and with Fast DDS's default duration (0) each start wakes the participant's
  event thread (dds.ev), which runs it at once: about 30 wakes a tick in the simulator and as many in
  the container. For 50 ms a reader's NACK of a sample just sent is ignored (it asks again at the next
  heartbeat, 100 ms at most), and one timer start serves the samples of 5 ticks: the simulator's and
  the container's context switches fell by a third and a half, the lockstep ratio while stepping rose
  from 0.83 to 0.92 (3 alternated pairs, docs/architecture.md, "Fast DDS's writers").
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
      <builtin>
        <discovery_config>
          <initialAnnouncements>
            <count>50</count>
            <period><nanosec>100000000</nanosec></period>
          </initialAnnouncements>
          <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
        </discovery_config>
      </builtin>
      <userTransports>
        <transport_id>iauv_shared_memory</transport_id>
        <transport_id>iauv_udp_loopback</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
  <data_writer profile_name="iauv_writer" is_default_profile="true">
    <times>
      <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      <nackSupressionDuration><sec>0</sec><nanosec>50000000</nanosec></nackSupressionDuration>
    </times>
  </data_writer>
</profiles>
