"""Part, tool and plan files: YAML or JSON, validated with pydantic (the ``io`` extra).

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
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from .errors import FileFormatError, InputError, MissingExtraError
from .geometry import rotate
from .output import write_atomic
from .part import MassElement, Part, polygon_area
from .planning import PushPlan, plan_to_json
from .tool import Tool

__all__ = ["PartSpec", "ToolSpec", "load_part", "load_part_spec", "load_tool", "save_part",
           "save_tool", "save_plan", "load_plan", "read_document"]

PathLike = str | os.PathLike[str]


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


def read_document(path: PathLike) -> Any:
    """The parsed content of a YAML or JSON file (JSON by the ``.json`` suffix)."""
    p = Path(path)
    name = str(path)
    try:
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
    if p.suffix.lower() == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as exc:
            raise FileFormatError(name, f"line {exc.lineno}", exc.msg, "valid JSON") from None
    yaml = _yaml()
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise FileFormatError(name, where, problem, "valid YAML") from None
    if data is None:
        raise FileFormatError(name, "", "", "a non-empty file")
    return data


# --------------------------------------------------------------------------- pydantic models

@lru_cache(maxsize=1)
def _models() -> dict[str, Any]:
    try:
        from typing import Annotated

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
            if (self.areal_density_g_per_mm2 is None) == (self.mass_g is None):
                raise ValueError("exactly one of areal_density_g_per_mm2 and mass_g")
            return self

    class Mass(BaseModel):
        model_config = strict
        body: Body
        holes: list[Hole] = []
        weights: list[Weight] = []

    class PartFile(BaseModel):
        model_config = strict
        name: Str = Field(min_length=1)
        outline_mm: list[pair] = Field(min_length=3)
        com_mm: pair | None = None
        mass: Mass | None = None
        corner: Int | None = Field(default=None, ge=0)
        schema_version: Int = 1

        @model_validator(mode="after")
        def _one(self) -> PartFile:
            if (self.com_mm is None) == (self.mass is None):
                raise ValueError("exactly one of com_mm and mass")
            return self

    class ToolFile(BaseModel):
        model_config = strict
        name: Str = Field(default="tool", min_length=1)
        finger_n_mm: pair | None = None
        finger_m_mm: pair | None = None
        spread_mm: Num | None = Field(default=None, gt=0)
        rotation_deg: Num | None = None
        finger_radius_mm: Num = Field(default=0.0, ge=0)
        mu_contact: Num | None = Field(default=None, ge=0)
        schema_version: Int = 1

        @model_validator(mode="after")
        def _fingers(self) -> ToolFile:
            pos = self.finger_n_mm is not None or self.finger_m_mm is not None
            if pos and self.spread_mm is not None:
                raise ValueError("either finger_n_mm and finger_m_mm or spread_mm, not both")
            if not pos and self.spread_mm is None:
                raise ValueError("finger_n_mm and finger_m_mm, or spread_mm")
            if pos and (self.finger_n_mm is None or self.finger_m_mm is None):
                raise ValueError("both finger_n_mm and finger_m_mm")
            if pos and self.rotation_deg is not None:
                raise ValueError("rotation_deg only with spread_mm")
            return self

    return {"PartFile": PartFile, "ToolFile": ToolFile}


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
    elif typ == "too_short" and "outline" in loc:
        expected = "a polygon with at least 3 vertices"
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
    from pydantic import ValidationError

    cls = _models()[model]
    try:
        return cls.model_validate(data)
    except ValidationError as exc:
        _raise_validation(path, exc, kind, [k for k in cls.model_fields if k != "schema_version"])


_PART_FIELDS = {"outline": "outline_mm", "com": "com_mm", "mass": "mass", "corner": "corner",
                "areal_density": "mass.body", "name": "name"}


def _rename(field: str, table: dict[str, str]) -> str:
    head, dot, rest = field.partition(".")
    head_b, br, idx = head.partition("[")
    mapped = table.get(head_b, head_b)
    return mapped + (br + idx if br else "") + (dot + rest if dot else "")


def load_part_spec(path: PathLike) -> PartSpec:
    """Read a part file (YAML or JSON) and the corner it names."""
    name = str(path)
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
                area = abs(polygon_area(data.outline_mm)) - sum(math.pi * r * r
                                                                for _, r in holes)
                if area <= 0:
                    raise InputError("mass.holes", len(holes),
                                     "holes smaller than the outline's area")
                rho = body.mass_g / area
            part = Part.from_mass(data.outline_mm, areal_density=rho, weights=weights,
                                  holes=holes, name=data.name)
        if data.corner is not None:
            part.corner(data.corner, source=True)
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
        raise FileFormatError(name, _rename(exc.field, table), exc.value, exc.expected) from None
    return ToolSpec(tool, data.name, data.mu_contact)


def _dump(data: dict[str, Any], path: PathLike) -> str:
    if Path(path).suffix.lower() == ".json":
        return json.dumps(data, indent=2, allow_nan=False) + "\n"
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


def save_plan(plan: PushPlan, path: PathLike, *, force: bool = False) -> Path:
    """Write a plan as JSON: the command line's keys (mm, degrees) and the full plan."""
    text = json.dumps(plan_to_json(plan), indent=2, allow_nan=False) + "\n"
    return write_atomic(path, text, force=force)


def load_plan(path: PathLike) -> PushPlan:
    """Read a plan written by :func:`save_plan` or ``pushplan plan --json``."""
    name = str(path)
    data = read_document(path)
    if isinstance(data, dict) and isinstance(data.get("plan"), dict):
        data = data["plan"]
    if not isinstance(data, dict):
        raise FileFormatError(name, "", type(data).__name__, "a plan (a JSON object)")
    try:
        return PushPlan.from_dict(data)
    except InputError as exc:
        raise FileFormatError(name, exc.field, exc.value, exc.expected) from None
