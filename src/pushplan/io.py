"""Part and tool files: YAML or JSON, validated with pydantic (the ``io`` extra).

Every error names the file, the field (a dotted path inside the file) and what was
expected, as a :class:`~pushplan.errors.FileFormatError`. The formats are documented in
``docs/parts.md``. Files use millimetres, degrees and grams.

Part file::

    name: plexiglas-90
    outline_mm: [[0, 0], [100, 0], [100, 80], [0, 80]]   # either order, non-convex allowed
    com_mm: [39.6, 30.2]          # the centre of mass, or instead:
    mass:                         #   mass elements
      body: {areal_density_g_per_mm2: 0.00714}   # or {mass_g: 57.1}
      holes: [{center_mm: [30, 20], radius_mm: 5}]
      weights: [{position_mm: [30, 20], mass_g: 50, radius_mm: 5}]
    corner: 0                     # optional: push only this vertex (0-based)

Tool file::

    name: paper-tool
    finger_n_mm: [-28.5, -2.5]    # or spread_mm: 57.9 with rotation_deg: 0
    finger_m_mm: [29.4, -2.5]
    finger_radius_mm: 0
    mu_contact: 0.3               # optional
"""

from __future__ import annotations

import json
import math
import os
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import SimpleNamespace
from typing import Any

from .errors import FileFormatError, InputError, MissingExtraError
from .geometry import rotate
from .output import json_text, write_atomic
from .part import MAX_VERTICES, MassElement, Part
from .polygon import signed_area
from .tool import MU_CONTACT_MAX, Tool

__all__ = ["PartSpec", "ToolSpec", "load_part", "load_part_spec", "load_tool", "save_part",
           "save_tool", "read_document", "MAX_FILE_BYTES",
           "MAX_VERTICES"]

PathLike = str | os.PathLike[str]

#: The largest part, tool or plan file read (a part file of MAX_VERTICES vertices is
#: about 0.3 MiB); anything larger is refused before it is parsed.
MAX_FILE_BYTES = 1 << 20


@dataclass(frozen=True)
class PartSpec:
    """A part file's content: the part and the corner it names (None: any)."""

    part: Part
    corner: int | None = None


@dataclass(frozen=True)
class ToolSpec:
    """A tool file's content: the tool (at γ = 0), its name and μ_c (None: not given)."""

    tool: Tool
    name: str = "tool"
    mu_contact: float | None = None


def _yaml() -> Any:
    try:
        import yaml
    except ImportError:
        raise MissingExtraError("io", "pyyaml") from None
    return yaml


class _DuplicateKey(Exception):
    """A mapping names the same key twice (YAML and JSON parsers keep the last silently)."""

    def __init__(self, key: Any, where: str) -> None:
        self.key = key
        self.where = where
        super().__init__(f"duplicate key {key!r}")


#: YAML 1.2's floats: PyYAML (YAML 1.1) reads ``1e-3`` and ``1.0e3`` as text.
_YAML12_FLOAT = re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)$")


@lru_cache(maxsize=1)
def _loader() -> Any:
    """A safe YAML loader (libyaml's when present) that refuses duplicate keys and reads
    YAML 1.2 floats such as ``1e-3``."""
    yaml = _yaml()
    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    merge = "tag:yaml.org,2002:merge"

    class Loader(base):  # type: ignore[misc, valid-type]
        def construct_mapping(self, node: Any, deep: bool = False) -> Any:
            seen: set[Any] = set()
            for key_node, _ in node.value:
                if key_node.tag == merge:
                    continue
                key = self.construct_object(key_node, deep=True)
                try:
                    fresh = key not in seen
                except TypeError:  # an unhashable key: the base class reports it
                    break
                if not fresh:
                    raise _DuplicateKey(key, f"line {key_node.start_mark.line + 1}")
                seen.add(key)
            return super().construct_mapping(node, deep=deep)

    Loader.add_implicit_resolver("tag:yaml.org,2002:float", _YAML12_FLOAT,
                                 list("-+0123456789."))
    return Loader


