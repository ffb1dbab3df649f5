"""Monte Carlo over an uncertainty set: how sure is the push?

N initial poses of the part are drawn uniformly from the box (±ε_x, ±ε_y, ±ε_θ) around
its nominal world pose (the pose of its body frame B; θ turns B about its origin), each is
pushed by the own quasi-static simulator (vectorised chunks, in parallel over the cores),
and the outcomes are summarised: the success rate, the final orientation in the world
(Table I's ω and Δω), the final position spread, the push distance needed, and the
reduction of part entropy.

Part entropy (Sanderson [13], see ``docs/montecarlo.md``): the entropy in bits of the
part's pose distribution measured in cells of a stated resolution (δx, δy, δθ). Before the
push the pose is uniform on the box, H₀ = log₂(Π max(2ε_j, δ_j)/δ_j). After it, H₁ is the
entropy of the final poses binned in such cells (the plug-in estimate; the CoM position
and the orientation). The reduction is ``entropy_bits = H₀ − H₁``; ``entropy_bound_bits``
uses the bounding box of the final poses instead, log₂(Π max(2ε_j, δ_j) / Π max(range_j,
δ_j)), a lower bound of the reduction that does not depend on the number of trials.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from .. import _display
from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..errors import InputError
from ..geometry import FloatArray, Pose, check_finite, wrap_angle
from ..progress import Progress
from ._pool import process_pool
from .pressure import PRESSURE_KINDS, make_pressure
from .quasistatic import SimSettings, simulate_starts
from .scene import PushScene, Wiggle

__all__ = [
    "Uncertainty",
    "Spread",
    "Quantiles",
    "MonteCarloResult",
    "sample_scenes",
    "part_entropy",
    "monte_carlo",
    "summarise",
]

#: The part entropy's cells by default: δx = δy = ``RESOLUTION_FRACTION`` × ρ (the part's
#: radius, the largest distance from its CoM to a vertex) and δθ = ``ANGLE_RESOLUTION``.
RESOLUTION_FRACTION = 0.002
ANGLE_RESOLUTION = math.radians(0.1)
#: The command line's cells (``simulate``, ``validate``, ``report``, ``sweep``): 0.1 mm, 0.1°.
RESOLUTION_MM = (0.1, 0.1, ANGLE_RESOLUTION)


def default_resolution(scene: PushScene) -> tuple[float, float, float]:
    """The part entropy's cells for ``scene``'s part, in its length unit (module constants):
    0.1 mm and 0.1° for a part of radius 50 mm."""
    d = np.asarray(scene.outline, dtype=float) - np.asarray(scene.com, dtype=float)
    r = RESOLUTION_FRACTION * float(np.max(np.hypot(d[:, 0], d[:, 1])))
    return (r, r, ANGLE_RESOLUTION)


#: The support pressure every command draws by default (condition 4: it is unknown, so a
#: random distribution per push): ``simulate``, ``validate`` and ``report`` share it.
DEFAULT_PRESSURE = "random"


@dataclass(frozen=True)
class Uncertainty:
    """Half-widths of the uncertainty box of the part's world pose (±x, ±y, ±θ radians)."""

    x: float
    y: float
    theta: float

    def __post_init__(self) -> None:
        for name in ("x", "y", "theta"):
            v = check_finite(f"uncertainty.{name}", getattr(self, name))
            if v < 0:
                raise InputError(f"uncertainty.{name}", v, "a half-width >= 0")
            object.__setattr__(self, name, v)


@dataclass(frozen=True)
class Spread:
    """Mean, smallest and largest value of a quantity over the trials."""

    mean: float
    min: float
    max: float

    @property
    def range(self) -> float:
        return self.max - self.min


@dataclass(frozen=True)
class Quantiles:
    """Median, 99th percentile and largest value of a quantity over the trials."""

    median: float
    p99: float
    max: float


