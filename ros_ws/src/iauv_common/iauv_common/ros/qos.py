"""The QoS profiles of the contract (docs/interfaces.md, "QoS").

Sensor data is published with qos_profile_sensor_data and read with it too: best effort matches
both best-effort and reliable publishers of any simulator. joint_states is the tick: the simulator
publishes it reliable (a reliable publisher serves best-effort readers as well) and the stack reads it
best effort, so that a simulator publishing it best effort is still understood. Commands and the
stack's own topics are reliable; latched data (robot_description, the a-priori grasp plan, the
simulator's info, readiness) is transient local.
"""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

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
