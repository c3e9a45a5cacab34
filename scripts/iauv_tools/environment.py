"""Create, check and describe the stack's environment: the virtualenv and the colcon workspace.

Standard library only: this module runs under the system interpreter before the venv exists.

Set-up is idempotent and crash-safe. Each stage writes its stamp only after it has fully
succeeded, and a stage whose stamp is missing or stale is redone from scratch (venv) or
rebuilt (workspace), so an interrupted set-up is detected and never used.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import shutil
import subprocess
import sys
import sysconfig
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
VENV = REPO / ".venv"
VENV_STAMP = VENV / "iauv-venv-stamp.json"
LOCK_FILE = REPO / "requirements" / "lock.txt"
WORKSPACE = REPO / "ros_ws"
SOURCES = WORKSPACE / "src"
BUILD = WORKSPACE / "build"
INSTALL = WORKSPACE / "install"
LOG = WORKSPACE / "log"
BUILD_STAMP = INSTALL / "iauv-build-stamp.json"
BUILD_MARKER = WORKSPACE / ".build-in-progress"
SETUP_LOCK = REPO / ".venv.lock"

PYTHON_VERSION = (3, 11)
# The ROS wheels were built in a manylinux image whose interpreter lives under this prefix; their
# exported CMake files keep pointing there (DEVELOPERS.md, "Platform notes").
WHEEL_BUILD_PREFIX = "/opt/python/cp311-cp311"
WHEEL_PYTHON_INCLUDE = f"{WHEEL_BUILD_PREFIX}/include/python3.11"
WHEEL_NUMPY_INCLUDE = f"{WHEEL_BUILD_PREFIX}/lib/python3.11/site-packages/numpy/_core/include"


class SetupError(RuntimeError):
    """Set-up failed; the message says what to do."""


def log(message: str) -> None:
    """Progress of the set-up, on stderr so that subcommand output stays clean."""
    print(f"[iauv] {message}", file=sys.stderr, flush=True)


def sha256_of_file(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def sources_digest(root: Path | None = None) -> str:
    """Digest of every source file of the workspace (names and contents)."""
    root = root or SOURCES
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        if not path.is_file() or "__pycache__" in path.parts or path.suffix == ".pyc":
            continue
        digest.update(str(path.relative_to(root)).encode())
        digest.update(b"\0")
        digest.update(path.read_bytes())
        digest.update(b"\0")
    return digest.hexdigest()


def venv_python() -> Path:
    return VENV / "bin" / "python"


def site_packages() -> Path:
    return VENV / "lib" / f"python{PYTHON_VERSION[0]}.{PYTHON_VERSION[1]}" / "site-packages"


def workspace_site_packages() -> Path:
    return INSTALL / "lib" / f"python{PYTHON_VERSION[0]}.{PYTHON_VERSION[1]}" / "site-packages"


def expected_venv_stamp() -> dict[str, str]:
    return {
        "lock_sha256": sha256_of_file(LOCK_FILE),
        "python": sys.version.split()[0],
        "base_prefix": sys.base_prefix,
        "cmake_fix": "1",
    }


def read_json(path: Path) -> dict[str, str] | None:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def write_json_atomically(path: Path, data: dict[str, str]) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True))
    os.replace(tmp, path)


def check_interpreter() -> None:
    if sys.version_info[:2] != PYTHON_VERSION:
        raise SetupError(
            f"the ROS 2 Jazzy wheels need CPython {PYTHON_VERSION[0]}.{PYTHON_VERSION[1]}; "
            f"this is {sys.version.split()[0]} ({sys.executable}). Run scripts/iauv with python3.11."
        )


def run_checked(
    command: list[str], env: dict[str, str] | None = None, cwd: Path | None = None, transcript: Path | None = None
) -> None:
    """Run a set-up command; with `transcript`, its output goes there and is shown only if it fails."""
    if transcript is None:
        result = subprocess.run(command, env=env, cwd=cwd, check=False)
    else:
        transcript.parent.mkdir(parents=True, exist_ok=True)
        with open(transcript, "w") as output:
            result = subprocess.run(command, env=env, cwd=cwd, check=False, stdout=output, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        if transcript is not None:
            lines = transcript.read_text(errors="replace").splitlines()
            print("\n".join(lines[-60:]), file=sys.stderr)
            log(f"full output: {transcript}")
        raise SetupError(f"command failed with exit code {result.returncode}: {' '.join(command)}")


def fix_cmake_exports() -> int:
    """Point the ROS wheels' exported CMake files at this interpreter and this venv's numpy.

    Returns the number of files rewritten.
    """
    python_include = sysconfig.get_paths()["include"]
    numpy_include = subprocess.run(
        [str(venv_python()), "-c", "import numpy; print(numpy.get_include())"],
        check=True,
        capture_output=True,
        text=True,
        env=bootstrap_free_env(),
    ).stdout.strip()
    if not Path(python_include, "Python.h").is_file():
        raise SetupError(f"Python headers not found at {python_include}")
    rewritten = 0
    for cmake_file in (VENV / "share").rglob("*.cmake"):
        text = cmake_file.read_text(errors="surrogateescape")
        if WHEEL_BUILD_PREFIX not in text:
            continue
        text = text.replace(WHEEL_NUMPY_INCLUDE, numpy_include).replace(WHEEL_PYTHON_INCLUDE, python_include)
        cmake_file.write_text(text, errors="surrogateescape")
        rewritten += 1
    return rewritten


def bootstrap_free_env() -> dict[str, str]:
    """Environment for running the venv's interpreter during set-up."""
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)
    env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
    return env


