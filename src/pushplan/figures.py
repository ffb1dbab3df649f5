"""The paper's figures, recomputed from the shipped example parts (``pushplan figures``).

Each ``figure_*`` function computes the numbers behind one figure of Balorda & Bajd (1994)
and returns a :class:`PaperFigure`: the numbers (mm and degrees, ready for JSON) and a
``draw`` callable that plots them through :mod:`pushplan.plotting`. :func:`write_figures`
writes every figure as a PNG with its numbers in a JSON file beside it.

The figures pushplan computes, and from what (``docs/figures.md``):

========  ============================================================================
Fig. 4    the stage-2 capture region of Table I's middle row (α = 90°), μ_c = 0 and 0.3
Fig. 4b   the same corner's capture set: three tiers, Figs. 13–14's starts, a plan's band
Fig. 7    the final orientation of two different parts: the CoM on the push line
          through the ICR
Fig. 8    ᴳT(ϑ) and ᴳT_y(ϑ) of Table I's middle row at its γ of eq. (16)
Figs. 9–10  a corner with no minimum at γ = 0, and the same corner at its γ of eq. (16)
Fig. 11   the friction cones at the contacts, the lines u and v, the rest interval (eq. 17)
Fig. 12   the friction at a contact wiggled vertically: its in-plane share over a period
Fig. 13   Table I's middle row pushed from three orientations with finger friction
Fig. 14   the same with the fingers wiggled
========  ============================================================================

Figs. 1–3 and 5–6 are sketches of the method (no numbers), drawn in ``docs/``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ._serialize import SCHEMA_VERSION, _plain
from .errors import InputError
from .geometry import rotate

__all__ = ["PaperFigure", "default_examples", "figure_4", "figure_4b", "figure_7", "figure_8",
           "figures_9_10", "figure_11", "figure_12", "figure_13", "figure_14", "wiggle_friction",
           "paper_figures", "write_figures", "FIGURE_PARTS"]

#: The example parts (file names under ``examples/parts``) each figure is drawn from.
FIGURE_PARTS = {
    "4": ("paper-alpha90-row5.yaml",),
    "7": ("paper-alpha90-row5.yaml", "paper-alpha60-row2.yaml"),
    "8": ("paper-alpha90-row5.yaml",),
    "9-10": ("paper-alpha90-row6.yaml",),
    "11": ("paper-alpha90-row5.yaml",),
    "13-14": ("paper-alpha90-row5.yaml",),
}
#: The tool file (under ``examples/tools``) of every figure: Table I's tool.
FIGURE_TOOL = "paper-tool.yaml"
#: Fig. 4's finger friction for the solid region (the paper's choice; dashed: μ_c = 0).
FIG4_MU = 0.3


@dataclass(frozen=True)
class PaperFigure:
    """One of the paper's figures as pushplan computes it.

    Attributes
    ----------
    number : str
        The paper's figure number (``"4"``, ``"9-10"``, ...).
    name : str
        The file stem (``fig04-capture-region``).
    caption : str
    data : dict
        The numbers behind the figure, mm and degrees.
    draw : callable
        Returns a matplotlib Figure of ``data`` (the ``plot`` extra).
    """

    number: str
    name: str
    caption: str
    data: dict[str, Any]
    draw: Callable[[], Any] = field(compare=False, repr=False)

    def to_json(self) -> dict[str, Any]:
        """The figure's numbers as written beside its PNG."""
        out: dict[str, Any] = _plain({"schema_version": SCHEMA_VERSION, "figure": self.number,
                                      "caption": self.caption, "data": self.data})
        return out


def default_examples() -> Path | None:
    """The ``examples`` folder of a pushplan source tree (beside ``src``), or of the cwd."""
    here = Path(__file__).resolve().parent
    for cand in (here.parents[1] / "examples", Path.cwd() / "examples"):
        if (cand / "parts").is_dir() and (cand / "tools").is_dir():
            return cand
    return None


