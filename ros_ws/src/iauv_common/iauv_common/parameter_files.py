"""ROS 2 parameter files: reading them, and the nested <-> dotted forms of their parameters. Pure.

Every package keeps its defaults in `config/<name>.yaml` of its install share, found through the
ament index (the same way for nodes, tests, benchmarks and tools).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml
from ament_index_python.packages import get_package_share_directory

# libyaml's parser, with PyYAML's safe constructors: the same documents as yaml.safe_load (tests/common/
# test_parameter_files.py::test_the_yaml_reader_is_libyamls_and_reads_every_configuration_as_yaml_safe_load_does);
# a stack's process reads some 17 parameter files as it starts, 0.07 s for the packages' 8 defaults
# through the pure-Python parser against 0.01 s.
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def yaml_document(text: str) -> Any:
    """The YAML document `text`, as yaml.safe_load reads it; for text that is not valid YAML, the
    yaml.YAMLError of yaml.safe_load, whose mark points at the problem (libyaml's can point past it:
    line 2, column 1 for "a: [1", against line 1, column 6)."""
    try:
        return yaml.load(text, Loader=SAFE_LOADER)
    except yaml.YAMLError:
        return yaml.safe_load(text)


class ParameterFileError(ValueError):
    """A parameter file that cannot be read; the message names the file and the problem."""


def config_file(package: str, name: str) -> Path:
    """config/<name>.yaml in the install share of `package`."""
    return Path(get_package_share_directory(package)) / "config" / f"{name}.yaml"


def load_parameter_file(path: str | Path) -> dict[str, Any]:
    """The `ros__parameters` mapping of a parameter file (its first node entry, usually `/**`)."""
    try:
        document = yaml_document(Path(path).read_text())
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise ParameterFileError(f"{path}: not valid YAML{where} ({getattr(error, 'problem', error)})") from error
    if isinstance(document, dict):
        for entry in document.values():
            if isinstance(entry, dict) and isinstance(entry.get("ros__parameters"), dict):
                return entry["ros__parameters"]
    raise ParameterFileError(f"{path}: not a ROS 2 parameter file (no <node>: ros__parameters: mapping)")


def package_defaults(package: str, name: str) -> dict[str, Any]:
    """The parameters of config/<name>.yaml of `package`."""
    return load_parameter_file(config_file(package, name))


def flatten(tree: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mapping -> {'a.b.c': value}, the names ROS 2 gives nested parameters."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten(value, name + "."))
        else:
            flat[name] = value
    return flat


def unflatten(flat: dict[str, Any]) -> dict[str, Any]:
    """{'a.b.c': value} -> nested mapping."""
    tree: dict[str, Any] = {}
    for name, value in flat.items():
        node = tree
        *parents, leaf = name.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return tree


def merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    """`override` laid over `base`, recursively for mappings (neither is modified)."""
    merged = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged
