"""Command-line interface of `scripts/iauv`: the parsers of every subcommand.

Standard library only, so that `--help` works at every level before anything is installed.
The implementation of each subcommand lives in its own module and runs inside the built
environment; it re-parses its arguments with the parser defined here.
"""

from __future__ import annotations

import argparse

DESCRIPTION = """\
The I-AUV dynamic-manipulation stack (ROS 2 Jazzy): simulator, perception, control and mission.
On first use, and whenever the pinned requirements or the workspace sources change, it installs the
pinned dependencies into .venv and builds ros_ws with colcon; later calls reuse them."""


def add_test(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "test",
        help="run the whole test suite (pytest)",
        description="Run the test suite under tests/ with pytest, in a ROS domain of its own. "
        "Extra arguments go to pytest, e.g. `scripts/iauv test -k contact -x`.",
    )
    parser.add_argument("pytest_args", nargs=argparse.REMAINDER, help="arguments passed to pytest")


def add_exec(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "exec",
        help="run any command inside the environment",
        description="Run CMD with the stack's environment (venv, built workspace, ROS variables).",
    )
    parser.add_argument("program", help="the command to run, e.g. python")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="its arguments")


def add_run(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "run",
        help="run one node, as `ros2 run` would",
        description="Run EXECUTABLE of PACKAGE from the built workspace, e.g. "
        "`scripts/iauv run iauv_sim simulator --ros-args -p seed:=3`.",
    )
    parser.add_argument("package", help="package name, e.g. iauv_sim")
    parser.add_argument("executable", help="executable name, e.g. simulator")
    parser.add_argument("args", nargs=argparse.REMAINDER, help="arguments of the node (--ros-args ...)")


def positive_float(text: str) -> float:
    value = float(text)
    if not value > 0.0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value


def port_number(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a port is a number in 1..65535, got {text!r}") from None
    if not 1 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"a port is a number in 1..65535, got {value}")
    return value


def add_live(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "live",
        help="serve the running graph to Foxglove (WebSocket)",
        description="Serve every topic of this ROS domain over the Foxglove WebSocket protocol, as the CDR "
        "bytes it was published with and its ros2msg schema. Open it in Foxglove with 'Open connection' and "
        "ws://127.0.0.1:PORT; docs/foxglove/iauv-layout.json is a ready layout.",
    )
    parser.add_argument("port", nargs="?", type=port_number, default=8765, help="port (default 8765)")
    parser.add_argument(
        "--host",
        default="127.0.0.1",
        help="address to listen on (default 127.0.0.1; another one exposes every topic, unauthenticated, to "
        "whoever reaches it)",
    )
    parser.add_argument("--image-rate", type=float, default=5.0, help="images per second per topic (default 5)")
    parser.add_argument("--use-sim-time", action="store_true", help="stamp messages with /clock")


def add_mission(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "mission",
        help="run the dynamic-grasp task of the paper end to end",
        description="Start the simulator and every perception and control node, sequence the task "
        "(navigation, tracking, positioning, grasping, lifting and carrying), record a bag, and write "
        "metrics and figures into the output directory.",
    )
    parser.add_argument(
        "--speed",
        type=float,
        default=0.25,
        help="cruise speed in m/s, in (0, 0.5] (default 0.25; the paper flies 0.1, 0.2 and 0.25, and "
        "docs/results.md gives how often the grasp works beyond)",
    )
    parser.add_argument("--seed", type=int, default=1, help="seed of every random generator (default 1)")
    parser.add_argument("--sensors", choices=("ideal", "noisy"), default="ideal", help="sensor noise (default ideal)")
    parser.add_argument(
        "--stepping",
        choices=("lockstep", "realtime"),
        default=None,
        help="lockstep (the default: reproducible, as fast as the machine allows) or realtime (the simulator "
        "runs free on the wall clock, as every other simulator and a real vehicle do)",
    )
    parser.add_argument(
        "--processes",
        choices=("composed", "separate"),
        default=None,
        help="the stack's nodes in one process (composed, the default of config/mission.yaml) or one each",
    )
    parser.add_argument("--out", default=None, help="output directory (default results/mission-<time>)")
    parser.add_argument("--config", default=None, help="a mission YAML file merged over config/mission.yaml")
    parser.add_argument(
        "--external-sim",
        action="store_true",
        help="do not start our simulator; drive one that is already running and honours the contract",
    )
    parser.add_argument(
        "--live",
        nargs="?",
        const=8765,
        type=port_number,
        metavar="PORT",
        help="serve the mission live to Foxglove on ws://127.0.0.1:PORT (default 8765; README, 'Live view')",
    )
    parser.add_argument("--no-report", action="store_true", help="do not draw the figures at the end")
    parser.add_argument("--quiet", action="store_true", help="no progress line while running")