def _examples(examples: str | os.PathLike[str] | None) -> Path:
    ex = Path(examples) if examples is not None else default_examples()
    if ex is None or not (ex / "parts").is_dir() or not (ex / "tools").is_dir():
        raise InputError("--examples", str(examples) if examples else None,
                         "a folder with parts/ and tools/ (pushplan's examples folder)")
    return ex


def _load(ex: Path, part_file: str) -> tuple[Any, Any]:
    from .io import load_part_spec, load_tool

    spec = load_part_spec(ex / "parts" / part_file)
    tool = load_tool(ex / "tools" / FIGURE_TOOL)
    return spec, tool


def _corner_of(spec: Any, r: float) -> Any:
    index = spec.corner if spec.corner is not None else spec.part.corners(r)[0].source_index
    return spec.part.corner(index, r)


def _figure_corner(ex: Path, part_file: str) -> tuple[Any, Any, Any, Any]:
    """A figure's part, tool, pushed corner and the γ of eq. (16) for it."""
    from .mechanics.symmetry import best_tool_rotation

    spec, tool = _load(ex, part_file)
    pc = _corner_of(spec, tool.tool.finger_radius)
    return spec, tool, pc, best_tool_rotation(pc.corner, tool.tool)


def _deg(x: Any) -> Any:
    return np.degrees(np.asarray(x, dtype=float)).tolist()


def _stage3_data(res: Any, num: int = 181) -> dict[str, Any]:
    """The samples of Fig. 8 (a) and (b) for one stage-3 result."""
    from .mechanics.stage3 import com_height, com_path

    lo, hi = res.domain
    th = np.linspace(lo, hi, num)
    ty = com_height(th, res.alpha, res.com_part, res.finger_n, res.finger_m)
    path = com_path(th, res.alpha, res.com_part, res.finger_n, res.finger_m)
    return {
        "status": res.status.value, "gamma_deg": math.degrees(res.gamma),
        "alpha_deg": math.degrees(res.alpha), "com_part_mm": list(res.com_part),
        "finger_n_mm": list(res.finger_n), "finger_m_mm": list(res.finger_m),
        "domain_deg": _deg(res.domain),
        "theta_f_deg": math.degrees(res.theta_f) if res.stable else None,
        "com_at_rest_mm": list(res.com) if res.stable else None,
        "symmetry_d_mm": res.symmetry, "depth_mm": res.depth if res.stable else None,
        "falls_at": res.falls_at.value if res.falls_at is not None else None,
        "theta_deg": _deg(th), "com_height_mm": ty.tolist(),
        "com_path_mm": path.tolist(),
    }


def figure_4(examples: str | os.PathLike[str] | None = None) -> PaperFigure:
    """Fig. 4: the capture region (eqs. 2–7) of Table I's middle row, μ_c = 0 and 0.3.

    As in the paper's discussion the facets are taken as infinite; the tool is Table I's at
    the γ of eq. (16).
    """
    from .mechanics.stage2 import capture_region

    ex = _examples(examples)
    part_file = FIGURE_PARTS["4"][0]
    _, tool, pc, rot = _figure_corner(ex, part_file)
    tl = tool.tool.with_rotation(rot.gamma)
    regions = [capture_region(pc, tl, mu, finite_facets=False) for mu in (FIG4_MU, 0.0)]
    sets = []
    for reg in regions:
        lo, hi = reg.theta_range
        th = np.linspace(lo, hi, 93)[1:-1]
        left, right = reg.bounds(th)
        sets.append({"mu_contact": reg.mu_contact, "theta_range_deg": _deg((lo, hi)),
                     "theta_deg": _deg(th), "left_mm": left.tolist(), "right_mm": right.tolist(),
                     "max_width_mm": reg.max_width()})
    data = {"part": part_file, "tool": FIGURE_TOOL, "corner_index": pc.source_index,
            "alpha_deg": math.degrees(pc.alpha), "com_part_mm": list(pc.corner.com),
            "gamma_deg": math.degrees(rot.gamma), "finger_n_mm": list(regions[0].finger_n),
            "finger_m_mm": list(regions[0].finger_m), "facets": "infinite", "regions": sets}

    def draw() -> Any:
        from .plotting import plot_capture_region, pyplot

        fig, ax = pyplot().subplots(figsize=(6, 4.5))
        plot_capture_region(regions[0], ax)
        ax.set_title(f"Fig. 4: capture region, α = {math.degrees(pc.alpha):.0f}°, "
                     f"γ = {math.degrees(rot.gamma):.1f}° (solid μ_c = {FIG4_MU:g}, "
                     "dashed μ_c = 0)", fontsize=9)
        fig.tight_layout()
        return fig

    return PaperFigure("4", "fig04-capture-region",
                       "The limits in lateral and orientation positioning error: the capture "
                       "region of stage 2 in the (C_x, ϑ) plane (eqs. 2–7).", data, draw)


