"""Recorder throughput and replay timing, on the bag source of the tests (tests/support/bag_source.py).

Throughput: the source publishes its simulator-like traffic (640x480 rgb8 images at 10 Hz of its sim
time, IMU and joint states at 100 Hz, ...) as fast as the speed factor asks; the recorder's figures are
what reached the bag per wall second while the source published (measured from its first tick to its
last, which a loaded machine makes longer than the nominal duration / speed), and whether anything was
lost; its CPU per MB (from the end of its own start-up, before the source starts, to its exit: the
topics' discovery and subscriptions, the recording and the bag's end; less what a recorder that
records nothing uses over as long, its shut-down included) beside mcap.Writer's writing the same
messages in one process, the messages already in memory (the least of its runs in several fresh
processes, with glibc's allocator as it comes and tuned to keep its buffers on the heap).
Replay timing: a recorded bag is replayed at rate 1 while a subscriber process notes when each IMU
message arrives; the figure is the deviation of each received inter-message time from the recorded one
(log times), p50, p99 and max.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from mcap.writer import CompressionType, Writer

from iauv_tools.bags.read import RecordedMessage, iter_messages, summarise
from iauv_tools.environment import REPO

IAUV = str(REPO / "scripts" / "iauv")
SPEED = 4.0  # source sim seconds per wall second: 40 images/s, 37 MB/s offered
DURATION = 20.0  # [s] of source sim time
# The reference, mcap.Writer, runs WRITER_RUNS times in each of WRITER_PROCESSES fresh processes, with
# glibc's allocator as it comes and with HEAP_ALLOCATOR. Its cost depends on where its growing chunk
# buffers come from: mapped afresh for each chunk (the pages faulted in anew, which costs much more on
# a VM that hands free memory back to its host), or kept on the heap. As it comes, a run costs either
# about 0.5-0.7 ms/MB or twice that, from run to run and process to process; HEAP_ALLOCATOR keeps the
# buffers on the heap, the fast kind (docs/architecture.md, "The recorder's data path"). The least of
# all is the strictest reference for the recorder.
WRITER_PROCESSES = 2
WRITER_RUNS = 2
HEAP_ALLOCATOR = {"MALLOC_MMAP_THRESHOLD_": str(64 << 20), "MALLOC_TRIM_THRESHOLD_": str(256 << 20)}
SETTLE_INTERVAL_S = 0.5
SETTLED_CPU_S = 0.02  # an idle recorder's CPU in SETTLE_INTERVAL_S is a few ms (its timers)


def record(bag: Path, duration: float, speed: float) -> tuple[dict[str, int], float, float, float]:
    """The source's published counts, the wall time of the run, the source's publishing wall time [s]
    (first tick to last) and the recorder's CPU time [s] from the end of its start-up to its exit."""
    recorder = start_recorder(bag)
    started_up = settled_cpu(recorder)
    start = time.monotonic()
    publishing = bag.with_name(f"{bag.name}.wall-time")
    source = subprocess.run(
        [sys.executable, "-m", "tests.support.bag_source", "--duration", str(duration), "--speed", str(speed)]
        + ["--wall-time", str(publishing)],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    wall = time.monotonic() - start
    counts = json.loads(source.stdout.strip().splitlines()[-1])
    return counts, wall, float(publishing.read_text()), stop_and_measure(recorder) - started_up


def process_cpu(pid: int) -> float:
    """The CPU time [s] a process has used so far, user and system (/proc/PID/stat)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def settled_cpu(recorder: subprocess.Popen) -> float:
    """Once the recorder's start-up is over (less than SETTLED_CPU_S of CPU in SETTLE_INTERVAL_S), its
    CPU time so far [s]."""
    deadline = time.monotonic() + 60.0
    used = process_cpu(recorder.pid)
    while time.monotonic() < deadline:
        time.sleep(SETTLE_INTERVAL_S)
        before, used = used, process_cpu(recorder.pid)
        if used - before < SETTLED_CPU_S:
            return used
    raise RuntimeError("the recorder was still busy starting up after 60 s")


def stop_and_measure(recorder: subprocess.Popen) -> float:
    """SIGINT, then the CPU time [s] of the recorder and of what it waited for."""
    recorder.send_signal(signal.SIGINT)
    _, status, usage = os.wait4(recorder.pid, 0)
    recorder.returncode = os.waitstatus_to_exitcode(status)
    return usage.ru_utime + usage.ru_stime


def start_recorder(bag: Path) -> subprocess.Popen:
    command = [IAUV, "record", "--all", "--use-sim-time", "-o", str(bag)]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def idle_recorder_cpu(bag: Path, seconds: float) -> float:
    """CPU time [s] of a recorder that records nothing, from the end of its start-up to its exit,
    `seconds` [s] later."""
    recorder = start_recorder(bag)
    started_up = settled_cpu(recorder)
    time.sleep(seconds)
    return stop_and_measure(recorder) - started_up


def mcap_writer_cpu(messages: list[RecordedMessage], target: Path) -> float:
    """CPU time [s] of mcap.Writer writing a bag's messages again in one process (chunked, CRCs, no
    compression, as the recorder writes), the messages already in memory."""
    started = time.process_time()
    with open(target, "wb") as stream:
        writer = Writer(stream, compression=CompressionType.NONE)
        writer.start(profile="ros2", library="bench")
        channels: dict[str, int] = {}
        for m in messages:
            if m.topic not in channels:
                schema = writer.register_schema(name=m.msgtype, encoding="ros2msg", data=b"")
                channels[m.topic] = writer.register_channel(topic=m.topic, message_encoding="cdr", schema_id=schema)
            writer.add_message(channels[m.topic], m.log_time_ns, m.data, m.log_time_ns)
        writer.finish()
    return time.process_time() - started


def mcap_writer_runs(bag: Path, target: Path) -> list[float]:
    """The CPU times [s] of WRITER_RUNS runs of `mcap_writer_cpu` in this process, each after the last
    one's file is deleted."""
    messages = list(iter_messages(bag))
    runs = []
    for _ in range(WRITER_RUNS):
        target.unlink(missing_ok=True)
        runs.append(mcap_writer_cpu(messages, target))
    return runs


