"""Messages with every field set to a value derived from its path, so that a message that went through
a transport or a bag can be compared field by field with a fresh copy (`populated(cls) == received`)."""

from __future__ import annotations

import hashlib
import importlib
from typing import Any

from rosidl_parser.definition import (
    AbstractNestedType,
    AbstractString,
    Array,
    BasicType,
    BoundedSequence,
    NamespacedType,
)


def message_class(name: str) -> type:
    """The class of a type written 'package/msg/Name' or 'package/Name'."""
    parts = name.split("/")
    package, kind, cls = (parts[0], "msg", parts[1]) if len(parts) == 2 else parts
    return getattr(importlib.import_module(f"{package}.{kind}"), cls)


def number(path: str) -> int:
    return int(hashlib.sha256(path.encode()).hexdigest()[:8], 16)


def value(kind: Any, path: str) -> Any:
    if isinstance(kind, NamespacedType):
        return populated(message_class("/".join([*kind.namespaces, kind.name])), path)
    if isinstance(kind, AbstractString):
        return f"text {number(path) % 1000}"
    if isinstance(kind, AbstractNestedType):
        size = kind.size if isinstance(kind, Array) else 2
        if isinstance(kind, BoundedSequence):
            size = min(size, kind.maximum_size)
        return [value(kind.value_type, f"{path}[{i}]") for i in range(size)]
    assert isinstance(kind, BasicType), kind
    n = number(path)
    t = kind.typename
    if t == "boolean":
        return bool(n % 2)
    if t in ("float", "double"):
        return (n % 10000) / 64.0  # exact in binary, also as float32
    if t in ("octet", "uint8", "char"):
        return n % 256 if t != "octet" else bytes([n % 256])
    if t.startswith("uint"):
        return n % (1 << min(int(t[4:]), 31))
    if t.startswith("int"):
        return n % (1 << (int(t[3:]) - 2)) - (1 << (int(t[3:]) - 3))
    raise AssertionError(f"unhandled type {t}")


def populated(cls: type, path: str = "") -> Any:
    message = cls()
    for field, kind in zip(cls.get_fields_and_field_types(), cls.SLOT_TYPES, strict=True):
        setattr(message, field, value(kind, f"{path}.{field}"))
    return message