#: Fig. 4b: the capture set (10 mm × 10° grid, a ϑ0 window) and the plan's uncertainty.
FIG4B_CAPTURE = {"mu_contact": 0.0, "resolution": (10.0, math.radians(10.0)),
                 "theta_window": (math.radians(-10.0), math.radians(130.0))}
FIG4B_UNCERTAINTY = (3.0, 3.0, math.radians(15.0))


def figure_4b(examples: str | os.PathLike[str] | None = None, *,
              cache: Any = None) -> PaperFigure:
    """Fig. 4 with the capture set's tiers (``docs/capture.md``) of Table I's middle row at γ of
    eq. (16), Figs. 13/14's starts (eq. 10), a plan's band; the set from ``cache`` if given."""
    from .planning import plan_push
    from .plotting.regions import capture_figure_data, capture_set_figure
    from .sim.capture import CaptureCache

    spec, tool = _load(_examples(examples), FIGURE_PARTS["4"][0])
    k = _corner_of(spec, tool.tool.finger_radius).source_index
    cs = (cache or CaptureCache()).get(spec.part, tool.tool, corner=k, progress=False,
                                       **FIG4B_CAPTURE)
    plan = plan_push(spec.part, tool.tool, (0.0, 0.0, 0.0), FIG4B_UNCERTAINTY, corner=k,
                     capture=lambda _k, _w: cs)
    data = {"part": FIGURE_PARTS["4"][0], "tool": FIGURE_TOOL,
            **capture_figure_data(cs, plan=plan, part=spec.part)}
    ex, et = FIG4B_UNCERTAINTY[0], math.degrees(FIG4B_UNCERTAINTY[2])
    return PaperFigure("4b", "fig04b-capture-tiers", "Fig. 4 with the capture set (μ_c = 0, "
                       "10 mm × 10° grid): the simulated and guaranteed tiers as cells, the "
                       "paper's region (eqs. 2–7) hatched, the starts of Figs. 13 and 14 (eq. 10) "
                       f"and the band of a plan from pose 0 at ±{ex:g} mm (x, y), ±{et:g}° "
                       f"({plan.capture.value} tier, scale {plan.scale:.2f}).", data,
                       lambda: capture_set_figure(cs, plan=plan, part=spec.part))