def mcap_writer_cpu_in_processes(bag: Path, target: Path, allocator: dict[str, str]) -> list[float]:
    """The CPU times [s] of `mcap_writer_runs` in WRITER_PROCESSES fresh processes, with glibc's
    allocator tuned by the environment variables `allocator`."""
    runs: list[float] = []
    for _ in range(WRITER_PROCESSES):
        reference = subprocess.run(
            [sys.executable, "-m", "benchmarks.bags", str(bag), str(target)],
            cwd=REPO,
            env=os.environ | allocator,
            capture_output=True,
            text=True,
            timeout=600,
            check=True,
        )
        runs += json.loads(reference.stdout)
    target.unlink(missing_ok=True)
    return runs


RECEIVER = """
import sys, time, rclpy
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import Imu
rclpy.init()
node = rclpy.create_node("replay_timing")
arrivals = []
node.create_subscription(Imu, "/src/imu/data", lambda m: arrivals.append(time.monotonic()), qos_profile_sensor_data)
deadline = time.monotonic() + float(sys.argv[1])
while time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.05)
print(" ".join(repr(a) for a in arrivals))
"""


def replay_timing(bag: Path) -> dict[str, float]:
    recorded = [m.log_time_ns * 1e-9 for m in iter_messages(bag, {"/src/imu/data"})]
    duration = recorded[-1] - recorded[0]
    receiver = subprocess.Popen(
        [sys.executable, "-c", RECEIVER, str(duration + 12.0)], stdout=subprocess.PIPE, text=True
    )
    subprocess.run(
        [IAUV, "replay", str(bag), "--topics", "/src/imu/data", "--wait-for-subscribers", "--delay", "1"],
        capture_output=True,
        timeout=600,
        check=True,
    )
    arrivals = [float(a) for a in receiver.communicate(timeout=120)[0].split()]
    received = np.diff(arrivals)
    expected = np.diff(recorded)
    n = min(len(received), len(expected))
    deviation = np.abs(received[:n] - expected[:n]) * 1e3
    return {
        "replay: IMU messages received / recorded [-]": len(arrivals) / len(recorded),
        "replay: inter-message time deviation p50 [ms]": float(np.percentile(deviation, 50)),
        "replay: inter-message time deviation p99 [ms]": float(np.percentile(deviation, 99)),
        "replay: inter-message time deviation max [ms]": float(deviation.max()),
    }


def run() -> dict[str, float]:
    with tempfile.TemporaryDirectory() as directory:
        bag = Path(directory) / "throughput"
        published, wall, publishing, recorder_cpu = record(bag, DURATION, SPEED)
        summary = summarise(bag)
        recorded = {name: t.count for name, t in summary.topics.items()}
        size = sum(p.stat().st_size for p in summary.files)
        lost = sum(max(0, count - recorded.get(name, 0)) for name, count in published.items())
        figures = {
            "record: written over the measured publishing time [MB/s]": size / publishing / 1e6,
            "record: messages written [msg/s]": sum(recorded.values()) / publishing,
            "record: messages lost [-]": float(lost),
            f"record: source's publishing wall time (nominal {DURATION / SPEED:g}) [s]": publishing,
            "record: wall time of the whole run incl. start-up [s]": wall,
        }
        again = Path(directory) / "again.mcap"
        as_it_comes = mcap_writer_cpu_in_processes(bag, again, {})
        on_the_heap = mcap_writer_cpu_in_processes(bag, again, HEAP_ALLOCATOR)
        writer_cpu = min(as_it_comes + on_the_heap)
        recorder_cpu -= idle_recorder_cpu(Path(directory) / "idle", wall)
        megabytes = size / 1e6
        runs = f"{WRITER_PROCESSES * WRITER_RUNS} runs in {WRITER_PROCESSES} processes"
        figures |= {
            "record: recorder CPU per MB, less an idle recorder's [ms/MB]": 1e3 * recorder_cpu / megabytes,
            f"record: mcap.Writer CPU per MB, glibc's allocator as it comes, least of {runs} [ms/MB]": (
                1e3 * min(as_it_comes) / megabytes
            ),
            f"record: mcap.Writer CPU per MB, glibc's allocator as it comes, most of {runs} [ms/MB]": (
                1e3 * max(as_it_comes) / megabytes
            ),
            f"record: mcap.Writer CPU per MB, its buffers kept on the heap, least of {runs} [ms/MB]": (
                1e3 * min(on_the_heap) / megabytes
            ),
            "record: recorder / mcap.Writer CPU (the least of all its runs) [-]": recorder_cpu / writer_cpu,
        }
        slow = Path(directory) / "timing"
        record(slow, 10.0, 1.0)
        figures |= replay_timing(slow)
    return figures


if __name__ == "__main__":  # one process of the reference: `mcap_writer_cpu_in_processes`
    print(json.dumps(mcap_writer_runs(Path(sys.argv[1]), Path(sys.argv[2]))))