def _json_object(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(key, "")
        out[key] = value
    return out


def _json_constant(name: str) -> float:
    raise ValueError(f"{name} is not JSON")


def read_document(path: PathLike) -> Any:
    """The parsed content of a YAML or JSON file (JSON by the ``.json`` suffix).

    Files over :data:`MAX_FILE_BYTES`, non-UTF-8 text, syntax errors, duplicate keys and
    JSON's non-standard ``NaN``/``Infinity`` are :class:`FileFormatError`.
    """
    p = Path(path)
    name = str(path)
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES and p.is_file():
            raise FileFormatError(name, "", f"{size} bytes",
                                  f"a file of at most {MAX_FILE_BYTES} bytes")
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileFormatError(name, "", name, "an existing file") from None
    except IsADirectoryError:
        raise FileFormatError(name, "", name, "a file, not a folder") from None
    except UnicodeDecodeError:
        raise FileFormatError(name, "", "binary data", "a UTF-8 text file") from None
    except OSError as exc:
        raise FileFormatError(name, "", name, f"a readable file ({exc.strerror})") from None
    if not text.strip():
        raise FileFormatError(name, "", "", "a non-empty file")
    try:
        if p.suffix.lower() == ".json":
            try:
                return json.loads(text, object_pairs_hook=_json_object,
                                  parse_constant=_json_constant)
            except json.JSONDecodeError as exc:
                raise FileFormatError(name, f"line {exc.lineno}", exc.msg,
                                      "valid JSON") from None
            except (ValueError, RecursionError) as exc:
                raise FileFormatError(name, "", str(exc), "valid JSON") from None
        yaml = _yaml()
        try:
            data = yaml.load(text, Loader=_loader())  # a safe loader (see _loader)
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = f"line {mark.line + 1}" if mark is not None else ""
            problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
            raise FileFormatError(name, where, problem, "valid YAML") from None
        except RecursionError:
            raise FileFormatError(name, "", "nesting too deep", "valid YAML") from None
    except _DuplicateKey as exc:
        raise FileFormatError(name, exc.where, exc.key, "each key once (a duplicate key)") \
            from None
    if data is None:
        raise FileFormatError(name, "", "", "a non-empty file")
    return data


# --------------------------------------------------------------------------- model rules

# The checks that involve more than one key, shared by the pydantic models and the fast path
# below: each returns what was expected, or None when the values are consistent.

def _body_rule(areal_density: Any, mass: Any) -> str | None:
    if (areal_density is None) == (mass is None):
        return "exactly one of areal_density_g_per_mm2 and mass_g"
    return None


def _part_rule(com: Any, mass: Any) -> str | None:
    if (com is None) == (mass is None):
        return "exactly one of com_mm and mass"
    return None


def _tool_rule(finger_n: Any, finger_m: Any, spread: Any, rotation: Any) -> str | None:
    pos = finger_n is not None or finger_m is not None
    if pos and spread is not None:
        return "either finger_n_mm and finger_m_mm or spread_mm, not both"
    if not pos and spread is None:
        return "finger_n_mm and finger_m_mm, or spread_mm"
    if pos and (finger_n is None or finger_m is None):
        return "both finger_n_mm and finger_m_mm"
    if pos and rotation is not None:
        return "rotation_deg only with spread_mm"
    return None


# --------------------------------------------------------------------------- pydantic models

@lru_cache(maxsize=1)
def _models() -> dict[str, Any]:
    try:
        from typing import Annotated, Literal

        from pydantic import BaseModel, ConfigDict, Field, Strict, model_validator
    except ImportError:
        raise MissingExtraError("io", "pydantic") from None

    # Unknown keys are errors; numbers, integers and names must be given as such (a number
    # written as text is an error), while [x, y] lists become pairs.
    strict = ConfigDict(extra="forbid", allow_inf_nan=False)
    Num = Annotated[float, Strict()]
    Int = Annotated[int, Strict()]
    Str = Annotated[str, Strict()]
    pair = tuple[Num, Num]

    class Weight(BaseModel):
        model_config = strict
        position_mm: pair
        mass_g: Num = Field(gt=0)
        radius_mm: Num = Field(default=0.0, ge=0)

    class Hole(BaseModel):
        model_config = strict
        center_mm: pair
        radius_mm: Num = Field(gt=0)

    class Body(BaseModel):
        model_config = strict
        areal_density_g_per_mm2: Num | None = Field(default=None, gt=0)
        mass_g: Num | None = Field(default=None, gt=0)

        @model_validator(mode="after")
        def _one(self) -> Body:
            if msg := _body_rule(self.areal_density_g_per_mm2, self.mass_g):
                raise ValueError(msg)
            return self

    class Mass(BaseModel):
        model_config = strict
        body: Body
        holes: list[Hole] = []
        weights: list[Weight] = []

    class PartFile(BaseModel):
        model_config = strict
        name: Str = Field(min_length=1)
        outline_mm: list[pair] = Field(min_length=3, max_length=MAX_VERTICES)
        com_mm: pair | None = None
        mass: Mass | None = None
        corner: Int | None = Field(default=None, ge=0)
        schema_version: Literal[1] = 1

        @model_validator(mode="after")
        def _one(self) -> PartFile:
            if msg := _part_rule(self.com_mm, self.mass):
                raise ValueError(msg)
            return self

    class ToolFile(BaseModel):
        model_config = strict
        name: Str = Field(default="tool", min_length=1)
        finger_n_mm: pair | None = None
        finger_m_mm: pair | None = None
        spread_mm: Num | None = Field(default=None, gt=0)
        rotation_deg: Num | None = None
        finger_radius_mm: Num = Field(default=0.0, ge=0)
        mu_contact: Num | None = Field(default=None, ge=0, le=MU_CONTACT_MAX)
        schema_version: Literal[1] = 1

        @model_validator(mode="after")
        def _fingers(self) -> ToolFile:
            if msg := _tool_rule(self.finger_n_mm, self.finger_m_mm, self.spread_mm,
                                 self.rotation_deg):
                raise ValueError(msg)
            return self

    return {"PartFile": PartFile, "ToolFile": ToolFile}


# --------------------------------------------------------------------------- fast path

# Importing pydantic and setting up its models takes longer than the rest of a whole
# ``pushplan plan`` run. A plain check therefore accepts the documents that are plainly
# valid, with the same values the models give; whatever it does not accept goes to the
# pydantic models, which decide and word the error. ``tests/test_io_fast.py`` checks that
# this table matches the models and that the fast path accepts nothing the models refuse.

_REQUIRED = object()
_NO = object()  # the fast path does not accept the value


def _num(x: Any) -> Any:
    if type(x) is float:
        return x if math.isfinite(x) else _NO
    if type(x) is int and abs(x) < 1 << 53:
        return float(x)
    return _NO


def _pair(x: Any) -> Any:
    if type(x) not in (list, tuple) or len(x) != 2:
        return _NO
    a, b = _num(x[0]), _num(x[1])
    return _NO if a is _NO or b is _NO else (a, b)


def _bounded(kind: Any, gt: float | None = None, ge: float | None = None,
             le: float | None = None) -> Any:
    def check(x: Any) -> Any:
        v = kind(x)
        if v is _NO or (gt is not None and not v > gt) or (ge is not None and not v >= ge) \
                or (le is not None and not v <= le):
            return _NO
        return v
    return check


def _name(x: Any) -> Any:
    return x if type(x) is str and x else _NO


def _index(x: Any) -> Any:
    return x if type(x) is int and x >= 0 else _NO


def _version(x: Any) -> Any:
    return x if type(x) is int and x == 1 else _NO


def _list_of(kind: Any, min_length: int = 0, max_length: int | None = None) -> Any:
    def check(x: Any) -> Any:
        if type(x) is not list or len(x) < min_length or \
                (max_length is not None and len(x) > max_length):
            return _NO
        out = [kind(v) for v in x]
        return _NO if any(v is _NO for v in out) else out
    return check


def _optional(kind: Any) -> Any:
    def check(x: Any) -> Any:
        return None if x is None else kind(x)
    return check


def _mapping(fields: dict[str, tuple[Any, Any]], rule: Any = None) -> Any:
    def check(x: Any) -> Any:
        if type(x) is not dict or not all(type(k) is str and k in fields for k in x):
            return _NO
        out: dict[str, Any] = {}
        for key, (kind, default) in fields.items():
            if key not in x:
                if default is _REQUIRED:
                    return _NO
                out[key] = list(default) if isinstance(default, list) else default
                continue
            v = kind(x[key])
            if v is _NO:
                return _NO
            out[key] = v
        ns = SimpleNamespace(**out)
        return _NO if rule is not None and rule(ns) else ns
    return check


_POSITIVE = _bounded(_num, gt=0)
_FAST_BODY = _mapping({"areal_density_g_per_mm2": (_optional(_POSITIVE), None),
                       "mass_g": (_optional(_POSITIVE), None)},
                      lambda b: _body_rule(b.areal_density_g_per_mm2, b.mass_g))
_FAST_MASS = _mapping({
    "body": (_FAST_BODY, _REQUIRED),
    "holes": (_list_of(_mapping({"center_mm": (_pair, _REQUIRED),
                                 "radius_mm": (_POSITIVE, _REQUIRED)})), []),
    "weights": (_list_of(_mapping({"position_mm": (_pair, _REQUIRED),
                                   "mass_g": (_POSITIVE, _REQUIRED),
                                   "radius_mm": (_bounded(_num, ge=0), 0.0)})), []),
})
#: The fast path of each model: key -> (check, default).
_FAST = {
    "PartFile": _mapping({
        "name": (_name, _REQUIRED),
        "outline_mm": (_list_of(_pair, 3, MAX_VERTICES), _REQUIRED),
        "com_mm": (_optional(_pair), None),
        "mass": (_optional(_FAST_MASS), None),
        "corner": (_optional(_index), None),
        "schema_version": (_version, 1),
    }, lambda p: _part_rule(p.com_mm, p.mass)),
    "ToolFile": _mapping({
        "name": (_name, "tool"),
        "finger_n_mm": (_optional(_pair), None),
        "finger_m_mm": (_optional(_pair), None),
        "spread_mm": (_optional(_POSITIVE), None),
        "rotation_deg": (_optional(_num), None),
        "finger_radius_mm": (_bounded(_num, ge=0), 0.0),
        "mu_contact": (_optional(_bounded(_num, ge=0, le=MU_CONTACT_MAX)), None),
        "schema_version": (_version, 1),
    }, lambda t: _tool_rule(t.finger_n_mm, t.finger_m_mm, t.spread_mm, t.rotation_deg)),
}


_EXPECTED = {
    "missing": "a value (missing field)",
    "extra_forbidden": "no such key",
    "float_type": "a number",
    "float_parsing": "a number",
    "int_type": "an integer",
    "int_parsing": "an integer",
    "int_from_float": "an integer",
    "string_type": "a string",
    "list_type": "a list",
    "tuple_type": "a list of two numbers [x, y]",
    "too_short": "more items",
    "too_long": "fewer items",
    "model_type": "a mapping of keys to values",
    "dict_type": "a mapping of keys to values",
    "finite_number": "a finite number",
    "string_too_short": "a non-empty string",
    "literal_error": "schema version 1",
}


def _raise_validation(path: str, exc: Any, kind: str, allowed: list[str]) -> None:
    err = exc.errors(include_url=False)[0]
    loc = ".".join(str(x) for x in err.get("loc", ()))
    typ = err.get("type", "")
    ctx = err.get("ctx") or {}
    value = err.get("input")
    if typ == "missing":
        value = None
    if typ in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
              "less_than_equal": "<="}[typ]
        bound = next(iter(ctx.values()), "?")
        expected = f"a number {op} {bound}"
    elif typ == "value_error":
        expected = str(err.get("msg", "")).removeprefix("Value error, ")
        value = f"keys {sorted(value)}" if isinstance(value, dict) else value
    elif typ == "too_short" and loc == "outline_mm":
        expected = "a polygon with at least 3 vertices"
        value = f"{len(value)} vertices" if isinstance(value, list) else value
    elif typ == "too_long" and loc == "outline_mm":
        expected = f"an outline of at most {MAX_VERTICES} vertices"
        value = f"{len(value)} vertices" if isinstance(value, list) else value
    elif typ in ("model_type", "dict_type") and not loc:
        expected = f"a {kind} description (a mapping of keys to values)"
    elif typ == "extra_forbidden" and len(err.get("loc", ())) == 1:
        expected = "a known key (" + ", ".join(allowed) + ")"
    else:
        expected = _EXPECTED.get(typ, str(err.get("msg", "a valid value")).lower())
    if isinstance(value, (dict, list)) and len(str(value)) > 60:
        value = type(value).__name__
    raise FileFormatError(path, loc, value, expected) from None


