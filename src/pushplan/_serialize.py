"""JSON round trips for pushplan's frozen result dataclasses.

Every stored result has a ``schema_version``; :func:`to_dict` turns a dataclass into plain
JSON types (enums by value, tuples as lists, NaN as ``null``, ±inf as the strings ``"inf"``
and ``"-inf"``) and :func:`from_dict` rebuilds it from the dataclass's type hints.
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
import types
import typing
from typing import Any, TypeVar

from .errors import InputError

__all__ = ["to_dict", "from_dict", "to_json", "from_json", "SCHEMA_VERSION"]

SCHEMA_VERSION = 1
T = TypeVar("T")


def _plain(value: Any) -> Any:
    kind = type(value)
    if kind is str or kind is int or kind is bool or value is None:
        return value  # the common leaves first (a plan of a fine outline has 10^5)
    if kind is float:
        if math.isfinite(value):
            return value
        # JSON has neither: NaN ("no value") becomes null, ±inf the strings "inf"/"-inf".
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return to_dict(value)
    if isinstance(value, enum.Enum):
        return value.value
    # Containers: their leaves inline (a fine outline's plan holds 10^5 of them).
    if isinstance(value, dict):
        return {str(k): v if type(v) in _LEAVES or type(v) is float and math.isfinite(v)
                else _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [v if type(v) in _LEAVES or type(v) is float and math.isfinite(v)
                else _plain(v) for v in value]
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return _plain(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        # JSON has neither: NaN ("no value") becomes null, ±inf the strings "inf"/"-inf".
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


def to_dict(obj: Any) -> dict[str, Any]:
    """A dataclass as a dict of JSON types, with its ``schema_version``."""
    names = _FIELD_NAMES.get(type(obj))
    if names is None:
        names = _FIELD_NAMES[type(obj)] = tuple(
            f.name for f in dataclasses.fields(obj) if not f.name.startswith("_"))
    out = {}
    for name in names:  # the leaves inline: a plan of a fine outline has 10^4 rankings
        value = getattr(obj, name)
        kind = type(value)
        if kind in _LEAVES or kind is float and math.isfinite(value):
            out[name] = value
        elif kind in _ENUMS or isinstance(value, enum.Enum):
            _ENUMS.add(kind)
            out[name] = value.value
        else:
            out[name] = _plain(value)
    out.setdefault("schema_version", SCHEMA_VERSION)
    return out


_LEAVES = frozenset({str, int, bool, type(None)})
_ENUMS: set[type] = set()


#: The public field names of each dataclass written so far (a plan of a fine outline
#: writes thousands of corner rankings).
_FIELD_NAMES: dict[type, tuple[str, ...]] = {}


def _build(tp: Any, value: Any, where: str) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if tp is Any:
        return value
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        inner = [a for a in args if a is not type(None)]
        if len(inner) == 1:
            return _build(inner[0], value, where)
        for a in inner:
            try:
                return _build(a, value, where)
            except (InputError, TypeError, ValueError):
                continue
        raise InputError(where, value, f"one of {inner}")
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        if not isinstance(value, dict):
            raise InputError(where, value, "an object")
        return from_dict(tp, value, where=where)
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        try:
            return tp(value)
        except ValueError:
            raise InputError(where, value, f"one of {[m.value for m in tp]}") from None
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise InputError(where, value, "a list")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_build(args[0], v, f"{where}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise InputError(where, value, f"a list of {len(args)} items")
        pairs = enumerate(zip(args, value, strict=True))
        return tuple(_build(a, v, f"{where}[{i}]") for i, (a, v) in pairs)
    if origin is list:
        if not isinstance(value, (list, tuple)):
            raise InputError(where, value, "a list")
        return [_build(args[0], v, f"{where}[{i}]") for i, v in enumerate(value)]
    if origin is dict:
        if not isinstance(value, dict):
            raise InputError(where, value, "an object")
        return {k: _build(args[1], v, f"{where}.{k}") for k, v in value.items()}
    if tp is float:
        if value is None:
            return math.nan
        if value in ("inf", "-inf"):
            return float(value)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(where, value, "a number")
        return float(value)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(where, value, "an integer")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise InputError(where, value, "true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise InputError(where, value, "a string")
        return value
    return value


def from_dict(cls: type[T], data: dict[str, Any], *, where: str = "") -> T:
    """Rebuild the dataclass ``cls`` from :func:`to_dict`'s output."""
    if not isinstance(data, dict):
        raise InputError(where or cls.__name__, data, "an object")
    version = data.get("schema_version", SCHEMA_VERSION)
    if version != SCHEMA_VERSION:
        raise InputError(f"{where}.schema_version" if where else "schema_version", version,
                         f"schema version {SCHEMA_VERSION}")
    hints = typing.get_type_hints(cls)
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        if not f.init:
            continue
        key = f"{where}.{f.name}" if where else f.name
        if f.name not in data:
            if f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING:
                continue
            raise InputError(key, None, "a value (missing field)")
        kwargs[f.name] = _build(hints[f.name], data[f.name], key)
    return cls(**kwargs)


def to_json(obj: Any, **kwargs: Any) -> str:
    """A dataclass as a JSON string."""
    return json.dumps(to_dict(obj), **kwargs)


def from_json(cls: type[T], text: str) -> T:
    """Rebuild the dataclass ``cls`` from :func:`to_json`'s output."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError("json", text[:40], f"valid JSON ({exc.msg})") from None
    return from_dict(cls, data)
