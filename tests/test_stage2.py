"""The capture region of stage 2 (eqs. 2-7, Fig. 4) against an independent Mason rule."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from pushplan.corner import Corner
from pushplan.mechanics.stage2 import (
    SpreadStatus,
    capture_region,
    contact_bound,
    recommended_spread,
)
from pushplan.part import Part
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.tool import Tool
from tests.mason import valid_start

ROW5 = TABLE_I[4]  # Balorda & Bajd 1994, Table I, row 5 (the middle row): Fig. 4's example
CORNER5 = Corner(math.radians(ROW5.alpha_deg), (ROW5.eta_mm, ROW5.xi_mm))
TOOL = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)


def _samples(reg, n_grid=60, n_rand=2400, seed=1):
    lo, hi = reg.theta_range
    rng = np.random.default_rng(seed)
    g_c, g_t = np.meshgrid(np.linspace(-40, 40, n_grid), np.linspace(lo - 0.2, hi + 0.2, n_grid))
    cx = np.concatenate([g_c.ravel(), rng.uniform(-40, 40, n_rand)])
    th = np.concatenate([g_t.ravel(), rng.uniform(lo - 0.2, hi + 0.2, n_rand)])
    return cx, th


def _near_boundary(reg, cx, th, dx=0.05, dth=1e-3):
    """Points within a thin band (0.05 mm or 0.06 deg) of the region's boundary."""
    base = reg.contains(cx, th)
    band = np.zeros_like(base)
    for ddx, ddt in ((dx, 0), (-dx, 0), (0, dth), (0, -dth)):
        band |= reg.contains(cx + ddx, th + ddt) != base
    return band


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_fig4_region_matches_mason_rule(mu):
    # Fig. 4: Table I row 5 and the paper's fingers, frictionless (dashed) and mu_c = 0.3.
    reg = capture_region(CORNER5, TOOL, mu)
    cx, th = _samples(reg)
    assert cx.size >= 2000
    ours = reg.contains(cx, th)
    mason = valid_start(cx, th, CORNER5.alpha, CORNER5.com, TOOL.n, TOOL.m, mu)
    disagree = ours != mason
    assert not np.any(disagree & ~_near_boundary(reg, cx, th))
    # Both sides of the question are well represented.
    assert 300 < np.sum(mason) < cx.size - 300


@pytest.mark.parametrize("row", TABLE_I, ids=lambda r: f"row{r.row}")
def test_every_table_row_matches_mason_rule_with_rotated_tool(row):
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    tool = TOOL.with_rotation(math.radians(row.gamma_deg))
    reg = capture_region(corner, tool, 0.2)
    cx, th = _samples(reg, n_grid=30, n_rand=600, seed=row.row)
    mason = valid_start(cx, th, corner.alpha, corner.com, tool.n, tool.m, 0.2)
    disagree = reg.contains(cx, th) != mason
    assert not np.any(disagree & ~_near_boundary(reg, cx, th))


def test_finite_facets_match_mason_rule():
    part = Part([(0, 0), (45, 0), (45, 38), (0, 38)], (20, 16))
    pc = part.corner(0)
    reg = capture_region(pc, TOOL, 0.3)
    cx, th = _samples(reg, n_grid=50, n_rand=2000, seed=7)
    mason = valid_start(cx, th, pc.alpha, pc.corner.com, TOOL.n, TOOL.m, 0.3,
                        lengths=(pc.length_m, pc.length_n))
    disagree = reg.contains(cx, th) != mason
    assert not np.any(disagree & ~_near_boundary(reg, cx, th))
    # The finite facets cut the region down.
    assert reg.area() < capture_region(pc, TOOL, 0.3, finite_facets=False).area()