def _validate(path: str, data: Any, model: str, kind: str) -> Any:
    """The validated content of a part or tool file: the fast path's when it accepts the
    document, else the pydantic model's (which raises the error)."""
    fast = _FAST[model](data)
    if fast is not _NO:
        return fast
    from pydantic import ValidationError

    cls = _models()[model]
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        _raise_validation(path, exc, kind, [k for k in cls.model_fields if k != "schema_version"])


_PART_FIELDS = {"outline": "outline_mm", "com": "com_mm", "mass": "mass", "corner": "corner",
                "areal_density": "mass.body", "name": "name", "holes": "mass.holes",
                "weights": "mass.weights"}


def _rename(field: str, table: dict[str, str]) -> str:
    head, dot, rest = field.partition(".")
    head_b, br, idx = head.partition("[")
    mapped = table.get(head_b, head_b)
    return mapped + (br + idx if br else "") + (dot + rest if dot else "")


def load_part_spec(path: PathLike) -> PartSpec:
    """Read a part file (YAML or JSON) and the corner it names, or a drawing (DXF, SVG) or
    mesh (STL, OBJ, PLY) by its suffix, as ``pushplan import`` reads it (:mod:`pushplan.cad`)."""
    name = str(path)
    if name.lower().endswith((".dxf", ".svg", ".stl", ".obj", ".ply")):
        from .cad import drawing_part, read_drawing  # the CAD libraries: only for these

        return PartSpec(drawing_part(read_drawing(path)))
    data = _validate(name, read_document(path), "PartFile", "part")
    try:
        if data.com_mm is not None:
            part = Part(data.outline_mm, data.com_mm, name=data.name)
        else:
            weights = tuple(MassElement(w.position_mm, w.mass_g, w.radius_mm)
                            for w in data.mass.weights)
            holes = tuple((h.center_mm, h.radius_mm) for h in data.mass.holes)
            body = data.mass.body
            if body.areal_density_g_per_mm2 is not None:
                rho = body.areal_density_g_per_mm2
            else:
                area = abs(float(signed_area(data.outline_mm))) - sum(math.pi * r * r
                                                                for _, r in holes)
                if area <= 0:
                    raise InputError("mass.holes", len(holes),
                                     "holes smaller than the outline's area")
                rho = body.mass_g / area
            part = Part.from_mass(data.outline_mm, areal_density=rho, weights=weights,
                                  holes=holes, name=data.name, mass_unit="g")
        if data.corner is not None:
            part.corner(data.corner)
    except FileFormatError:
        raise
    except InputError as exc:
        raise FileFormatError(name, _rename(exc.field, _PART_FIELDS), exc.value,
                              exc.expected) from None
    return PartSpec(part, data.corner)


