"""The catalogue model of a sweep: its part files, its options and the rows to compute.

:func:`catalogue_files` lists a catalogue's part files (a folder, a list file or one part
file), :class:`SweepOptions` is what every row is computed with (the uncertainty, the
tier of capture sets, the Monte Carlo) and :class:`SweepTask` one row to compute: a part,
a tool and μ_c, with the hashes that identify the row for a resumed run.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from ..errors import InputError

#: Bumped whenever what a row holds changes: rows of another version are computed again.
SWEEP_VERSION = 1
#: The file formats a catalogue folder's parts may have (what :func:`pushplan.io.load_part_spec`
#: reads); other files in the folder are ignored.
PART_SUFFIXES = (".yaml", ".yml", ".json", ".dxf", ".svg", ".stl", ".obj", ".ply")
#: The tiers a sweep can compute, cheapest first.
TIERS = ("guaranteed", "simulated")
#: The default capture-set grid of each tier (mm, degrees): the simulated tier costs a push
#: per start and model, so its grid is coarser.
DEFAULT_TIER_RESOLUTION = {"guaranteed": (5.0, 5.0), "simulated": (10.0, 10.0)}


@dataclass(frozen=True)
class SweepOptions:
    """What every row of a sweep is computed with (files' units: mm and degrees).

    Attributes
    ----------
    uncertainty : (ε_x mm, ε_y mm, ε_θ deg)
        The pose uncertainty each part is planned for (at the nominal pose (0, 0, 0)).
    trials : int
        Monte Carlo pushes per row (0: none; ``success_rate`` is then null).
    seed : int
        The Monte Carlo's seed (the same draws for every row).
    pressure : str
        The Monte Carlo's support pressure (:func:`pushplan.sim.montecarlo.monte_carlo`).
    tier : {"guaranteed", "simulated"}
        The most expensive tier computed: ``guaranteed`` (eqs. 2-7 and the guaranteed
        capture set) or ``simulated`` (also the simulated capture set).
    resolution : (mm, deg)
        The guaranteed capture set's grid spacing.
    sim_resolution : (mm, deg)
        The simulated capture set's grid spacing (a push per start and model: coarser).
    """

    uncertainty: tuple[float, float, float] = (2.0, 2.0, 5.0)
    trials: int = 50
    seed: int = 0
    pressure: str = "random"
    tier: str = "guaranteed"
    resolution: tuple[float, float] = DEFAULT_TIER_RESOLUTION["guaranteed"]
    sim_resolution: tuple[float, float] = DEFAULT_TIER_RESOLUTION["simulated"]

    def __post_init__(self) -> None:
        if self.tier not in TIERS:
            raise InputError("tier", self.tier, " or ".join(TIERS))
        ex, ey, et = (float(v) for v in self.uncertainty)
        if not all(math.isfinite(v) and v >= 0 for v in (ex, ey, et)) or et >= 90:
            raise InputError("uncertainty", self.uncertainty,
                             "three half-widths >= 0 (mm, mm, degrees below 90)")
        for field in ("resolution", "sim_resolution"):
            dx, dth = (float(v) for v in getattr(self, field))
            if not (math.isfinite(dx) and math.isfinite(dth) and dx > 0 and dth > 0):
                raise InputError(field, getattr(self, field), "two grid spacings > 0 (mm,deg)")
            object.__setattr__(self, field, (dx, dth))
        if not isinstance(self.trials, int) or self.trials < 0:
            raise InputError("trials", self.trials, "a number of pushes >= 0")
        object.__setattr__(self, "uncertainty", (ex, ey, et))

    def digest(self) -> str:
        """A hash of the options and of the versions of what the rows depend on."""
        from .._version import __version__
        from ..sim.capture import CAPTURE_VERSION

        doc = {"options": [list(self.uncertainty), self.trials, self.seed, self.pressure,
                           self.tier, list(self.resolution), list(self.sim_resolution)],
               "sweep": SWEEP_VERSION, "capture": CAPTURE_VERSION, "pushplan": __version__}
        return _sha256(json_bytes(doc))


def json_bytes(doc: Any) -> bytes:
    """``doc`` as canonical JSON bytes (sorted keys), for hashing."""
    import json

    return json.dumps(doc, sort_keys=True, separators=(",", ":")).encode()


def _sha256(data: bytes) -> str:
    import hashlib

    return hashlib.sha256(data).hexdigest()


@dataclass(frozen=True)
class SweepTask:
    """One row to compute: a part (with the corner its file names), a tool and μ_c."""

    part_label: str
    part: Any  # Part
    corner: int | None
    tool_label: str
    tool_name: str
    tool: Any  # Tool
    mu_contact: float
    options: SweepOptions
    keys: tuple[str, str, str]  # part, tool and options sha256

    @property
    def key(self) -> tuple[str, str, float, str]:
        """What identifies the row for a resumed run."""
        return (self.keys[0], self.keys[1], float(self.mu_contact), self.keys[2])


def catalogue_files(catalogue: str | os.PathLike[str]) -> list[str]:
    """The part files of a catalogue: a folder (its files of :data:`PART_SUFFIXES`, in
    sub-folders too, sorted), a list file (one path a line, relative to the list's folder;
    blank lines and ``#`` comments skipped) or one part file.

    Raises
    ------
    InputError
        The catalogue does not exist, holds no part file, or lists a missing file.
    """
    from pathlib import Path

    root = Path(catalogue)
    field = "CATALOGUE"
    if root.is_dir():
        files = sorted(str(p) for p in root.rglob("*")
                       if p.is_file() and p.suffix.lower() in PART_SUFFIXES
                       and not any(q.startswith(".") for q in p.relative_to(root).parts))
        if not files:
            raise InputError(field, str(root), "a folder with at least one part file ("
                             + ", ".join(PART_SUFFIXES) + ")")
        return files
    if not root.is_file():
        raise InputError(field, str(root), "a folder of part files or a list file of parts "
                         "(no such file or folder)")
    if root.suffix.lower() in PART_SUFFIXES:
        return [str(root)]
    try:
        text = root.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(field, str(root), f"a readable list file of parts ({exc})") from None
    files = []
    for number, line in enumerate(text.splitlines(), 1):
        entry = line.split("#", 1)[0].strip()
        if not entry:
            continue
        path = Path(entry) if Path(entry).is_absolute() else root.parent / entry
        if not path.is_file():
            raise InputError(f"{root}:{number}", entry, "the path of an existing part file")
        files.append(str(path))
    if not files:
        raise InputError(field, str(root), "a list file naming at least one part file")
    return files


def _load_tools(tool_files: Iterable[str]) -> list[tuple[str, Any, str]]:
    """(label, ToolSpec, sha256 of the file) of each tool file; bad files raise."""
    from pathlib import Path

    from ..io import load_tool

    out = []
    for f in tool_files:
        spec = load_tool(f)
        out.append((str(f), spec, _sha256(Path(f).read_bytes())))
    if not out:
        raise InputError("tool", [], "at least one tool file")
    return out
