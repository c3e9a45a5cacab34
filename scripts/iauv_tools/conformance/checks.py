"""The items of the conformance report, judged from what the probe observed (docs/interfaces.md,
contract v2). Pure: no rclpy.

Each item says what was measured and what the contract expects; the report passes when every item
does. Rates are measured in sim time, over the stamps received.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from iauv_common import contract

# The contract's sensor topics: message type, frame and nominal rate [Hz] (docs/interfaces.md, the
# paper's sensors); --rate TOPIC=HZ changes a rate for a simulator configured otherwise.
SENSORS: dict[str, tuple[str, str, float]] = {
    contract.GPS: ("sensor_msgs/msg/NavSatFix", contract.GPS_FRAME, 10.0),
    contract.PRESSURE: ("sensor_msgs/msg/FluidPressure", contract.PRESSURE_FRAME, 10.0),
    contract.IMU: ("sensor_msgs/msg/Imu", contract.IMU_FRAME, 100.0),
    contract.DVL: ("geometry_msgs/msg/TwistWithCovarianceStamped", contract.DVL_FRAME, 10.0),
    contract.IMAGE: ("sensor_msgs/msg/Image", contract.CAMERA_OPTICAL, 10.0),
    contract.CAMERA_INFO: ("sensor_msgs/msg/CameraInfo", contract.CAMERA_OPTICAL, 10.0),
    **{
        contract.wrench_topic(f): ("geometry_msgs/msg/WrenchStamped", contract.fingertip_frame(f), 100.0)
        for f in contract.FINGERS
    },
}
RATE_TOLERANCE = 0.1  # relative


@dataclass(frozen=True)
class Item:
    name: str
    passed: bool | None  # None: not checked
    measured: str
    expected: str

    def line(self) -> str:
        verdict = {True: "PASS", False: "FAIL", None: "SKIP"}[self.passed]
        return f"{verdict}  {self.name:<42} {self.measured}  (expected: {self.expected})"


@dataclass
class Observations:
    """What the probe saw: per topic the (stamp [ns], frame_id) of each message and its type."""

    types: dict[str, str] = field(default_factory=dict)
    samples: dict[str, list[tuple[int, str]]] = field(default_factory=dict)
    reliable: dict[str, bool] = field(default_factory=dict)  # every publisher of the topic reliable
    latched: dict[str, bool] = field(default_factory=dict)  # some publisher transient local
    info: dict | None = None  # simulator/info as a mapping
    description_ok: str | None = "not received"  # None: parsed; else why not
    ticks: list[int] = field(default_factory=list)
    clock: list[int] = field(default_factory=list)
    delayed_tick: int | None = None  # lockstep: the tick the probe answered late
    answered: int = 0
    rejected_before: int = 0  # the simulator's count of rejected commands before the bad one
    rejected_after: int | None = None
    bad_command_sent: bool = False
    state_finite: bool = True
    tf_children: set[str] = field(default_factory=set)
    ahead: dict[str, int] = field(default_factory=dict)  # per topic: its newest stamp after the last /clock [ns]
    wall_seconds: float = 0.0
    sessions: list[int] = field(default_factory=list)  # simulator/info's session, in arrival order
    restart_index: int | None = None  # the first tick older than the one before it: the world restarted
    wall_before_restart: float = 0.0  # [s] from the handshake to the last tick before the restart
    answered_after_restart: int = 0

    def ticks_before_restart(self) -> list[int]:
        return self.ticks if self.restart_index is None else self.ticks[: self.restart_index]

    def ticks_after_restart(self) -> list[int]:
        return [] if self.restart_index is None else self.ticks[self.restart_index :]


def rate_of(stamps: list[int]) -> float:
    unique = sorted(set(stamps))
    if len(unique) < 2:
        return 0.0
    return (len(unique) - 1) / ((unique[-1] - unique[0]) * 1e-9)


def judge(o: Observations, stepping: str | None, rates: dict[str, float], expect_restart: bool = False) -> list[Item]:
    """Every item; with `expect_restart` (the simulator was restarted while the probe ran) the ticks
    are judged before the restart, and the restart itself by its own items."""
    items: list[Item] = []
    info = o.info
    if info is None:
        items.append(Item("simulator/info", False, "not published", "latched, contract version >= 2"))
    else:
        version = info["contract_version"]
        items.append(Item("simulator/info: version", version >= 2, f"v{version} ({info['name']})", "v2 or later"))
        if stepping is not None:
            items.append(Item("simulator/info: stepping", info["stepping"] == stepping, info["stepping"], stepping))
        items.append(
            Item("simulator/info: latched", o.latched.get(contract.SIMULATOR_INFO, False), "", "transient local")
        )
    items.append(
        Item(
            "robot_description",
            o.description_ok is None,
            "a URDF with the contract's joints and frames" if o.description_ok is None else o.description_ok,
            "latched URDF with every contract joint and frame",
        )
    )
    items.append(
        Item("robot_description: latched", o.latched.get(contract.ROBOT_DESCRIPTION, False), "", "transient local")
    )
    for topic, (kind, frame, nominal) in SENSORS.items():
        samples = o.samples.get(topic, [])
        got = o.types.get(topic)
        items.append(Item(f"{topic}: type", got == kind, got or "not published", kind))
        frames = sorted({f for _, f in samples})
        items.append(Item(f"{topic}: frame", frames == [frame], ", ".join(frames) or "no message", frame))
        expected = rates.get(topic, nominal)
        rate = rate_of([s for s, _ in samples])
        ok = abs(rate - expected) <= RATE_TOLERANCE * expected
        items.append(Item(f"{topic}: rate", ok, f"{rate:.1f} Hz", f"{expected:g} Hz ± {RATE_TOLERANCE:.0%}"))
        if samples:
            period = (info or {}).get("control_period_ns", 0)
            lead = o.ahead.get(topic, 0)
            items.append(
                Item(
                    f"{topic}: stamps not ahead of sim time",
                    lead <= period,
                    f"newest {lead * 1e-6:g} ms after the last /clock",
                    f"<= one tick ({period * 1e-6:g} ms: the last tick's samples may precede its /clock)",
                )
            )
    items.append(Item("joint_states: reliable", o.reliable.get(contract.JOINT_STATES, False), "", "reliable"))
    ticks = o.ticks_before_restart() if expect_restart else o.ticks
    items += tick_items(o, ticks)
    items.append(clock_item(o))
    lockstep = (stepping or (info or {}).get("stepping")) == "lockstep"
    if lockstep:
        period = (info or {}).get("control_period_ns", 0)
        later = [t for t in ticks if o.delayed_tick is not None and t > o.delayed_tick]
        following = later[0] - o.delayed_tick if later else None
        items.append(
            Item(
                "lockstep: waits for a late answer",
                following == period,
                "no delayed tick" if following is None else f"next tick {following * 1e-6:g} ms of sim time later",
                f"{period * 1e-6:g} ms: the simulator waited for the answer",
            )
        )
    else:
        factor = (info or {}).get("realtime_factor", 1.0)
        span = (ticks[-1] - ticks[0]) * 1e-9 if len(ticks) > 1 else 0.0
        wall = o.wall_before_restart if expect_restart and o.restart_index is not None else o.wall_seconds
        measured = span / wall if wall else 0.0
        items.append(
            Item(
                "realtime: sim time / wall time",
                abs(measured - factor) <= 0.2 * factor,
                f"{measured:.2f}",
                f"{factor:g} ± 20%",
            )
        )
    if o.bad_command_sent:
        rejected = o.rejected_after is not None and o.rejected_after > o.rejected_before
        state = "finite" if o.state_finite else "NOT finite"
        items.append(
            Item(
                "a non-finite thrust command is rejected",
                rejected and o.state_finite,
                f"rejected {o.rejected_before} -> {o.rejected_after}, state {state}",
                "counted on diagnostics, the state finite",
            )
        )
    else:
        items.append(
            Item("a non-finite thrust command is rejected", False, "no tick to send it at", "counted on diagnostics")
        )
    wanted = {contract.GROUND_TRUTH_BASE, contract.OBJECT}
    items.append(
        Item(
            "/tf",
            wanted <= o.tf_children,
            ", ".join(sorted(wanted & o.tf_children)) or "none",
            ", ".join(sorted(wanted)),
        )
    )
    if expect_restart:
        items += restart_items(o)
    else:
        items.append(Item("a sim-time restart", None, "not checked", "--expect-restart, and a restart while it runs"))
    return items


def restart_items(o: Observations) -> list[Item]:
    """docs/interfaces.md, "Restarts": a new session on simulator/info, ticks from t = 0 again, on the grid
    and without gaps, and the probe's answers taken (the handshake done again)."""
    if o.restart_index is None:
        return [Item("restart: sim time goes back", False, "no tick older than its predecessor", "a restart")]
    before, after = o.ticks_before_restart(), o.ticks_after_restart()
    period = (o.info or {}).get("control_period_ns") or 0
    gaps = sum(1 for a, b in zip(after, after[1:], strict=False) if b - a != period)
    sessions = list(dict.fromkeys(o.sessions))
    return [
        Item(
            "restart: sim time goes back",
            True,
            f"from {before[-1] * 1e-9:.2f} s to {after[0] * 1e-9:.2f} s",
            "a tick older than its predecessor",
        ),
        Item("restart: starts at t = 0", after[0] == 0, f"first tick {after[0] * 1e-9:g} s", "0 s"),
        Item(
            "restart: a new session",
            len(sessions) >= 2,
            " -> ".join(str(s) for s in sessions),
            "simulator/info again, with another session",
        ),
        Item("restart: ticks after it", gaps == 0 and len(after) > 1, f"{len(after)} ticks, {gaps} gaps", "0 gaps"),
        Item(
            "restart: answered after it",
            o.answered_after_restart > 0,
            f"{o.answered_after_restart} ticks answered",
            "> 0 (the handshake done again)",
        ),
    ]


