"""`scripts/iauv campaign SPEC.yaml`: Monte Carlo sweeps of the mission on Dask (iauv_tools.campaign.spec
for the spec, .engine for the cluster, .run for one run, .results and .report for what comes out).

Everything is checked before anything starts: the spec, the output folder, the scheduler. Every run
has its own folder (runs/NNNN-ID: run.json, config.yaml, mission.log, mission/) and its own ROS domain.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import time
from pathlib import Path
from typing import Any

import pyarrow
import yaml
from distributed import as_completed
from iauv_common.atomic_files import write_json_atomically
from iauv_common.parameter_files import package_defaults
from iauv_common.validation import ConfigurationError

from iauv_tools.campaign.engine import EngineError, TlsFiles, local_cluster, remote_client
from iauv_tools.campaign.report import write_campaign_report
from iauv_tools.campaign.results import (
    adopt_finished_runs,
    check_finished_runs,
    collect_rows,
    read_any_table,
    write_tables,
)
from iauv_tools.campaign.run import (
    RESULT,
    finished_result,
    identity_columns,
    run_directory,
    run_mission,
    stop_leftovers,
    stop_runs_under_way,
    wait_for_previous_attempt,
)
from iauv_tools.campaign.spec import RunSpec, expand, load_spec, select_runs
from iauv_tools.cli import build_parser
from iauv_tools.launch.mission_config import load_mission_config

PROG = "scripts/iauv campaign"


def fail(message: str) -> int:
    print(f"{PROG}: error: {message}", file=sys.stderr)
    return 2


def simulator_defaults() -> dict[str, Any]:
    return package_defaults("iauv_sim", "scenario") | package_defaults("iauv_sim", "iauv")


def check_runs(runs: list[RunSpec], folder: Path) -> None:
    """Each run's --config against the mission's schemas now, not at its turn on a worker."""
    for run in runs:
        path = folder / "check.yaml"
        path.write_text(yaml.safe_dump(run.config))
        arguments = dict(zip(run.arguments[::2], run.arguments[1::2], strict=True))
        try:
            load_mission_config(
                str(path),
                arguments.get("--sensors", "noisy"),
                float(arguments.get("--speed", "0.25")),
                int(arguments.get("--seed", "1")),
                arguments.get("--stepping"),
                False,
            )
        finally:
            path.unlink()


def progress(done: int, total: int, succeeded: int, started: float, skipped: int) -> str:
    elapsed = time.monotonic() - started
    fresh = done - skipped
    left = (total - done) * elapsed / fresh if fresh else float("nan")
    rate = f"{succeeded / done:.0%}" if done else "-"
    eta = f"~{left / 60:.0f} min left" if fresh else "time left unknown"
    bar = "#" * round(30 * done / total) + "." * (30 - round(30 * done / total))
    return f"[campaign] [{bar}] {done}/{total} runs, {succeeded} succeeded ({rate}), {eta}"


def run(arguments: argparse.Namespace) -> int:
    try:
        values = yaml.safe_load(Path(arguments.spec).read_text())
    except OSError as error:
        return fail(f"{arguments.spec}: {error.strerror}")
    except yaml.YAMLError as error:
        return fail(f"{arguments.spec}: not YAML: {str(error).splitlines()[0]}")
    try:
        spec = load_spec(values, str(arguments.spec))
        runs = expand(spec, simulator_defaults())
        selected = select_runs(runs, arguments.only or [])
    except ConfigurationError as error:
        for problem in error.problems:
            print(f"{PROG}: {arguments.spec}: {problem}", file=sys.stderr)
        return 2
    out = Path(arguments.out) if arguments.out else Path("results") / f"campaign-{spec.name}"
    if out.exists() and any(out.iterdir()) and not (arguments.resume or arguments.resume_from):
        return fail(f"{out} is not empty: choose another --out, or --resume the campaign in it")
    try:
        out.mkdir(parents=True, exist_ok=True)
        check_runs(selected, out)
    except OSError as error:
        return fail(f"{out}: {error.strerror}")
    except ConfigurationError as error:
        for problem in error.problems:
            print(f"{PROG}: {arguments.spec}: config: {problem}", file=sys.stderr)
        return 2
    try:
        unchecked = check_finished_runs(out, [r.as_dict() for r in runs])
    except ConfigurationError as error:
        for problem in error.problems:
            print(f"{PROG}: --resume: {problem}", file=sys.stderr)
        return fail(f"{out} holds runs that are not this campaign's: choose another --out")
    if unchecked:
        print(
            f"[campaign] warning: {unchecked} runs finished in {out} carry no mission_digest (written before it "
            "existed): that their missions had this spec's settings beside its variables is not checked",
            flush=True,
        )
    if arguments.resume_from:
        table = Path(arguments.resume_from)
        try:
            adopted, unchecked = adopt_finished_runs(
                out, [r.as_dict() for r in runs], read_any_table(table), str(table)
            )
        except (OSError, pyarrow.ArrowInvalid) as error:
            return fail(f"--resume-from {table}: {error}")
        except ConfigurationError as error:
            for problem in error.problems:
                print(f"{PROG}: --resume-from: {problem}", file=sys.stderr)
            return 2
        print(f"[campaign] {adopted} finished runs taken from {table}", flush=True)
        if unchecked:
            print(
                f"[campaign] warning: {unchecked} of them carry no mission_digest (written before it existed): "
                "that their missions had this spec's settings beside its variables is not checked",
                flush=True,
            )
    if arguments.workers is not None and arguments.workers < 1:
        return fail(f"--workers {arguments.workers}: at least 1")
    tls = None
    if any((arguments.tls_ca, arguments.tls_cert, arguments.tls_key)):
        if not all((arguments.tls_ca, arguments.tls_cert, arguments.tls_key)):
            return fail("--tls-ca, --tls-cert and --tls-key go together")
        tls = TlsFiles(arguments.tls_ca, arguments.tls_cert, arguments.tls_key)
    cluster = None
    try:
        if arguments.scheduler:
            client = remote_client(arguments.scheduler, arguments.insecure, tls)
        else:
            client, cluster = local_cluster(arguments.workers or os.cpu_count() or 1)
    except EngineError as error:
        return fail(str(error))
    write_json_atomically(
        out / "campaign.json", {"name": spec.name, "spec": values, "runs": [r.as_dict() for r in runs]}
    )
    pending = [r for r in selected if finished_result(out, r.as_dict()) is None]
    skipped = len(selected) - len(pending)
    part = f" of {len(runs)} (--only {' '.join(arguments.only)})" if arguments.only else ""
    where = (
        arguments.scheduler or f"a local cluster of {len(cluster.workers)} workers (dashboard {client.dashboard_link})"
    )
    print(
        f"[campaign] {spec.name}: {len(selected)} runs{part} ({skipped} already done) on {where}; output in {out}",
        flush=True,
    )
    started = time.monotonic()
    done, succeeded = (
        skipped,
        sum(bool(finished_result(out, r.as_dict()).get("success")) for r in selected if r not in pending),
    )
    interrupted = False
    futures = {}
    try:
        for r in pending:
            futures[
                client.submit(
                    run_mission,
                    r.as_dict(),
                    str(out.resolve()),
                    arguments.keep_bags,
                    key=f"run-{r.index}-{r.run_id}",
                    pure=False,
                )
            ] = r
        for future in as_completed(futures):
            r = futures[future]
            try:
                row = future.result()
            except Exception as error:  # the run's worker died twice (KilledWorker), or the run itself raised
                row = error_row(out, r, error)
            done += 1
            succeeded += bool(row["success"])
            print(progress(done, len(selected), succeeded, started, skipped), flush=True)
    except KeyboardInterrupt:
        interrupted = True
        print("[campaign] interrupted: stopping the runs under way (the finished ones are kept)", flush=True)
        client.cancel(list(futures))
        stopped = client.run(stop_runs_under_way, on_error="return")
        print(f"[campaign] stopped {sum(n for n in stopped.values() if isinstance(n, int))} missions", flush=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    if interrupted and cluster is not None:  # a worker that died first: its missions stop themselves
        for r in pending:
            folder = run_directory(out, r.as_dict())
            if folder.is_dir() and finished_result(out, r.as_dict()) is None:
                wait_for_previous_attempt(folder)
                stop_leftovers(folder)
    rows = collect_rows(out)
    if rows:
        write_tables(out, rows)
        report = write_campaign_report(out, spec.name)
        total = sum(bool(r.get("success")) for r in rows)
        print(f"[campaign] {total}/{len(rows)} succeeded; results in {out / 'results.parquet'}, report {report}")
    return 130 if interrupted else 0


def error_row(out: Path, r: RunSpec, error: BaseException) -> dict[str, Any]:
    """A run that never gave a row: recorded as an error, with its log."""
    folder = run_directory(out, r.as_dict())
    folder.mkdir(parents=True, exist_ok=True)
    log = folder / "mission.log"
    row = {
        **identity_columns(r.as_dict()),
        "status": "error",
        "outcome": "ERROR",
        "completed": False,
        "success": False,
        "shortfalls": "ended ERROR",
        "reason": f"{type(error).__name__}: {error}"[:300] + (f"\n{log.read_text()[-500:]}" if log.is_file() else ""),
        "aborted_in": "",
        "wall_time": None,
        "folder": str(folder.relative_to(out)),
    }
    write_json_atomically(folder / RESULT, row)
    return row


def interrupt(*_: object) -> None:
    raise KeyboardInterrupt


def main(argv: list[str]) -> int:
    # Both set explicitly: a campaign started in the background inherits SIGINT ignored (POSIX shells
    # do that to background jobs), and a user's `kill -INT` must still stop it as Ctrl-C does.
    signal.signal(signal.SIGTERM, interrupt)
    signal.signal(signal.SIGINT, interrupt)
    return run(build_parser().parse_args(["campaign", *argv]))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