def ensure_venv() -> None:
    expected = expected_venv_stamp()
    if read_json(VENV_STAMP) == expected and venv_python().exists():
        return
    if VENV.exists():
        log("the virtualenv is missing, stale or half-built: recreating it")
        shutil.rmtree(VENV)
    log(f"creating {VENV.relative_to(REPO)} and installing the pinned dependencies (a few minutes)")
    run_checked([sys.executable, "-m", "venv", str(VENV)])
    env = bootstrap_free_env()
    run_checked([str(venv_python()), "-m", "pip", "install", "--quiet", "--no-deps", "-r", str(LOCK_FILE)], env=env)
    run_checked([str(venv_python()), "-m", "pip", "check"], env=env)
    count = fix_cmake_exports()
    log(f"rewrote the Python and numpy include paths in {count} exported CMake files")
    write_json_atomically(VENV_STAMP, expected)


def expected_build_stamp() -> dict[str, str]:
    return {"sources_sha256": sources_digest(), "venv_stamp": json.dumps(expected_venv_stamp(), sort_keys=True)}


def build_env() -> dict[str, str]:
    env = bootstrap_free_env()
    env["PATH"] = f"{VENV / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["VIRTUAL_ENV"] = str(VENV)
    env["AMENT_PREFIX_PATH"] = str(VENV)
    env["CMAKE_PREFIX_PATH"] = f"{VENV}{os.pathsep}{site_packages() / 'cmeel.prefix'}"
    env["PYTHONPATH"] = str(workspace_site_packages())
    env["COLCON_HOME"] = str(WORKSPACE / ".colcon")
    return env


def ensure_workspace() -> None:
    expected = expected_build_stamp()
    if read_json(BUILD_STAMP) == expected and not BUILD_MARKER.exists():
        return
    if BUILD_MARKER.exists() or (read_json(BUILD_STAMP) or {}).get("venv_stamp") != expected["venv_stamp"]:
        if BUILD.exists() or INSTALL.exists():
            log("the previous workspace build was interrupted or used another venv: building from clean")
        for directory in (BUILD, INSTALL):
            shutil.rmtree(directory, ignore_errors=True)
    BUILD_MARKER.write_text("colcon build started; removed when it succeeds\n")
    log("building the colcon workspace (the compiled physics core takes about two minutes)")
    command = [
        str(VENV / "bin" / "colcon"),
        "--log-base",
        str(LOG),
        "build",
        "--base-paths",
        str(SOURCES),
        "--build-base",
        str(BUILD),
        "--install-base",
        str(INSTALL),
        "--merge-install",
        "--event-handlers",
        "console_stderr-",
        "console_package_list-",
        "--cmake-args",
        f"-DPython3_EXECUTABLE={venv_python()}",
        "-DCMAKE_BUILD_TYPE=Release",
        "-DBUILD_TESTING=OFF",
    ]
    run_checked(command, env=build_env(), cwd=WORKSPACE, transcript=LOG / "iauv-build-transcript.log")
    write_json_atomically(BUILD_STAMP, expected)
    BUILD_MARKER.unlink()


@contextmanager
def setup_lock() -> Iterator[None]:
    """Serialise concurrent set-ups of the same checkout."""
    with open(SETUP_LOCK, "w") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


@dataclass(frozen=True)
class Environment:
    """What a subcommand runs in."""

    variables: dict[str, str]
    python: Path


def runtime_env() -> dict[str, str]:
    """The environment of every process the stack starts."""
    env = dict(os.environ)
    env["VIRTUAL_ENV"] = str(VENV)
    env["PATH"] = f"{VENV / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["AMENT_PREFIX_PATH"] = f"{INSTALL}{os.pathsep}{VENV}"
    python_path = [str(workspace_site_packages()), str(REPO / "scripts")]
    env["PYTHONPATH"] = os.pathsep.join(python_path + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    ld_path = [str(INSTALL / "lib")] + [p for p in env.get("LD_LIBRARY_PATH", "").split(os.pathsep) if p]
    env["LD_LIBRARY_PATH"] = os.pathsep.join(ld_path)
    env.setdefault("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")
    # DDS must never leave this machine; a user who wants otherwise sets it explicitly.
    env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    # Transports: big shared-memory segments for the images, UDP on loopback only (config/fastdds.xml).
    env.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(REPO / "config" / "fastdds.xml"))
    env["IAUV_REPO"] = str(REPO)
    return env


def ensure_environment() -> Environment:
    check_interpreter()
    with setup_lock():
        try:
            ensure_venv()
            ensure_workspace()
        except subprocess.CalledProcessError as error:
            raise SetupError(str(error)) from error
    return Environment(variables=runtime_env(), python=venv_python())
