"""Table I of Balorda & Bajd (1994): the tool rotation γ chosen by criterion (16)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan import Corner, RotationStatus, Tool, analyze_stage3, best_tool_rotation
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from tests._independent import brute_force_minimum, independent_com_height, table1_scene

TOOL = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
ROWS_60_90 = [r for r in TABLE_I if r.alpha_deg in (60.0, 90.0)]
ROWS_120 = [r for r in TABLE_I if r.alpha_deg == 120.0]


@pytest.mark.parametrize("row", ROWS_60_90, ids=lambda r: f"row{r.row}")
def test_gamma_within_1p2_deg_of_table_i(row):
    # Balorda & Bajd 1994, Table I, rows 1-6 (α = 60° and 90°), last column γ.
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    res = best_tool_rotation(corner, TOOL)
    assert res.status is RotationStatus.BALANCED
    assert abs(math.degrees(res.gamma) - row.gamma_deg) <= 1.2
    assert res.stage3.stable
    assert res.symmetry < 1e-9


def _grid_roots(row, lo_deg=-80.0, hi_deg=80.0, step=0.005, min_width_deg=5.0):
    """Sign changes of ᴳT_y(ϑ_h) − ᴳT_y(ϑ_l) over γ, from the independent stage-3 model."""
    out = []
    prev = None
    for gd in np.arange(lo_deg, hi_deg + step, step):
        alpha, com, n, m, lo, hi = table1_scene(row, gd)
        if hi - lo < math.radians(min_width_deg):
            prev = None
            continue
        d = float(independent_com_height(np.array(hi), alpha, com, n, m)
                  - independent_com_height(np.array(lo), alpha, com, n, m))
        if prev is not None and prev[1] * d <= 0:
            out.append(gd)
        prev = (gd, d)
    return out


@pytest.mark.parametrize("row", ROWS_120, ids=lambda r: f"row{r.row}")
def test_alpha_120_rows_literal_reading_documented(row):
    # Table I, rows 7-9 (α = 120°): a literal reading of eqs. (13)-(16) does not give the
    # paper's γ (docs/table1.md). The library's answer must equal the independent grid
    # search, and lie far from the printed γ.
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    res = best_tool_rotation(corner, TOOL)
    roots = _grid_roots(row, lo_deg=-60, hi_deg=60, step=0.01)
    if res.status is RotationStatus.BALANCED:
        assert any(abs(math.degrees(res.gamma) - r) < 0.02 for r in roots)
    else:
        assert roots == []
    assert abs(math.degrees(res.gamma) - row.gamma_deg) > 20.0


@pytest.mark.parametrize("row", ROWS_120, ids=lambda r: f"row{r.row}")
def test_alpha_120_paper_gamma_still_gives_a_stable_rest(row):
    # At the γ printed in Table I the part still comes to rest between the fingers: the
    # experiment was possible with that γ, only eq. (16) is not met there.
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    r = analyze_stage3(corner, TOOL.with_rotation(math.radians(row.gamma_deg)))
    assert r.stable
    assert r.symmetry > 5.0


def _grid_margin_argmax(row, lo_deg=-60.0, hi_deg=60.0, step=0.05):
    """argmax over γ of min(ᴳT_y(ϑ_l), ᴳT_y(ϑ_h)) − min ᴳT_y, by the independent model."""
    best = (-np.inf, None)
    for gd in np.arange(lo_deg, hi_deg + step, step):
        alpha, com, n, m, lo, hi = table1_scene(row, gd)
        if hi - lo < math.radians(5.0):
            continue
        x, fx = brute_force_minimum(alpha, com, n, m, lo, hi, grid=2001, iterations=50)
        ends = [float(independent_com_height(np.array(t), alpha, com, n, m)) for t in (lo, hi)]
        if not (x - lo > 1e-4 and hi - x > 1e-4 and fx < min(ends)):
            continue
        margin = min(ends) - fx
        if margin > best[0]:
            best = (margin, gd)
    return best


@pytest.mark.parametrize("row", ROWS_60_90, ids=lambda r: f"row{r.row}")
def test_max_margin_equals_eq16_for_60_and_90_degree_rows(row):
    # Where both barriers vary smoothly with γ, the largest margin is where they are equal,
    # d = 0 (eq. 16); Table I rows 1-6 are such cases.
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    sym = best_tool_rotation(corner, TOOL)
    mar = best_tool_rotation(corner, TOOL, criterion="margin")
    assert abs(mar.gamma - sym.gamma) < math.radians(0.01)
    assert abs(math.degrees(mar.gamma) - row.gamma_deg) <= 1.2


@pytest.mark.parametrize("row", TABLE_I, ids=lambda r: f"row{r.row}")
def test_max_margin_matches_independent_grid(row):
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    mar = best_tool_rotation(corner, TOOL, criterion="margin")
    _, coarse = _grid_margin_argmax(row, step=1.0)
    margin, _ = _grid_margin_argmax(row, lo_deg=coarse - 1.1, hi_deg=coarse + 1.1, step=0.01)
    assert mar.stage3.depth == pytest.approx(margin, abs=2e-3)
    assert mar.stage3.depth >= margin - 1e-9


def test_max_margin_reproduces_row_9():
    # Table I, row 9 (α = 120°, T = (11.7, 39.9)): γ = −0.1°. The margin criterion gives
    # γ = 0 (the kink where ϑ_l switches from 0 to β in eq. 14); docs/table1.md.
    row = TABLE_I[8]
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
    mar = best_tool_rotation(corner, TOOL, criterion="margin")
    assert abs(math.degrees(mar.gamma) - row.gamma_deg) <= 1.2