def _rest_data(part_file: str, ex: Path) -> tuple[dict[str, Any], Any, Any]:
    """One part at its final orientation between the fingers, in the tool frame G."""
    from .mechanics.stage3 import analyze_stage3
    from .push_distance import _icr

    spec, tool, pc, rot = _figure_corner(ex, part_file)
    res = analyze_stage3(pc.corner, tool.tool.with_rotation(rot.gamma))
    th = res.theta_f
    outline_p = pc.to_part_frame(spec.part.vertices)
    outline_g = rotate(outline_p, th) + np.asarray(res.vertex)
    icr = _icr(np.asarray(th), res.alpha, np.asarray(res.finger_n), np.asarray(res.finger_m))
    d = {"part": part_file, "corner_index": pc.source_index,
         "alpha_deg": math.degrees(res.alpha), "com_part_mm": list(res.com_part),
         "gamma_deg": math.degrees(res.gamma), "finger_n_mm": list(res.finger_n),
         "finger_m_mm": list(res.finger_m), "theta_f_deg": math.degrees(th),
         "vertex_mm": list(res.vertex), "com_mm": list(res.com), "icr_mm": icr.tolist(),
         "outline_mm": outline_g.tolist()}
    return d, res, outline_g


def figure_7(examples: str | os.PathLike[str] | None = None) -> PaperFigure:
    """Fig. 7: the final orientation of two different parts (eq. 9: r = 0).

    At rest the CoM lies on the line along the push through the ICR, the intersection of the
    two contact normals (§II).
    """
    ex = _examples(examples)
    items = [_rest_data(p, ex) for p in FIGURE_PARTS["7"]]
    data = {"tool": FIGURE_TOOL, "parts": [d for d, _, _ in items]}

    def draw() -> Any:
        from .plotting import plot_rest_pose, pyplot

        fig, axes = pyplot().subplots(1, len(items), figsize=(5 * len(items), 4.6))
        for ax, (d, res, outline) in zip(np.atleast_1d(axes), items, strict=True):
            plot_rest_pose(res, outline, d["icr_mm"], ax)
            ax.set_title(f"{d['part'].removesuffix('.yaml')}: α = {d['alpha_deg']:.0f}°, "
                         f"ϑ_f = {d['theta_f_deg']:.1f}°", fontsize=9)
        fig.suptitle("Fig. 7: the final orientation, CoM on the push line through the ICR",
                     fontsize=10)
        fig.tight_layout()
        return fig

    return PaperFigure("7", "fig07-final-orientation",
                       "The final orientation for two different objects: the centre of mass "
                       "on the line along the push through the ICR.", data, draw)


def figure_8(examples: str | os.PathLike[str] | None = None) -> PaperFigure:
    """Fig. 8: ᴳT(ϑ) (eq. 12) and ᴳT_y(ϑ) (eq. 13) of Table I's middle row at its γ."""
    ex = _examples(examples)
    part_file = FIGURE_PARTS["8"][0]
    _, _, pc, rot = _figure_corner(ex, part_file)
    res = rot.stage3
    data = {"part": part_file, "tool": FIGURE_TOOL, "corner_index": pc.source_index,
            **_stage3_data(res)}

    def draw() -> Any:
        from .plotting import plot_stage3

        return plot_stage3(res)

    return PaperFigure("8", "fig08-stage3",
                       "The plot of the tip of (a) ᴳT(ϑ), (b) ᴳT_y(ϑ), with the minimum ϑ_f "
                       "(eqs. 12–15).", data, draw)


def figures_9_10(examples: str | os.PathLike[str] | None = None) -> PaperFigure:
    """Figs. 9–10: no minimum at γ = 0 (task failure), and a stable rest at the γ of eq. 16."""
    from .mechanics.stage3 import analyze_stage3

    ex = _examples(examples)
    part_file = FIGURE_PARTS["9-10"][0]
    _, tool, pc, rot = _figure_corner(ex, part_file)
    fail = analyze_stage3(pc.corner, tool.tool.with_rotation(0.0))
    better = rot.stage3
    data = {"part": part_file, "tool": FIGURE_TOOL, "corner_index": pc.source_index,
            "fig9": _stage3_data(fail), "fig10": _stage3_data(better)}

    def draw() -> Any:
        from .plotting import plot_stage3

        return plot_stage3(fail, better)

    return PaperFigure("9-10", "fig09-10-failure-and-better-tool",
                       "The case leading to a task failure (γ = 0: ᴳT_y has no minimum) and "
                       "the improved stability of a proper tool configuration (γ of eq. 16).",
                       data, draw)


