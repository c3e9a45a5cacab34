"""`scripts/iauv`: parse, set up the environment, dispatch. Standard library only."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from iauv_tools import cli, environment, shared_memory
from iauv_tools.domains import acquire_domain_id

# Subcommands that say when they removed the shared memory of Fast DDS processes that are gone (every
# subcommand removes it; these say so in their logs).
REPORT_SHARED_MEMORY = {"test", "mission", "campaign"}
# Subcommands whose implementation is a module run by the venv's interpreter.
MODULE_COMMANDS = {
    "mission": "iauv_tools.launch.mission",
    "record": "iauv_tools.bags.recorder",
    "replay": "iauv_tools.bags.replay",
    "bag": "iauv_tools.bags.info",
    "report": "iauv_tools.report",
    "bench": "iauv_tools.bench",
    "docs": "iauv_tools.parameter_docs",
    "campaign": "iauv_tools.campaign",
    "campaign-report": "iauv_tools.campaign.report",
    "live": "iauv_tools.live",
    "conformance": "iauv_tools.conformance",
}


def fail(message: str, code: int = 2) -> int:
    print(f"scripts/iauv: error: {message}", file=sys.stderr)
    return code


def installed_executables(package: str) -> list[str]:
    directory = environment.INSTALL / "lib" / package
    if not directory.is_dir():
        return []
    return sorted(p.name for p in directory.iterdir() if p.is_file() and os.access(p, os.X_OK))


def installed_packages() -> list[str]:
    index = environment.INSTALL / "share" / "ament_index" / "resource_index" / "packages"
    return sorted(p.name for p in index.iterdir()) if index.is_dir() else []


def run_node(package: str, executable: str, args: list[str], env: dict[str, str]) -> int:
    packages = installed_packages()
    if package not in packages:
        return fail(f"unknown package '{package}'; the workspace has: {', '.join(packages)}")
    executables = installed_executables(package)
    if executable not in executables:
        listing = ", ".join(executables) or "none"
        return fail(f"package '{package}' has no executable '{executable}'; it has: {listing}")
    path = environment.INSTALL / "lib" / package / executable
    os.execve(path, [str(path), *args], env)
    return 0  # not reached


def run_tests(pytest_args: list[str], env: dict[str, str], python: Path) -> int:
    lease = acquire_domain_id()
    env = dict(env)
    env["ROS_DOMAIN_ID"] = str(lease.domain_id)
    print(f"[iauv] test session in ROS_DOMAIN_ID={lease.domain_id}", file=sys.stderr, flush=True)
    try:
        command = [str(python), "-m", "pytest", *pytest_args]
        return subprocess.run(command, env=env, cwd=environment.REPO, check=False).returncode
    except KeyboardInterrupt:
        return 130
    finally:
        lease.release()


def main(argv: list[str]) -> int:
    parser = cli.build_parser()
    if argv[:1] == ["test"] and argv[1:2] not in (["-h"], ["--help"]):
        # everything after `test` belongs to pytest, options first included (`test -x -k contact`)
        arguments = parser.parse_args(["test"])
        arguments.pytest_args = argv[1:]
    else:
        arguments = parser.parse_args(argv)
    try:
        env = environment.ensure_environment()
    except environment.SetupError as error:
        return fail(f"set-up failed: {error}", code=1)
    except KeyboardInterrupt:
        return fail("set-up interrupted; the next call redoes what was left half-done", code=130)
    removed = shared_memory.remove_stale_segments()
    if removed and arguments.command in REPORT_SHARED_MEMORY:
        print(
            f"[iauv] removed {removed} Fast DDS shared-memory segments of processes that are gone "
            f"({shared_memory.SHARED_MEMORY})",
            file=sys.stderr,
            flush=True,
        )
    if arguments.command == "test":
        return run_tests(arguments.pytest_args, env.variables, env.python)
    if arguments.command == "exec":
        try:
            os.execvpe(arguments.program, [arguments.program, *arguments.args], env.variables)
        except FileNotFoundError:
            return fail(f"command not found: {arguments.program}", code=127)
    if arguments.command == "run":
        return run_node(arguments.package, arguments.executable, arguments.args, env.variables)
    module = MODULE_COMMANDS[arguments.command]
    # exec: the subcommand is this very process, so that signals sent to scripts/iauv reach it
    os.execve(env.python, [str(env.python), "-m", module, *argv[1:]], env.variables)
    return 0  # not reached