def add_record(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "record",
        help="record topics into a rosbag2 MCAP bag",
        description="Record topics into a rosbag2 folder (metadata.yaml version 9, MCAP storage, CDR).",
    )
    parser.add_argument("topics", nargs="*", help="topics to record")
    parser.add_argument("-o", "--output", default=None, help="bag folder to create (default bag-<time>)")
    parser.add_argument("-a", "--all", action="store_true", help="record every topic, also those appearing later")
    parser.add_argument("--exclude", default=None, help="regular expression of topics not to record")
    parser.add_argument(
        "--chunk-seconds", type=positive_float, default=0.5, help="longest span of data in one chunk (default 0.5 s)"
    )
    parser.add_argument("--duration", type=positive_float, default=None, help="stop after this many wall seconds")
    parser.add_argument(
        "--use-sim-time", action="store_true", help="stamp messages with sim time from /clock (log time = sim time)"
    )
    parser.add_argument(
        "--ready-namespace",
        default=None,
        metavar="NS",
        help="take part in the stack's start-up handshake in namespace NS (ready once subscribed to every "
        "topic NS/simulator/info lists)",
    )


def add_replay(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "replay",
        help="publish the messages of a bag with their original timing",
        description="Publish a bag's messages with their recorded timing scaled by --rate.",
    )
    parser.add_argument("bag", help="bag folder")
    parser.add_argument("--rate", type=positive_float, default=1.0, help="speed factor (default 1.0)")
    parser.add_argument("--topics", nargs="+", default=None, help="only these topics")
    parser.add_argument(
        "--remap", action="append", default=[], metavar="FROM:=TO", help="publish topic FROM as TO (repeatable)"
    )
    parser.add_argument("--loop", action="store_true", help="start again at the end")
    parser.add_argument(
        "--clock", action="store_true", help="publish /clock from the bag's log times (the bag's own /clock is dropped)"
    )
    parser.add_argument(
        "--delay", type=float, default=0.5, help="wall seconds to wait after creating the publishers (default 0.5)"
    )
    parser.add_argument(
        "--wait-for-subscribers",
        action="store_true",
        help="start only once every replayed topic has a subscriber (then wait --delay)",
    )


