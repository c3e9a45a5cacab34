"""The live view (issue 16): a mission served with `--live` is decoded by an independent client of the
Foxglove WebSocket protocol (the npm packages @foxglove/ws-protocol and @foxglove/rosmsg2-serialization,
run with node; tests/support/foxglove_client) exactly as the simulator published it: joint_states,
/tf and the camera against the mission's own bag. The mission is cut short (TRACKING may last 1.5 s)."""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
import socket
import subprocess
import threading
import time
from collections import defaultdict
from pathlib import Path

import pytest
import rclpy
from iauv_common.message_definitions import stack_typestore
from iauv_common.ros.qos import LATCHED, RELIABLE
from rclpy.context import Context
from rclpy.node import Node
from rosbags.highlevel import AnyReader
from std_msgs.msg import String

from iauv_tools.environment import REPO
from tests.e2e.test_mission_lifecycle import thread_policies
from tests.support.missions import IAUV

pytestmark = [pytest.mark.process, pytest.mark.e2e]
CLIENT = REPO / "tests" / "support" / "foxglove_client"
SHORT = """
mission: {post_completion_time: 0.5}
parameters:
  sequencer: {phases: {timeouts: {NAVIGATION: 60.0, TRACKING: 1.5, POSITIONING: 15.0, GRASPING: 10.0, LIFTING: 15.0}}}
"""
TOPICS = ("/iauv/joint_states", "/tf", "/iauv/camera/image_raw")
LATE_CLIENT_PATIENCE = 60.0  # [s] the late client gets this long to receive the description


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("foxglove_client")
    for name in ("package.json", "package-lock.json", "client.mjs"):
        shutil.copy(CLIENT / name, folder / name)
    subprocess.run(["npm", "ci", "--no-audit", "--no-fund"], cwd=folder, check=True, capture_output=True, timeout=600)
    return folder


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def live_mission(tmp_path_factory: pytest.TempPathFactory, client: Path) -> tuple[Path, str, str]:
    """A short mission served live, the client's output lines and its stderr."""
    tmp_path = tmp_path_factory.mktemp("live")
    port = free_port()
    config = tmp_path / "short.yaml"
    config.write_text(SHORT)
    out = tmp_path / "mission"
    # into files: a pipe nobody reads during the mission would fill and block the client
    seen, errors = tmp_path / "client.jsonl", tmp_path / "client.err"
    with open(seen, "w") as stdout, open(errors, "w") as stderr:
        viewer = subprocess.Popen(
            ["node", "client.mjs", f"ws://127.0.0.1:{port}", "600", *TOPICS], cwd=client, stdout=stdout, stderr=stderr
        )
    command = [IAUV, "mission", "--live", str(port), "--config", str(config), "--out", str(out), "--quiet"]
    result = subprocess.run([*command, "--no-report", "--seed", "7"], capture_output=True, text=True, timeout=900)
    viewer.send_signal(signal.SIGTERM)
    viewer.wait(timeout=30)
    assert (out / "mission.json").is_file(), result.stderr[-3000:]
    return out, seen.read_text(), errors.read_text()


def test_an_independent_client_decodes_a_live_mission_as_the_simulator_published_it(
    live_mission: tuple[Path, str, str],
) -> None:
    out, output, errors = live_mission
    lines = [json.loads(line) for line in output.splitlines()]
    by_topic = defaultdict(list)
    for line in lines:
        by_topic[line["topic"]].append(line)
    assert set(by_topic) == set(TOPICS), (set(by_topic), errors[-2000:])
    assert {line["encoding"] for line in lines} == {"cdr"}
    assert by_topic["/iauv/joint_states"][0]["schema"] == "sensor_msgs/msg/JointState"

    store = stack_typestore()
    recorded: dict[str, dict] = defaultdict(dict)
    with AnyReader([out / "bag"], default_typestore=store) as reader:
        connections = [c for c in reader.connections if c.topic in TOPICS]
        for connection, _, raw in reader.messages(connections=connections):
            message = reader.deserialize(raw, connection.msgtype)
            if connection.topic == "/tf":
                for t in message.transforms:
                    key = (t.header.stamp.sec * 10**9 + t.header.stamp.nanosec, t.child_frame_id)
                    recorded["/tf"][key] = t
            else:
                stamp = message.header.stamp.sec * 10**9 + message.header.stamp.nanosec
                recorded[connection.topic][stamp] = message
    joints = by_topic["/iauv/joint_states"]
    assert len(joints) > 100
    for line in joints:
        message = recorded["/iauv/joint_states"][line["stamp"]]
        assert line["name"] == list(message.name) and line["position"] == list(message.position)
    images = by_topic["/iauv/camera/image_raw"]
    assert images
    for line in images:
        message = recorded["/iauv/camera/image_raw"][line["stamp"]]
        assert (line["width"], line["height"], line["image_encoding"]) == (
            message.width,
            message.height,
            message.encoding,
        )
        assert line["sha256"] == hashlib.sha256(bytes(message.data)).hexdigest()
    children = set()
    for line in by_topic["/tf"]:
        for t in line["transforms"]:
            message = recorded["/tf"][(t["stamp"], t["child"])]
            assert t["parent"] == message.header.frame_id
            translation = [
                message.transform.translation.x,
                message.transform.translation.y,
                message.transform.translation.z,
            ]
            assert t["translation"] == translation
            children.add(t["child"])
    assert {"ground_truth/base_link", "object", "odom", "base_link"} <= children  # simulator and navigation


