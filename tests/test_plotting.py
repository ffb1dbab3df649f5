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


# --- Fig. 4 with a capture set's tiers -------------------------------------------------

ROUND = EXAMPLES / "tools" / "round-fingers.json"


def _hand_set(rng, *, alpha=math.pi / 2, radius=4.0, shape=(7, 9)):
    """A capture set made up here (random tiers on a grid), for the drawing alone."""
    from pushplan.capture_set import CaptureSet

    ni, nj = shape
    vx = tuple(float(v) for v in np.linspace(-40.0, 40.0, nj))
    th = tuple(float(v) for v in np.radians(np.linspace(0.0, 120.0, ni)))
    masks = [tuple(tuple(bool(b) for b in row) for row in rng.random(shape) < p)
             for p in (0.3, 0.3, 0.6)]
    return CaptureSet(
        part_name="hand", corner_index=0, alpha=alpha, gamma=math.radians(15.0),
        finger_n=(-28.5, -2.5), finger_m=(29.4, 5.0), finger_radius=radius, mu_contact=0.0,
        clearance=5.0, theta_f=math.radians(52.0), vertex_x=vx, theta=th, analytic=masks[0],
        guaranteed=masks[1], simulated=masks[2],
        push_distance=tuple(tuple(math.nan for _ in vx) for _ in th),
        pressure_models=("uniform",), rest_margin=0.05, settle_tolerance=1e-3, pushes=0)


def test_the_band_is_where_the_real_vertex_of_sampled_poses_lies():
    """The band of :func:`real_vertex_band` against the box's poses placed one by one: the
    part at (x, y, θ) in the world, its real vertex C (the file's vertex) read in the tool
    frame G of the plan's start, ϑ from the world direction of its M facet."""
    from matplotlib.path import Path

    from pushplan.placement import uncertainty_band
    from pushplan.plotting.regions import real_vertex_band

    part = load_part(ROW5)
    tool = load_tool(ROUND)
    plan = plan_push(part, tool.tool, (100.0, 50.0, math.radians(10.0)),
                     (2.0, 1.5, math.radians(6.0)), target=0.0)
    assert plan.finger_radius == 4.0
    num = 61
    bx, by = real_vertex_band(plan, part, num)
    pc = part.corner(plan.corner_index, plan.finger_radius)
    c_body = np.asarray(part.vertices[pc.index], dtype=float)
    m_body = np.asarray(part.vertices[pc.m_neighbour], dtype=float)
    g = plan.tool_start

    def placed(x, y, th):
        rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        c_w, m_w = rot @ c_body + (x, y), rot @ m_body + (x, y)
        cg = g.inverse_apply(c_w)
        facet = math.atan2(m_w[1] - c_w[1], m_w[0] - c_w[0])
        vt = (facet - g.theta + math.pi) % (2 * math.pi) - math.pi
        return float(cg[0]), math.degrees(vt)

    (x0, y0, t0), (ex, ey, et) = (plan.pose.x, plan.pose.y, plan.pose.theta), plan.uncertainty
    for k, th in enumerate(t0 + np.linspace(-et, et, num)):
        pts = [placed(x0 + sx * ex, y0 + sy * ey, th) for sx in (-1, 1) for sy in (-1, 1)]
        xs = [p[0] for p in pts]
        assert all(p[1] == pytest.approx(by[k], abs=1e-9) for p in pts)
        # The band's left edge runs forward, its right edge back (a closed outline).
        assert bx[k] == pytest.approx(min(xs), abs=1e-9)
        assert bx[2 * num - 1 - k] == pytest.approx(max(xs), abs=1e-9)
    outline = Path(np.column_stack([bx, by]))
    rng = np.random.default_rng(5)
    inner = [placed(x0 + ex * a, y0 + ey * b, t0 + et * c)
             for a, b, c in 0.98 * rng.uniform(-1, 1, (200, 3))]
    assert outline.contains_points(inner).all()
    # The effective vertex's band lies elsewhere for round fingers: the shift matters.
    ebx, _ = uncertainty_band(plan, part, num)
    assert np.min(np.abs(ebx - bx)) > 1.0


def test_the_drawn_tier_cells_are_the_sets_masks(rng):
    """Each cell's colour is that of its tiers (simulated light, guaranteed and simulated
    dark, none white) and the hatched cells are the analytic tier's, cell by cell."""
    from matplotlib.colors import to_rgba

    from pushplan.plotting.regions import plot_capture_set

    cs = _hand_set(rng)
    ax = plot_capture_set(cs)
    mesh = next(c for c in ax.collections if c.get_gid() == "tiers")
    sim, gua, ana = (np.asarray(getattr(cs, n)) for n in ("simulated", "guaranteed", "analytic"))
    want = np.where((sim & gua)[..., None], to_rgba("#1f78b4"),
                    np.where(sim[..., None], to_rgba("#a6cee3"),
                             np.where(gua[..., None], to_rgba("#fb9a99"), to_rgba("white"))))
    ax.figure.canvas.draw()  # the colours are mapped when drawn
    got = mesh.get_facecolors().reshape(*sim.shape, 4)
    assert np.allclose(got, want)
    hatch = next(c for c in ax.collections if c.get_gid() == "analytic")
    centres = {(round(float(np.mean(p.vertices[:4, 0])), 6),
                round(float(np.mean(p.vertices[:4, 1])), 6)) for p in hatch.get_paths()}
    vx, th = np.asarray(cs.vertex_x), np.degrees(cs.theta)
    assert centres == {(round(float(vx[j]), 6), round(float(th[i]), 6))
                       for i, j in zip(*np.nonzero(ana), strict=True)}
    labels = [t.get_text() for t in ax.get_legend().texts]
    assert f"simulated ({int(sim.sum())})" in labels
    assert f"analytic, eqs. 2-7 ({int(ana.sum())})" in labels


def test_fig13_14_starts_put_both_round_fingers_on_the_facets(rng):
    """The Fig. 13/14 starts: the real vertex C at which both finger discs touch the facets
    (each centre at the radius r outside its facet's line), two line equations solved here."""
    from pushplan.plotting.regions import paper_fig13_14_starts

    cs = _hand_set(rng, radius=4.0)
    n, m, r, a = np.asarray(cs.finger_n), np.asarray(cs.finger_m), cs.finger_radius, cs.alpha
    starts = paper_fig13_14_starts(cs)
    assert [round(math.degrees(t)) for t in (p[1] for v in starts.values() for p in v)] == [
        20, 44, 81, 23, 67, 87]
    for cx, th in (p for v in starts.values() for p in v):
        # Inward normals: of the M facet (y_P) and of the N facet (the part on its right).
        nm = np.array([-math.sin(th), math.cos(th)])
        nn = np.array([math.sin(th + a), -math.cos(th + a)])
        c = np.linalg.solve(np.array([nm, nn]), [nm @ m + r, nn @ n + r])
        assert cx == pytest.approx(float(c[0]), abs=1e-9)
