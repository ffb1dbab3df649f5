"""Which finger friction and which wiggling reproduce the spreads of Figs. 13 and 14?

The paper pushed the Table I row 5 part (α = 90°, T = (39.6, 30.2) mm, the Table I tool
at γ = 14.8°) 150 mm from three initial orientations relative to the tool: 20°, 44°, 81°
without wiggling, measuring a spread Δϑ_f = 9° (Fig. 13), and 23°, 67°, 87° with wiggling,
measuring 0.6° (Fig. 14). This script simulates both with the own quasi-static simulator:
the spread without wiggling as a function of μ_c, and with wiggling as a function of the
vertical speed of the fingers, and solves for the values that give 9° and 0.6°. It prints
the tables of ``docs/simulator.md`` ("Figs. 13 and 14") and, with ``--plot DIR``, draws
the two figures and an animation.

Run: ``python examples/fig13_14.py [--plot DIR]``.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from pushplan import Corner, Tool, friction_ambiguity
from pushplan.geometry import Pose
from pushplan.sim import Wiggle, corner_scene, simulate_pushes

ROW5 = Corner(math.radians(90.0), (39.6, 30.2))
TOOL = Tool((-28.5, -2.5), (29.4, -2.5), math.radians(14.8))  # Table I, row 5: γ = 14.8°
FIG13 = (20.0, 44.0, 81.0)
FIG14 = (23.0, 67.0, 87.0)
PUSH = 150.0  # mm (§III)
SPEED = 10.0  # mm/s


def _scenes(starts: tuple[float, ...], mu: float, wiggle: Wiggle | None) -> list:
    # The tool turned so that the part ends at ω = 0 in the world (ψ = ω − ϑ_f + π/2).
    theta_f = friction_ambiguity(ROW5, TOOL, 0.0).theta_f
    pose = Pose(0.0, 0.0, -theta_f)
    return [corner_scene(ROW5, TOOL, math.radians(a), push_distance=PUSH, mu_contact=mu,
                         wiggle=wiggle, speed=SPEED, tool_pose=pose, clearance=8.0)
            for a in starts]


def spread(starts: tuple[float, ...], mu: float, wiggle: Wiggle | None) -> tuple[float, list]:
    out = simulate_pushes(_scenes(starts, mu, wiggle), record=False)
    th = [math.degrees(o.final_pose.theta) for o in out]
    return max(th) - min(th), th


def solve(f: object, lo: float, hi: float, target: float, log: bool = False) -> float:
    """Bisection for f(x) = target on [lo, hi] (f monotone)."""
    g = f  # type: ignore[assignment]
    a, b = (math.log(lo), math.log(hi)) if log else (lo, hi)
    fa = g(math.exp(a) if log else a) - target  # type: ignore[operator]
    for _ in range(30):
        m = 0.5 * (a + b)
        fm = g(math.exp(m) if log else m) - target  # type: ignore[operator]
        if (fm > 0) == (fa > 0):
            a, fa = m, fm
        else:
            b = m
    m = 0.5 * (a + b)
    return math.exp(m) if log else m


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plot", metavar="DIR", help="draw Figs. 13-14 and a GIF into DIR")
    args = ap.parse_args()

    print("Fig. 13 (no wiggling, starts 20°, 44°, 81°, 150 mm): spread against μ_c\n")
    print("| μ_c | rest interval | final orientations (world) | Δϑ_f |")
    print("| --- | --- | --- | --- |")
    for mu in (0.05, 0.08, 0.1, 0.2, 0.3, 0.4, 0.5):
        d, th = spread(FIG13, mu, None)
        a0, a1 = (math.degrees(v) for v in friction_ambiguity(ROW5, TOOL, mu).interval)
        print(f"| {mu:g} | {a0:.1f}° – {a1:.1f}° | "
              f"{', '.join(f'{t:+.2f}°' for t in th)} | {d:.2f}° |")
    mu9 = solve(lambda m: spread(FIG13, m, None)[0], 0.02, 0.3, 9.0)
    print(f"\nΔϑ_f = 9° at μ_c = {mu9:.3f}\n")

    print("Fig. 14 (wiggling at 1 Hz, starts 23°, 67°, 87°, 150 mm at 10 mm/s): spread "
          "against the amplitude, for μ_c = "
          f"{mu9:.3f} and 0.4\n")
    print("| amplitude (mm) | peak vertical speed / push speed | Δϑ_f, μ_c = "
          f"{mu9:.3f} | Δϑ_f, μ_c = 0.4 |")
    print("| --- | --- | --- | --- |")
    for amp in (0.05, 0.1, 0.2, 0.5, 1.0, 2.0):
        w = Wiggle(amp, 1.0)
        d1, _ = spread(FIG14, mu9, w)
        d2, _ = spread(FIG14, 0.4, w)
        print(f"| {amp:g} | {2 * math.pi * amp / SPEED:.3f} | {d1:.3f}° | {d2:.3f}° |")
    amps = {}
    for mu in (mu9, 0.4):
        amp = amps[mu] = solve(lambda a, mu=mu: -spread(FIG14, mu, Wiggle(a, 1.0))[0], 0.01,
                               2.0, -0.6, log=True)
        print(f"\nμ_c = {mu:.3f}: Δϑ_f = 0.6° at an amplitude of {amp:.3f} mm at 1 Hz "
              f"(peak vertical speed {2 * math.pi * amp:.2f} mm/s = "
              f"{2 * math.pi * amp / SPEED:.3f} × the push speed)")
    nodiff, th14 = spread(FIG14, mu9, None)
    print(f"\nWithout wiggling, Fig. 14's starts at μ_c = {mu9:.3f} would spread "
          f"{nodiff:.2f}° ({', '.join(f'{t:+.2f}°' for t in th14)}).")

    if args.plot:
        from pushplan.plotting import animate_push, plot_fig13_14, save_figure

        out = Path(args.plot)
        s13 = _scenes(FIG13, mu9, None)
        s14 = _scenes(FIG14, mu9, Wiggle(amps[mu9], 1.0))
        o13, o14 = simulate_pushes(s13), simulate_pushes(s14)
        save_figure(plot_fig13_14((s13, o13), (s14, o14)), out / "fig13_14.png", force=True)
        animate_push(s13[0], o13[0], out / "push.gif", force=True)
        print(f"\nwrote {out / 'fig13_14.png'} and {out / 'push.gif'}")


if __name__ == "__main__":
    main()
