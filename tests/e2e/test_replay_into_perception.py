"""Replaying a mission bag's camera topics (with /clock from the bag) into a fresh pose-estimation node
reproduces the estimates the mission recorded, frame by frame (matched by image stamp). The replay starts
once the pose estimator has subscribed to both topics: after a fixed 2 s the first 1.4-2.3 s of frames
were lost on a loaded machine, whose discovery took longer."""

from __future__ import annotations

import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
from iauv_common.message_definitions import stack_typestore

from iauv_tools.bags.read import iter_messages
from iauv_tools.environment import INSTALL
from tests.support.missions import IAUV, MissionRunner

pytestmark = [pytest.mark.process, pytest.mark.e2e]

POSE = "/iauv/perception/object_pose"


def estimates(bag: Path) -> dict[int, np.ndarray]:
    store = stack_typestore()
    found = {}
    for message in iter_messages(bag, {POSE}):
        pose = store.deserialize_cdr(message.data, message.msgtype)
        stamp = pose.header.stamp.sec * 10**9 + pose.header.stamp.nanosec
        p = pose.pose.pose.position
        found[stamp] = np.array([p.x, p.y, p.z])
    return found


def test_replayed_camera_images_give_the_recorded_pose_estimates(missions: MissionRunner, tmp_path: Path) -> None:
    run = missions("ideal", 0.25)
    bag = run["out"] / "bag"
    recorded = estimates(bag)
    assert len(recorded) > 50, "the mission saw the object in too few frames to compare"
    node = subprocess.Popen(
        [
            str(INSTALL / "lib" / "iauv_perception" / "pose_estimation"),
            "--ros-args",
            "-r",
            "__ns:=/iauv",
            "-p",
            "use_sim_time:=true",
            *(
                a
                for name in ("perception", "object", "stack_node")
                for a in ("--params-file", str(run["out"] / "params" / f"{name}.yaml"))
            ),
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    replayed_bag = tmp_path / "replayed"
    recorder = subprocess.Popen(
        [IAUV, "record", "--use-sim-time", "-o", str(replayed_bag), POSE],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        time.sleep(3.0)
        replay = subprocess.run(
            [
                IAUV,
                "replay",
                str(bag),
                "--clock",
                "--rate",
                "1",
                "--wait-for-subscribers",  # the pose estimator's: discovery on a loaded machine took over 2 s
                "--delay",
                "1",
                "--topics",
                "/iauv/camera/image_raw",
                "/iauv/camera/camera_info",
            ],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert replay.returncode == 0, replay.stderr
        time.sleep(1.0)
    finally:
        recorder.send_signal(signal.SIGINT)
        recorder.wait(30)
        node.send_signal(signal.SIGINT)
        node.wait(30)
    reproduced = estimates(replayed_bag)
    common = sorted(set(recorded) & set(reproduced))
    assert len(common) >= 0.9 * len(recorded), f"{len(common)} of {len(recorded)} estimates reproduced"
    errors = np.array([np.linalg.norm(recorded[s] - reproduced[s]) for s in common])
    assert errors.max() < 1e-3, f"largest difference {errors.max() * 1e3:.3f} mm"