@dataclass(frozen=True)
class MonteCarloResult:
    """The summary of a Monte Carlo run of one push.

    Attributes
    ----------
    trials : int
        Poses drawn.
    valid : int
        Trials whose start is possible (no finger starts inside the part); the statistics
        below are over these.
    success_rate : float
        Fraction of the valid trials that ended with the corner between the fingers.
    settled_rate : float
        Fraction of the valid trials whose orientation settled within the push.
    theta_final : Spread
        Final orientation of the part (its body frame B) in the world, radians, over the
        successful trials (Table I's ω; its range is Δω).
    x_final, y_final : Spread
        Final CoM position in the world over the successful trials.
    push_distance : Quantiles
        Tool travel until the orientation settled (``settle_tolerance``), over the
        successful trials; ``max`` is NaN if one of them had not settled.
    entropy_bits, entropy_bound_bits : float
        The reduction of part entropy (plug-in estimate, and its lower bound from the
        bounding box of the final poses), over the valid trials.
    entropy_initial_bits, entropy_final_bits : float
        H₀ and H₁.
    resolution : tuple of float
        (δx, δy, δθ) of the entropy.
    uncertainty : Uncertainty
    seed : int
    pressure : str
        The pressure kind, or ``"scene"`` for the nominal scene's own.
    wiggle : Wiggle or None
    settle_tolerance : float
    engine : str
    """

    trials: int
    valid: int
    success_rate: float
    settled_rate: float
    theta_final: Spread
    x_final: Spread
    y_final: Spread
    push_distance: Quantiles
    entropy_bits: float
    entropy_bound_bits: float
    entropy_initial_bits: float
    entropy_final_bits: float
    resolution: tuple[float, float, float]
    uncertainty: Uncertainty
    seed: int
    pressure: str
    wiggle: Wiggle | None
    settle_tolerance: float
    engine: str = "quasistatic"
    schema_version: int = SCHEMA_VERSION

    def describe(self) -> str:
        """One sentence, the same in every output: how many pushes succeeded and settled,
        and where the final orientation lay."""
        t = self.theta_final
        where = (f"final orientation mean {math.degrees(t.mean):.1f} deg, from "
                 f"{math.degrees(t.min):.1f} to {math.degrees(t.max):.1f} deg"
                 if math.isfinite(t.mean) else "no final orientation")
        return (f"{self.engine}, {self.trials} pushes, support pressure {self.pressure}: "
                f"{100 * self.success_rate:.0f} % succeeded, {100 * self.settled_rate:.0f} % "
                f"settled within the push; {where}")

    def _repr_html_(self) -> str:
        """The result as a table, for Jupyter."""
        return _display.repr_html(self)

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MonteCarloResult:
        return from_dict(cls, data)


_SCENE: Literal["scene"] = "scene"


def _pressure_key(pressure: str | None) -> str:
    if pressure is None or pressure == _SCENE:
        return _SCENE
    if pressure not in PRESSURE_KINDS:
        raise InputError("pressure", pressure, f"one of {', '.join(PRESSURE_KINDS)}")
    return pressure


def sample_scenes(scene: PushScene, uncertainty: Uncertainty, trials: int, seed: int, *,
                  pressure: str | None = None,
                  wiggle: Wiggle | None | Literal["scene"] = _SCENE) -> list[PushScene]:
    """The scenes of the trials: the nominal scene with its part pose drawn from the box.

    ``pressure`` (a kind of :data:`~pushplan.sim.pressure.PRESSURE_KINDS`) replaces the
    scene's pressure; ``random`` and ``tripod`` draw a new distribution for every trial. ``wiggle``
    replaces the scene's wiggle (None: no wiggling). The draws depend only on ``seed``.
    """
    n = int(trials)
    if n < 1:
        raise InputError("trials", trials, "a number of trials >= 1")
    kind = _pressure_key(pressure)
    ss = np.random.SeedSequence(int(seed))
    pose_seq, press_seq = ss.spawn(2)
    rng = np.random.default_rng(pose_seq)
    u = rng.uniform(-1.0, 1.0, size=(n, 3)) * np.array([uncertainty.x, uncertainty.y,
                                                        uncertainty.theta])
    p0 = scene.part_pose
    base = scene if wiggle == _SCENE else replace(scene, wiggle=wiggle)
    shared = None
    drawn = kind in ("random", "tripod")  # a new distribution for every trial
    if kind != _SCENE and not drawn:
        shared = make_pressure(kind, scene.outline, scene.com)
        base = replace(base, pressure=shared)
    seeds = press_seq.spawn(n) if drawn else None
    out = []
    for i in range(n):
        sc = replace(base, part_pose=Pose(p0.x + float(u[i, 0]), p0.y + float(u[i, 1]),
                                          p0.theta + float(u[i, 2])))
        if seeds is not None:
            sc = replace(sc, pressure=make_pressure(kind, scene.outline, scene.com,
                                                    rng=np.random.default_rng(seeds[i])))
        out.append(sc)
    return out