def load_part(path: PathLike) -> Part:
    """Read a part file (YAML or JSON); see :func:`load_part_spec`."""
    return load_part_spec(path).part


def load_tool(path: PathLike) -> ToolSpec:
    """Read a tool file (YAML or JSON)."""
    name = str(path)
    data = _validate(name, read_document(path), "ToolFile", "tool")
    try:
        if data.spread_mm is not None:
            rot = math.radians(data.rotation_deg or 0.0)
            half = data.spread_mm / 2.0
            n = rotate([-half, 0.0], rot)
            m = rotate([half, 0.0], rot)
            tool = Tool((float(n[0]), float(n[1])), (float(m[0]), float(m[1])), 0.0,
                        data.finger_radius_mm)
        else:
            tool = Tool(data.finger_n_mm, data.finger_m_mm, 0.0, data.finger_radius_mm)
        if not tool.finger_m[0] > tool.finger_n[0]:
            field = "rotation_deg" if data.spread_mm is not None else "finger_m_mm"
            raise InputError(field, list(tool.finger_m),
                             "the right finger M to the right of the left finger N (M_x > N_x)")
    except FileFormatError:
        raise
    except InputError as exc:
        table = {"finger_n": "finger_n_mm", "finger_m": "finger_m_mm", "spread": "spread_mm",
                 "finger_radius": "finger_radius_mm"}
        if data.spread_mm is not None:  # the fingers were made from spread_mm
            table.update(finger_n="spread_mm", finger_m="spread_mm")
        raise FileFormatError(name, _rename(exc.field, table), exc.value, exc.expected) from None
    return ToolSpec(tool, data.name, data.mu_contact)


def _dump(data: dict[str, Any], path: PathLike) -> str:
    if Path(path).suffix.lower() == ".json":
        return json_text(data)
    return str(_yaml().safe_dump(data, sort_keys=False))


def save_part(part: Part, path: PathLike, *, force: bool = False,
              corner: int | None = None) -> Path:
    """Write a part file (YAML, or JSON by the ``.json`` suffix) with its CoM."""
    data: dict[str, Any] = {"name": part.name, "outline_mm": [list(v) for v in part.outline],
                            "com_mm": list(part.com)}
    if corner is not None:
        data["corner"] = corner
    return write_atomic(path, _dump(data, path), force=force)


def save_tool(spec: ToolSpec, path: PathLike, *, force: bool = False) -> Path:
    """Write a tool file (YAML, or JSON by the ``.json`` suffix)."""
    t = spec.tool
    data: dict[str, Any] = {"name": spec.name, "finger_n_mm": list(t.finger_n),
                            "finger_m_mm": list(t.finger_m),
                            "finger_radius_mm": t.finger_radius}
    if spec.mu_contact is not None:
        data["mu_contact"] = spec.mu_contact
    return write_atomic(path, _dump(data, path), force=force)
