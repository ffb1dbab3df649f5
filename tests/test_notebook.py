"""The notebook API: results show themselves in Jupyter and ``result.plot()`` returns Axes."""

from __future__ import annotations

import io
import math
from html.parser import HTMLParser

import matplotlib
import numpy as np
import pytest
from matplotlib.axes import Axes
from PIL import Image

import pushplan
from pushplan.mechanics.stage2 import capture_region
from pushplan.part import Part
from pushplan.planning import plan_push

matplotlib.use("Agg")

PART = Part([(0, 0), (100, 0), (100, 80), (0, 80)], (39.6, 30.2), name="row5")
TOOL = pushplan.Tool((-28.5, -2.5), (29.4, -2.5))


@pytest.fixture(scope="module")
def plan():
    return plan_push(PART, TOOL, (200, 100, math.radians(10)), (2, 2, math.radians(5)),
                     mu_contact=0.3, target=0.0)


class _Table(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.rows: dict[str, str] = {}
        self._cell: list[str] = []
        self._cur: str | None = None

    def handle_starttag(self, tag, attrs):
        if tag in ("th", "td"):
            self._cur = ""

    def handle_endtag(self, tag):
        if tag in ("th", "td") and self._cur is not None:
            self._cell.append(self._cur)
            self._cur = None
        if tag == "tr" and len(self._cell) == 2:
            self.rows[self._cell[0]] = self._cell[1]
        if tag == "tr":
            self._cell = []

    def handle_data(self, data):
        if self._cur is not None:
            self._cur += data


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return Image.open(io.BytesIO(data)).size


def test_plan_repr_html_holds_the_numbers(plan):
    t = _Table()
    t.feed(plan._repr_html_())
    rows = t.rows
    assert rows["status"] == "ok"
    assert rows["pushed corner"] == f"vertex {plan.corner_index} (α = 90.0°)"
    # ψ = ω + φ − ϑ_f + π/2 (§III) with ω = 0 and φ = 0 for this corner.
    assert rows["push direction ψ"] == f"{90 - math.degrees(plan.theta_f):.2f}°"
    fp = plan.final_pose
    assert rows["predicted final pose"] == f"({fp.x:.2f}, {fp.y:.2f}) mm, 0.00°"
    assert rows["guarantee (Fig. 11)"] == plan.guarantee.value


def test_plan_plot_returns_axes_with_the_part_at_its_final_pose(plan):
    ax = plan.plot(PART)
    assert isinstance(ax, Axes)
    # The filled outline at the end: the part's vertices moved to the final pose by hand.
    th = plan.final_pose.theta
    rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    expected = PART.vertices @ rot.T + [plan.final_pose.x, plan.final_pose.y]
    polys = [p.get_xy() for p in ax.patches if hasattr(p, "get_xy")]
    assert any(len(p) >= 4 and np.allclose(p[:4], expected, atol=1e-9) for p in polys)
    assert plan.plot(ax=ax) is ax  # without the part: its frames, into the given Axes
    matplotlib.pyplot.close("all")


def test_stage3_result_plot_and_png():
    r = pushplan.analyze_stage3(pushplan.Corner(math.radians(90), (39.6, 30.2)), TOOL)
    ax = r.plot()
    assert isinstance(ax, Axes)
    x, y = ax.lines[0].get_data()
    # The curve spans the domain of eqs. (14)-(15): 0 to 90 degrees for aligned fingers.
    assert np.min(x) == pytest.approx(0.0) and np.max(x) == pytest.approx(90.0)
    w, h = _png_size(r._repr_png_())
    assert w > 300 and h > 200
    matplotlib.pyplot.close("all")


def test_capture_region_plot_and_png():
    reg = capture_region(pushplan.Corner(math.radians(90), (39.6, 30.2)), TOOL, 0.3)
    ax = reg.plot()
    assert isinstance(ax, Axes)
    solid = ax.lines[0].get_data()[1]
    # eq. (7): -arctan μ_c < ϑ < π − α + arctan μ_c.
    cone = math.degrees(math.atan(0.3))
    assert np.min(solid) == pytest.approx(-cone, abs=0.1)
    assert np.max(solid) == pytest.approx(90 + cone, abs=0.1)
    w, h = _png_size(reg._repr_png_())
    assert w > 300 and h > 200
    matplotlib.pyplot.close("all")


def test_monte_carlo_result_repr_html(plan):
    from pushplan.report import own_monte_carlo

    res = own_monte_carlo(plan, PART, 6, 1)
    t = _Table()
    t.feed(res._repr_html_())
    html = res._repr_html_()
    assert "<table" in html and "quasistatic" in html
    # H0 = log2 of the box over the cells: ±2 mm, ±2 mm, ±5° in 0.1 mm, 0.1 mm, 0.1°.
    assert f"{math.log2(40 * 40 * 100):.1f} bits" in html
    assert res.trials == 6


def test_hooks_load_the_presentation_layer_on_first_use():
    # docs/architecture.md: the results' modules do not import plotting or report; the
    # first hook call loads them (the façade's loader), the same table as report's.
    import subprocess
    import sys
    import textwrap

    code = textwrap.dedent("""
        import sys
        from pushplan.part import Part
        from pushplan.planning import plan_push
        from pushplan.tool import Tool
        plan = plan_push(Part([(0, 0), (100, 0), (100, 80), (0, 80)], (39.6, 30.2)),
                         Tool((-28.5, -2.5), (29.4, -2.5)), (200, 100, 0.1), (2, 2, 0.05))
        late = {'pushplan.plotting', 'pushplan.report', 'matplotlib'} & set(sys.modules)
        assert not late, late
        html = plan._repr_html_()
        from pushplan.report import plan_table_html
        assert html.startswith(plan_table_html(plan)), html
        assert 'matplotlib' not in sys.modules
        """)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_an_unregistered_hook_says_so():
    from pushplan import _display
    from pushplan.errors import HookNotRegisteredError

    class Unshown:
        pass

    with pytest.raises(HookNotRegisteredError, match=r"plot: no implementation .*Unshown"):
        _display.plot(Unshown(), None)
    with pytest.raises(TypeError, match="repr_html"):
        _display.repr_html(Unshown())