def layout_paths(layout: dict) -> list[str]:
    """Every topic or message path the layout's panels name."""
    found = []

    def walk(value: object, key: str = "") -> None:
        if isinstance(value, dict):
            for k, v in value.items():
                walk(v, k)
        elif isinstance(value, list):
            for v in value:
                walk(v, key)
        elif isinstance(value, str) and key in ("value", "topic", "imageTopic", "calibrationTopic"):
            found.append(value)

    walk(layout["configById"])
    for panel in layout["configById"].values():
        found += [t for t in panel.get("topics", {})]
    return found


def test_the_foxglove_layout_names_topics_and_fields_a_mission_records(live_mission: tuple[Path, str, str]) -> None:
    layout = json.loads((REPO / "docs" / "foxglove" / "iauv-layout.json").read_text())
    out = live_mission[0]
    with AnyReader([out / "bag"], default_typestore=stack_typestore()) as reader:
        first = {}
        for connection in reader.connections:
            for c, _, raw in reader.messages(connections=[connection]):
                first[c.topic] = reader.deserialize(raw, c.msgtype)
                break
    for path in layout_paths(layout):
        topic, _, field_path = path.partition(".")
        assert topic in first, f"{path}: no such topic in a mission's bag"
        value = first[topic]
        for part in filter(None, field_path.replace("]", "").replace("[", ".").split(".")):
            value = value[int(part)] if part.isdigit() else getattr(value, part)


def test_a_late_client_gets_the_latched_description_and_an_unwatched_topic_costs_nothing(
    client: Path, tmp_path: Path
) -> None:
    """`scripts/iauv live` attached to a graph of a latched description and a 200 Hz stream: a client
    connecting seconds later still receives the description (the bridge subscribes afresh), and the
    stream, which no client watches, is never subscribed to, so nothing of it is forwarded. The stream
    goes on until the client has the description (the bridge finds new topics twice a second, and a
    loaded machine once took longer than the 2.5 s a client used to listen for: nothing arrived). The
    server runs at SCHED_BATCH, every thread of it."""
    context = Context()
    rclpy.init(context=context)
    node = Node("graph", context=context)
    description = node.create_publisher(String, "/late/robot_description", LATCHED)
    stream = node.create_publisher(String, "/late/stream", RELIABLE)
    description.publish(String(data="<robot name='late'/>"))
    port = free_port()
    live = subprocess.Popen([IAUV, "live", str(port)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines: list[str] = []
    try:
        sent, started = 0, time.monotonic()
        viewer = None
        while time.monotonic() < started + LATE_CLIENT_PATIENCE:
            stream.publish(String(data=f"{sent}"))
            sent += 1
            if viewer is None and time.monotonic() > started + 3.0:  # seconds after the bridge came up
                viewer = subprocess.Popen(
                    [
                        "node",
                        "client.mjs",
                        f"ws://127.0.0.1:{port}",
                        str(LATE_CLIENT_PATIENCE),
                        "/late/robot_description",
                    ],
                    cwd=client,
                    stdout=subprocess.PIPE,
                    text=True,
                )
                reader = threading.Thread(target=lambda v=viewer: lines.extend(v.stdout), daemon=True)
                reader.start()
            if lines and sent > 500:
                break
            time.sleep(0.005)
        assert viewer is not None
        viewer.terminate()
        viewer.wait(timeout=30)
        reader.join(timeout=30)
        seen = "".join(lines)
        policies = thread_policies(live.pid)
    finally:
        live.send_signal(signal.SIGINT)
        log, _ = live.communicate(timeout=30)
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    topics = [json.loads(line)["topic"] for line in seen.splitlines()]
    assert "/late/robot_description" in topics, (seen, log)
    assert sent > 500
    forwarded = int(log.split("[live] forwarded ")[1].split()[0])
    assert 1 <= forwarded <= 2, log  # the description (once more if the client's subscription was renewed)
    assert policies == {os.SCHED_BATCH}, policies  # every thread of the server (iauv_tools.scheduling)