def wiggle_friction(ratio: Any, phase: Any) -> Any:
    """The in-plane share of the Coulomb friction at a contact wiggled vertically (Fig. 12).

    The friction force opposes the contact's relative velocity (v_t, v_z): its in-plane
    sliding velocity v_t (from the part's rotation, r × ϑ̇) and the finger's vertical velocity
    v_z = V cos(phase) of the wiggle z = A sin(ωt), V = Aω. Its magnitude is μ_c F_n, so the
    share left in the plane, against the sliding, is

        f_t / (μ_c F_n) = 1 / sqrt(1 + (V/v_t)² cos² phase),

    with ``ratio`` = V/v_t. Over a period it averages (2/π) K(−ratio²) (K the complete
    elliptic integral of the first kind), about (2/π) ln(4 ratio)/ratio for a fast wiggle:
    the friction left in the plane falls as the wiggle speeds up, and at rest (v_t → 0) none
    is left (§II-C). Broadcasts.

    Examples
    --------
    >>> float(wiggle_friction(0.0, 1.0)), float(wiggle_friction(3.0, 0.0))
    (1.0, 0.31622776601683794)
    """
    k = np.asarray(ratio, dtype=float)
    c = np.cos(np.asarray(phase, dtype=float))
    return 1.0 / np.sqrt(1.0 + (k * c) ** 2)


#: The ratios V/v_t of peak wiggle speed to in-plane sliding speed drawn in Fig. 12.
FIG12_RATIOS = (0.0, 1.0, 3.0, 10.0)


def figure_12(examples: str | os.PathLike[str] | None = None) -> PaperFigure:
    """Fig. 12: the forces at a contact with friction while the fingers wiggle (§II-C).

    (a) the contact's relative velocity, the sum of the finger's vertical velocity and the
    part's in-plane sliding, and the friction force against it, inside the friction cone,
    at one instant; (b) the in-plane share of the friction over a wiggle period for several
    ratios of wiggle speed to sliding speed (:func:`wiggle_friction`), and its mean.
    """
    phase = np.linspace(0.0, 2 * math.pi, 241)
    curves = [{"ratio": k, "share": wiggle_friction(k, phase).tolist(),
               "mean": float(np.mean(wiggle_friction(k, phase[:-1])))} for k in FIG12_RATIOS]
    mu = FIG4_MU
    instant: dict[str, Any] = {"ratio": 3.0, "phase_deg": 30.0, "mu_contact": mu}
    vt, vz = 1.0, 3.0 * math.cos(math.radians(30.0))
    speed = math.hypot(vt, vz)
    instant.update({"velocity": [vt, vz], "friction": [-mu * vt / speed, -mu * vz / speed],
                    "in_plane_share": float(wiggle_friction(3.0, math.radians(30.0)))})
    data = {"phase_deg": _deg(phase), "curves": curves, "instant": instant}

    def draw() -> Any:
        from .plotting import plot_wiggle_friction

        return plot_wiggle_friction(data)

    return PaperFigure("12", "fig12-wiggle-friction",
                       "The forces at the contact point with friction while the fingers move "
                       "up and down: the friction opposes the sum of the vertical and the "
                       "sliding velocity, and its share in the plane falls as the wiggle gets "
                       "faster.", data, draw)


#: Fig. 11's finger friction (as Fig. 4's).
FIG11_MU = 0.3


