"""The polygon module's convex decomposition and the MuJoCo model build it feeds: time.

Prints, for a 202-vertex comb (50 teeth), a 1,000-vertex star and a 1,000-vertex ellipse:

1. the time of :func:`pushplan.polygon.convex_pieces` (shapely's constrained Delaunay
   triangulation and a Hertel–Mehlhorn merge), against the former ear clipping + Hertel–
   Mehlhorn code (O(n³), kept below only as the baseline) and against shapely computing
   the polygon's area (a floor: building the GEOS polygon), all measured in this run;
2. the number of pieces each gives;
3. the MuJoCo model build (:func:`pushplan.sim.mujoco.build_push`) for the 1,000-vertex
   star and ellipse, with the new decomposition and with the baseline's.

Run: ``python benchmarks/bench_polygon.py [--quick]``. ``--quick`` skips the baseline on
the star (about half a minute for the decomposition alone, once more for the build).
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from pushplan.errors import InputError
from pushplan.geometry import FloatArray, Pose, cross2
from pushplan.polygon import convex_pieces, counter_clockwise

_EPS = 1e-12


# ------------------------------------------------------------------ the former code (baseline)


def _is_convex(a: FloatArray, b: FloatArray, c: FloatArray) -> bool:
    return float(cross2(b - a, c - b)) > _EPS


def _in_triangle(p: FloatArray, a: FloatArray, b: FloatArray, c: FloatArray) -> bool:
    d1 = float(cross2(b - a, p - a))
    d2 = float(cross2(c - b, p - b))
    d3 = float(cross2(a - c, p - c))
    return d1 >= -_EPS and d2 >= -_EPS and d3 >= -_EPS


def old_triangulate(outline: ArrayLike) -> list[tuple[int, int, int]]:
    """Ear-clipping triangulation of a simple counter-clockwise polygon.

    Returns the triangles as vertex-index triples, each counter-clockwise.
    """
    p = np.asarray(outline, dtype=float)
    idx = list(range(len(p)))
    tris: list[tuple[int, int, int]] = []
    guard = 0
    while len(idx) > 3:
        n = len(idx)
        for k in range(n):
            i0, i1, i2 = idx[(k - 1) % n], idx[k], idx[(k + 1) % n]
            a, b, c = p[i0], p[i1], p[i2]
            if not _is_convex(a, b, c):
                continue
            if any(_in_triangle(p[j], a, b, c) for j in idx if j not in (i0, i1, i2)):
                continue
            tris.append((i0, i1, i2))
            idx.pop(k)
            break
        else:
            # Only collinear or degenerate ears remain: drop a vertex that adds no area.
            flat = [k for k in range(n) if abs(float(cross2(p[idx[k]] - p[idx[k - 1]],
                                                          p[idx[(k + 1) % n]] - p[idx[k]])))
                    <= _EPS]
            if not flat:
                raise InputError("outline", p.tolist(), "a simple (non-self-intersecting) "
                                 "polygon")
            idx.pop(flat[0])
        guard += 1
        if guard > 10 * len(p) ** 2:  # pragma: no cover - defensive
            raise InputError("outline", p.tolist(), "a simple polygon")
    tris.append((idx[0], idx[1], idx[2]))
    return tris


def _convex_ring(p: FloatArray, ring: list[int]) -> bool:
    n = len(ring)
    return all(_is_convex(p[ring[k - 1]], p[ring[k]], p[ring[(k + 1) % n]]) or
               abs(float(cross2(p[ring[k]] - p[ring[k - 1]],
                                p[ring[(k + 1) % n]] - p[ring[k]]))) <= _EPS
               for k in range(n))


def _merge(r1: list[int], r2: list[int], u: int, v: int) -> list[int]:
    """Join two rings that share the edge u→v (in r1) / v→u (in r2)."""
    k1 = r1.index(u)
    rot1 = r1[k1 + 1:] + r1[:k1 + 1]  # ... ends with u, starts after u: begins with v
    k2 = r2.index(u)
    rot2 = r2[k2:] + r2[:k2]  # starts with u, ends with v
    # rot1 = [v, ..., u]; rot2 = [u, ..., v]; the union drops the shared endpoints once.
    return rot1[:-1] + rot2[:-1]


def old_convex_pieces(outline: ArrayLike) -> list[FloatArray]:
    """The former ear clipping + Hertel–Mehlhorn decomposition (the baseline)."""
    p = counter_clockwise(outline)
    n = len(p)
    if _convex_ring(p, list(range(n))):
        return [p.copy()]
    rings = [list(t) for t in old_triangulate(p)]
    merged = True
    while merged:
        merged = False
        for i in range(len(rings)):
            for j in range(i + 1, len(rings)):
                r1, r2 = rings[i], rings[j]
                shared = None
                for k in range(len(r1)):
                    u, v = r1[k], r1[(k + 1) % len(r1)]
                    # A diagonal is traversed u→v in one ring and v→u in the other.
                    if v in r2 and r2[(r2.index(v) + 1) % len(r2)] == u:
                        shared = (u, v)
                        break
                if shared is None:
                    continue
                cand = _merge(r1, r2, *shared)
                if _convex_ring(p, cand):
                    rings[i] = cand
                    rings.pop(j)
                    merged = True
                    break
            if merged:
                break
    return [p[r].copy() for r in rings]


# ------------------------------------------------------------------ shapes


def comb(teeth: int) -> FloatArray:
    """A comb of unit teeth and gaps on a stepped base bar: 4 · teeth + 2 vertices."""
    right = 2.0 * teeth - 1.0
    pts = [(0.0, 0.0), (0.5 * right, 0.0), (0.5 * right, -1.0), (right, -1.0)]
    for i in range(teeth - 1, -1, -1):
        x0 = 2.0 * i
        pts += [(x0 + 1.0, 12.0), (x0, 12.0)]
        if i > 0:
            pts += [(x0, 2.0), (x0 - 1.0, 2.0)]
    return np.array(pts)


def star(n: int) -> FloatArray:
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    r = np.where(np.arange(n) % 2 == 0, 50.0, 20.0)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=-1)


def ellipse(n: int) -> FloatArray:
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    return np.stack([60.0 * np.cos(th), 25.0 * np.sin(th)], axis=-1)


def best_of(fn: Callable[[], Any], seconds: float = 0.5, at_most: int = 50) -> float:
    """The best wall time of repeated calls (at least one, until ``seconds`` are spent)."""
    best = math.inf
    spent = 0.0
    for _ in range(at_most):
        t0 = time.perf_counter()
        fn()
        dt = time.perf_counter() - t0
        best = min(best, dt)
        spent += dt
        if spent >= seconds:
            break
    return best


def decomposition(shapes: dict[str, FloatArray], quick: bool) -> None:
    import shapely

    print("1. convex decomposition (best wall time)")
    print(f"{'outline':<22}{'vertices':>9}{'shapely area':>14}{'new':>11}{'pieces':>8}"
          f"{'baseline':>12}{'pieces':>8}{'baseline/new':>14}{'new/area':>10}")
    for name, p in shapes.items():
        t_area = best_of(lambda p=p: shapely.Polygon(p).area)
        t_new = best_of(lambda p=p: convex_pieces(p))
        k_new = len(convex_pieces(p))
        if quick and name.startswith("star"):
            old = "skipped"
            k_old = ratio = ""
        else:
            t0 = time.perf_counter()
            k_old = str(len(old_convex_pieces(p)))  # once: it takes seconds
            t_old = time.perf_counter() - t0
            old = f"{t_old * 1e3:.1f} ms"
            ratio = f"{t_old / t_new:.0f}×"
        print(f"{name:<22}{len(p):>9}{t_area * 1e3:>11.3f} ms{t_new * 1e3:>8.2f} ms{k_new:>8}"
              f"{old:>12}{k_old:>8}{ratio:>14}{t_new / t_area:>9.0f}×")


def build(shapes: dict[str, FloatArray], quick: bool) -> None:
    from pushplan.errors import MissingExtraError
    from pushplan.sim import _mujoco_model as model
    from pushplan.sim import mujoco as adapter
    from pushplan.sim.scene import PushScene

    try:
        adapter._mujoco()
    except MissingExtraError:
        print("2. MuJoCo build: skipped (needs the sim extra)")
        return
    print("2. MuJoCo model build, build_push (best wall time)")
    print(f"{'outline':<22}{'vertices':>9}{'new':>11}{'baseline':>12}{'baseline/new':>14}")
    for name, p in shapes.items():
        if len(p) < 1000:
            continue
        outline = tuple(map(tuple, p.tolist()))
        scene = PushScene(outline=outline, com=(0.0, 0.0), part_pose=Pose(0.0, 0.0, 0.0),
                          finger_n=(-30.0, -80.0), finger_m=(30.0, -80.0),
                          tool_start=Pose(0.0, 0.0, 0.0), push_distance=10.0)
        t_new = best_of(lambda scene=scene: adapter.build_push(scene), seconds=1.0, at_most=5)
        if quick and name.startswith("star"):
            old, ratio = "skipped", ""
        else:
            saved = model.convex_pieces
            model.convex_pieces = old_convex_pieces  # type: ignore[assignment]
            try:
                t_old = best_of(lambda scene=scene: adapter.build_push(scene), seconds=0.0,
                                at_most=1)
            finally:
                model.convex_pieces = saved  # type: ignore[assignment]
            old, ratio = f"{t_old * 1e3:.0f} ms", f"{t_old / t_new:.0f}×"
        print(f"{name:<22}{len(p):>9}{t_new * 1e3:>8.0f} ms{old:>12}{ratio:>14}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="skip the baseline on the star")
    args = ap.parse_args()
    shapes = {"comb (50 teeth)": comb(50), "star (500 points)": star(1000),
              "ellipse": ellipse(1000)}
    decomposition(shapes, args.quick)
    print()
    build(shapes, args.quick)


if __name__ == "__main__":
    main()
