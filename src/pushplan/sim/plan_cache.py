"""Checked plans on disk: a repeated ``pushplan plan`` is read back, its check included.

A plan of :func:`~pushplan.sim.verify.plan_checked` depends on its inputs (the part, the
tool, the pose and its uncertainty, μ_c, the target, the options) and on the code that
planned and checked it. The key holds the inputs and a digest of the package's source, so a
plan made by other code (another release, or an edited checkout) is never read back; the
file is the plan as :meth:`~pushplan.planning.PushPlan.to_dict` writes it. The folder is the
capture sets' (:class:`~pushplan.sim.capture.CaptureCache`: ``$PUSHPLAN_CACHE``, else
``$XDG_CACHE_HOME/pushplan``, else ``~/.cache/pushplan``).
"""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..part import Part
from ..plan_result import PushPlan
from ..tool import Tool
from .capture import DiskCache

__all__ = ["PlanCache", "source_digest"]


@functools.cache
def source_digest() -> str:
    """A digest of every Python source file of the package (names and contents)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:32]


class PlanCache(DiskCache):
    """Checked plans on disk, one JSON file each, keyed by their inputs and the code
    (:class:`~pushplan.sim.capture.DiskCache`'s folder). ``enabled=False`` (``pushplan plan
    --no-cache``) neither reads nor writes. A file that cannot be read is planned again.
    """

    def path(self, part: Part, tool: Tool, inputs: dict[str, Any]) -> Path:
        """The file of the plan of ``part``, ``tool`` (at γ = 0) and ``inputs``."""
        base = tool.with_rotation(0.0)
        doc = {"code": source_digest(), "outline": part.outline, "com": part.com,
               "name": part.name, "finger_n": base.n.tolist(), "finger_m": base.m.tolist(),
               "radius": tool.finger_radius, "inputs": inputs}
        key = hashlib.sha256(json.dumps(doc, sort_keys=True, default=repr).encode()
                             ).hexdigest()[:32]
        return self.folder / f"plan-{key}.json"

    def load(self, path: Path) -> PushPlan | None:
        """The plan stored at ``path``, or None (missing, unreadable, or disabled)."""
        if not self.enabled or not path.is_file():
            self.misses += 1
            return None
        try:
            plan = PushPlan.from_dict(json.loads(path.read_text()))
        except (OSError, ValueError, TypeError, KeyError, InputError):
            self.misses += 1
            return None
        self.hits += 1
        return plan

    def store(self, path: Path, plan: PushPlan) -> None:
        """Keep ``plan`` at ``path`` (when enabled)."""
        if self.enabled:
            self._write(path, json.dumps(plan.to_dict()))