def figure_11(examples: str | os.PathLike[str] | None = None) -> PaperFigure:
    """Fig. 11: the friction cones at the two contacts and the lines u and v (eq. 17).

    Table I's middle row at its γ with μ_c = 0.3: the part may rest wherever its CoM lies
    between u and v (:func:`pushplan.mechanics.friction.friction_ambiguity`); drawn at the
    upper end of the rest interval, where the CoM crosses v.
    """
    from .mechanics.friction import contact_normals, friction_ambiguity
    from .mechanics.stage3 import com_path, vertex_position
    from .push_distance import _icr

    ex = _examples(examples)
    part_file = FIGURE_PARTS["11"][0]
    spec, tool, pc, rot = _figure_corner(ex, part_file)
    tl = tool.tool.with_rotation(rot.gamma)
    fa = friction_ambiguity(pc.corner, tl, FIG11_MU)
    lo, hi = fa.domain
    th = np.linspace(lo, hi, 181)
    u, v = fa.lines(th)
    tx = com_path(th, fa.alpha, fa.com_part, fa.finger_n, fa.finger_m)[:, 0]
    show = fa.interval[1]
    n_m, n_n = contact_normals(show, fa.alpha)
    c = vertex_position(show, fa.alpha, fa.finger_n, fa.finger_m)
    outline = rotate(pc.to_part_frame(spec.part.vertices), show) + c
    us, vs = fa.lines(show)
    icr = _icr(np.asarray(show), fa.alpha, np.asarray(fa.finger_n), np.asarray(fa.finger_m))
    com = com_path(show, fa.alpha, fa.com_part, fa.finger_n, fa.finger_m)
    data = {"part": part_file, "tool": FIGURE_TOOL, "corner_index": pc.source_index,
            "alpha_deg": math.degrees(fa.alpha), "com_part_mm": list(fa.com_part),
            "gamma_deg": math.degrees(fa.gamma), "finger_n_mm": list(fa.finger_n),
            "finger_m_mm": list(fa.finger_m), "mu_contact": fa.mu_contact,
            "theta_f_deg": math.degrees(fa.theta_f), "interval_deg": _deg(fa.interval),
            "width_deg": math.degrees(fa.width), "domain_deg": _deg(fa.domain),
            "theta_deg": _deg(th), "u_mm": u.tolist(), "v_mm": v.tolist(),
            "com_x_mm": tx.tolist(),
            "shown": {"theta_deg": math.degrees(show), "u_mm": float(us), "v_mm": float(vs),
                      "normal_m": n_m.tolist(), "normal_n": n_n.tolist(),
                      "vertex_mm": c.tolist(), "com_mm": com.tolist(), "icr_mm": icr.tolist(),
                      "outline_mm": outline.tolist()}}

    def draw() -> Any:
        return fa.plot(show)

    return PaperFigure("11", "fig11-friction-cones",
                       "The forces acting on the object during pushing by fingers with "
                       "friction: the friction cones at N and M and the lines u and v; the "
                       "part may rest wherever its centre of mass lies between them (eq. 17).",
                       data, draw)


#: Figs. 13–14: the initial orientations of the part in the tool frame (the paper's), the
#: push distance (mm), the finger friction, and the wiggle of Fig. 14 (amplitude mm, Hz).
FIG13_STARTS_DEG = (20.0, 44.0, 81.0)
FIG14_STARTS_DEG = (23.0, 67.0, 87.0)
FIG13_DISTANCE = 150.0
FIG13_MU = 0.3
FIG14_WIGGLE = (3.0, 1.0)
#: The tool speed of Figs. 13–14's pushes (mm/s): it sets the travel per wiggle period.
FIG13_SPEED = 10.0