def test_eq3_bound_by_hand():
    # Eq. (3) with delta_M = arctan(mu) for theta >= arctan(mu): eta - xi * mu.
    lam = contact_bound(math.radians(50), CORNER5.alpha, CORNER5.com, 0.3, "M")
    assert lam == pytest.approx(39.6 - 30.2 * 0.3)
    # Eq. (5) for alpha = 90 deg: T.(alpha) = xi, T.(alpha - pi/2) = eta.
    lam_n = contact_bound(math.radians(80), CORNER5.alpha, CORNER5.com, 0.0, "N")
    assert lam_n == pytest.approx(30.2)


def test_region_grows_with_friction():
    # Balorda & Bajd 1994, §II: "the region becomes larger if the friction exists".
    regs = [capture_region(CORNER5, TOOL, mu) for mu in (0.0, 0.1, 0.3, 0.6)]
    areas = [r.area() for r in regs]
    assert all(b > a for a, b in zip(areas, areas[1:], strict=False))
    cx, th = _samples(regs[0])
    for small, big in zip(regs, regs[1:], strict=False):
        assert np.all(big.contains(cx, th)[small.contains(cx, th)])


def test_region_grows_with_finger_spread():
    # "A wider tool can handle greater uncertainty than a narrower one."
    widths = (40.0, 57.9, 80.0, 100.0)
    regs = [capture_region(CORNER5, Tool.from_spread(w, y=-2.5), 0.3) for w in widths]
    areas = [r.area() for r in regs]
    assert all(b > a for a, b in zip(areas, areas[1:], strict=False))
    assert all(b.max_width() > a.max_width() for a, b in zip(regs, regs[1:], strict=False))


def test_polygons_enclose_the_members():
    from matplotlib.path import Path as MplPath

    reg = capture_region(CORNER5, TOOL, 0.3)
    polys = reg.polygons(2001)
    cx, th = _samples(reg)
    inside_poly = np.zeros(cx.shape, dtype=bool)
    for p in polys:
        inside_poly |= MplPath(p).contains_points(np.stack([cx, th], axis=1))
    disagree = inside_poly != reg.contains(cx, th)
    assert not np.any(disagree & ~_near_boundary(reg, cx, th, dx=0.3, dth=0.01))


def test_recommended_spread_and_warnings():
    part = Part([(0, 0), (100, 0), (100, 80), (0, 80)], (39.6, 30.2))
    pc = part.corner(0)
    adv = recommended_spread(part, pc, TOOL, 0.3)
    # Eq. (7)'s range for alpha = 90 deg includes theta = 0 and 90 deg, where the rectangle's
    # cross-section across the push is its height 80 and width 100; it is never below 80.
    assert adv.recommended == pytest.approx(80.0, abs=0.05)
    assert adv.status is SpreadStatus.OK
    wide = recommended_spread(part, pc, Tool.from_spread(90.0), 0.3)
    assert wide.status is SpreadStatus.TOO_WIDE and "slip" in wide.warnings[0]
    narrow = recommended_spread(part, pc, TOOL, 0.0, lateral_uncertainty=30.0)
    assert narrow.status is SpreadStatus.TOO_NARROW


def test_spread_warnings_give_their_lengths_in_millimetres():
    # Issue 17: the warnings printed lengths without a unit. The same rectangle: its
    # cross-section across the push is never below its height 80 (above); a 90 mm tool
    # is wider; with ±30 mm across the push no region of the paper's tool is 60 mm wide.
    part = Part([(0, 0), (100, 0), (100, 80), (0, 80)], (39.6, 30.2))
    pc = part.corner(0)
    (wide,) = recommended_spread(part, pc, Tool.from_spread(90.0), 0.3).warnings
    assert wide.startswith("the fingers are 90.0 mm apart across the push, at least the "
                           "part's smallest cross-section 80.0 mm (at ϑ = ")
    (narrow,) = recommended_spread(part, pc, TOOL, 0.0, lateral_uncertainty=30.0).warnings
    assert re.fullmatch(r"the capture region is at most \d+\.\d mm wide, less than the "
                        r"lateral uncertainty ±30\.0 mm: a wider tool \(up to 80\.0 mm\) "
                        r"tolerates more \(Fig\. 4\)", narrow), narrow
