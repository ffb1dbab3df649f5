"""Plan files: a :class:`~pushplan.planning.PushPlan` written as JSON and read back.

The file holds the command line's keys (mm, degrees) beside the full plan (radians), as
``pushplan plan --json`` prints it (:func:`pushplan.planning.plan_to_json`). It lives above
the planner, so that reading a part or tool file (:mod:`pushplan.io`) does not load it.
"""

from __future__ import annotations

import math
from pathlib import Path

from ._serialize import SCHEMA_VERSION, _plain
from .errors import FileFormatError, InputError
from .geometry import Pose
from .io import PathLike, read_document
from .output import json_text, write_atomic
from .planning import PushPlan, plan_to_json

__all__ = ["plan_text", "save_plan", "load_plan"]


def plan_text(plan: PushPlan) -> str:
    """The text of a plan file: :func:`~pushplan.plan_result.plan_to_json` as JSON."""
    return json_text(_plain(plan_to_json(plan)))


def save_plan(plan: PushPlan, path: PathLike, *, force: bool = False) -> Path:
    """Write a plan as JSON: the command line's keys (mm, degrees) and the full plan."""
    return write_atomic(path, plan_text(plan), force=force)


#: The plan's fields that a robot program needs: they must be finite numbers in a plan file.
_PLAN_FINITE = ("gamma", "psi", "tool_start", "finger_n", "finger_m", "finger_radius",
                "path_start", "path_end", "push_distance", "theta_f", "final_pose")


def load_plan(path: PathLike) -> PushPlan:
    """Read a plan written by :func:`save_plan` or ``pushplan plan --json``.

    The file's ``schema_version`` (at the top and in ``plan``) must be the current one, and
    the tool path, the final pose and the push's angles must be finite numbers.
    """
    name = str(path)
    data = read_document(path)
    if isinstance(data, dict) and "plan" in data:
        version = data.get("schema_version", SCHEMA_VERSION)
        if version != SCHEMA_VERSION:
            raise FileFormatError(name, "schema_version", version,
                                  f"schema version {SCHEMA_VERSION}")
        if not isinstance(data["plan"], dict):
            raise FileFormatError(name, "plan", type(data["plan"]).__name__,
                                  "a plan (a JSON object)")
        data = data["plan"]
    if not isinstance(data, dict):
        raise FileFormatError(name, "", type(data).__name__, "a plan (a JSON object)")
    try:
        plan = PushPlan.from_dict(data)
    except InputError as exc:
        raise FileFormatError(name, exc.field, exc.value, exc.expected) from None
    for key in _PLAN_FINITE:
        value = getattr(plan, key)
        numbers = (value.x, value.y, value.theta) if isinstance(value, Pose) else \
            value if isinstance(value, tuple) else (value,)
        if not all(math.isfinite(v) for v in numbers):
            raise FileFormatError(name, key, data.get(key), "finite numbers")
    return plan