def part_entropy(poses: ArrayLike, resolution: ArrayLike) -> float:
    """Plug-in entropy (bits) of poses (N, 3) binned in cells of ``resolution``."""
    p = np.asarray(poses, dtype=float)
    if p.shape[0] == 0:
        return math.nan
    res = np.asarray(resolution, dtype=float)
    cells = np.floor((p - p.min(axis=0)) / res).astype(np.int64)
    _, counts = np.unique(cells, axis=0, return_counts=True)
    q = counts / counts.sum()
    return float(-np.sum(q * np.log2(q)))


def _run_chunk(args: tuple[list[PushScene], SimSettings, bool]) -> dict[str, FloatArray]:
    scenes, settings, stop_early = args
    valid, res = simulate_starts(scenes, settings, stop_early=stop_early)
    out = {
        "pose": np.full((len(scenes), 3), np.nan),
        "com": np.full((len(scenes), 2), np.nan),
        "success": np.zeros(len(scenes), dtype=bool),
        "settle": np.full(len(scenes), np.nan),
        "valid": valid,
        "stopped": np.zeros(len(scenes), dtype=np.int8),
    }
    if valid.any():
        out["pose"][valid] = res.final_pose
        out["com"][valid] = res.final_com
        out["success"][valid] = res.success
        out["settle"][valid] = res.settle_distance
        out["stopped"][valid] = res.stopped
    return out


def _chunks(items: list[PushScene], size: int) -> Iterator[list[PushScene]]:
    for i in range(0, len(items), size):
        yield items[i: i + size]


def simulate_parallel(scenes: list[PushScene], settings: SimSettings, *, workers: int = 1,
                      chunk_size: int | None = None, bar: Progress | None = None,
                      stop_early: bool = False) -> dict[str, FloatArray]:
    """Simulate pushes in chunks on ``workers`` processes; per push arrays.

    ``stop_early`` stops each push once its outcome is decided
    (:func:`~pushplan.sim.quasistatic.simulate_batch`).

    Returns a dict of ``pose`` (M, 3), ``com`` (M, 2), ``success``, ``settle``, ``valid``
    and ``stopped`` (M,) — ``valid`` is False where a finger starts inside the part (such a
    push is not simulated; its other entries are NaN, False or 0); ``stopped`` is the code
    into :data:`~pushplan.sim.quasistatic.STOP_REASONS`.
    """
    n = len(scenes)
    if n == 0:
        return {"pose": np.zeros((0, 3)), "com": np.zeros((0, 2)),
                "success": np.zeros(0, dtype=bool), "settle": np.zeros(0),
                "valid": np.zeros(0, dtype=bool), "stopped": np.zeros(0, dtype=np.int8)}
    size = chunk_size or int(min(5000, max(16, math.ceil(n / (2 * workers)))))
    if size < 1:
        raise InputError("chunk_size", chunk_size, "a chunk size >= 1")
    parts = list(_chunks(scenes, size))
    results: list[dict[str, FloatArray]] = []
    if workers == 1 or len(parts) == 1:
        for p in parts:
            results.append(_run_chunk((p, settings, stop_early)))
            if bar is not None:
                bar.advance(len(p))
    else:
        with process_pool(min(workers, len(parts))) as pool:
            for r in pool.imap(_run_chunk, [(p, settings, stop_early) for p in parts]):
                results.append(r)
                if bar is not None:
                    bar.advance(len(r["valid"]))
    return {k: np.concatenate([r[k] for r in results]) for k in results[0]}


def _spread(x: FloatArray) -> Spread:
    if x.size == 0:
        return Spread(math.nan, math.nan, math.nan)
    return Spread(float(np.mean(x)), float(np.min(x)), float(np.max(x)))