def tick_items(o: Observations, ticks: list[int]) -> list[Item]:
    if not ticks:
        return [Item("joint_states: ticks", False, "no tick", "one per control period")]
    period = (o.info or {}).get("control_period_ns") or 0
    increasing = all(b > a for a, b in zip(ticks, ticks[1:], strict=False))
    on_grid = period > 0 and all(t % period == 0 for t in ticks)
    gaps = sum(1 for a, b in zip(ticks, ticks[1:], strict=False) if period and b - a != period)
    return [
        Item("joint_states: ticks increase", increasing, f"{len(ticks)} ticks", "strictly increasing"),
        Item("joint_states: on the tick grid", on_grid, f"period {period} ns", "k * control_period_ns"),
        Item("joint_states: no tick missing", gaps == 0, f"{gaps} gaps", "0"),
        Item("answered", o.answered > 0, f"{o.answered} ticks answered by the probe", "> 0"),
    ]


def clock_item(o: Observations) -> Item:
    """Every tick between the first and the last /clock received has its /clock. Ticks outside that window
    are not judged: before it the probe's /clock reader may not have matched yet, after it the tick's
    /clock (published first, on another topic) may still be on its way when the probe stops."""
    if not o.clock:
        return Item("/clock", False, "not published", "the sim time of every tick")
    first, last = min(o.clock), max(o.clock)
    missing = {t for t in o.ticks if first <= t <= last} - set(o.clock)
    return Item("/clock", not missing, f"{len(missing)} ticks without their /clock", "the sim time of every tick")
