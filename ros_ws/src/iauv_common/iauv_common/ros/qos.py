"""The QoS profiles of the contract (docs/interfaces.md, "QoS").

Sensor data is published with qos_profile_sensor_data and read with it too: best effort matches
both best-effort and reliable publishers of any simulator. joint_states is the tick: the simulator
publishes it reliable (a reliable publisher serves best-effort readers as well) and the stack reads it
best effort, so that a simulator publishing it best effort is still understood. Commands and the
stack's own topics are reliable; latched data (robot_description, the a-priori grasp plan, the
simulator's info, readiness) is transient local.

The stack's command publishers also offer AUTOMATIC liveliness with a lease (COMMAND): DDS then tells
a reader within about a lease that a writer's process died (it stops asserting its liveliness), while a
writer that is only slow stays alive. A lockstep simulator awaits a live controller longer than one it
cannot tell is alive (docs/interfaces.md, "Stepping"). A lease offered is compatible with a reader that
requests none, so every reader of contract v1 still matches.
"""

from __future__ import annotations

from rclpy.duration import Duration
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    LivelinessPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)

SENSOR = qos_profile_sensor_data
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST)
# What a reliable publisher keeps for a reader that falls behind (the recorder writing a chunk on a
# busy machine): a reliable KEEP_LAST writer overwrites what a reader has not acknowledged, and with
# 10 samples a mission's bag lost 24 consecutive ticks of every topic (two missions on 2 cores).
# History depth is no part of QoS matching, so readers keep theirs (iauv_common.ros.lean_node).
RELIABLE_PUBLISHER_DEPTH = 1000
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
# A latched topic with one sample per publisher (stack/node_ready): a keyless topic has one instance, so
# the reader's history must hold a sample of every publisher.
LATCHED_PER_PUBLISHER = QoSProfile(
    depth=64, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)
# [s, wall] offered by the stack's command publishers: twice the longest stall of a whole stack seen on a
# loaded 2-core machine (1 s), so that a slow stack stays alive; a dead one is known within about a lease.
COMMAND_LIVELINESS_LEASE = 2.0
COMMAND = QoSProfile(
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    history=HistoryPolicy.KEEP_LAST,
    liveliness=LivelinessPolicy.AUTOMATIC,
    liveliness_lease_duration=Duration(seconds=COMMAND_LIVELINESS_LEASE),
)
# A reader that only watches the liveliness of a topic's writers: a requested lease matches the writers
# that offer one at most as long (a writer offering none is not matched, and so never taken for dead).
# Fast DDS judges a writer by the reader's requested lease (requested 10 s against an offered 1 s, a
# killed writer was reported after 9 s), hence the same lease.
LIVELINESS_WATCH = QoSProfile(
    depth=1,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    liveliness=COMMAND.liveliness,
    liveliness_lease_duration=COMMAND.liveliness_lease_duration,
)