def monte_carlo(scene: PushScene, uncertainty: Uncertainty | Sequence[float], *,
                trials: int = 1000, seed: int = 0, pressure: str | None = None,
                wiggle: Wiggle | None | Literal["scene"] = _SCENE,
                workers: int | None = None, chunk_size: int | None = None,
                settings: SimSettings | None = None,
                resolution: Sequence[float] | None = None,
                progress: bool | None = None) -> MonteCarloResult:
    """Push the part from ``trials`` initial poses drawn from the uncertainty box.

    Parameters
    ----------
    scene : PushScene
        The nominal push (the part at its nominal world pose).
    uncertainty : Uncertainty or (ε_x, ε_y, ε_θ)
        Half-widths of the box of the part's initial world pose (θ in radians).
    trials : int
    seed : int
        The draws, and hence the result, depend only on the seed (not on the workers).
    pressure : {"uniform", "com", "points", "random"}, optional
        The support pressure; default: the scene's own. ``random`` draws one per trial.
    wiggle : Wiggle or None, optional
        Replaces the scene's wiggle; None pushes without wiggling. Default: the scene's.
    workers : int, optional
        Processes (default: the number of cores); 1 runs in this process.
    chunk_size : int, optional
        Pushes simulated together by one vectorised call (default: half of the trials per
        worker, at most 5,000; larger chunks spend less time outside numpy).
    settings : SimSettings, optional
    resolution : (δx, δy, δθ)
        Cells of the part entropy.
    progress : bool, optional
        Draw a progress bar on stderr (default: when stderr is a terminal).

    Returns
    -------
    MonteCarloResult
    """
    unc = uncertainty if isinstance(uncertainty, Uncertainty) else Uncertainty(*uncertainty)
    if resolution is None:
        resolution = default_resolution(scene)
    res_cells = tuple(check_finite("resolution", r) for r in resolution)
    if len(res_cells) != 3 or min(res_cells) <= 0:
        raise InputError("resolution", resolution, "three cell sizes > 0 (dx, dy, dtheta)")
    cfg = settings or SimSettings()
    n_workers = int(workers) if workers is not None else (os.cpu_count() or 1)
    if n_workers < 1:
        raise InputError("workers", workers, "a number of workers >= 1")
    kind = _pressure_key(pressure)
    scenes = sample_scenes(scene, unc, trials, seed, pressure=kind, wiggle=wiggle)
    with Progress(len(scenes), "simulate", enabled=progress) as bar:
        cat = simulate_parallel(scenes, cfg, workers=n_workers, chunk_size=chunk_size,
                                bar=bar)
    return summarise(cat, unc, res_cells, seed=int(seed), pressure=kind,
                     wiggle=scene.wiggle if wiggle == _SCENE else wiggle,
                     settle_tolerance=cfg.settle_tolerance)


def summarise(out: dict[str, FloatArray], unc: Uncertainty, resolution: Sequence[float], *,
              seed: int, pressure: str, wiggle: Wiggle | None,
              settle_tolerance: float) -> MonteCarloResult:
    """The :class:`MonteCarloResult` of per-trial arrays ``pose`` (N, 3), ``com`` (N, 2),
    ``success``, ``settle`` and ``valid`` (N,)."""
    valid = out["valid"].astype(bool)
    ok = valid & out["success"].astype(bool)
    nv = int(valid.sum())
    th = out["pose"][ok, 2]
    if th.size:
        ref = float(np.angle(np.mean(np.exp(1j * th))))
        th = ref + wrap_angle(th - ref)
    settle = out["settle"][ok]
    fin = np.isfinite(settle)
    if settle.size and fin.any():
        q = Quantiles(float(np.median(settle[fin])), float(np.percentile(settle[fin], 99)),
                      float(np.max(settle)) if fin.all() else math.nan)
    else:
        q = Quantiles(math.nan, math.nan, math.nan)
    res = np.asarray(resolution, dtype=float)
    box = 2.0 * np.array([unc.x, unc.y, unc.theta])
    h0 = float(np.sum(np.log2(np.maximum(box, res) / res)))
    fin_pose = np.column_stack([out["com"][valid], out["pose"][valid, 2]])
    if fin_pose.shape[0]:
        ref_all = float(np.angle(np.mean(np.exp(1j * fin_pose[:, 2]))))
        fin_pose[:, 2] = ref_all + wrap_angle(fin_pose[:, 2] - ref_all)
        h1 = part_entropy(fin_pose, res)
        rng = np.ptp(fin_pose, axis=0)
        bound = float(np.sum(np.log2(np.maximum(box, res) / np.maximum(rng, res))))
    else:
        h1 = bound = math.nan
    return MonteCarloResult(
        trials=int(valid.size), valid=nv,
        success_rate=float(ok.sum() / nv) if nv else math.nan,
        settled_rate=float(np.isfinite(out["settle"][valid]).sum() / nv) if nv else math.nan,
        theta_final=_spread(th), x_final=_spread(out["com"][ok, 0]),
        y_final=_spread(out["com"][ok, 1]), push_distance=q,
        entropy_bits=h0 - h1, entropy_bound_bits=bound, entropy_initial_bits=h0,
        entropy_final_bits=h1, resolution=(float(res[0]), float(res[1]), float(res[2])),
        uncertainty=unc, seed=seed, pressure=pressure, wiggle=wiggle,
        settle_tolerance=settle_tolerance)