def add_bag(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("bag", help="inspect bags", description="Inspect rosbag2 MCAP bags.")
    bag_sub = parser.add_subparsers(dest="bag_command", metavar="COMMAND")
    bag_sub.required = True
    info = bag_sub.add_parser(
        "info", help="duration, topics, types, counts, rates", description="Summarise a bag folder."
    )
    info.add_argument("bag", help="bag folder")


def add_report(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "report",
        help="redraw a mission's figures and metrics from its bag",
        description="Recompute metrics.json and the figures of a mission directory from its bag.",
    )
    parser.add_argument("directory", help="a mission output directory (holding bag/)")


def add_bench(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "bench",
        help="run the benchmarks and print their figures",
        description="Speed and memory benchmarks. Without arguments, all of them.",
    )
    parser.add_argument("names", nargs="*", help="benchmarks to run (default: all); --list shows them")
    parser.add_argument("--list", action="store_true", help="list the benchmarks")


def add_campaign(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "campaign",
        help="run a Monte Carlo campaign of missions on Dask",
        description="Run every mission of SPEC (a grid and random draws over seed, speed, sensors, current, "
        "object placement, stepping and the simulated robot) on a local Dask cluster, or on a running "
        "scheduler; write results.parquet, results.csv and report.html. README, 'Campaigns'.",
    )
    parser.add_argument("spec", help="the campaign's YAML spec, e.g. campaigns/smoke.yaml")
    parser.add_argument("--out", help="output folder (default: results/campaign-<name>)")
    parser.add_argument("--workers", type=int, help="local worker processes, one mission each (default: the cores)")
    parser.add_argument("--scheduler", help="a running Dask scheduler: tls://HOST:PORT, or tcp:// on loopback")
    parser.add_argument("--insecure", action="store_true", help="allow plain tcp:// to another machine")
    parser.add_argument("--tls-ca", help="CA certificate of the cluster (tls://)")
    parser.add_argument("--tls-cert", help="this client's certificate (tls://)")
    parser.add_argument("--tls-key", help="this client's private key (tls://)")
    parser.add_argument(
        "--resume", action="store_true", help="keep the runs already finished in --out (checked to be this spec's)"
    )
    parser.add_argument(
        "--resume-from",
        metavar="TABLE",
        help="count the runs of TABLE (the results.csv of a published report, or another folder's "
        "results.parquet, of this spec) as finished, in --out, and run the others (implies --resume)",
    )
    parser.add_argument(
        "--only",
        action="append",
        metavar="NAME=VALUE",
        help="run only the runs whose variable NAME has VALUE (repeatable: each NAME with one of its values "
        "given, e.g. --only speed=0.3 --only speed=0.35): part of the campaign first, in its own folders, "
        "which a later --resume of the whole spec keeps",
    )
    parser.add_argument(
        "--keep-bags", choices=("failed", "all", "none"), default="failed", help="whose bags to keep (default: failed)"
    )


def add_campaign_report(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "campaign-report",
        help="redraw a campaign's report from its results",
        description="Write report.html and the figures of a campaign folder from its results.parquet.",
    )
    parser.add_argument("directory", help="a campaign output folder")
    parser.add_argument(
        "--publish",
        metavar="DEST",
        help="write report.html, figures/ and results.csv into DEST instead (a repository's "
        "campaigns/reports/NAME), the runs named without links to their folders, which stay behind",
    )


def add_conformance(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "conformance",
        help="check a running simulator against the contract",
        description="Play the stack against a simulator already running in this ROS domain and check it "
        "against contract v2 (docs/interfaces.md): topics, types, QoS, frames, rates, stamps, ticks, the "
        "handshake, the lockstep protocol, bad-command rejection, /tf. Prints one line per item with its "
        "measured figure; exit status 1 if any fails.",
    )
    parser.add_argument("--namespace", default="/iauv", help="the simulator's namespace (default /iauv)")
    parser.add_argument("--stepping", choices=("lockstep", "realtime"), help="the stepping it must say it does")
    parser.add_argument("--duration", type=positive_float, default=5.0, help="wall seconds of ticks (default 5)")
    parser.add_argument("--wait", type=positive_float, default=60.0, help="for the simulator (default 60 s)")
    parser.add_argument(
        "--rate", action="append", default=[], metavar="TOPIC=HZ", help="a sensor rate other than the paper's"
    )
    parser.add_argument(
        "--expect-restart",
        action="store_true",
        help="restart (or reset) the simulator while the kit runs: the restart is checked too",
    )


def add_docs(sub: argparse._SubParsersAction) -> None:
    sub.add_parser(
        "docs",
        help="regenerate docs/parameters.md from the parameter schemas",
        description="Write docs/parameters.md from the schemas and the shipped parameter files.",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="scripts/iauv", description=DESCRIPTION)
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for add in (
        add_mission,
        add_test,
        add_run,
        add_exec,
        add_record,
        add_replay,
        add_bag,
        add_report,
        add_bench,
        add_campaign,
        add_campaign_report,
        add_live,
        add_conformance,
        add_docs,
    ):
        add(sub)
    return parser