def _start_scene(part: Any, pc: Any, tool: Any, region: Any, theta0: float, tool_start: Any,
                 *, distance: float, mu: float, wiggle: Any, gap: float = 2.0) -> Any:
    """The part at ϑ_0 in the tool frame, its vertex mid-way across the capture interval of
    eq. (6) at ϑ_0, ``gap`` ahead of the foremost finger; the scene in the world."""
    from .geometry import Pose
    from .sim.scene import PushScene

    left, right = region.bounds(theta0)
    cx = 0.5 * (float(left) + float(right))
    eff = pc.effective_frame
    back = rotate([-eff.x, -eff.y], -eff.theta)
    body = Pose(cx, 0.0, theta0).compose(Pose(float(back[0]), float(back[1]), -eff.theta))
    lowest = float(np.min(body.apply(part.vertices)[:, 1]))
    top = max(float(tool.n[1]), float(tool.m[1])) + tool.finger_radius + gap
    body = Pose(body.x, body.y + top - lowest, body.theta)
    n, m = tool.n, tool.m
    return PushScene(outline=part.outline, com=part.com, part_pose=tool_start.compose(body),
                     finger_n=(float(n[0]), float(n[1])), finger_m=(float(m[0]), float(m[1])),
                     tool_start=tool_start, push_distance=distance,
                     finger_radius=tool.finger_radius, mu_contact=mu, wiggle=wiggle,
                     speed=FIG13_SPEED)


def _push_runs(examples: str | os.PathLike[str] | None, starts_deg: tuple[float, ...],
               wiggle: Any, engine: str) -> tuple[dict[str, Any], list[Any], list[Any], Any]:
    """Figs. 13–14: Table I's middle row pushed from three orientations, ω = 0 (§III)."""
    from .geometry import Pose
    from .mechanics.stage2 import capture_region

    ex = _examples(examples)
    part_file = FIGURE_PARTS["13-14"][0]
    spec, tool, pc, rot = _figure_corner(ex, part_file)
    tl = tool.tool.with_rotation(rot.gamma)
    region = capture_region(pc, tl, FIG13_MU)
    # ψ = ω + φ − ϑ_f + π/2 with ω = 0 (§III): the pushed corner's x_P ends at 0°.
    psi = pc.frame.theta - rot.stage3.theta_f + math.pi / 2
    g = Pose(0.0, 0.0, psi - math.pi / 2)
    scenes = [_start_scene(spec.part, pc, tl, region, math.radians(a), g,
                           distance=FIG13_DISTANCE, mu=FIG13_MU, wiggle=wiggle)
              for a in starts_deg]
    if engine == "quasistatic":
        from .sim.quasistatic import simulate_pushes

        outs = simulate_pushes(scenes, record=False)
    elif engine == "mujoco":
        from .sim.mujoco import MujocoSettings, run_pushes

        outs = run_pushes(scenes, MujocoSettings(speed=50.0), progress=False)
    else:
        raise InputError("engine", engine, "'quasistatic' or 'mujoco'")
    finals = [math.degrees(o.final_pose.theta) for o in outs]
    data = {"part": part_file, "tool": FIGURE_TOOL, "engine": engine,
            "corner_index": pc.source_index, "gamma_deg": math.degrees(rot.gamma),
            "theta_f_deg": math.degrees(rot.stage3.theta_f), "target_deg": 0.0,
            "push_direction_deg": math.degrees(psi), "push_distance_mm": FIG13_DISTANCE,
            "mu_contact": FIG13_MU,
            "wiggle": None if wiggle is None else {"amplitude_mm": wiggle.amplitude,
                                                   "frequency_hz": wiggle.frequency},
            "runs": [{"start_theta_deg": a, "start_pose": _pose_deg(sc.part_pose),
                      "final_pose": _pose_deg(o.final_pose), "success": o.success,
                      "settle_distance_mm": o.settle_distance}
                     for a, sc, o in zip(starts_deg, scenes, outs, strict=True)],
            "final_theta_deg": finals, "spread_deg": max(finals) - min(finals)}
    return data, scenes, outs, spec.part


def _pose_deg(p: Any) -> dict[str, float]:
    return {"x_mm": p.x, "y_mm": p.y, "theta_deg": math.degrees(p.theta)}


def _draw_runs(scenes: list[Any], outs: list[Any], title: str) -> Any:
    from .plotting import plot_push_outcomes, pyplot

    fig, ax = pyplot().subplots(figsize=(7, 6))
    plot_push_outcomes(scenes, outs, ax, title=title)
    fig.tight_layout()
    return fig


