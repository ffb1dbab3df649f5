"""The plan's figures: holes drawn where the part file puts them, finger labels outside
the finger discs, and Fig. 4's pinches where the derivation of eq. 6 puts them."""

from __future__ import annotations

import math

import matplotlib
import numpy as np
import pytest
import yaml
from matplotlib.patches import Circle
from matplotlib.text import Annotation

from pushplan.io import load_part, load_tool
from pushplan.mechanics.stage2 import capture_region
from pushplan.planning import plan_push
from pushplan.plotting import plot_capture_region, plot_part, plot_push_world, plot_tool, pyplot
from pushplan.tool import Tool
from tests.conftest import EXAMPLES

matplotlib.use("Agg")

ROW5 = EXAMPLES / "parts" / "paper-alpha90-row5.yaml"


@pytest.fixture(autouse=True)
def _close():
    yield
    pyplot().close("all")


def _file_holes():
    """The holes as the part file writes them (read here with yaml, not pushplan)."""
    data = yaml.safe_load(ROW5.read_text())
    return [(tuple(h["center_mm"]), h["radius_mm"]) for h in data["mass"]["holes"]]


def _hole_patches(ax):
    # A hole is a disc filled white (the part around it is tinted).
    return [p for p in ax.patches if isinstance(p, Circle)
            and matplotlib.colors.same_color(p.get_facecolor(), "white")]


def _sorted(circles):
    return sorted((round(c[0][0], 6), round(c[0][1], 6), round(c[1], 6)) for c in circles)


def test_the_part_figure_draws_every_hole_of_the_file():
    holes = _file_holes()
    assert len(holes) == 3  # docs/parts.md: three drilled holes of radius 5 mm
    ax = plot_part(load_part(ROW5))
    drawn = [(p.center, p.radius) for p in _hole_patches(ax)]
    assert _sorted(drawn) == _sorted(holes)


def _rot(t):
    return np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])


def test_the_push_figure_draws_the_holes_at_the_start_and_at_the_end():
    part = load_part(ROW5)
    plan = plan_push(part, Tool((-28.5, -2.5), (29.4, -2.5)), (300, 200, math.radians(30)),
                     (3, 3, math.radians(10)), mu_contact=0.3)
    ax = plot_push_world(plan, part)
    want = []
    for pose in (plan.pose, plan.final_pose):
        for c, r in _file_holes():  # B -> W by hand: R(θ) c + (x, y)
            w = _rot(pose.theta) @ np.asarray(c) + np.array([pose.x, pose.y])
            want.append(((float(w[0]), float(w[1])), r))
    drawn = [(p.center, p.radius) for p in _hole_patches(ax)]
    assert len(drawn) == 6
    assert np.allclose(np.array(_sorted(drawn)), np.array(_sorted(want)), atol=1e-6)


def _label_clear_of_discs(ax):
    """For each N/M label: the distance in pixels from each finger disc's centre to the
    label's box, less the disc's radius in pixels (> 0: the label is outside the disc)."""
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    discs = [p for p in ax.patches if isinstance(p, Circle)]
    labels = [t for t in ax.texts if isinstance(t, Annotation) and t.get_text() in "NM"
              and t.get_text()]
    assert discs and len(labels) >= 2
    gaps = []
    for t in labels:
        box = t.get_window_extent(renderer)
        for d in discs:
            c = ax.transData.transform(d.center)
            edge = ax.transData.transform((d.center[0] + d.radius, d.center[1]))
            top = ax.transData.transform((d.center[0], d.center[1] + d.radius))
            r_px = max(abs(edge[0] - c[0]), abs(top[1] - c[1]))
            # The nearest point of the box to the centre.
            q = np.clip(c, [box.x0, box.y0], [box.x1, box.y1])
            gaps.append(float(np.hypot(*(q - c))) - r_px)
    return gaps


@pytest.mark.parametrize("radius", [0.0, 5.0, 12.0])
@pytest.mark.parametrize("gamma_deg", [None, 13.4, -30.0])
def test_finger_labels_lie_outside_every_finger_disc(radius, gamma_deg):
    # Issue 17: with 5 mm discs the labels, put 10 x 8 points from the centre, hid under
    # them. The fingers are the paper's 57.9 mm apart.
    tool = Tool((-28.5, -2.5), (29.4, -2.5), 0.0, radius)
    gamma = None if gamma_deg is None else math.radians(gamma_deg)
    ax = plot_tool(tool, gamma=gamma)
    assert min(_label_clear_of_discs(ax)) > 0


def test_the_push_figure_labels_the_fingers_outside_their_discs():
    part = load_part(ROW5)
    tool = load_tool(EXAMPLES / "tools" / "round-fingers.json").tool
    plan = plan_push(part, tool, (300, 200, math.radians(30)), (3, 3, math.radians(10)),
                     mu_contact=0.3)
    ax = plot_push_world(plan, part)
    names = sorted(t.get_text() for t in ax.texts if t.get_text() in ("N", "M"))
    assert names == ["M", "N"]
    assert min(_label_clear_of_discs(ax)) > 0


def test_fig4_pinches_where_a_finite_facet_lies_along_the_push():
    # Eq. 6 with a facet of length L: N striking first must land on its facet, so
    # C_x <= N_x - L cos(ϑ + α), and C_x >= N_x - λ_N cos(ϑ + α) >= N_x (λ_N >= 0 and
    # cos(ϑ + α) < 0 just past ϑ = 90° - α): the width is at most L |cos(ϑ + α)|, which
    # vanishes at ϑ = 90° - α. Likewise for M at ϑ = 90°. The paper's infinite facets do
    # not pinch. Both lines are drawn, and named in the legend.
    part = load_part(ROW5)  # α = 90°: 90° - α = 0
    pc = part.corner(0)
    reg = capture_region(pc, Tool((-28.5, -2.5), (29.4, -2.5)), 0.3)
    eps = math.radians(0.1)
    for th, length in ((eps, pc.length_n), (math.pi / 2 - eps, pc.length_m)):
        left, right = reg.bounds(th)
        assert 0 < right - left <= length * math.sin(eps) + 1e-9
    # Either side of the pinch the region is wide: one finger misses the part there.
    for th in (-math.radians(5), math.radians(95)):
        left, right = reg.bounds(th)
        assert right - left > 10
    ax = plot_capture_region(reg)
    lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-."]
    assert sorted(round(float(ln.get_ydata()[0]), 9) for ln in lines) == [0.0, 90.0]
    assert "facet along the push (pinch)" in [t.get_text() for t in ax.get_legend().texts]


def test_fig4_of_the_paper_has_no_pinch_lines():
    # The paper's corner (infinite facets): Table I row 5, η_T = 39.6, ξ_T = 30.2.
    from pushplan.corner import Corner

    reg = capture_region(Corner(math.pi / 2, (39.6, 30.2)), Tool((-28.5, -2.5), (29.4, -2.5)),
                         0.3)
    left, right = reg.bounds(math.radians(0.1))
    assert right - left > 10
    ax = plot_capture_region(reg)
    assert not [ln for ln in ax.get_lines() if ln.get_linestyle() == "-."]