def figure_13(examples: str | os.PathLike[str] | None = None, *,
              engine: str = "quasistatic") -> PaperFigure:
    """Fig. 13: a simple push (no wiggle) of Table I's middle row from the paper's three
    orientations, 20°, 44° and 81°, with finger friction: the final orientations spread."""
    data, scenes, outs, _ = _push_runs(examples, FIG13_STARTS_DEG, None, engine)

    def draw() -> Any:
        return _draw_runs(scenes, outs, f"Fig. 13: simple pushing, μ_c = {FIG13_MU:g} "
                          f"({engine})")

    return PaperFigure("13", "fig13-simple-push",
                       "Simple pushing operation: three initial positions, pushed without "
                       "wiggling; the finger friction leaves the final orientation uncertain.",
                       data, draw)


def figure_14(examples: str | os.PathLike[str] | None = None, *,
              engine: str = "quasistatic") -> PaperFigure:
    """Fig. 14: the same push with the fingers wiggled (§II-C), from 23°, 67° and 87°."""
    from .sim.scene import Wiggle

    data, scenes, outs, _ = _push_runs(examples, FIG14_STARTS_DEG, Wiggle(*FIG14_WIGGLE),
                                       engine)

    def draw() -> Any:
        return _draw_runs(scenes, outs, f"Fig. 14: pushing with wiggling, μ_c = {FIG13_MU:g} "
                          f"({engine})")

    return PaperFigure("14", "fig14-wiggle-push",
                       "Improving positioning accuracy by pushing with wiggling: the same "
                       "push from three other positions, the fingers moving up and down.",
                       data, draw)


#: Every figure function, in the paper's order.
FIGURES: tuple[Callable[..., PaperFigure], ...] = (
    figure_4, figure_4b, figure_7, figure_8, figures_9_10, figure_11, figure_12, figure_13,
    figure_14)
#: The file stems of :data:`FIGURES`, in the same order (checked before anything is drawn).
FIGURE_NAMES = ("fig04-capture-region", "fig04b-capture-tiers", "fig07-final-orientation",
                "fig08-stage3", "fig09-10-failure-and-better-tool", "fig11-friction-cones",
                "fig12-wiggle-friction", "fig13-simple-push", "fig14-wiggle-push")


def paper_figures(examples: str | os.PathLike[str] | None = None) -> list[PaperFigure]:
    """Every figure pushplan computes, in the paper's order."""
    return [f(examples) for f in FIGURES]


def write_figures(out: str | os.PathLike[str], *, force: bool = False,
                  examples: str | os.PathLike[str] | None = None,
                  figures: list[PaperFigure] | None = None) -> list[Path]:
    """Draw every figure into the folder ``out``: ``NAME.png`` and ``NAME.json`` each.

    Refuses to overwrite existing files unless ``force``; creates ``out`` if needed, but
    not a missing folder above it (like every output path). Returns the paths written.
    """
    from .output import check_output_path, check_parent_folder, write_atomic
    from .plotting import save_figure

    folder = check_parent_folder(out, field="--out")
    if folder.exists() and not folder.is_dir():
        raise InputError("--out", str(out), "a folder")
    names = [f.name for f in figures] if figures is not None else list(FIGURE_NAMES)
    if folder.is_dir():
        for name in names:
            check_output_path(folder / f"{name}.png", force=force, field="--out")
            check_output_path(folder / f"{name}.json", force=force, field="--out")
    figs = figures if figures is not None else paper_figures(examples)
    folder.mkdir(exist_ok=True)
    targets = [(f, folder / f"{f.name}.png", folder / f"{f.name}.json") for f in figs]
    written: list[Path] = []
    for f, png, js in targets:
        save_figure(f.draw(), png, force=force, field="--out")
        write_atomic(js, json.dumps(f.to_json(), indent=1, allow_nan=False) + "\n",
                     force=force, field="--out")
        written += [png, js]
    return written
